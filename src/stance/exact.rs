//! The exact stance: numerical integration of the full SLIP stance dynamics with located
//! events. This is the project's ground truth (SPEC §2).
//!
//! # Model
//! A point mass $m$ on a massless spring leg of rest length $l_0$ and stiffness $k$, the toe
//! pinned at the origin. In Cartesian coordinates about the toe (no polar singularity),
//! $$ m\ddot{\mathbf x} = k\,(l_0 - r)\,\frac{\mathbf x}{r} - m g\,\hat{\mathbf y},
//!   \qquad r = \lVert \mathbf x \rVert, $$
//! equivalent to the polar form $m\ddot r = m r\dot\theta^2 + k(l_0 - r) - m g\cos\theta$,
//! $\dot p_\theta = m g r \sin\theta$ (SPEC §1).
//!
//! # Scaling
//! The integration runs in units of $l_0$ and $\sqrt{l_0/g}$, where the dynamics have the single
//! parameter $\kappa = k l_0/(m g)$ (the paper's dimensionless stiffness):
//! $\ddot{\mathbf x} = \kappa (1/r - 1)\,\mathbf x - \hat{\mathbf y}$. The tolerance therefore
//! means the same thing for a 1 kg hopper and an 80 kg runner.
//!
//! # Events
//! - liftoff: $r = l_0$ while rising (terminal; starts at exactly zero at touchdown);
//! - bottom: $\dot r = 0$ while rising, i.e. maximum compression (recorded);
//! - falls: the body reaches the ground $y = 0$ (terminal).
//!
//! A stance longer than [`ExactStance::max_stance_time`] is reported as `falls` (the leg never
//! returns to its rest length). A touchdown whose outward (centrifugal) acceleration is so
//! large against its compression rate that the leg compresses by less than
//! [`MIN_COMPRESSION`] `l0` (a dip too shallow for any integrator to resolve) is not
//! integrated: its stance lasts $\tau = -2\dot r_{td}/\ddot r_{td}$ and the liftoff state is
//! the second-order Taylor expansion of the dynamics at touchdown, exact to $O(\tau^2)$.

use crate::error::SlipError;
use crate::model::{CartesianState, PolarState, SlipParams};
use crate::ode::{
    integrate, integrate_lanes, Arithmetic, DenseOutput, Direction, Event, EventFunctions,
    EventHit, LaneProblem, LaneSystem, Lanes, Observer, OdeError, OdeSystem, Options, Solution,
};
use crate::stance::{NoLiftoff, StanceMap, StanceResult};

/// Smallest compression (in leg lengths) that a stance is integrated for; shallower dips are
/// expanded in a Taylor series (see the module documentation).
pub const MIN_COMPRESSION: f64 = 1e-14;

/// Default integration tolerance (SPEC §2): truth accurate to about `1e-9` relative.
pub const DEFAULT_TOLERANCE: f64 = 1e-12;

/// Ground truth: the stance integrated with DOP853 ([`crate::ode`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactStance {
    options: Options,
}

impl Default for ExactStance {
    fn default() -> Self {
        ExactStance::new(DEFAULT_TOLERANCE).expect("the default tolerance is valid")
    }
}

/// Everything the exact simulation of one stance reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactRun {
    /// The stance map result (liftoff state, stance time, maximum compression).
    pub result: StanceResult,
    /// Time from touchdown (s) and state of the deepest bottom (maximum compression).
    pub bottom: Option<(f64, PolarState)>,
    /// Sampled states `(t, body relative to the toe)` when sampling was asked for, including
    /// the final state.
    pub samples: Vec<(f64, CartesianState)>,
    /// Accepted integration steps.
    pub steps: usize,
    /// Evaluations of the dynamics.
    pub evaluations: usize,
}

/// Stances integrated side by side by [`ExactStance::liftoffs`]: four lanes measured fastest
/// (`cargo bench --bench maps`, the `exact` rows), two SSE2 or one AVX register per operation.
pub const LANES: usize = 4;

/// Dimensionless stance dynamics about the toe; state `[x, y, ẋ, ẏ]`. With `T` =
/// [`Lanes`], several stances of different stiffness at once.
struct Dynamics<T> {
    kappa: T,
}

impl<T: Arithmetic> OdeSystem<4, T> for Dynamics<T> {
    #[inline(always)]
    fn derivative(&self, _t: T, z: &[T; 4]) -> [T; 4] {
        let one = T::splat(1.0);
        let r = (z[0] * z[0] + z[1] * z[1]).sqrt();
        let spring = self.kappa * (one / r - one);
        [z[2], z[3], spring * z[0], spring * z[1] - one]
    }
}

impl<const L: usize> LaneSystem<4, L> for Dynamics<f64> {
    type Lanes = Dynamics<Lanes<L>>;

    fn splat(&self) -> Self::Lanes {
        Dynamics {
            kappa: Lanes::splat(self.kappa),
        }
    }

    fn put(&self, lanes: &mut Self::Lanes, lane: usize) {
        lanes.kappa.0[lane] = self.kappa;
    }
}

const LIFTOFF: usize = 0;
const BOTTOM: usize = 1;
// Guard 2 is the ground, y = 0.

/// The guards; `r0` is the touchdown leg length as rounded in the dimensionless state, so that
/// the liftoff guard is exactly zero at touchdown (see [`crate::ode`] on guards that start at
/// zero).
struct Guards {
    r0: f64,
}

impl EventFunctions<4, 3> for Guards {
    fn events(&self) -> [Event; 3] {
        [
            Event {
                direction: Direction::Rising,
                terminal: true,
            },
            Event {
                direction: Direction::Rising,
                terminal: false,
            },
            Event {
                direction: Direction::Falling,
                terminal: true,
            },
        ]
    }

    #[inline]
    fn guard(&self, index: usize, _t: f64, z: &[f64; 4]) -> f64 {
        match index {
            LIFTOFF => (z[0] * z[0] + z[1] * z[1]).sqrt() - self.r0,
            // r ṙ: zero at the bottom, rising through it.
            BOTTOM => z[0] * z[2] + z[1] * z[3],
            _ => z[1],
        }
    }
}

struct Recorder {
    bottom: Option<(f64, [f64; 4])>,
    sample_dt: Option<f64>,
    next_sample: usize,
    samples: Vec<(f64, [f64; 4])>,
}

impl Observer<4> for Recorder {
    fn event(&mut self, hit: &EventHit<4>) {
        let r2 = |z: &[f64; 4]| z[0] * z[0] + z[1] * z[1];
        if hit.index == BOTTOM && self.bottom.is_none_or(|(_, z)| r2(&hit.y) < r2(&z)) {
            self.bottom = Some((hit.t, hit.y));
        }
    }

    fn wants_steps(&self) -> bool {
        self.sample_dt.is_some()
    }

    fn step(&mut self, dense: &DenseOutput<4>, until: f64) {
        let Some(dt) = self.sample_dt else { return };
        loop {
            let t = self.next_sample as f64 * dt;
            if t > until {
                break;
            }
            self.samples.push((t, dense.eval(t)));
            self.next_sample += 1;
        }
    }
}

impl ExactStance {
    /// Integration with relative and absolute tolerance `tolerance` (in units of `l0` and
    /// `sqrt(g l0)`), which must lie in `[1e-15, 1e-2]`.
    pub fn new(tolerance: f64) -> Result<Self, SlipError> {
        Ok(ExactStance {
            options: Options::with_tolerance(tolerance)?,
        })
    }

    /// With full control of the integrator (step limit, maximum step …).
    pub fn with_options(options: Options) -> Self {
        ExactStance { options }
    }

    /// The integrator settings.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The longest stance simulated before it is called a fall (s): 20 free-fall time units
    /// `sqrt(l0/g)` plus 20 spring periods. A real stance lasts about half a spring period.
    pub fn max_stance_time(params: &SlipParams) -> f64 {
        let unit = (params.leg_length() / params.gravity()).sqrt();
        let kappa = params.dimensionless_stiffness();
        unit * (20.0 + 20.0 * std::f64::consts::TAU / kappa.sqrt())
    }

    /// Simulates one stance from `touchdown` (which must be valid; see [`crate::stance::stance`]),
    /// optionally sampling the state every `sample_dt` seconds from touchdown.
    pub fn run(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
        sample_dt: Option<f64>,
    ) -> Result<ExactRun, SlipError> {
        if let Some(dt) = sample_dt {
            crate::error::positive("sample_dt", dt)?;
        }
        match Stance::start(params, touchdown, sample_dt)? {
            Start::Done(run) => Ok(run),
            Start::Integrate(mut stance) => {
                let solution = integrate(
                    &stance.dynamics,
                    &stance.guards,
                    0.0,
                    stance.z0,
                    stance.t_max,
                    self.options,
                    &mut stance.recorder,
                )?;
                Ok(stance.finish(solution))
            }
        }
    }

    /// The liftoff of every stance of `stances`, in order: the results of
    /// [`StanceMap::liftoff`] on each, to the last bit, with the integrations run
    /// [`LANES`] at a time in lockstep ([`crate::ode::integrate_lanes`]).
    pub fn liftoffs(
        &self,
        stances: &[(SlipParams, PolarState)],
    ) -> Vec<Result<StanceResult, SlipError>> {
        let mut out: Vec<Option<Result<StanceResult, SlipError>>> = std::iter::repeat_with(|| None)
            .take(stances.len())
            .collect();
        let mut queue = Vec::with_capacity(stances.len());
        for (index, (params, touchdown)) in stances.iter().enumerate() {
            match Stance::start(params, touchdown, None) {
                Ok(Start::Done(run)) => out[index] = Some(Ok(run.result)),
                Ok(Start::Integrate(stance)) => queue.push((index, stance)),
                Err(e) => out[index] = Some(Err(e)),
            }
        }
        let problems = queue.into_iter().map(|(index, stance)| LaneProblem {
            t0: 0.0,
            y0: stance.z0,
            t_end: stance.t_max,
            system: Dynamics {
                kappa: stance.dynamics.kappa,
            },
            guards: Guards {
                r0: stance.guards.r0,
            },
            observer: (index, stance),
        });
        in_lockstep(problems, self.options, &mut |problem, solution| {
            let (index, mut stance) = problem.observer;
            out[index] = Some(
                solution
                    .map(|solution| stance.finish(solution).result)
                    .map_err(SlipError::from),
            );
        });
        out.into_iter()
            .map(|r| r.expect("every stance has its result"))
            .collect()
    }
}

/// A stance as a problem for the lockstep integrator, with its position in the batch.
type LaneStance = LaneProblem<Dynamics<f64>, Guards, (usize, Stance), 4>;

/// What [`in_lockstep`] hands back for each stance.
type Finished<'a> = dyn FnMut(LaneStance, Result<Solution<4>, OdeError>) + 'a;

/// Integrates `stances` [`LANES`] at a time ([`integrate_lanes`]). On x86-64 processors with
/// AVX the integrator is compiled for AVX too and chosen at run time: one 256-bit register
/// holds four lanes where SSE2, the baseline, holds two. The operations are the same IEEE
/// ones (no fused multiply-adds), so are the results.
fn in_lockstep(
    stances: impl Iterator<Item = LaneStance>,
    options: Options,
    done: &mut Finished<'_>,
) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX.
        return unsafe { in_lockstep_avx(stances, options, done) };
    }
    integrate_lanes::<_, _, _, 4, 3, LANES>(stances, options, done)
}

/// [`integrate_lanes`] compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn in_lockstep_avx(
    stances: impl Iterator<Item = LaneStance>,
    options: Options,
    done: &mut Finished<'_>,
) {
    integrate_lanes::<_, _, _, 4, 3, LANES>(stances, options, done)
}

/// What one stance needs from its start to its result: its units, dynamics, guards and
/// recorder.
struct Stance {
    params: SlipParams,
    sample_dt: Option<f64>,
    dynamics: Dynamics<f64>,
    guards: Guards,
    recorder: Recorder,
    /// Initial state and time bound, dimensionless.
    z0: [f64; 4],
    t_max: f64,
}

/// A stance's start: finished without integration, or to be integrated.
enum Start {
    Done(ExactRun),
    Integrate(Stance),
}

/// The recorder of one lane: the stance's own, whose events the lane reports.
impl Observer<4> for (usize, Stance) {
    fn event(&mut self, hit: &EventHit<4>) {
        self.1.recorder.event(hit);
    }

    fn wants_steps(&self) -> bool {
        self.1.recorder.wants_steps()
    }

    fn step(&mut self, dense: &DenseOutput<4>, until: f64) {
        self.1.recorder.step(dense, until);
    }
}

impl Stance {
    /// The integration's set-up, or the stance when it needs none (see the module
    /// documentation).
    fn start(
        params: &SlipParams,
        touchdown: &PolarState,
        sample_dt: Option<f64>,
    ) -> Result<Start, SlipError> {
        let l0 = params.leg_length();
        let time_unit = (l0 / params.gravity()).sqrt();
        let speed_unit = (params.gravity() * l0).sqrt();
        let c = touchdown.to_cartesian();
        let z0 = [c.x / l0, c.y / l0, c.vx / speed_unit, c.vy / speed_unit];
        // Finite inputs can still overflow here (a huge θ̇ times l0, or a tiny √(g l0)).
        if !z0.iter().all(|v| v.is_finite()) {
            return Err(SlipError::Overflow {
                quantity: "the touchdown state in the exact map's units",
            });
        }
        let dynamics = Dynamics {
            kappa: params.dimensionless_stiffness(),
        };
        // At touchdown the spring is slack; when the centrifugal pull beats gravity the leg
        // only dips by ṙ²/(2 r̈) for τ = −2ṙ/r̈. Below MIN_COMPRESSION no integration resolves
        // that dip, but the Taylor expansion at touchdown is exact to O(τ²) there.
        let r_dot = touchdown.length_rate / speed_unit;
        let r_ddot = (touchdown.angle_rate * time_unit).powi(2) - touchdown.angle.cos();
        if r_ddot > 0.0 && r_dot * r_dot / (2.0 * r_ddot) < MIN_COMPRESSION {
            let tau = -2.0 * r_dot / r_ddot;
            let a0 = dynamics.derivative(0.0, &z0);
            let z = std::array::from_fn(|i| {
                if i < 2 {
                    z0[i] + tau * (z0[i + 2] + 0.5 * tau * a0[i + 2])
                } else {
                    z0[i] + tau * a0[i]
                }
            });
            let to_physical = physical(l0, speed_unit);
            let mut liftoff = PolarState::from_cartesian(&to_physical(&z));
            liftoff.length = l0;
            let compression = r_dot * r_dot / (2.0 * r_ddot);
            return Ok(Start::Done(ExactRun {
                result: StanceResult::lifted_off(liftoff, Some(tau * time_unit), Some(compression)),
                bottom: None,
                samples: if sample_dt.is_some() {
                    vec![(0.0, c), (tau * time_unit, to_physical(&z))]
                } else {
                    Vec::new()
                },
                steps: 0,
                evaluations: 1,
            }));
        }
        let t_max = ExactStance::max_stance_time(params) / time_unit;
        // Finite parameters can overflow here too (a dimensionless stiffness that underflows).
        if !t_max.is_finite() {
            return Err(SlipError::Overflow {
                quantity: "the stance time bound in the exact map's units",
            });
        }
        Ok(Start::Integrate(Stance {
            params: *params,
            sample_dt,
            dynamics,
            guards: Guards {
                r0: (z0[0] * z0[0] + z0[1] * z0[1]).sqrt(),
            },
            recorder: Recorder {
                bottom: None,
                sample_dt: sample_dt.map(|dt| dt / time_unit),
                next_sample: 0,
                samples: Vec::new(),
            },
            z0,
            t_max,
        }))
    }

    /// The run from the integration's `solution` and what the recorder saw.
    fn finish(&mut self, solution: Solution<4>) -> ExactRun {
        let l0 = self.params.leg_length();
        let time_unit = (l0 / self.params.gravity()).sqrt();
        let to_physical = physical(l0, (self.params.gravity() * l0).sqrt());
        let recorder = &mut self.recorder;
        let mut samples: Vec<(f64, CartesianState)> = recorder
            .samples
            .iter()
            .map(|(t, z)| (t * time_unit, to_physical(z)))
            .collect();
        if self.sample_dt.is_some() {
            samples.push((solution.t * time_unit, to_physical(&solution.y)));
        }
        let bottom = recorder
            .bottom
            .map(|(t, z)| (t * time_unit, PolarState::from_cartesian(&to_physical(&z))));
        let result = match solution.terminal_event.map(|e| e.index) {
            Some(LIFTOFF) => {
                let mut liftoff = PolarState::from_cartesian(&to_physical(&solution.y));
                // The event is located to rounding error; state the convention exactly.
                liftoff.length = l0;
                StanceResult::lifted_off(
                    liftoff,
                    Some(solution.t * time_unit),
                    bottom.map(|(_, b)| (l0 - b.length) / l0),
                )
            }
            // The ground (GROUND), or still in stance at t_max.
            _ => StanceResult::without_liftoff(NoLiftoff::Falls),
        };
        ExactRun {
            result,
            bottom,
            samples,
            steps: solution.steps,
            evaluations: solution.evaluations,
        }
    }
}

/// The dimensionless state `z` in physical units about the toe.
fn physical(l0: f64, speed_unit: f64) -> impl Fn(&[f64; 4]) -> CartesianState {
    move |z| CartesianState {
        x: z[0] * l0,
        y: z[1] * l0,
        vx: z[2] * speed_unit,
        vy: z[3] * speed_unit,
    }
}

impl StanceMap for ExactStance {
    fn name(&self) -> &str {
        "exact"
    }

    fn reference(&self) -> &str {
        "Numerical integration of the SLIP stance dynamics: Dormand-Prince 8(5,3) with dense \
         output and event location (Hairer, Norsett & Wanner, Solving Ordinary Differential \
         Equations I, 2nd ed., Springer 1993)"
    }

    fn liftoff(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<StanceResult, SlipError> {
        Ok(self.run(params, touchdown, None)?.result)
    }

    fn liftoffs(
        &self,
        stances: &[(SlipParams, PolarState)],
    ) -> Vec<Result<StanceResult, SlipError>> {
        ExactStance::liftoffs(self, stances)
    }

    fn path(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
        samples: usize,
    ) -> Result<Option<Vec<(f64, PolarState)>>, SlipError> {
        let first = self.run(params, touchdown, None)?;
        let Some(duration) = first.result.stance_time else {
            return Ok(None);
        };
        let dt = duration / (samples.max(2) - 1) as f64;
        let run = self.run(params, touchdown, Some(dt))?;
        Ok(Some(
            run.samples
                .iter()
                .map(|(t, c)| (*t, PolarState::from_cartesian(c)))
                .collect(),
        ))
    }
}
