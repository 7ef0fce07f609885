//! Many problems of one form integrated `L` at a time in lockstep.
//!
//! [`integrate_lanes`] keeps `L` problems in the lanes of one structure of arrays
//! ([`LaneVector`]s) and advances them together: every iteration makes one attempt in each
//! lane, with the lane's own step size, error norm and controller state, so a lane accepts or
//! rejects independently of the others. After an accepted step a lane's events are located
//! on its own dense output (built for that lane alone, through the scalar stepper, when the
//! step may hold an event), exactly as [`super::integrate`] locates them (the same code), and
//! a lane whose integration ends takes the next problem from the queue, so the lanes stay
//! busy until the queue runs dry.
//!
//! The expensive part of a step, the stage sums and the right-hand side, runs on all lanes at
//! once, and so do the error norms and the moves of the accepted lanes' states; the rest of the
//! bookkeeping (the controller's verdict, events) runs per lane. Each lane performs the
//! scalar integrator's operations in the same order ([`super::Arithmetic`]), so every problem
//! ends with the same bits as [`super::integrate`] gives it alone; the tests check this.
//! [`integrate_four_lanes`] chooses the lanes' numbers for the processor: AVX registers where
//! it has AVX, the portable [`Lanes`] arrays otherwise.

use super::dop853::{
    attempt_size, dense_output, error_norm, error_sums, extended_stages, first_step, step_stages,
    verdict, Stages, Verdict,
};
use super::lanes::{LaneVector, Lanes};
use super::tableau::{STAGES, STAGES_EXTENDED};
use super::{
    finished, locate_events, needs_dense_output, DenseOutput, Event, EventFunctions, Observer,
    OdeError, OdeSystem, Options, Solution,
};

/// A system of a family whose members differ in parameters, integrated `L` at a time.
pub trait LaneSystem<const N: usize, const L: usize>: OdeSystem<N> {
    /// `L` members of the family side by side, one per lane of numbers `V`.
    type Lanes<V: LaneVector<L>>: OdeSystem<N, V>;
    /// `L` lanes that all hold this member.
    fn splat<V: LaneVector<L>>(&self) -> Self::Lanes<V>;
    /// Puts this member into lane `lane` of `lanes`.
    fn put<V: LaneVector<L>>(&self, lanes: &mut Self::Lanes<V>, lane: usize);
}

/// One initial-value problem for [`integrate_lanes`]: the arguments of [`super::integrate`].
pub struct LaneProblem<S, E, O, const N: usize> {
    /// The system.
    pub system: S,
    /// Its event guards.
    pub guards: E,
    /// Its observer, handed back with the solution.
    pub observer: O,
    /// Initial time.
    pub t0: f64,
    /// Initial state.
    pub y0: [f64; N],
    /// Time at which the integration stops if no terminal event came first.
    pub t_end: f64,
}

/// The scalar state of the problem in one lane (its vectors are in the lanes' arrays).
struct Lane<S, E, O, const N: usize, const M: usize> {
    problem: LaneProblem<S, E, O, N>,
    events: [Event; M],
    /// The guards' values at `t`.
    previous: [f64; M],
    t: f64,
    t_old: f64,
    /// Proposed size of the next step.
    h: f64,
    rejected: bool,
    steps: usize,
    evaluations: usize,
}

/// `lanes[..][lane] = values`.
#[inline(always)]
fn put_lane<V: LaneVector<L>, const N: usize, const L: usize>(
    lanes: &mut [V; N],
    lane: usize,
    values: &[f64; N],
) {
    for (l, v) in lanes.iter_mut().zip(values) {
        l.set_lane(lane, *v);
    }
}

/// `lanes[..][lane]`.
#[inline(always)]
fn get_lane<V: LaneVector<L>, const N: usize, const L: usize>(
    lanes: &[V; N],
    lane: usize,
) -> [f64; N] {
    let mut values = [0.0; N];
    for (v, l) in values.iter_mut().zip(lanes) {
        *v = l.lane(lane);
    }
    values
}

/// Integrates every problem of `problems` as [`super::integrate`] would, `L` at a time in
/// lockstep in the lanes of numbers `V`, and hands each back to `done` with its solution (or
/// its error) as it finishes; problems finish in no particular order. Results are identical to [`super::integrate`]'s
/// on each problem alone, evaluation counts included.
///
/// Always inlined, so that a caller compiled for wider vector registers (`#[target_feature]`)
/// gets the whole integrator compiled for them.
#[inline(always)]
pub fn integrate_lanes<S, E, O, V, const N: usize, const M: usize, const L: usize>(
    problems: impl IntoIterator<Item = LaneProblem<S, E, O, N>>,
    options: Options,
    mut done: impl FnMut(LaneProblem<S, E, O, N>, Result<Solution<N>, OdeError>),
) where
    S: LaneSystem<N, L>,
    E: EventFunctions<N, M>,
    O: Observer<N>,
    V: LaneVector<L>,
{
    // The lanes that move on and the finite ones are bits of 32-bit masks, whatever `V` is.
    const { assert!(L <= 32, "at most 32 lanes in a 32-bit mask") };
    let mut queue = problems.into_iter();
    let mut slots: [Option<Lane<S, E, O, N, M>>; L] = std::array::from_fn(|_| None);
    let mut system: Option<S::Lanes<V>> = None;
    let zero = [V::splat(0.0); N];
    let (mut y, mut f, mut y_old) = (zero, zero, zero);
    let mut k: Stages<V, N> = [zero; STAGES_EXTENDED];
    loop {
        // Each lane's next attempt; a lane that has finished takes the next problem.
        let mut t = [0.0; L];
        let mut h = [0.0; L];
        let mut remaining = [0.0; L];
        for (lane, slot) in slots.iter_mut().enumerate() {
            loop {
                if slot.is_none() {
                    let Some(problem) = queue.next() else { break };
                    match start(problem, options) {
                        Ok((started, f0)) => {
                            let lanes =
                                system.get_or_insert_with(|| started.problem.system.splat());
                            started.problem.system.put(lanes, lane);
                            put_lane(&mut y, lane, &started.problem.y0);
                            put_lane(&mut f, lane, &f0);
                            *slot = Some(started);
                        }
                        Err((problem, e)) => {
                            done(problem, Err(e));
                            continue;
                        }
                    }
                }
                let Some(s) = slot else { break };
                match attempt_size(&options, s.steps, s.t, s.h, s.problem.t_end) {
                    Ok((size, left)) => {
                        (t[lane], h[lane], remaining[lane]) = (s.t, size, left);
                        break;
                    }
                    Err(e) => done(slot.take().expect("occupied").problem, Err(e)),
                }
            }
        }
        if slots.iter().all(Option::is_none) {
            return;
        }
        let system = system.as_ref().expect("a lane is occupied");
        let (tv, hv) = (V::from_lanes(t), V::from_lanes(h));
        k[0] = f;
        let end = step_stages(system, tv, &y, hv, &mut k);
        let (err5, err3) = error_sums(&options, &y, &end, &k);
        let err = error_norm(N, hv, err5, err3);
        let y_new = end.y;
        let mut accepted = [None; L];
        for (lane, slot) in slots.iter_mut().enumerate() {
            let Some(s) = slot else { continue };
            s.evaluations += STAGES - 1;
            match verdict(err.lane(lane), h[lane], s.rejected) {
                Verdict::Accept { h_new, .. } => accepted[lane] = Some(h_new),
                Verdict::Reject { h_new } => {
                    s.rejected = true;
                    s.h = h_new;
                }
            }
        }
        if accepted.iter().all(Option::is_none) {
            continue;
        }
        let f_new = system.derivative(tv + hv, &y_new);
        k[STAGES] = f_new;
        let mut moved = 0;
        for (lane, slot) in slots.iter_mut().enumerate() {
            let (Some(s), Some(h_new)) = (slot.as_mut(), accepted[lane]) else {
                continue;
            };
            s.evaluations += 1;
            s.rejected = false;
            s.t_old = s.t;
            s.t = if h[lane] == remaining[lane] {
                s.problem.t_end
            } else {
                s.t + h[lane]
            };
            s.h = h_new;
            s.steps += 1;
            moved |= 1 << lane;
        }
        if moved == u32::MAX >> (32 - L) {
            // Every lane moves on, the common case.
            (y_old, y, f) = (y, y_new, f_new);
        } else {
            // The accepted lanes move on, blended into whole vectors. A loop: the compiler may
            // leave an iterator's closure out of line, compiled without the caller's target
            // features.
            for i in 0..N {
                y_old[i] = y_old[i].select(y[i], moved);
                y[i] = y[i].select(y_new[i], moved);
                f[i] = f[i].select(f_new[i], moved);
            }
        }
        let mut finite = u32::MAX;
        for i in 0..N {
            finite &= y[i].finite_lanes() & f[i].finite_lanes();
        }
        for (lane, slot) in slots.iter_mut().enumerate() {
            if accepted[lane].is_none() {
                continue;
            }
            let s = slot.as_mut().expect("accepted lanes are occupied");
            let y_lane = get_lane(&y, lane);
            if finite & (1 << lane) == 0 {
                let t = s.t;
                done(
                    slot.take().expect("occupied").problem,
                    Err(OdeError::NonFinite { t }),
                );
                continue;
            }
            let LaneProblem {
                system: lane_system,
                guards,
                observer,
                ..
            } = &mut s.problem;
            let (t_old, t_new) = (s.t_old, s.t);
            let current: [f64; M] = std::array::from_fn(|i| guards.guard(i, t_new, &y_lane));
            let guard_values = (&s.previous, &current);
            // Built here, so that it is compiled with the stepping loop (for its vector
            // registers).
            let terminal = if needs_dense_output(&s.events, guard_values, observer) {
                let dense =
                    dense_output_of_lane(&*lane_system, (t_old, t_new), &y_old, &y, &k, lane);
                s.evaluations += STAGES_EXTENDED - STAGES - 1;
                locate_events(
                    &*guards,
                    &s.events,
                    guard_values,
                    (t_old, t_new),
                    &dense,
                    observer,
                )
            } else {
                Ok(None)
            };
            let end = match terminal {
                Ok(terminal) => {
                    finished(terminal, s.t, &y_lane, s.problem.t_end, s.steps).map(|solution| {
                        Ok(Solution {
                            evaluations: s.evaluations,
                            ..solution
                        })
                    })
                }
                Err(e) => Some(Err(e)),
            };
            match end {
                Some(result) => done(slot.take().expect("occupied").problem, result),
                None => s.previous = current,
            }
        }
    }
}

/// The numbers [`integrate_four_lanes`] holds its lanes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LaneNumbers {
    /// Four lanes in [`Lanes`] arrays, on any processor.
    Portable,
    /// Four lanes in one AVX register per state component (x86-64 with AVX).
    Avx,
}

impl LaneNumbers {
    /// Every kind this processor has (the tests run each).
    #[cfg(test)]
    pub(crate) fn every_available() -> impl Iterator<Item = LaneNumbers> {
        [LaneNumbers::Portable, LaneNumbers::Avx]
            .into_iter()
            .filter(|n| n.available())
    }

    /// The fastest this processor has.
    pub(crate) fn fastest() -> Self {
        if LaneNumbers::Avx.available() {
            LaneNumbers::Avx
        } else {
            LaneNumbers::Portable
        }
    }

    /// Whether this processor has them.
    pub(crate) fn available(self) -> bool {
        match self {
            LaneNumbers::Portable => true,
            #[cfg(target_arch = "x86_64")]
            LaneNumbers::Avx => std::is_x86_feature_detected!("avx"),
            #[cfg(not(target_arch = "x86_64"))]
            LaneNumbers::Avx => false,
        }
    }
}

/// [`integrate_lanes`] with four lanes, in the numbers that suit the processor: on x86-64 with
/// AVX one 256-bit register per state component, the whole integrator compiled for AVX;
/// otherwise [`Lanes`] arrays. The results are the same either way, those of
/// [`super::integrate`].
pub fn integrate_four_lanes<S, E, O, const N: usize, const M: usize>(
    problems: impl IntoIterator<Item = LaneProblem<S, E, O, N>>,
    options: Options,
    done: impl FnMut(LaneProblem<S, E, O, N>, Result<Solution<N>, OdeError>),
) where
    S: LaneSystem<N, 4>,
    E: EventFunctions<N, M>,
    O: Observer<N>,
{
    integrate_in(LaneNumbers::fastest(), problems, options, done);
}

/// [`integrate_four_lanes`] in the lanes of `numbers`, which the processor must have
/// ([`LaneNumbers::available`]).
pub(crate) fn integrate_in<S, E, O, const N: usize, const M: usize>(
    numbers: LaneNumbers,
    problems: impl IntoIterator<Item = LaneProblem<S, E, O, N>>,
    options: Options,
    done: impl FnMut(LaneProblem<S, E, O, N>, Result<Solution<N>, OdeError>),
) where
    S: LaneSystem<N, 4>,
    E: EventFunctions<N, M>,
    O: Observer<N>,
{
    assert!(
        numbers.available(),
        "the processor has no {numbers:?} lanes"
    );
    match numbers {
        // SAFETY: the processor has AVX.
        #[cfg(target_arch = "x86_64")]
        LaneNumbers::Avx => unsafe { super::avx::integrate(problems, options, done) },
        _ => integrate_lanes::<S, E, O, Lanes<4>, N, M, 4>(problems, options, done),
    }
}

/// The dense output of lane `lane`'s accepted step from `t_old` to `t_new`, built through the
/// scalar stepper from the lane's stages: a step that may hold an event is rare and seldom
/// shared by several lanes at once, so building the extended stages of all lanes costs more
/// than building them for the lanes that ask. The operations are those of the lanes, so are
/// the bits.
#[inline(always)]
fn dense_output_of_lane<S: OdeSystem<N>, V: LaneVector<L>, const N: usize, const L: usize>(
    system: &S,
    (t_old, t_new): (f64, f64),
    y_old: &[V; N],
    y: &[V; N],
    k: &Stages<V, N>,
    lane: usize,
) -> DenseOutput<N> {
    let mut k_lane: Stages<f64, N> = [[0.0; N]; STAGES_EXTENDED];
    for (stage, stage_lanes) in k_lane.iter_mut().zip(k).take(STAGES + 1) {
        *stage = get_lane(stage_lanes, lane);
    }
    let (y_old, y) = (get_lane(y_old, lane), get_lane(y, lane));
    let h = t_new - t_old;
    extended_stages(system, t_old, &y_old, h, &mut k_lane);
    dense_output(t_old, h, &y_old, &y, &k_lane)
}

/// Starts `problem`: the checks, first derivative and first step size of
/// [`super::integrate`] (through the scalar stepper, so they are its own).
#[allow(clippy::type_complexity)]
fn start<S, E, O, const N: usize, const M: usize>(
    problem: LaneProblem<S, E, O, N>,
    options: Options,
) -> Result<(Lane<S, E, O, N, M>, [f64; N]), (LaneProblem<S, E, O, N>, OdeError)>
where
    S: OdeSystem<N>,
    E: EventFunctions<N, M>,
{
    let (t0, y0, t_end) = (problem.t0, problem.y0, problem.t_end);
    if !(t_end > t0) {
        let e = OdeError::invalid("t_end", t_end, format!("must be after t0 = {t0}"));
        return Err((problem, e));
    }
    let (f0, h, evaluations) = match first_step(&problem.system, t0, &y0, &options) {
        Ok(first) => first,
        Err(e) => return Err((problem, e)),
    };
    let previous = std::array::from_fn(|i| problem.guards.guard(i, t0, &y0));
    Ok((
        Lane {
            events: problem.guards.events(),
            problem,
            previous,
            t: t0,
            t_old: t0,
            h,
            rejected: false,
            steps: 0,
            evaluations,
        },
        f0,
    ))
}
