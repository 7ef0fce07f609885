//! Our own Dormand–Prince 8(5,3) integrator (DOP853) with 7th-order dense output and event
//! location, for small fixed-size systems.
//!
//! # Method
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I: Nonstiff
//! Problems*, 2nd ed., Springer 1993, Sec. II.5 and II.10 (code `dop853.f`): an explicit 12-stage
//! Runge–Kutta method of order 8, error estimated by the embedded 5th- and 3rd-order
//! solutions, step size chosen by the standard controller of `dop853.f`, and a continuous
//! extension of order 7 that costs three extra evaluations per step, only for steps where it is
//! asked for.
//!
//! # Events
//! An event is a guard function `g(t, y)` with a direction (rising, falling, or either) and a
//! flag saying whether it ends the integration. After each accepted step the guards are
//! evaluated at the step's end; a sign change in the requested direction is located on the
//! dense output with Brent's method ([`crate::math::brent`]) to machine precision in `t`, and the
//! state at the event is the dense output there. A guard that *starts* at exactly zero (the
//! liftoff guard `r − l0` at touchdown) is not an event at the start: its sign is unknown until
//! it leaves zero, and if the first step ends on the requested side the dense output is sampled
//! inside the step, evenly and then geometrically closer to the start, to find where it
//! returned. A guard that should start at zero must be exactly zero there: one that is only
//! within rounding of zero may be reported as an event at the start. Events come back as data ([`EventHit`]), in time
//! order, as in SciPy's `solve_ivp`.
//!
//! # Why not a crate
//! The SLIP ground truth needs DOP853's accuracy per function evaluation *and* events located
//! on its 7th-order interpolant. When this module was written, the Rust ODE crates either had
//! no DOP853 with event location (russell's `russell_ode` has DOP853 and dense output but no
//! event functions; `diffsol` targets stiff and large systems and locates events on a
//! lower-order interpolant), or located events wrongly (`ode_solvers` has DOP853 but its
//! solout-based stop condition only truncates at the end of a step, so the event time is off by
//! up to a whole step). Heap-allocated `Vec` states in those crates also cost more than the
//! stance itself for a 4-component system. This implementation is generic over `[f64; N]` and
//! allocates nothing per step.

#[cfg(target_arch = "x86_64")]
mod avx;
mod dop853;
mod error;
mod lanes;
mod lockstep;
mod tableau;

use crate::math::brent::brent;
pub use dop853::{DenseOutput, Dop853};
pub use error::OdeError;
pub use lanes::{Arithmetic, LaneVector, Lanes};
pub use lockstep::{integrate_four_lanes, integrate_lanes, LaneProblem, LaneSystem};
pub(crate) use lockstep::{integrate_in, LaneNumbers};

/// A first-order system `y' = f(t, y)` with `N` components, over numbers `T`: `f64` for one
/// problem, [`LaneVector`]s for several integrated in lockstep ([`integrate_lanes`]).
pub trait OdeSystem<const N: usize, T = f64> {
    /// The right-hand side `f(t, y)`.
    fn derivative(&self, t: T, y: &[T; N]) -> [T; N];
}

/// Integrator settings, built by [`Options::with_tolerance`] and refined by the checked
/// `with_…` methods, so every value the integrator reads has passed its rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    relative_tolerance: f64,
    absolute_tolerance: f64,
    max_step: f64,
    initial_step: Option<f64>,
    max_steps: usize,
}

/// Smallest tolerance accepted: below it the error estimate is dominated by rounding.
pub const MIN_TOLERANCE: f64 = 1e-15;
/// Largest tolerance accepted.
pub const MAX_TOLERANCE: f64 = 1e-2;

impl Options {
    /// Relative and absolute tolerance both `tolerance`, which must lie in
    /// [`MIN_TOLERANCE`, `MAX_TOLERANCE`]; at most 100 000 steps.
    pub fn with_tolerance(tolerance: f64) -> Result<Self, OdeError> {
        check_tolerance("tolerance", tolerance)?;
        Ok(Options {
            relative_tolerance: tolerance,
            absolute_tolerance: tolerance,
            max_step: f64::INFINITY,
            initial_step: None,
            max_steps: 100_000,
        })
    }

    /// The same options with absolute tolerance `tolerance` (same rule as the relative one).
    pub fn with_absolute_tolerance(self, tolerance: f64) -> Result<Self, OdeError> {
        Ok(Options {
            absolute_tolerance: check_tolerance("absolute_tolerance", tolerance)?,
            ..self
        })
    }

    /// The same options with a first step of `step` (finite, > 0) instead of the automatic
    /// choice.
    pub fn with_initial_step(self, step: f64) -> Result<Self, OdeError> {
        Ok(Options {
            initial_step: Some(positive("initial_step", step)?),
            ..self
        })
    }

    /// The same options with steps of at most `step` (> 0; infinite means no limit).
    pub fn with_max_step(self, step: f64) -> Result<Self, OdeError> {
        if !(step > 0.0) {
            return Err(OdeError::invalid(
                "max_step",
                step,
                "must be greater than zero",
            ));
        }
        Ok(Options {
            max_step: step,
            ..self
        })
    }

    /// The same options with at most `steps` (≥ 1) accepted steps before
    /// [`OdeError::StepLimit`].
    pub fn with_max_steps(self, steps: usize) -> Result<Self, OdeError> {
        if steps == 0 {
            return Err(OdeError::invalid("max_steps", 0.0, "must be at least 1"));
        }
        Ok(Options {
            max_steps: steps,
            ..self
        })
    }

    /// Relative tolerance per component.
    pub fn relative_tolerance(&self) -> f64 {
        self.relative_tolerance
    }

    /// Absolute tolerance per component.
    pub fn absolute_tolerance(&self) -> f64 {
        self.absolute_tolerance
    }

    /// Largest step size.
    pub fn max_step(&self) -> f64 {
        self.max_step
    }

    /// First step size; `None` chooses it automatically (`hinit` of `dop853.f`).
    pub fn initial_step(&self) -> Option<f64> {
        self.initial_step
    }

    /// Maximum number of accepted steps.
    pub fn max_steps(&self) -> usize {
        self.max_steps
    }
}

/// `value` when it is finite and greater than zero (the same rule, in the same words, as the
/// model's inputs).
fn positive(name: &'static str, value: f64) -> Result<f64, OdeError> {
    if !value.is_finite() {
        Err(OdeError::invalid(name, value, "must be a finite number"))
    } else if value > 0.0 {
        Ok(value)
    } else {
        Err(OdeError::invalid(name, value, "must be greater than zero"))
    }
}

/// `tolerance` when it lies in [`MIN_TOLERANCE`, `MAX_TOLERANCE`].
fn check_tolerance(name: &'static str, tolerance: f64) -> Result<f64, OdeError> {
    positive(name, tolerance)?;
    if !(MIN_TOLERANCE..=MAX_TOLERANCE).contains(&tolerance) {
        return Err(OdeError::invalid(
            name,
            tolerance,
            format!("must lie in [{MIN_TOLERANCE:e}, {MAX_TOLERANCE:e}]"),
        ));
    }
    Ok(tolerance)
}

/// Which sign changes of a guard count as its event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either way.
    Either,
}

/// How an event is detected and what it does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Event {
    /// The sign change that counts.
    pub direction: Direction,
    /// Whether the event ends the integration.
    pub terminal: bool,
}

/// `M` guard functions `g_i(t, y)` whose zeros are events.
pub trait EventFunctions<const N: usize, const M: usize> {
    /// How each guard's zeros are detected and whether they stop the integration.
    fn events(&self) -> [Event; M];
    /// The value of guard `index` at `(t, y)`.
    fn guard(&self, index: usize, t: f64, y: &[f64; N]) -> f64;
}

/// A located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Which guard.
    pub index: usize,
    /// When.
    pub t: f64,
    /// The state there (from the dense output).
    pub y: [f64; N],
}

/// What the caller sees while [`integrate`] runs.
pub trait Observer<const N: usize> {
    /// Called for every located event, in time order, the terminal one last.
    fn event(&mut self, _hit: &EventHit<N>) {}
    /// Whether [`Observer::step`] should be called (it costs three evaluations per step).
    fn wants_steps(&self) -> bool {
        false
    }
    /// Called with the dense output of every accepted step and the time up to which it is
    /// part of the solution (the step's end, or the terminal event inside it).
    fn step(&mut self, _dense: &DenseOutput<N>, _until: f64) {}
}

/// An observer that ignores everything.
impl<const N: usize> Observer<N> for () {}

/// How [`integrate`] ended and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// The terminal event, or `None` when `t_end` was reached first.
    pub terminal_event: Option<EventHit<N>>,
    /// Final time.
    pub t: f64,
    /// Final state.
    pub y: [f64; N],
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Where the dense output is sampled, as fractions of the step, to find where a guard that
/// started at zero returned through zero: evenly across the step, then geometrically towards
/// its start (down to 16⁻¹³ of the step), for a dip far shorter than the step.
const START_SAMPLES: [f64; 27] = {
    let mut f = [0.0; 27];
    let mut i = 0;
    while i < 15 {
        f[i] = (15 - i) as f64 / 16.0;
        i += 1;
    }
    let mut scale = 1.0 / 256.0;
    while i < 27 {
        f[i] = scale;
        scale /= 16.0;
        i += 1;
    }
    f
};

/// Integrates from `(t0, y0)` to the first terminal event or `t_end`, reporting events to
/// `observer`.
///
/// Always inlined, so that a caller compiled for wider vector registers (`#[target_feature]`)
/// gets the integrator's stage sums compiled for them.
#[inline(always)]
pub fn integrate<S, E, O, const N: usize, const M: usize>(
    system: &S,
    guards: &E,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    options: Options,
    observer: &mut O,
) -> Result<Solution<N>, OdeError>
where
    S: OdeSystem<N>,
    E: EventFunctions<N, M>,
    O: Observer<N>,
{
    if !(t_end > t0) {
        return Err(OdeError::invalid(
            "t_end",
            t_end,
            format!("must be after t0 = {t0}"),
        ));
    }
    let events = guards.events();
    let mut stepper = Dop853::new(system, t0, y0, options)?;
    let mut previous: [f64; M] = std::array::from_fn(|i| guards.guard(i, t0, &y0));
    loop {
        stepper.step(t_end)?;
        let (t_new, y_new) = (stepper.t(), *stepper.y());
        let current: [f64; M] = std::array::from_fn(|i| guards.guard(i, t_new, &y_new));
        let t_old = stepper.t_previous();
        let guard_values = (&previous, &current);
        // Most steps hold no event: they go on at once, before any of the work of one that may.
        let terminal = if needs_dense_output(&events, guard_values, observer) {
            locate_events(
                guards,
                &events,
                guard_values,
                (t_old, t_new),
                &stepper.dense_output(),
                observer,
            )?
        } else {
            None
        };
        if let Some(solution) = finished(terminal, t_new, &y_new, t_end, stepper.steps()) {
            return Ok(Solution {
                evaluations: stepper.evaluations(),
                ..solution
            });
        }
        previous = current;
    }
}

/// The solution when an accepted step ending at `(t_new, y_new)` ends the integration: at
/// its terminal event, or at `t_end` (evaluations left for the caller to fill in).
#[inline]
fn finished<const N: usize>(
    terminal: Option<EventHit<N>>,
    t_new: f64,
    y_new: &[f64; N],
    t_end: f64,
    steps: usize,
) -> Option<Solution<N>> {
    if let Some(hit) = terminal {
        Some(Solution {
            terminal_event: Some(hit),
            t: hit.t,
            y: hit.y,
            steps,
            evaluations: 0,
        })
    } else if t_new >= t_end {
        Some(Solution {
            terminal_event: None,
            t: t_new,
            y: *y_new,
            steps,
            evaluations: 0,
        })
    } else {
        None
    }
}

/// Whether a step whose guards go from `previous` to `current` needs [`locate_events`], and
/// with it the dense output: when `observer` wants every step, or the step may hold an event
/// ([`may_hold_events`]).
#[inline(always)]
fn needs_dense_output<const N: usize, const M: usize>(
    events: &[Event; M],
    guard_values: (&[f64; M], &[f64; M]),
    observer: &impl Observer<N>,
) -> bool {
    observer.wants_steps() || may_hold_events(events, guard_values)
}

/// Whether [`locate_events`] may find an event in a step whose guards go from `previous` to
/// `current`: a sign change in an event's direction, or a guard that leaves zero towards its
/// event side (which may have returned through zero within the step). Exactly the cases in
/// which [`locate_events`] looks further.
#[inline(always)]
fn may_hold_events<const M: usize>(
    events: &[Event; M],
    (previous, current): (&[f64; M], &[f64; M]),
) -> bool {
    (0..M).any(|i| {
        let (g0, g1) = (previous[i], current[i]);
        if g0 == 0.0 {
            !(g1 == 0.0 || leaves_zero_away(events[i].direction, g1))
        } else {
            crosses(events[i].direction, g0, g1)
        }
    })
}

/// Whether a guard that starts at zero and ends at `g1` left zero away from the side that
/// `direction` counts: that cannot be an event (a return within the same step is missed as
/// any double crossing is).
#[inline(always)]
fn leaves_zero_away(direction: Direction, g1: f64) -> bool {
    match direction {
        Direction::Rising => g1 < 0.0,
        Direction::Falling => g1 > 0.0,
        Direction::Either => false,
    }
}

/// Whether a guard going from `ga` to `g1` changes sign in `direction`.
#[inline(always)]
fn crosses(direction: Direction, ga: f64, g1: f64) -> bool {
    let rising = ga < 0.0 && g1 >= 0.0;
    let falling = ga > 0.0 && g1 <= 0.0;
    match direction {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Either => rising || falling,
    }
}

/// Locates the events of one accepted step from `t_old` to `t_new`, given the guards'
/// values at both ends, reports them (and the step, if asked for) to `observer`, and returns
/// the terminal one, on the step's dense output `dense`. Called only for steps that
/// [`needs_dense_output`] selects, each of which uses `dense`.
#[inline(never)]
fn locate_events<E, O, const N: usize, const M: usize>(
    guards: &E,
    events: &[Event; M],
    (previous, current): (&[f64; M], &[f64; M]),
    (t_old, t_new): (f64, f64),
    d: &DenseOutput<N>,
    observer: &mut O,
) -> Result<Option<EventHit<N>>, OdeError>
where
    E: EventFunctions<N, M>,
    O: Observer<N>,
{
    // Located events of this step, at most one per guard.
    let mut hits: [Option<EventHit<N>>; M] = [None; M];
    for i in 0..M {
        let (g0, g1) = (previous[i], current[i]);
        let bracket_start = if g0 == 0.0 {
            if g1 == 0.0 || leaves_zero_away(events[i].direction, g1) {
                continue;
            }
            // Sign unknown at the start: find the last sample of the other sign.
            let h = t_new - t_old;
            // The latest sample of the other sign brackets the return with t_new.
            START_SAMPLES
                .iter()
                .map(|f| {
                    let t = t_old + h * f;
                    (t, guards.guard(i, t, &d.eval(t)))
                })
                .find(|&(_, g)| g != 0.0 && g.signum() != g1.signum())
        } else {
            Some((t_old, g0))
        };
        let Some((ta, ga)) = bracket_start else {
            continue;
        };
        if !crosses(events[i].direction, ga, g1) {
            continue;
        }
        let t = brent(
            |t| guards.guard(i, t, &d.eval(t)),
            (ta, ga),
            (t_new, g1),
            0.0,
            100,
        )?;
        hits[i] = Some(EventHit {
            index: i,
            t,
            y: d.eval(t),
        });
    }
    // In time order; `None`s last.
    hits.sort_by(|a, b| match (a, b) {
        (Some(a), Some(b)) => a.t.total_cmp(&b.t),
        _ => b.is_some().cmp(&a.is_some()),
    });
    let terminal = hits
        .iter()
        .flatten()
        .find(|h| events[h.index].terminal)
        .copied();
    let until = terminal.map_or(t_new, |h| h.t);
    for hit in hits.iter().flatten().filter(|h| h.t <= until) {
        observer.event(hit);
    }
    if observer.wants_steps() {
        observer.step(d, until);
    }
    Ok(terminal)
}

#[cfg(test)]
mod tests;
