//! The approximate stance map of Geyer, Seyfarth and Blickhan (SPEC §3.1; paper Sec. II-B,
//! eqs. 3–8), with the linearised gravity $g_s = g$.
//!
//! **Reference.** H. Geyer, A. Seyfarth, R. Blickhan, "Spring-mass running: simple
//! approximate solution and application to gait stability", *Journal of Theoretical Biology*
//! 232 (2005) 315–328. Summarised in Ö. Arslan, U. Saranlı, Ö. Morgül, "An approximate stance
//! map of the spring mass hopper with gravity correction for nonsymmetric locomotions", IEEE
//! ICRA 2009, Sec. II-B, whose equation numbers are cited here.
//!
//! # Assumptions
//!
//! 1. *Small angular sweep.* Gravity is linearised about the vertical: its radial component
//!    $m g \cos\theta$ becomes the constant $m g_s$, with $g_s = g$ (SPEC §3.1), and its torque
//!    about the toe is neglected, so the angular momentum $p_\theta = m r^2 \dot\theta$ and the
//!    energy (eq. 1) are constants of the motion.
//! 2. *Small compression.* With $\rho = (r - l_0)/l_0$ and $|\rho| \ll 1$, the centrifugal term
//!    of the energy (eq. 2) is expanded as $1/(1+\rho)^2 \approx 1 - 2\rho + 3\rho^2$; the radial
//!    motion is then harmonic.
//! 3. *Constant angular rate in the angle equation.* $\dot\theta = \omega/(1+\rho)^2$ is
//!    linearised to $\omega (1 - 2\rho)$ (eq. 7) and integrated along the harmonic $\rho(t)$.
//!
//! # Equations
//!
//! With $\omega = p_\theta / (m l_0^2) = \dot\theta_{td}$, $\omega_0^2 = k/m$ and
//! $\dot\rho_{td} = \dot r_{td} / l_0$:
//!
//! $$\epsilon = \dot\rho_{td}^2 + \omega^2 + 2 g / l_0 \qquad \text{(eq. 2 at touchdown, where } \rho = 0 \text{)}$$
//!
//! $$\hat\omega_0 = \sqrt{\omega_0^2 + 3 \omega^2}, \qquad a = \frac{\omega^2 - g/l_0}{\hat\omega_0^2}, \qquad b = \sqrt{a^2 + \frac{\epsilon - \omega^2 - 2 g / l_0}{\hat\omega_0^2}}$$
//!
//! $$r(t) = l_0 \left( 1 + a + b \sin \hat\omega_0 t \right) \qquad \text{(eq. 3)}$$
//!
//! $$t_{td} = \frac{\pi - \arcsin(-a/b)}{\hat\omega_0} \quad \text{(eq. 4)}, \qquad t_b = \frac{3\pi}{2 \hat\omega_0} \quad \text{(eq. 5)}, \qquad t_{lo} = \frac{2\pi + \arcsin(-a/b)}{\hat\omega_0} \quad \text{(eq. 6)}$$
//!
//! $$\dot\theta(t) = \omega \left( 1 - 2 \rho(t) \right) \qquad \text{(eq. 7)}$$
//!
//! $$\theta(t) = \theta_{td} + \omega (1 - 2a)(t - t_{td}) + \frac{2 b \omega}{\hat\omega_0} \left( \cos \hat\omega_0 t - \cos \hat\omega_0 t_{td} \right) \qquad \text{(eq. 8)}$$
//!
//! Liftoff (SPEC §3.1): $\theta_{lo} = \theta(t_{lo})$, $\dot r_{lo} = l_0 b \hat\omega_0 \cos \hat\omega_0 t_{lo}$
//! $= -\dot r_{td}$, $\dot\theta_{lo} = \omega$; stance time $t_{lo} - t_{td}$; bottom
//! $r_b = r(t_b) = l_0 (1 + a - b)$, maximum compression $(l_0 - r_b)/l_0$.
//!
//! *Evaluation.* With $\phi = \arcsin(-a/b)$, the two event phases are
//! $\hat\omega_0 t_{td} = \pi - \phi$ and $\hat\omega_0 t_{lo} = 2\pi + \phi$, so
//! $\cos \hat\omega_0 t_{lo} = -\cos \hat\omega_0 t_{td} = \cos\phi = \sqrt{b^2 - a^2}/b$, and
//! $\phi = \arctan\left(-a / \sqrt{b^2 - a^2}\right)$. These identities are used instead of
//! evaluating $\arcsin$ and $\cos$ at the rounded phase: near $|a/b| = 1$ (a slow compression)
//! that evaluation loses all digits of $\cos\phi$ and can even give $\dot r_{lo} < 0$. Where
//! it is well conditioned the two agree to rounding error.
//!
//! # Outcomes
//!
//! - `no_solution` when the formulas have no real value: $b = 0$ (so $-a/b$ is undefined) or
//!   $|a/b| > 1$ (outside the domain of $\arcsin$), or an intermediate overflows.
//! - `falls` when the predicted body reaches the ground: $r_b \le 0$ (the leg passes through
//!   zero length) or $|\theta_{lo}| \ge \pi/2$. Since $\rho \le 0$ in stance, $\dot\theta$ has
//!   the sign of $\omega$ throughout and $\theta(t)$ is monotone, so its end values bound it.
//!
//! [`GeyerTrajectory`] holds the evaluated formulas; the gravity correction
//! ([`super::gravity_corrected`]) evaluates them twice.

use std::f64::consts::{FRAC_PI_2, PI};

use super::{
    check_touchdown, LiftoffResult, NoLiftoff, PathResult, StanceMap, StancePath, StanceResult,
};
use crate::error::SlipError;
use crate::model::{PolarState, SlipParams};

/// The stance map of Geyer, Seyfarth and Blickhan (2005) (see the [module docs](self)).
///
/// ```
/// use slipmap::stance::{stance, Geyer};
/// use slipmap::{PolarState, SlipParams};
///
/// let params = SlipParams::paper(500.0)?;
/// let touchdown = PolarState { length: 1.0, angle: 0.2, length_rate: -1.0, angle_rate: -3.0 };
/// let result = stance(&Geyer, &params, &touchdown)?;
/// let liftoff = result.liftoff().unwrap();
/// // Geyer's radial motion is symmetric: ṙ_lo = −ṙ_td, and θ̇_lo = θ̇_td.
/// assert!((liftoff.length_rate - 1.0).abs() < 1e-12);
/// assert_eq!(liftoff.angle_rate, -3.0);
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Geyer;

impl Geyer {
    /// The map (it has no options).
    pub fn new() -> Self {
        Geyer
    }

    /// The analytic stance trajectory from a touchdown state, for plotting and analysis.
    ///
    /// Errors on an invalid touchdown state (as [`super::stance`]); `None` when the leg does
    /// not compress at touchdown (`ṙ_td ≥ 0`) or the formulas have no real solution.
    pub fn trajectory(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<Option<GeyerTrajectory>, SlipError> {
        checked_trajectory(params, touchdown, || {
            GeyerTrajectory::with_angular_rate(params, touchdown, touchdown.angle_rate)
        })
    }
}

/// The `trajectory` of Geyer's map and of the gravity correction, for plotting and analysis:
/// errors on an invalid touchdown state (as [`super::stance`]); `None` when the leg does not
/// compress at touchdown (`ṙ_td ≥ 0`), else what `evaluate` gives.
pub(super) fn checked_trajectory<T>(
    params: &SlipParams,
    touchdown: &PolarState,
    evaluate: impl FnOnce() -> Option<T>,
) -> Result<Option<T>, SlipError> {
    check_touchdown(params, touchdown)?;
    Ok(if touchdown.length_rate < 0.0 {
        evaluate()
    } else {
        None
    })
}

impl StanceMap for Geyer {
    /// Closed form: one stance at a time is as fast.
    fn computes_stances_together(&self) -> bool {
        false
    }

    fn name(&self) -> &str {
        "geyer"
    }

    fn reference(&self) -> &str {
        "H. Geyer, A. Seyfarth, R. Blickhan, Spring-mass running: simple approximate solution \
         and application to gait stability, J. Theor. Biol. 232 (2005) 315-328; as summarised \
         in Arslan, Saranli, Morgul, ICRA 2009, Sec. II-B, eqs. 3-8"
    }

    #[inline]
    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        Ok(GeyerTrajectory::prediction(
            GeyerTrajectory::with_angular_rate(params, touchdown, touchdown.angle_rate),
        ))
    }

    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        Ok(
            GeyerTrajectory::with_angular_rate(params, touchdown, touchdown.angle_rate)
                .and_then(|trajectory| trajectory.path(samples)),
        )
    }
}

/// The evaluated formulas of Geyer et al. for one touchdown state and one constant angular
/// rate $\omega$ (eqs. 3–8): the stance trajectory $r(t)$, $\theta(t)$ in the formulas' own
/// time, from [`touchdown_time`](Self::touchdown_time) to [`liftoff_time`](Self::liftoff_time).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GeyerTrajectory {
    leg_length: f64,
    touchdown_angle: f64,
    omega: f64,
    epsilon: f64,
    omega_hat0: f64,
    inv_omega_hat0: f64,
    a: f64,
    b: f64,
    t_td: f64,
    t_lo: f64,
    /// $\cos \hat\omega_0 t_{td}$ and $\cos \hat\omega_0 t_{lo}$, used by every evaluation.
    cos_td: f64,
    cos_lo: f64,
}

impl GeyerTrajectory {
    /// The formulas of SPEC §3.1 with the angular rate `omega` in place of $\dot\theta_{td}$;
    /// `touchdown` supplies $\theta_{td}$ and $\dot r_{td}$ (its length is taken to be $l_0$
    /// and its angle rate is not read).
    ///
    /// [`Geyer`] uses `omega = θ̇_td`; the gravity correction uses its corrected rate
    /// $\hat\omega$ ("$\hat p_\theta$ replaces $p_\theta$ in all derivations", SPEC §3.2).
    /// `None` when the formulas have no real solution or an intermediate is not finite.
    #[inline]
    pub fn with_angular_rate(
        params: &SlipParams,
        touchdown: &PolarState,
        omega: f64,
    ) -> Option<Self> {
        Self::evaluate(&TouchdownConstants::new(params, touchdown), omega)
    }

    /// The formulas for the angular rate `omega`, from what does not depend on it.
    #[inline]
    pub(super) fn evaluate(constants: &TouchdownConstants, omega: f64) -> Option<Self> {
        let TouchdownConstants {
            leg_length: l0,
            touchdown_angle,
            g_over_l0,
            omega0_sq,
            rho_dot_td,
        } = *constants;
        let omega_sq = omega * omega;
        // eq. (2) at touchdown (ρ = 0).
        let epsilon = rho_dot_td * rho_dot_td + omega_sq + 2.0 * g_over_l0;
        let omega_hat0_sq = omega0_sq + 3.0 * omega_sq;
        let a = (omega_sq - g_over_l0) / omega_hat0_sq;
        // b² − a², the second term under b's root.
        let excess = (epsilon - omega_sq - 2.0 * g_over_l0) / omega_hat0_sq;
        let omega_hat0 = omega_hat0_sq.sqrt();
        Self::harmonic(
            l0,
            touchdown_angle,
            omega,
            epsilon,
            (omega_hat0, omega_hat0 / omega_hat0_sq),
            a,
            (excess, excess.sqrt()),
        )
    }

    /// A harmonic radial motion $\rho(t) = a + b \sin \hat\omega_0 t$ of any offset $a$ and
    /// frequency $\hat\omega_0$ (a linearisation of the radial force other than eq. 3's),
    /// through $\rho = 0$ at touchdown with the touchdown rate, so
    /// $b^2 = a^2 + \dot\rho_{td}^2 / \hat\omega_0^2$; times from eqs. (4)–(6), and the angle
    /// of eq. (8) with the angular rate `omega`. $\epsilon$ is reported as in
    /// [`with_angular_rate`](Self::with_angular_rate). `None` as there.
    pub fn with_radial_motion(
        params: &SlipParams,
        touchdown: &PolarState,
        omega: f64,
        omega_hat0: f64,
        a: f64,
    ) -> Option<Self> {
        let l0 = params.leg_length();
        let rho_dot_td = touchdown.length_rate / l0;
        let epsilon = rho_dot_td * rho_dot_td + omega * omega + 2.0 * params.gravity() / l0;
        let inv_omega_hat0 = 1.0 / omega_hat0;
        let root_excess = (rho_dot_td * inv_omega_hat0).abs();
        Self::harmonic(
            l0,
            touchdown.angle,
            omega,
            epsilon,
            (omega_hat0, inv_omega_hat0),
            a,
            (root_excess * root_excess, root_excess),
        )
    }

    /// eqs. (4) and (6) for the harmonic $\rho = a + b \sin \hat\omega_0 t$ with
    /// $b^2 = a^2 + $ `excess`. The excess is passed rather than $b^2$: recomputing it as
    /// $b^2 - a^2$ would lose exactly the digits that matter for a slow compression. The
    /// frequency comes with its reciprocal, `(ω̂0, 1/ω̂0)`, and the excess with its root
    /// (NaN when it is negative), as the callers have them.
    #[inline]
    fn harmonic(
        l0: f64,
        touchdown_angle: f64,
        omega: f64,
        epsilon: f64,
        (omega_hat0, inv_omega_hat0): (f64, f64),
        a: f64,
        (excess, root_excess): (f64, f64),
    ) -> Option<Self> {
        let b_sq = a * a + excess;
        // b = 0 leaves −a/b undefined.
        if !(b_sq > 0.0) {
            return None;
        }
        let b = b_sq.sqrt();
        // arcsin(−a/b) is real iff |a/b| ≤ 1, i.e. b² − a² ≥ 0 (with SPEC's ε it is
        // algebraically ρ̇_td²/ω̂0², so only rounding can make it negative).
        if !(excess >= 0.0) {
            return None;
        }
        // φ = arcsin(−a/b) = arctan(−a/√(b² − a²)), which unlike arcsin keeps its digits near
        // ±π/2 (|a/b| → 1, a slow compression; b² − a² = 0 gives ±∞ and φ = ±π/2 exactly);
        // cos φ = √(1 − a²/b²) = √(b² − a²)/b likewise.
        let phase = (-a / root_excess).atan();
        let cos_phase = root_excess / b;
        let t_td = (PI - phase) * inv_omega_hat0; // eq. (4)
        let t_lo = (2.0 * PI + phase) * inv_omega_hat0; // eq. (6)
        let trajectory = GeyerTrajectory {
            leg_length: l0,
            touchdown_angle,
            omega,
            epsilon,
            omega_hat0,
            inv_omega_hat0,
            a,
            b,
            t_td,
            t_lo,
            // cos ω̂0 t_td = cos(π − φ) and cos ω̂0 t_lo = cos(2π + φ), without the rounding
            // of ω̂0 t near 3π/2 that would leave ṙ_lo of the wrong sign when cos φ ≈ 0.
            cos_td: -cos_phase,
            cos_lo: cos_phase,
        };
        trajectory.is_finite().then_some(trajectory)
    }

    #[inline]
    fn is_finite(&self) -> bool {
        [
            self.touchdown_angle,
            self.omega,
            self.epsilon,
            self.omega_hat0,
            self.inv_omega_hat0,
            self.a,
            self.b,
            self.t_td,
            self.t_lo,
            self.cos_td,
            self.cos_lo,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    /// The constant angular rate $\omega$ (rad/s).
    #[inline]
    pub fn angular_rate(&self) -> f64 {
        self.omega
    }

    /// $\epsilon = 2E/(m l_0^2)$ of the linearised model (1/s²).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The radial frequency $\hat\omega_0 = \sqrt{\omega_0^2 + 3\omega^2}$ (rad/s).
    pub fn omega_hat0(&self) -> f64 {
        self.omega_hat0
    }

    /// $1/\hat\omega_0$ (s).
    pub(super) fn inverse_omega_hat0(&self) -> f64 {
        self.inv_omega_hat0
    }

    /// The offset $a$ of the relative compression $\rho = a + b \sin \hat\omega_0 t$.
    pub fn a(&self) -> f64 {
        self.a
    }

    /// The amplitude $b$ of the relative compression $\rho = a + b \sin \hat\omega_0 t$.
    pub fn b(&self) -> f64 {
        self.b
    }

    /// $t_{td}$, eq. (4), in the formulas' time (s).
    pub fn touchdown_time(&self) -> f64 {
        self.t_td
    }

    /// $t_{lo}$, eq. (6), in the formulas' time (s).
    pub fn liftoff_time(&self) -> f64 {
        self.t_lo
    }

    /// $t_b = 3\pi / (2 \hat\omega_0)$, eq. (5), in the formulas' time (s).
    pub fn bottom_time(&self) -> f64 {
        1.5 * PI * self.inv_omega_hat0
    }

    /// The phase $Y = \hat\omega_0 (t_{lo} - t_b) = \hat\omega_0 (t_b - t_{td})$ from the bottom
    /// to liftoff, with $\sin Y = \cos \hat\omega_0 t_{lo}$ and $\cos Y = a/b$ (ρ = 0 at
    /// liftoff): `(Y, sin Y, cos Y)`.
    #[inline]
    pub(super) fn half_phase(&self) -> (f64, f64, f64) {
        (
            0.5 * self.omega_hat0 * self.stance_time(),
            self.cos_lo,
            self.a / self.b,
        )
    }

    /// The stance duration $t_{lo} - t_{td}$ (s).
    #[inline]
    pub fn stance_time(&self) -> f64 {
        self.t_lo - self.t_td
    }

    /// The approximate bottom leg length $r_b = l_0 (1 + a - b)$ (m).
    #[inline]
    pub fn bottom_length(&self) -> f64 {
        self.leg_length * (1.0 + self.a - self.b)
    }

    /// The maximum relative compression $(l_0 - r_b)/l_0$.
    pub fn max_compression(&self) -> f64 {
        (self.leg_length - self.bottom_length()) / self.leg_length
    }

    /// Leg length $r(t)$, eq. (3) (m).
    pub fn leg_length_at(&self, t: f64) -> f64 {
        self.leg_length * (1.0 + self.a + self.b * (self.omega_hat0 * t).sin())
    }

    /// Leg length rate $\dot r(t) = l_0 b \hat\omega_0 \cos \hat\omega_0 t$, from eq. (3) (m/s).
    pub fn leg_length_rate_at(&self, t: f64) -> f64 {
        self.leg_length * self.b * self.omega_hat0 * (self.omega_hat0 * t).cos()
    }

    /// Leg angle at the bottom, eq. (8) at $t_b$ of eq. (5), where $\cos \hat\omega_0 t_b = 0$
    /// (rad).
    pub fn bottom_angle(&self) -> f64 {
        self.angle(self.bottom_time(), 0.0)
    }

    /// Leg angle $\theta(t)$, eq. (8) (rad).
    pub fn leg_angle_at(&self, t: f64) -> f64 {
        self.angle(t, (self.omega_hat0 * t).cos())
    }

    /// Leg angle rate $\dot\theta(t) = \omega (1 - 2\rho(t))$, eq. (7) (rad/s).
    pub fn leg_angle_rate_at(&self, t: f64) -> f64 {
        self.angle_rate(self.a + self.b * (self.omega_hat0 * t).sin())
    }

    /// The state at time `t` of the formulas (eqs. 3, 7, 8).
    pub fn state_at(&self, t: f64) -> PolarState {
        let (sin, cos) = (self.omega_hat0 * t).sin_cos();
        let rho = self.a + self.b * sin; // eq. (3)
        PolarState {
            length: self.leg_length * (1.0 + rho),
            angle: self.angle(t, cos),
            length_rate: self.leg_length * self.b * self.omega_hat0 * cos,
            angle_rate: self.angle_rate(rho),
        }
    }

    /// The predicted liftoff state (SPEC §3.1): `r = l0`, $\theta_{lo} = \theta(t_{lo})$,
    /// $\dot r_{lo} = l_0 b \hat\omega_0 \cos \hat\omega_0 t_{lo}$, $\dot\theta_{lo} = \omega$.
    #[inline]
    pub fn liftoff(&self) -> PolarState {
        PolarState {
            length: self.leg_length,
            angle: self.angle(self.t_lo, self.cos_lo),
            length_rate: self.leg_length * self.b * self.omega_hat0 * self.cos_lo,
            angle_rate: self.omega,
        }
    }

    /// The mean of $r(t)$ over the stance (paper Sec. III; SPEC §3.2 step 2, with the $l_0$
    /// on the second term that the paper drops):
    /// $\bar q = l_0 (1 + a) - \frac{l_0 b}{\hat\omega_0 T} \left( \cos \hat\omega_0 t_{lo} - \cos \hat\omega_0 t_{td} \right)$,
    /// $T = t_{lo} - t_{td}$ (m).
    #[inline]
    pub fn mean_leg_length(&self) -> f64 {
        let l0 = self.leg_length;
        let stance_time = self.stance_time();
        l0 * (1.0 + self.a)
            - l0 * self.b * self.inv_omega_hat0 / stance_time * (self.cos_lo - self.cos_td)
    }

    /// `samples` pairs (time since touchdown, state), evenly spaced in time from touchdown
    /// to liftoff (both included when `samples ≥ 2`).
    pub fn samples(&self, samples: usize) -> StancePath {
        let duration = self.stance_time();
        (0..samples)
            .map(|i| {
                let t = if i + 1 == samples && i > 0 {
                    self.t_lo
                } else {
                    self.t_td + duration * i as f64 / (samples - 1).max(1) as f64
                };
                (t - self.t_td, self.state_at(t))
            })
            .collect()
    }

    /// The map's prediction: liftoff, or `falls` when the predicted body reaches the ground.
    #[inline]
    pub fn stance_result(&self) -> StanceResult {
        // θ(t) is monotone (eq. 7 with ρ ≤ 0): its end values bound the sweep.
        let liftoff = self.liftoff();
        approximate_stance_result(
            self.leg_length,
            liftoff,
            liftoff.angle.sin_cos(),
            self.bottom_length(),
            None,
            self.stance_time(),
        )
    }

    /// The prediction of a map whose evaluation of the formulas is `trajectory`:
    /// [`stance_result`](Self::stance_result), or `no_solution` when they have no real
    /// solution.
    #[inline]
    pub(super) fn prediction(trajectory: Option<Self>) -> StanceResult {
        trajectory.map_or(StanceResult::without_liftoff(NoLiftoff::NoSolution), |t| {
            t.stance_result()
        })
    }

    /// [`StanceMap::path`]: [`samples`](Self::samples) when the stance lifts off.
    pub(crate) fn path(&self, samples: usize) -> Option<StancePath> {
        self.stance_result().liftoff.map(|_| self.samples(samples))
    }

    /// eq. (8), given $\cos \hat\omega_0 t$.
    #[inline]
    fn angle(&self, t: f64, cos_omega_hat0_t: f64) -> f64 {
        self.touchdown_angle
            + self.omega * (1.0 - 2.0 * self.a) * (t - self.t_td)
            + 2.0 * self.b * self.omega * self.inv_omega_hat0 * (cos_omega_hat0_t - self.cos_td)
    }

    /// eq. (7), given $\rho$.
    fn angle_rate(&self, rho: f64) -> f64 {
        self.omega * (1.0 - 2.0 * rho)
    }
}

/// What Geyer's formulas take from the parameters and the touchdown state, independent of
/// the angular rate: computed once for the two evaluations of the gravity correction.
#[derive(Debug, Clone, Copy)]
pub(super) struct TouchdownConstants {
    leg_length: f64,
    touchdown_angle: f64,
    g_over_l0: f64,
    omega0_sq: f64,
    rho_dot_td: f64,
}

impl TouchdownConstants {
    #[inline]
    pub(super) fn new(params: &SlipParams, touchdown: &PolarState) -> Self {
        let l0 = params.leg_length();
        let inv_l0 = 1.0 / l0;
        TouchdownConstants {
            leg_length: l0,
            touchdown_angle: touchdown.angle,
            g_over_l0: params.gravity() * inv_l0,
            omega0_sq: params.stiffness() / params.mass(),
            rho_dot_td: touchdown.length_rate * inv_l0,
        }
    }
}

/// An approximate map's prediction, checked for the body reaching the ground (SPEC §1
/// `falls`): the body is at height $r \cos\theta$ above the toe, so it must have $r > 0$ and
/// $|\theta| < \pi/2$ at the bottom (`bottom_length`, and `bottom_angle` where the map
/// predicts one) and at liftoff. Shared by the approximate maps; `liftoff_sin_cos` is
/// $(\sin\theta_{lo}, \cos\theta_{lo})$, which a map may have computed already.
#[inline]
pub(super) fn approximate_stance_result(
    leg_length: f64,
    liftoff: PolarState,
    liftoff_sin_cos: (f64, f64),
    bottom_length: f64,
    bottom_angle: Option<f64>,
    stance_time: f64,
) -> StanceResult {
    let upright = |angle: f64| angle.abs() < FRAC_PI_2;
    if bottom_length > 0.0 && bottom_angle.is_none_or(upright) && upright(liftoff.angle) {
        StanceResult::lifted_off_with_body(
            liftoff,
            liftoff.cartesian_given(liftoff_sin_cos),
            Some(stance_time),
            Some((leg_length - bottom_length) / leg_length),
        )
    } else {
        StanceResult::without_liftoff(NoLiftoff::Falls)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Outcome;
    use crate::stance::stance_path;
    use crate::stance::test_support::touchdown;
    use approx::assert_relative_eq;

    fn running() -> (SlipParams, PolarState) {
        let params = SlipParams::builder(800.0)
            .mass(1.3)
            .leg_length(0.9)
            .build()
            .unwrap();
        let touchdown = PolarState {
            length: 0.9,
            angle: 0.25,
            length_rate: -1.1,
            angle_rate: -3.5,
        };
        (params, touchdown)
    }

    #[test]
    fn trajectory_ends_at_rest_length_with_mirrored_radial_rate() {
        let (params, td) = running();
        let tr = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        for t in [tr.touchdown_time(), tr.liftoff_time()] {
            assert_relative_eq!(tr.leg_length_at(t), 0.9, max_relative = 1e-14);
        }
        assert_relative_eq!(
            tr.leg_length_rate_at(tr.touchdown_time()),
            -1.1,
            max_relative = 1e-13
        );
        assert_relative_eq!(tr.liftoff().length_rate, 1.1, max_relative = 1e-13);
        assert_relative_eq!(
            tr.leg_angle_at(tr.touchdown_time()),
            0.25,
            max_relative = 1e-15
        );
        // The bottom is at t_b (eq. 5), where ṙ = 0 and r = r_b.
        assert_relative_eq!(
            tr.leg_length_at(tr.bottom_time()),
            tr.bottom_length(),
            max_relative = 1e-14
        );
        assert!(tr.leg_length_rate_at(tr.bottom_time()).abs() < 1e-12);
    }

    #[test]
    fn angle_is_the_integral_of_its_rate() {
        // eq. (8) is the integral of eq. (7): check by Simpson's rule, which is exact to
        // about 1e-12 here with 2000 panels.
        let (params, td) = running();
        let tr = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        let n = 2000;
        let h = tr.stance_time() / n as f64;
        let f = |i: usize| tr.leg_angle_rate_at(tr.touchdown_time() + i as f64 * h);
        let simpson = (1..n)
            .map(|i| f(i) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum::<f64>();
        let integral = (f(0) + f(n) + simpson) * h / 3.0;
        assert_relative_eq!(
            tr.liftoff().angle - td.angle,
            integral,
            max_relative = 1e-10
        );
        // And the mean leg length is the mean of eq. (3).
        let g = |i: usize| tr.leg_length_at(tr.touchdown_time() + i as f64 * h);
        let simpson = (1..n)
            .map(|i| g(i) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum::<f64>();
        let mean = (g(0) + g(n) + simpson) * h / 3.0 / tr.stance_time();
        assert_relative_eq!(tr.mean_leg_length(), mean, max_relative = 1e-12);
    }

    #[test]
    fn samples_run_from_touchdown_to_liftoff() {
        let (params, td) = running();
        let tr = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        let s = tr.samples(5);
        assert_eq!(s.len(), 5);
        assert_eq!(s[0].0, 0.0);
        assert_eq!(s[4].0, tr.stance_time());
        assert_eq!(s[4].1, tr.state_at(tr.liftoff_time()));
        assert!(s.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!(tr.samples(1).len(), 1);
        assert!(tr.samples(0).is_empty());
        let path = stance_path(&Geyer, &params, &td, 7).unwrap().unwrap();
        assert_eq!(path.len(), 7);
        assert_relative_eq!(path[6].1.angle, tr.liftoff().angle, max_relative = 1e-15);
    }

    #[test]
    fn no_real_solution_is_explicit() {
        // ṙ_td = 0 and ω² = g/l0 exactly (g = 4, l0 = 1, ω = 2): a = 0 and b = 0, so −a/b
        // is undefined.
        let params = SlipParams::builder(500.0).gravity(4.0).build().unwrap();
        let td = touchdown(0.1, 0.0, 2.0);
        assert!(GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).is_none());
        // Overflow of ω² is no solution either.
        assert!(GeyerTrajectory::with_angular_rate(&params, &td, 1e200).is_none());
        let td = PolarState {
            length_rate: -1.0,
            ..td
        };
        assert_eq!(
            Geyer
                .liftoff(
                    &params,
                    &PolarState {
                        angle_rate: 1e200,
                        ..td
                    }
                )
                .unwrap()
                .outcome,
            Outcome::NoSolution
        );
    }

    #[test]
    fn a_collapsing_leg_falls() {
        // A very soft leg: r_b = l0 (1 + a − b) < 0.
        let params = SlipParams::paper(1.0).unwrap();
        let td = touchdown(0.1, -2.0, -0.5);
        let tr = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        assert!(tr.bottom_length() < 0.0);
        assert_eq!(Geyer.liftoff(&params, &td).unwrap().outcome, Outcome::Falls);
        assert_eq!(stance_path(&Geyer, &params, &td, 10).unwrap(), None);
        // A fast sweep past the horizontal falls too.
        let params = SlipParams::paper(5.0).unwrap();
        let td = PolarState {
            angle_rate: -3.0,
            ..td
        };
        let tr = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        assert!(tr.bottom_length() > 0.0 && tr.liftoff().angle < -FRAC_PI_2);
        assert_eq!(Geyer.liftoff(&params, &td).unwrap().outcome, Outcome::Falls);
    }

    #[test]
    fn trajectory_validates_its_input() {
        let (params, td) = running();
        assert!(Geyer.trajectory(&params, &td).unwrap().is_some());
        let rising = PolarState {
            length_rate: 0.5,
            ..td
        };
        assert!(Geyer.trajectory(&params, &rising).unwrap().is_none());
        let short = PolarState { length: 0.8, ..td };
        assert!(Geyer.trajectory(&params, &short).is_err());
        let nan = PolarState {
            angle_rate: f64::NAN,
            ..td
        };
        assert!(Geyer.trajectory(&params, &nan).is_err());
    }
}
