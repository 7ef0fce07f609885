//! The exact stance: numerical integration of the full SLIP stance dynamics with located
//! events. This is the project's ground truth (SPEC §2), with the leg's losses and actuation
//! (SPEC, "Losses and actuation").
//!
//! # Model
//! A point mass $m$ on a massless leg of rest length $l_0$, stiffness $k$ and linear viscous
//! damping $c$, the toe pinned at the origin. The leg pushes along itself with the force
//! $F = k (l_0 - r) - c \dot r$; in Cartesian coordinates about the toe (no polar singularity),
//! $$ m\ddot{\mathbf x} = F\,\frac{\mathbf x}{r} - m g\,\hat{\mathbf y},
//!   \qquad r = \lVert \mathbf x \rVert, \quad \dot r = \frac{\mathbf x \cdot \dot{\mathbf x}}{r}, $$
//! equivalent to the polar form $m\ddot r = m r\dot\theta^2 + k(l_0 - r) - c\dot r - m g\cos\theta$,
//! $\dot p_\theta = m g r \sin\theta$ (SPEC §1; Saranlı et al., Nonlinear Dynamics 62, 2010,
//! Eq. 1 for the damped leg).
//!
//! # Scaling
//! The integration runs in units of $l_0$, $T = \sqrt{l_0/g}$ and $\sqrt{g l_0}$. With
//! $\mathbf x = l_0 \mathbf X$ and $t = T \tau$, dividing the model by $m g$ gives
//! $$ \mathbf X'' = \Bigl[\kappa\,(1 - R) - \beta R'\Bigr] \frac{\mathbf X}{R} - \hat{\mathbf y},
//!   \qquad \kappa = \frac{k l_0}{m g}, \quad
//!   \beta = \frac{c\,\sqrt{g l_0}}{m g} = \frac{c\,T}{m} = 2 \zeta \sqrt{\kappa}, $$
//! where $\kappa$ is the paper's dimensionless stiffness and $\beta$ the scaled damping
//! ($\zeta = c / (2\sqrt{k m})$ the damping ratio). The tolerance therefore means the same
//! thing for a 1 kg hopper and an 80 kg runner. Without damping ($\beta = 0$) the damping term
//! is not evaluated at all, so lossless results are those of the undamped model to the bit.
//!
//! # Energy input
//! The leg actuator adds the energy $\Delta E$ once per stance by a stiffness switch at the
//! first maximum compression (the bottom, $\dot r = 0$, leg length $r_b$): the integration stops
//! at the located bottom and restarts there with the stiffness
//! $$ k_d = k + \frac{2 \Delta E}{(l_0 - r_b)^2}, \qquad
//!   \text{scaled } \kappa_d = \kappa + \frac{2\,\Delta E / (m g l_0)}{(1 - R_b)^2}, $$
//! so that the spring energy $\tfrac12 k_d (l_0 - r_b)^2$ exceeds $\tfrac12 k (l_0 - r_b)^2$ by
//! exactly $\Delta E$ while the state is continuous. A $\Delta E \le -\tfrac12 k (l_0 - r_b)^2$
//! (more than the spring stores) would need $k_d \le 0$ and is an error naming `energy_input`.
//!
//! # Events
//! - liftoff, by the [`LiftoffRule`]: $r = l_0$ while extending (`rest-length`; this guard
//!   starts at exactly zero at touchdown), or the leg force $F$ falling through zero
//!   (`zero-force`; positive from touchdown on, since $F = -c\dot r_{td} > 0$ there). Without
//!   damping the two are the same event and the rest-length guard serves both (terminal);
//! - bottom: $\dot r = 0$ while rising, i.e. maximum compression (recorded; terminal for the
//!   stiffness switch when there is an energy input);
//! - falls: the body reaches the ground $y = 0$ (terminal).
//!
//! A stance longer than [`ExactStance::max_stance_time`] is reported as `falls` (the leg never
//! lifts off: overdamped, or too little energy to return to the liftoff condition).
//!
//! # Shallow dips
//! A touchdown whose outward (centrifugal and damping) acceleration is so large against its
//! compression rate that the leg compresses by less than [`MIN_COMPRESSION`] `l0` (a dip too
//! shallow for any integrator to resolve) is not integrated. With the outward acceleration net
//! of gravity $a = R\dot\theta^2 - \cos\theta$, at touchdown $\ddot R = a - \beta \dot R$, and
//! the dip is predicted shallow when $\ddot R > 0$ and $\dot R^2 / (2\ddot R)$ is below
//! [`MIN_COMPRESSION`]. Its end is then taken in closed form, to the integrator's tolerance
//! $\epsilon$ (the smaller of its two, in units of $l_0$ and $\sqrt{g l_0}$):
//!
//! **Taylor expansion.** The leg length follows its second-order expansion
//! $R = R_{td} + \dot R \tau + \tfrac12 \ddot R \tau^2$ at touchdown to the liftoff condition:
//! $R = R_{td}$ at $\tau = -2\dot R/\ddot R$, or the zero of the force
//! $\kappa(1 - R) - \beta \dot R$ (a quadratic in $\tau$). The damper's push decays with
//! $\dot R$, so the third derivative holds $-\beta \ddot R$, which the expansion leaves out;
//! that moves the liftoff speed by $\tfrac12 \beta \ddot R \tau^2$ ($= \beta\tau\,|\dot R_{td}|$
//! at rest length). The expansion is used without damping, and with damping where that term
//! is at most $\epsilon$.
//!
//! **Damped closed form.** Otherwise, where $a > 0$, the radial equation over the dip with
//! $a$ constant and the spring's force (at most $\kappa$ times the depth) left out,
//! $\ddot R = a - \beta \dot R$, gives
//! $$ \dot R = \frac{a}{\beta} + \Bigl(\dot R_{td} - \frac{a}{\beta}\Bigr) e^{-\beta\tau},
//! \qquad R = R_{td} + \frac{a}{\beta}\,\tau +
//! \Bigl(\dot R_{td} - \frac{a}{\beta}\Bigr) \frac{1 - e^{-\beta\tau}}{\beta}. $$
//! With $q = -\beta \dot R_{td} / a$, the leg is deepest ($\dot R = 0$) at
//! $\beta\tau = \ln(1 + q)$, by $\frac{|\dot R_{td}|}{\beta}\bigl(1 - \ln(1+q)/q\bigr)$. The
//! zero-force liftoff is there (the force is $-\beta\dot R$); the rest-length liftoff is back
//! at $R = R_{td}$, at $\beta\tau = s$ with $s / (1 - e^{-s}) - 1 = q$ (solved by Newton's
//! method). The angular momentum $R^2\dot\theta$ grows at $R\sin\theta$, and the angle is
//! taken to second order in $\tau$. The form is used where what it leaves out, the change of
//! $a$ ($|\dot a| = 3\,|\dot\theta\sin\theta - \dot R\dot\theta^2|$) and the spring's force,
//! moves $\dot R$ by at most $\tfrac12 |\dot a|\,\tau^2 + \kappa\,(1 - R_b)\,\tau \le \epsilon$.
//! For a huge damper with zero-force liftoff, $\tau \approx \ln(q)/\beta \to 0$ and
//! $\dot R_{lo} = 0$: a perfectly inelastic radial impact, which dissipates the radial kinetic
//! energy $\tfrac12 m \dot r_{td}^2$ and keeps the tangential motion. With rest-length liftoff
//! the leg instead holds the body, in tension, for $\tau \approx |\dot R_{td}|/a$ (the
//! damper's impulse over a stance back to rest length is zero): a dip that long is not
//! shallow, and is integrated.
//!
//! Where $a \le 0$ the damper only slows a compression that gravity carries on: the dip is
//! not shallow, and the stance is integrated.
//!
//! An energy input in a shallow dip meets a spring that stores (almost) nothing: it is
//! delivered as radial kinetic energy, $\dot R_{lo}^2 \to \dot R_{lo}^2 + 2\,\Delta E/(m g l_0)$,
//! the limit of the stiffness switch for a vanishing compression.
//!
//! # A damper too stiff to integrate
//! An explicit integrator is stable only for steps up to a few $1/\beta$ (DOP853: about
//! $6/\beta$, its stability interval on the negative real axis), so a stiff damper
//! ($\zeta \gg 1$) costs at least $\beta / 6$ steps per time unit $\sqrt{l_0/g}$. A damped stance
//! whose integration reaches the step limit with a mean step of at least $1/\beta$, or whose
//! step size underflows while $\beta$ is its fastest rate ($\beta \ge 1$ and
//! $\beta \ge \sqrt\kappa$), is the error [`SlipError::StiffDamper`], which names the damping
//! and its time scale $m/c$.

use crate::error::SlipError;
use crate::model::{CartesianState, LiftoffRule, PolarState, SlipParams};
use crate::ode::{
    integrate, integrate_in, Arithmetic, DenseOutput, Direction, Event, EventFunctions, EventHit,
    LaneNumbers, LaneProblem, LaneSystem, LaneVector, Observer, OdeError, OdeSystem, Options,
    Solution,
};
use crate::stance::{LiftoffResult, NoLiftoff, PathResult, StanceMap, StanceResult};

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

/// Stances integrated side by side by [`ExactStance::liftoffs`] (four: one AVX register, two
/// SSE2 registers per operation).
pub const LANES: usize = 4;

/// Dimensionless stance dynamics about the toe; state `[x, y, ẋ, ẏ]`; scaled stiffness
/// `kappa` and damping `beta` (see the module documentation).
#[derive(Clone, Copy)]
struct Dynamics {
    kappa: f64,
    beta: f64,
}

/// The spring's force over `m g R`, `κ (1/R − 1)`, which multiplies `X`.
#[inline(always)]
fn spring_per_length<T: Arithmetic>(kappa: T, z: &[T; 4]) -> T {
    let one = T::splat(1.0);
    let r2 = z[0] * z[0] + z[1] * z[1];
    kappa * (one / r2.sqrt() - one)
}

/// `[ẋ, ẏ, ẍ, ÿ]` under the leg force over `m g R`, `force`.
#[inline(always)]
fn derivative_under<T: Arithmetic>(force: T, z: &[T; 4]) -> [T; 4] {
    [z[2], z[3], force * z[0], force * z[1] - T::splat(1.0)]
}

impl Dynamics {
    /// The leg force over `m g R`, `κ (1/R − 1) − β Ṙ/R`, which multiplies `X`.
    #[inline]
    fn force_per_length(&self, z: &[f64; 4]) -> f64 {
        let spring = spring_per_length(self.kappa, z);
        if self.beta == 0.0 {
            spring
        } else {
            let r2 = z[0] * z[0] + z[1] * z[1];
            spring - self.beta * (z[0] * z[2] + z[1] * z[3]) / r2
        }
    }
}

impl OdeSystem<4> for Dynamics {
    #[inline]
    fn derivative(&self, _t: f64, z: &[f64; 4]) -> [f64; 4] {
        derivative_under(self.force_per_length(z), z)
    }
}

/// The lossless dynamics (`β = 0`, the same operations as [`Dynamics`] then), for stances of
/// different stiffness integrated in lockstep: `T` = a [`LaneVector`] holds one `κ` per lane.
struct Spring<T> {
    kappa: T,
}

impl<T: Arithmetic> OdeSystem<4, T> for Spring<T> {
    #[inline(always)]
    fn derivative(&self, _t: T, z: &[T; 4]) -> [T; 4] {
        derivative_under(spring_per_length(self.kappa, z), z)
    }
}

impl<const L: usize> LaneSystem<4, L> for Spring<f64> {
    type Lanes<V: LaneVector<L>> = Spring<V>;

    fn splat<V: LaneVector<L>>(&self) -> Spring<V> {
        Spring {
            kappa: V::splat(self.kappa),
        }
    }

    fn put<V: LaneVector<L>>(&self, lanes: &mut Spring<V>, lane: usize) {
        lanes.kappa.set_lane(lane, self.kappa);
    }
}

const LIFTOFF: usize = 0;
const BOTTOM: usize = 1;
// Guard 2 is the ground, y = 0.

/// The guards; `r0` is the touchdown leg length as rounded in the dimensionless state, so that
/// the rest-length liftoff guard is exactly zero at touchdown (see [`crate::ode`] on guards
/// that start at zero). With `zero_force` the liftoff guard is the leg force of `dynamics`
/// instead; `stop_at_bottom` makes the bottom terminal (for the stiffness switch).
#[derive(Clone, Copy)]
struct Guards {
    r0: f64,
    dynamics: Dynamics,
    zero_force: bool,
    stop_at_bottom: bool,
}

impl EventFunctions<4, 3> for Guards {
    fn events(&self) -> [Event; 3] {
        [
            Event {
                direction: if self.zero_force {
                    Direction::Falling
                } else {
                    Direction::Rising
                },
                terminal: true,
            },
            Event {
                direction: Direction::Rising,
                terminal: self.stop_at_bottom,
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
            LIFTOFF if self.zero_force => self.dynamics.force_per_length(z),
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

/// The deepest bottom so far, `(t, z)`: `bottom`, or `hit` where it is a deeper one.
fn record_bottom(bottom: &mut Option<(f64, [f64; 4])>, hit: &EventHit<4>) {
    let r2 = |z: &[f64; 4]| z[0] * z[0] + z[1] * z[1];
    if hit.index == BOTTOM && bottom.is_none_or(|(_, z)| r2(&hit.y) < r2(&z)) {
        *bottom = Some((hit.t, hit.y));
    }
}

impl Observer<4> for Recorder {
    fn event(&mut self, hit: &EventHit<4>) {
        record_bottom(&mut self.bottom, hit);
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

    /// What the closed forms of a shallow dip may neglect: the smaller of the integrator's
    /// tolerances (module documentation).
    fn shallow_tolerance(&self) -> f64 {
        self.options
            .absolute_tolerance()
            .min(self.options.relative_tolerance())
    }

    /// The longest stance simulated before it is called a fall (s): 20 free-fall time units
    /// `sqrt(l0/g)` plus 20 spring periods. A real stance lasts about half a spring period.
    pub fn max_stance_time(params: &SlipParams) -> f64 {
        let (_, unit, _) = units(params);
        let kappa = params.dimensionless_stiffness();
        unit * (20.0 + 20.0 * std::f64::consts::TAU / kappa.sqrt())
    }

    /// Simulates one stance from `touchdown` (which must be valid; see [`crate::stance::stance`]),
    /// optionally sampling the state every `sample_dt` seconds from touchdown.
    ///
    /// Errors, besides integrator failures, when the energy input removes more than the spring
    /// stores at the bottom (see the module documentation).
    pub fn run(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
        sample_dt: Option<f64>,
    ) -> Result<ExactRun, SlipError> {
        if let Some(dt) = sample_dt {
            crate::error::positive("sample_dt", dt)?;
        }
        match Stance::start(params, touchdown, sample_dt, self.shallow_tolerance())? {
            Start::Done(run) => Ok(run),
            Start::Integrate(mut stance) => {
                let solution = integrate_stance(
                    &stance.dynamics,
                    &stance.guards,
                    (0.0, stance.z0),
                    stance.t_max,
                    self.options,
                    &mut stance.recorder,
                )
                .map_err(|e| stance.integration_error(e, 0.0))?;
                let solution = stance.decompress(solution, self.options)?;
                Ok(stance.finish(solution))
            }
        }
    }

    /// The liftoff of every stance of `stances`, in order: the results of
    /// [`StanceMap::liftoff`] on each, to the last bit. Lossless stances
    /// ([`SlipParams::is_lossless`]) are integrated [`LANES`] at a time in lockstep
    /// ([`crate::ode::integrate_four_lanes`]); the others one at a time.
    pub fn liftoffs(&self, stances: &[(SlipParams, PolarState)]) -> Vec<LiftoffResult> {
        self.liftoffs_in(LaneNumbers::fastest(), stances)
    }

    /// [`ExactStance::liftoffs`] with the lossless stances in the lanes of `numbers` (which
    /// the processor must have).
    fn liftoffs_in(
        &self,
        numbers: LaneNumbers,
        stances: &[(SlipParams, PolarState)],
    ) -> Vec<LiftoffResult> {
        let mut out: Vec<Option<LiftoffResult>> = std::iter::repeat_with(|| None)
            .take(stances.len())
            .collect();
        let mut integrated = Vec::with_capacity(stances.len());
        for (index, (params, touchdown)) in stances.iter().enumerate() {
            if !params.is_lossless() {
                out[index] = Some(self.run(params, touchdown, None).map(|run| run.result));
                continue;
            }
            match Stance::start(params, touchdown, None, self.shallow_tolerance()) {
                Ok(Start::Done(run)) => out[index] = Some(Ok(run.result)),
                Ok(Start::Integrate(stance)) => integrated.push((index, stance)),
                Err(e) => out[index] = Some(Err(e)),
            }
        }
        // A lane's problem carries only the stance's place and its bottom: the lanes move
        // their problems in and out, and the stance itself stays here.
        let problems = integrated
            .iter()
            .enumerate()
            .map(|(place, (_, stance))| LaneProblem {
                t0: 0.0,
                y0: stance.z0,
                t_end: stance.t_max,
                system: Spring {
                    kappa: stance.dynamics.kappa,
                },
                guards: stance.guards,
                observer: LaneRecorder {
                    place,
                    bottom: None,
                },
            });
        integrate_in(
            numbers,
            problems,
            self.options,
            |problem: LaneStance, solution| {
                let LaneRecorder { place, bottom } = problem.observer;
                let (index, stance) = &integrated[place];
                out[*index] = Some(
                    solution
                        .map(|solution| stance.result(&solution, bottom))
                        .map_err(SlipError::from),
                );
            },
        );
        out.into_iter()
            .map(|r| r.expect("every stance has its result"))
            .collect()
    }
}

/// A stance as a problem for the lockstep integrator.
type LaneStance = LaneProblem<Spring<f64>, Guards, LaneRecorder, 4>;

/// What a lane records of its stance: the deepest bottom (a lane's stance is not sampled).
struct LaneRecorder {
    /// The stance's place among those integrated.
    place: usize,
    bottom: Option<(f64, [f64; 4])>,
}

/// Declares `fn` as written and, on x86-64, the same body compiled for AVX, chosen at run time
/// when the processor has it. Only the register width changes: the operations are the same
/// IEEE ones (no fused multiply-adds), so are the results.
macro_rules! with_avx_twin {
    ($(#[$doc:meta])* fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$doc])*
        fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx") {
                #[target_feature(enable = "avx")]
                fn avx($($arg: $ty),*) $(-> $ret)? $body
                // SAFETY: the processor has AVX.
                return unsafe { avx($($arg),*) };
            }
            $body
        }
    };
}

with_avx_twin! {
    /// One stance through the scalar integrator ([`integrate`]) from `start = (t0, z0)`. With
    /// AVX the stage sums of the four components fill one 256-bit register.
    fn integrate_stance(
        dynamics: &Dynamics,
        guards: &Guards,
        start: (f64, [f64; 4]),
        t_max: f64,
        options: Options,
        recorder: &mut Recorder,
    ) -> Result<Solution<4>, OdeError> {
        integrate(dynamics, guards, start.0, start.1, t_max, options, recorder)
    }
}

/// What one stance needs from its start to its result: its units, dynamics, guards and
/// recorder.
struct Stance {
    params: SlipParams,
    sample_dt: Option<f64>,
    dynamics: Dynamics,
    guards: Guards,
    recorder: Recorder,
    /// Initial state and time bound, dimensionless.
    z0: [f64; 4],
    t_max: f64,
    /// The energy input in units of `m g l0`.
    energy_input: f64,
}

/// A stance's start: finished without integration, or to be integrated.
enum Start {
    Done(ExactRun),
    Integrate(Stance),
}

impl Observer<4> for LaneRecorder {
    fn event(&mut self, hit: &EventHit<4>) {
        record_bottom(&mut self.bottom, hit);
    }
}

/// The exact map's units for `params`: the leg length `l0`, the time unit `√(l0/g)` and the
/// speed unit `√(g l0)`.
fn units(params: &SlipParams) -> (f64, f64, f64) {
    let l0 = params.leg_length();
    (
        l0,
        (l0 / params.gravity()).sqrt(),
        (params.gravity() * l0).sqrt(),
    )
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

impl Stance {
    /// The integration's set-up, or the stance when it needs none (see the module
    /// documentation).
    /// `tolerance` (in units of `l0` and `sqrt(g l0)`) bounds what the closed forms of a
    /// shallow dip may neglect.
    fn start(
        params: &SlipParams,
        touchdown: &PolarState,
        sample_dt: Option<f64>,
        tolerance: f64,
    ) -> Result<Start, SlipError> {
        let (l0, time_unit, speed_unit) = units(params);
        let c = touchdown.to_cartesian();
        let z0 = [c.x / l0, c.y / l0, c.vx / speed_unit, c.vy / speed_unit];
        // Finite inputs can still overflow here (a huge θ̇ times l0, or a tiny √(g l0)).
        if !z0.iter().all(|v| v.is_finite()) {
            return Err(SlipError::Overflow {
                quantity: "the touchdown state in the exact map's units",
            });
        }
        let to_physical = physical(l0, speed_unit);
        let dynamics = Dynamics {
            kappa: params.dimensionless_stiffness(),
            beta: params.damping() * time_unit / params.mass(),
        };
        let energy_unit = params.mass() * params.gravity() * l0;
        let energy_input = params.energy_input() / energy_unit;
        if !dynamics.beta.is_finite() || !energy_input.is_finite() {
            return Err(SlipError::Overflow {
                quantity: "the damping or energy input in the exact map's units",
            });
        }
        // Without damping the zero-force and rest-length rules are the same event.
        let zero_force = params.liftoff() == LiftoffRule::ZeroForce && dynamics.beta > 0.0;
        // At touchdown the spring is slack; when the centrifugal pull (and the damper's push)
        // beats gravity the leg only dips by ṙ²/(2 r̈) for τ = −2ṙ/r̈. Below MIN_COMPRESSION no
        // integration resolves that dip: it is taken in closed form (module documentation).
        let r_dot = touchdown.length_rate / speed_unit;
        let outward = (touchdown.angle_rate * time_unit).powi(2) - touchdown.angle.cos();
        let r_ddot = outward - dynamics.beta * r_dot;
        if r_ddot > 0.0 && r_dot * r_dot / (2.0 * r_ddot) < MIN_COMPRESSION {
            let scaled = PolarState {
                length: touchdown.length / l0,
                length_rate: r_dot,
                angle_rate: touchdown.angle_rate * time_unit,
                ..*touchdown
            };
            let dip = ShallowDip {
                dynamics,
                zero_force,
                touchdown: scaled,
                outward,
                r_ddot,
            };
            if let Some(DipEnd {
                tau,
                mut z,
                compression,
                evaluations,
            }) = dip.end(&z0, tolerance)
            {
                if energy_input != 0.0 {
                    // Only the sign rule applies: the stiffness switch itself is the limit below.
                    if energy_input < 0.0 {
                        switch_stiffness(dynamics.kappa, compression, energy_input, params)?;
                    }
                    add_radial_energy(&mut z, energy_input);
                }
                let mut liftoff = PolarState::from_cartesian(&to_physical(&z));
                if !zero_force {
                    liftoff.length = l0;
                }
                return Ok(Start::Done(ExactRun {
                    result: StanceResult::lifted_off(
                        liftoff,
                        Some(tau * time_unit),
                        Some(compression),
                    ),
                    bottom: None,
                    samples: if sample_dt.is_some() {
                        vec![(0.0, c), (tau * time_unit, to_physical(&z))]
                    } else {
                        Vec::new()
                    },
                    steps: 0,
                    evaluations,
                }));
            }
        }
        let t_max = ExactStance::max_stance_time(params) / time_unit;
        // Finite parameters can overflow here too (a dimensionless stiffness that underflows).
        if !t_max.is_finite() {
            return Err(SlipError::Overflow {
                quantity: "the stance time bound in the exact map's units",
            });
        }
        let guards = Guards {
            r0: (z0[0] * z0[0] + z0[1] * z0[1]).sqrt(),
            dynamics,
            zero_force,
            stop_at_bottom: energy_input != 0.0,
        };
        Ok(Start::Integrate(Stance {
            params: *params,
            sample_dt,
            dynamics,
            guards,
            recorder: Recorder {
                bottom: None,
                sample_dt: sample_dt.map(|dt| dt / time_unit),
                next_sample: 0,
                samples: Vec::new(),
            },
            z0,
            t_max,
            energy_input,
        }))
    }

    /// The energy input: when the integration's `solution` stopped at the bottom, the
    /// decompression from there with the stiffness `k_d`; steps and evaluations count both.
    fn decompress(
        &mut self,
        solution: Solution<4>,
        options: Options,
    ) -> Result<Solution<4>, SlipError> {
        if solution.terminal_event.is_none_or(|e| e.index != BOTTOM) {
            return Ok(solution);
        }
        let z = solution.y;
        let compression = 1.0 - (z[0] * z[0] + z[1] * z[1]).sqrt();
        let kappa = self.dynamics.kappa;
        let decompression = Dynamics {
            kappa: switch_stiffness(kappa, compression, self.energy_input, &self.params)?,
            ..self.dynamics
        };
        self.guards.dynamics = decompression;
        self.guards.stop_at_bottom = false;
        let second = integrate_stance(
            &decompression,
            &self.guards,
            (solution.t, z),
            self.t_max,
            options,
            &mut self.recorder,
        )
        .map_err(|e| self.integration_error(e, solution.t))?;
        Ok(Solution {
            steps: solution.steps + second.steps,
            evaluations: solution.evaluations + second.evaluations,
            ..second
        })
    }

    /// The integrator's `error` in an integration from the dimensionless time `t0`, naming the
    /// damper where it is the cause. An explicit method is stable only for steps up to a few
    /// `1/β` (DOP853: about `6/β`): a step limit reached with a mean step of at least `1/β` is
    /// the damper's doing; so is a step size that underflows when `β` is the fastest rate of
    /// the stance (`β ≥ 1`, the rate of gravity, and `β ≥ √κ`, the spring's).
    fn integration_error(&self, error: OdeError, t0: f64) -> SlipError {
        let Dynamics { kappa, beta } = self.dynamics;
        let stiff = match error {
            OdeError::StepLimit { max_steps, t } => beta * (t - t0) >= max_steps as f64,
            OdeError::StepSizeUnderflow { .. } => beta > 0.0 && beta >= 1f64.max(kappa.sqrt()),
            _ => false,
        };
        let t = match error {
            OdeError::StepLimit { t, .. } | OdeError::StepSizeUnderflow { t, .. } if stiff => t,
            _ => return error.into(),
        };
        let (_, time_unit, _) = units(&self.params);
        SlipError::StiffDamper {
            damping: self.params.damping(),
            damping_ratio: self.params.damping_ratio(),
            time_scale: self.params.mass() / self.params.damping(),
            time: t * time_unit,
            source: error,
        }
    }

    /// The run from the integration's `solution` and what the recorder saw.
    fn finish(&mut self, solution: Solution<4>) -> ExactRun {
        let (l0, time_unit, speed_unit) = units(&self.params);
        let to_physical = physical(l0, speed_unit);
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
        ExactRun {
            result: self.result(&solution, self.recorder.bottom),
            bottom,
            samples,
            steps: solution.steps,
            evaluations: solution.evaluations,
        }
    }

    /// The stance map's result of the integration's `solution` with the deepest `bottom`
    /// `(t, z)` it passed: [`Stance::finish`]'s, without the rest of the run (for the bottom
    /// only its leg length, not its whole polar state).
    fn result(&self, solution: &Solution<4>, bottom: Option<(f64, [f64; 4])>) -> StanceResult {
        let (l0, time_unit, speed_unit) = units(&self.params);
        let to_physical = physical(l0, speed_unit);
        match solution.terminal_event.map(|e| e.index) {
            Some(LIFTOFF) => {
                let mut liftoff = PolarState::from_cartesian(&to_physical(&solution.y));
                // The event is located to rounding error; state the convention exactly.
                if !self.guards.zero_force {
                    liftoff.length = l0;
                }
                // The bottom's leg length, as `PolarState::from_cartesian` has it.
                let bottom_length = bottom.map(|(_, z)| {
                    let c = to_physical(&z);
                    c.x.hypot(c.y)
                });
                StanceResult::lifted_off(
                    liftoff,
                    Some(solution.t * time_unit),
                    bottom_length.map(|length| (l0 - length) / l0),
                )
            }
            // The ground (GROUND), or still in stance at t_max.
            _ => StanceResult::without_liftoff(NoLiftoff::Falls),
        }
    }
}

/// The scaled stiffness `κ_d = κ + 2 ΔE / (1 − R_b)²` after the energy input `energy_input`
/// (units of `m g l0`) at the bottom of scaled `compression = 1 − R_b`; an error naming
/// `energy_input` when it is not positive (the input removes more than the spring stores).
fn switch_stiffness(
    kappa: f64,
    compression: f64,
    energy_input: f64,
    params: &SlipParams,
) -> Result<f64, SlipError> {
    let kappa_d = kappa + 2.0 * energy_input / (compression * compression);
    if kappa_d > 0.0 && kappa_d.is_finite() {
        return Ok(kappa_d);
    }
    let stored = 0.5 * params.stiffness() * (compression * params.leg_length()).powi(2);
    Err(SlipError::invalid(
        "energy_input",
        params.energy_input(),
        if kappa_d > 0.0 {
            format!(
                "gives a leg stiffness that overflows at maximum compression \
                 {compression:e} l0 (the spring stores {stored:e} J there)"
            )
        } else {
            format!(
                "removes more than the spring stores at maximum compression, \
                 k (l0 - r_b)^2 / 2 = {stored} J"
            )
        },
    ))
}

/// The time of the zero of the leg force `κ (1 − R) − β Ṙ` on the Taylor expansion
/// `R = 1 + ṙ τ + r̈ τ²/2` of a shallow dip: the positive root of
/// `κ r̈ τ²/2 + (κ ṙ + β r̈) τ + β ṙ = 0` (whose roots have the product `2 β ṙ/(κ r̈) < 0`),
/// taken in the form without cancellation.
fn shallow_zero_force_time(dynamics: Dynamics, r_dot: f64, r_ddot: f64) -> f64 {
    let Dynamics { kappa, beta } = dynamics;
    let (a, b, c) = (
        0.5 * kappa * r_ddot,
        kappa * r_dot + beta * r_ddot,
        beta * r_dot,
    );
    let root = (b * b - 4.0 * a * c).sqrt();
    if b >= 0.0 {
        2.0 * c / -(b + root)
    } else {
        (root - b) / (2.0 * a)
    }
}

/// A touchdown whose leg dips by less than [`MIN_COMPRESSION`] (module documentation), in
/// units of `l0` and `sqrt(l0/g)`.
struct ShallowDip {
    dynamics: Dynamics,
    zero_force: bool,
    /// The touchdown state `(R, θ, Ṙ, θ̇)`.
    touchdown: PolarState,
    /// The outward acceleration net of gravity, `a = R θ̇² − cos θ`.
    outward: f64,
    /// `R̈ = a − β Ṙ`, positive.
    r_ddot: f64,
}

/// Where a shallow dip ends: its duration `tau`, the dimensionless state `z` there, its depth
/// `compression` (in `l0`) and the evaluations of the dynamics it took.
struct DipEnd {
    tau: f64,
    z: [f64; 4],
    compression: f64,
    evaluations: usize,
}

impl ShallowDip {
    /// The dip's end from the dimensionless touchdown state `z0` by the Taylor expansion, or
    /// by the damped closed form where the expansion's neglected damping exceeds `tolerance`;
    /// `None` where neither holds to `tolerance` (the stance is then integrated).
    fn end(&self, z0: &[f64; 4], tolerance: f64) -> Option<DipEnd> {
        let Dynamics { kappa: _, beta } = self.dynamics;
        let (r_dot, r_ddot) = (self.touchdown.length_rate, self.r_ddot);
        let tau = if self.zero_force {
            shallow_zero_force_time(self.dynamics, r_dot, r_ddot)
        } else {
            -2.0 * r_dot / r_ddot
        };
        // The damper's push decays with Ṙ (its share of the third derivative is −β R̈), which
        // moves the expansion's liftoff speed by β R̈ τ²/2.
        if beta == 0.0 || 0.5 * beta * r_ddot * tau * tau <= tolerance {
            let a0 = self.dynamics.derivative(0.0, z0);
            let z = std::array::from_fn(|i| {
                if i < 2 {
                    z0[i] + tau * (z0[i + 2] + 0.5 * tau * a0[i + 2])
                } else {
                    z0[i] + tau * a0[i]
                }
            });
            return Some(DipEnd {
                tau,
                z,
                compression: r_dot * r_dot / (2.0 * r_ddot),
                evaluations: 1,
            });
        }
        self.damped_end(tolerance)
    }

    /// The closed form of a dip the damper dominates, `R̈ = a − β Ṙ` with `a > 0` constant
    /// (module documentation); `None` when `a ≤ 0` (the leg keeps compressing: no shallow
    /// dip) or when what it neglects exceeds `tolerance`.
    fn damped_end(&self, tolerance: f64) -> Option<DipEnd> {
        let Dynamics { kappa, beta } = self.dynamics;
        let PolarState {
            length: r0,
            angle,
            length_rate: r_dot,
            angle_rate,
        } = self.touchdown;
        let a = self.outward;
        let q = -beta * r_dot / a;
        if !(a > 0.0 && q > 0.0) {
            return None;
        }
        // The terminal (drift) speed a/β and the depth at the bottom Ṙ = 0, βτ = ln(1 + q).
        let drift = a / beta;
        let compression = -r_dot / beta * (1.0 - q.ln_1p() / q);
        let (s, length, length_rate) = if self.zero_force {
            (q.ln_1p(), r0 - compression, 0.0)
        } else {
            let s = rest_length_return(q);
            (s, r0, r_dot * (-s).exp() - drift * (-s).exp_m1())
        };
        let tau = s / beta;
        // Neglected: the change of a, |ȧ| = |3 θ̇ sin θ − 3 Ṙ θ̇²|, and the spring's force,
        // at most κ times the depth; each moves Ṙ by at most its integral over the dip.
        let sin = angle.sin();
        let jerk = 3.0 * angle_rate.abs() * (sin.abs() + angle_rate.abs() * r_dot.abs().max(drift));
        if !(0.5 * jerk * tau * tau + kappa * compression * tau <= tolerance) {
            return None;
        }
        // The angular momentum R² θ̇ grows at R sin θ; the angle to second order in τ.
        let momentum = r0 * r0 * angle_rate + r0 * sin * tau;
        let c = PolarState {
            length,
            angle: angle + tau * (angle_rate + 0.5 * tau * sin),
            length_rate,
            angle_rate: momentum / (length * length),
        }
        .to_cartesian();
        Some(DipEnd {
            tau,
            z: [c.x, c.y, c.vx, c.vy],
            compression,
            evaluations: 0,
        })
    }
}

/// The scaled time `s = β τ > 0` at which a damped shallow dip is back at its touchdown length:
/// the root of `s / (1 − e^{−s}) − 1 = q` (module documentation), by Newton's method from
/// above (the left side is convex and increasing, so the iterates decrease to the root).
fn rest_length_return(q: f64) -> f64 {
    // s/(1 − e^{−s}) − 1 and its derivative; for small s by its series (Bernoulli numbers),
    // which avoids the cancellation.
    let excess = |s: f64| -> (f64, f64) {
        if s < 0.1 {
            let s2 = s * s;
            (
                s * (0.5
                    + s * (1.0 / 12.0
                        + s2 * (-1.0 / 720.0 + s2 * (1.0 / 30240.0 - s2 / 1_209_600.0)))),
                0.5 + s * (1.0 / 6.0 + s2 * (-1.0 / 180.0 + s2 * (1.0 / 5040.0 - s2 / 151_200.0))),
            )
        } else {
            let e = -(-s).exp_m1();
            (s / e - 1.0, (e - s * (-s).exp()) / (e * e))
        }
    };
    // Upper bounds of the root: the left side exceeds both s/2 and s − 1.
    let mut s = (2.0 * q).min(q + 1.0);
    for _ in 0..100 {
        let (h, slope) = excess(s);
        let next = s - (h - q) / slope;
        if !(next < s) {
            break;
        }
        s = next;
    }
    s
}

/// Adds the scaled energy `energy` to the radial kinetic energy of `z`:
/// `Ṙ² → max(Ṙ² + 2 energy, 0)`, keeping the position and the tangential velocity.
fn add_radial_energy(z: &mut [f64; 4], energy: f64) {
    let r = (z[0] * z[0] + z[1] * z[1]).sqrt();
    let radial = (z[0] * z[2] + z[1] * z[3]) / r;
    let new_radial = (radial * radial + 2.0 * energy).max(0.0).sqrt();
    for i in 0..2 {
        z[i + 2] += (new_radial - radial) * z[i] / r;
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

    fn models_losses(&self) -> bool {
        true
    }

    fn liftoffs(&self, stances: &[(SlipParams, PolarState)]) -> Vec<LiftoffResult> {
        ExactStance::liftoffs(self, stances)
    }

    /// In lockstep (see [`ExactStance::liftoffs`]).
    fn computes_stances_together(&self) -> bool {
        true
    }

    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        Ok(self.run(params, touchdown, None)?.result)
    }

    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ApexState;
    use crate::stance::stance;

    /// A body in the integration's own units (`m = g = l0 = 1`): `κ = k`, `β = c`.
    fn unit_body(kappa: f64, beta: f64, liftoff: LiftoffRule) -> SlipParams {
        SlipParams::builder(kappa)
            .mass(1.0)
            .leg_length(1.0)
            .gravity(1.0)
            .damping(beta)
            .liftoff(liftoff)
            .build()
            .unwrap()
    }

    /// The full stance dynamics in polar coordinates, with the deviations from touchdown as
    /// the variables, `[R − 1, θ − θ_td, Ṙ, θ̇ − θ̇_td]` (so that neither a dip of `1e-14` nor
    /// thousands of tiny increments lose precision to rounding), by fixed-step RK4 with the
    /// liftoff located by bisecting one step's length: an independent reference for the closed
    /// forms of a shallow dip. Returns the time and the state `[R, θ, Ṙ, θ̇]` there.
    fn polar_reference(params: &SlipParams, td: &PolarState, h: f64) -> (f64, [f64; 4]) {
        let (kappa, beta) = (params.stiffness(), params.damping());
        let zero_force = params.liftoff() == LiftoffRule::ZeroForce;
        let rhs = |q: &[f64; 4]| {
            let [d, dth, rd, dthd] = *q;
            let (r, th, thd) = (1.0 + d, td.angle + dth, td.angle_rate + dthd);
            [
                rd,
                thd,
                r * thd * thd - kappa * d - beta * rd - th.cos(),
                (th.sin() - 2.0 * rd * thd) / r,
            ]
        };
        let rk4 = |q: &[f64; 4], h: f64| {
            let add = |a: &[f64; 4], b: &[f64; 4], s: f64| -> [f64; 4] {
                std::array::from_fn(|i| a[i] + s * b[i])
            };
            let k1 = rhs(q);
            let k2 = rhs(&add(q, &k1, h / 2.0));
            let k3 = rhs(&add(q, &k2, h / 2.0));
            let k4 = rhs(&add(q, &k3, h));
            std::array::from_fn(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        };
        // Positive in stance: the leg force, or the compression 1 − R once the leg has dipped.
        let guard = |q: &[f64; 4]| {
            if zero_force {
                -kappa * q[0] - beta * q[2]
            } else {
                -q[0]
            }
        };
        let mut q = [0.0, 0.0, td.length_rate, 0.0];
        let mut t = 0.0;
        loop {
            let next = rk4(&q, h);
            if t > 0.0 && guard(&next) <= 0.0 {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if guard(&rk4(&q, mid)) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let [d, dth, rd, dthd] = rk4(&q, hi);
                return (t + hi, [1.0 + d, td.angle + dth, rd, td.angle_rate + dthd]);
            }
            (q, t) = (next, t + h);
        }
    }

    #[test]
    fn a_dip_the_damper_dominates_follows_the_full_dynamics() {
        // ṙ_td = −1e-7 with a = θ̇² − cos θ ≈ 1.6 and β = 1e6: the dip (≈ 3e-15) is below
        // MIN_COMPRESSION, and the Taylor expansion's neglected damping, β R̈ τ²/2 ≈ 1e-8, is
        // far above the tolerance. The closed form keeps to the tolerance, 1e-12, of the full
        // dynamics; what it leaves out, |ȧ| τ²/2, is about 1e-14 here.
        let td = PolarState {
            length: 1.0,
            angle: 0.3,
            length_rate: -1e-7,
            angle_rate: 1.6,
        };
        for rule in LiftoffRule::ALL {
            let params = unit_body(100.0, 1e6, rule);
            let run = ExactStance::default().run(&params, &td, None).unwrap();
            assert_eq!(run.evaluations, 0, "the closed form, not the expansion");
            let result = run.result;
            let lo = result.liftoff().unwrap();
            let tau = result.stance_time().unwrap();
            let (t, q) = polar_reference(&params, &td, tau / 1000.0);
            let worst = [
                tau - t,
                lo.angle - q[1],
                lo.angle_rate - q[3],
                lo.length_rate - q[2],
                lo.length - q[0],
            ]
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()));
            println!("{rule}: largest deviation from the reference {worst:.1e}");
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12;
            assert!(close(tau, t), "{rule}: τ {tau:e} vs {t:e}");
            assert!(
                close(lo.angle, q[1]) && close(lo.angle_rate, q[3]),
                "{rule}"
            );
            assert!(close(lo.length_rate, q[2]), "{rule}: {lo:?} vs {q:?}");
            assert!(close(lo.length, q[0]), "{rule}: {lo:?} vs {q:?}");
            // The mirror bounce of the expansion, Ṙ_lo = −ṙ_td, is far off.
            assert!((lo.length_rate + td.length_rate).abs() > 1e-9, "{rule}");
            let compression = result.max_compression().unwrap();
            assert!(compression > 1e-15 && compression < MIN_COMPRESSION);
        }
    }

    #[test]
    fn a_huge_damper_absorbs_the_radial_kinetic_energy_at_touchdown() {
        // ζ = 1e300, zero-force liftoff, a sweep fast enough that the leg pulls outward
        // (θ̇² l0 > g cos θ): a perfectly inelastic radial impact. The leg stops its radial
        // motion within m/c and lifts off at once with the tangential motion it had.
        let params = SlipParams::builder(500.0)
            .damping_ratio(1e300)
            .liftoff(LiftoffRule::ZeroForce)
            .build()
            .unwrap();
        let td = PolarState {
            length: 1.0,
            angle: 0.3,
            length_rate: -2.0,
            angle_rate: 5.0,
        };
        let result = stance(&ExactStance::default(), &params, &td).unwrap();
        let lo = result.liftoff().unwrap();
        assert!(lo.length_rate.abs() <= 1e-15, "{lo:?}");
        assert!((lo.angle - td.angle).abs() <= 1e-15, "{lo:?}");
        assert!((lo.angle_rate - td.angle_rate).abs() <= 1e-14, "{lo:?}");
        assert!(result.stance_time().unwrap() < 1e-290);
        let lost = td.stance_energy(&params) - lo.stance_energy(&params);
        let radial = 0.5 * params.mass() * td.length_rate.powi(2);
        assert!(
            (lost - radial).abs() <= 1e-14 * radial,
            "{lost} vs {radial}"
        );
    }

    #[test]
    fn a_damper_too_stiff_to_integrate_is_an_error_naming_it() {
        let exact = ExactStance::default();
        let apex = ApexState::new(1.2, 3.0).unwrap();
        let body = |zeta: f64| {
            SlipParams::builder(500.0)
                .damping_ratio(zeta)
                .build()
                .unwrap()
        };
        // ζ = 1e6: the stance runs into the step limit at steps of about 2 m/c.
        let e = crate::apex_map::apex_return_map(&exact, &body(1e6), &apex, 0.25).unwrap_err();
        assert!(
            matches!(
                e,
                SlipError::StiffDamper {
                    source: OdeError::StepLimit { .. },
                    ..
                }
            ),
            "{e:?}"
        );
        let message = e.to_string();
        assert!(
            message.starts_with("the damper (damping = 4.47213595")
                && message.contains("damping_ratio = 1e6) is too stiff for the explicit")
                && message.contains("after its limit of 100000 steps"),
            "{message}"
        );
        // ζ = 1e300 with gravity beating the sweep: no shallow dip, and the integrator's first
        // step underflows. With rest-length liftoff and a sweep that pulls outward, the leg
        // holds the body for about |ṙ_td| / (θ̇² − g cos θ / l0): no shallow dip either.
        let e = crate::apex_map::apex_return_map(&exact, &body(1e300), &apex, 0.25).unwrap_err();
        assert!(matches!(e, SlipError::StiffDamper { .. }), "{e:?}");
        let td = PolarState {
            length: 1.0,
            angle: 0.3,
            length_rate: -2.0,
            angle_rate: 5.0,
        };
        let e = stance(&exact, &body(1e300), &td).unwrap_err();
        assert!(matches!(e, SlipError::StiffDamper { .. }), "{e:?}");
        // A light damper is not blamed for a step limit it did not cause.
        let few = Options::with_tolerance(1e-12)
            .unwrap()
            .with_max_steps(3)
            .unwrap();
        let e = crate::apex_map::apex_return_map(
            &ExactStance::with_options(few),
            &body(0.1),
            &apex,
            0.25,
        )
        .unwrap_err();
        assert!(
            matches!(e, SlipError::Ode(OdeError::StepLimit { .. })),
            "{e:?}"
        );
    }

    #[test]
    fn stances_in_every_kind_of_lanes_end_with_the_bits_they_end_with_alone() {
        // A grid over the paper's body, speeds, apex heights and touchdown angles (some of
        // which fall), through each kind of lanes this processor has (the portable arrays on
        // every one) against the scalar integrator, stance by stance.
        let mut touchdowns = Vec::new();
        for stiffness in [20.0, 300.0, 500.0, 700.0, 900.0] {
            let params = SlipParams::paper(stiffness).unwrap();
            for speed in [2.0, 3.5, 5.0, 6.5, 8.0] {
                for height in [1.05, 1.2, 1.4] {
                    for angle in [0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 0.9] {
                        let apex = ApexState::new(height, speed).unwrap();
                        if let Ok(td) = crate::flight::apex_to_touchdown(&params, &apex, angle) {
                            touchdowns.push((params, td.state));
                        }
                    }
                }
            }
        }
        assert!(touchdowns.len() > 250, "{} touchdowns", touchdowns.len());
        let exact = ExactStance::default();
        let alone: Vec<LiftoffResult> = touchdowns
            .iter()
            .map(|(params, td)| exact.liftoff(params, td))
            .collect();
        let outcomes = |results: &[LiftoffResult]| {
            let mut lifted = 0;
            for r in results {
                lifted += usize::from(r.as_ref().is_ok_and(|r| r.liftoff().is_some()));
            }
            (lifted, results.len() - lifted)
        };
        let (lifted, other) = outcomes(&alone);
        assert!(
            lifted > 100 && other > 0,
            "{lifted} lift off, {other} do not"
        );
        for numbers in LaneNumbers::every_available() {
            let together = exact.liftoffs_in(numbers, &touchdowns);
            // `{:?}` of an `f64` is the shortest text that reads back to it: the same bits.
            for (i, (a, b)) in alone.iter().zip(&together).enumerate() {
                assert_eq!(
                    format!("{a:?}"),
                    format!("{b:?}"),
                    "{numbers:?}: {:?}",
                    touchdowns[i]
                );
            }
        }
    }

    #[test]
    fn the_rest_length_return_solves_its_equation() {
        for q in [1e-12, 1e-6, 0.01, 0.3, 1.0, 7.0, 1e3, 1e12] {
            let s = rest_length_return(q);
            // s = (1 + q)(1 − e^{−s}), to rounding.
            let residual = (1.0 + q) * -(-s).exp_m1() - s;
            assert!(residual.abs() <= 4.0 * f64::EPSILON * s, "q = {q}: s = {s}");
            // For small q the series s = 2q − 2q²/3 + O(q³).
            if q < 1e-5 {
                let series = 2.0 * q - 2.0 * q * q / 3.0;
                assert!((s - series).abs() <= 1e-12 * s, "q = {q}: {s} vs {series}");
            }
        }
    }
}
