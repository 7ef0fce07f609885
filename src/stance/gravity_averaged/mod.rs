//! The gravity-averaged stance map: a closed-form approximation that keeps the structure of
//! the gravity correction of Arslan, Saranlı and Morgül ([`super::gravity_corrected`]) on
//! Geyer's trajectory ([`super::geyer`]), but lets each part of the prediction see the
//! quantity it physically depends on. CLI and study name: `gravity-averaged`.
//!
//! **References.** Builds on H. Geyer, A. Seyfarth, R. Blickhan, "Spring-mass running:
//! simple approximate solution and application to gait stability", *J. Theor. Biol.* 232
//! (2005) 315–328, and Ö. Arslan, U. Saranlı, Ö. Morgül, "An approximate stance map of the
//! spring mass hopper with gravity correction for nonsymmetric locomotions", IEEE ICRA 2009,
//! Sec. II-B and III, whose equation numbers are cited (`eq. (8)`). Simpson's rule and the
//! equivalent linearisation about the mean state are textbook (e.g. A. H. Nayfeh,
//! D. T. Mook, *Nonlinear Oscillations*, Wiley 1979, ch. 4 on equivalent linearisation). The
//! derivation and the measured effect of every step are in `docs/improved-map.md`.
//!
//! # Model
//!
//! Exact stance dynamics (SPEC §1), with $I = m l_0^2$, $\omega_0^2 = k/m$, $\rho = r/l_0 - 1$,
//! $p = m r^2 \dot\theta$:
//! $$\ddot\rho = \frac{p^2}{I^2 (1+\rho)^3} - \omega_0^2 \rho - \frac{g}{l_0}\cos\theta, \qquad \dot p = m g r \sin\theta, \qquad \dot\theta = \frac{p}{I (1+\rho)^2}.$$
//!
//! # Assumptions
//!
//! 1. The radial motion is harmonic (as Geyer's eq. 3), symmetric about the bottom, with the
//!    angular momentum and the radial gravity at their stance means, linearised about the
//!    mean compression instead of about $\rho = 0$.
//! 2. The gravity torque $\tau(t) = m g r \sin\theta$ is a quadratic in time through its values
//!    at touchdown, bottom and liftoff of the previous pass (Simpson's rule, in place of the
//!    paper's two-point eq. 9).
//! 3. Energy is conserved exactly (the stance is conservative), which fixes the liftoff
//!    radial rate once the liftoff angle and angular momentum are known.
//!
//! # Equations
//!
//! **Pass 0** is Geyer's map (eqs. 3–8) with $\omega = \dot\theta_{td}$. Each of the
//! `passes` full passes that follow (default 1) takes from the previous one its stance time
//! $T$, bottom length $r_b$, mean leg length $\bar q$, bottom angle $\theta_b$ and liftoff
//! angle $\theta_{lo}$, and computes steps (i)–(iv). Each of the `momentum-passes` after them
//! (default 1) computes only steps (i) and (iv): the torque on the previous pass's angles and
//! the angle on the previous pass's radial motion, whose stance time the torque model then
//! spans exactly. The radial motion changes little after the first full pass, the angles
//! still do: one full and one momentum pass are as accurate as two full passes on the study
//! grid (mean PE_ap 0.105 % against 0.103 %), and the apex map takes 24 % less time with them
//! (`docs/improved-map.md`).
//!
//! *(i) Torque and momentum.* With $s$ the time from the bottom ($s = \pm T/2$ at touchdown and
//! liftoff), $\tau(s) = \tau_b + \tau_1 s + \tau_2 s^2$ through $\tau_{td} = m g l_0
//! \sin\theta_{td}$, $\tau_b = m g r_b \sin\theta_b$, $\tau_{lo} = m g l_0 \sin\theta_{lo}$:
//! $\tau_1 = (\tau_{lo} - \tau_{td})/T$, $\tau_2 = 2(\tau_{lo} + \tau_{td} - 2\tau_b)/T^2$. Then
//! $p(s) = p_{td} + \int_{-T/2}^{s} \tau$ in closed form, and
//! $$P_c = p(T/2) - p_{td} = \frac{T}{6}(\tau_{td} + 4\tau_b + \tau_{lo}), \qquad \bar p = \frac1T \int p\,ds = p_{td} + \frac{T}{6}(\tau_{td} + 2\tau_b), \qquad p_b = p(0) = p_{td} + \frac{\tau_b T}{2} - \frac{\tau_1 T^2}{8} + \frac{\tau_2 T^3}{24}.$$
//! ($\bar p$ is exact for the quadratic $\tau$: $\int \tau(s)(T/2 - s)\,ds$ is a cubic's
//! integral, which Simpson's rule gives exactly.) The paper's rule (`torque = "trapezoid"`)
//! is the constant torque $P_c/T$ with its $P_c$ of Sec. III.
//!
//! *(ii) Radial gravity.* $g_s = g \langle\cos\theta\rangle = \frac{g}{6}(\cos\theta_{td} +
//! 4\cos\theta_b + \cos\theta_{lo})$ (Simpson; Geyer's $g_s = g$ is `radial-gravity =
//! "vertical"`).
//!
//! *(iii) Radial motion.* The radial force with the mean momentum $\bar\omega = \bar p / I$,
//! $F(\rho) = \bar\omega^2 (1+\rho)^{-3} - \omega_0^2 \rho - g_s/l_0$, is linearised about the
//! mean compression of the previous pass, $\bar\rho = \bar q / l_0 - 1$:
//! $$F(\rho) \approx F(\bar\rho) - K (\rho - \bar\rho), \qquad K = \omega_0^2 + \frac{3\bar\omega^2}{(1+\bar\rho)^4}, \qquad \hat\omega_0 = \sqrt K, \qquad a = \bar\rho + \frac{F(\bar\rho)}{K},$$
//! so $\ddot\rho = -\hat\omega_0^2 (\rho - a)$. At $\bar\rho = 0$, $g_s = g$ this is eq. (3)'s
//! $\hat\omega_0^2 = \omega_0^2 + 3\omega^2$, $a = (\omega^2 - g/l_0)/\hat\omega_0^2$; but with
//! up to 25 % compression the centrifugal stiffness $3\bar\omega^2/(1+\rho)^4$ at the mean
//! compression is up to twice its touchdown value. Through $\rho = 0$ with $\dot\rho_{td}$ at
//! touchdown, $b^2 = a^2 + \dot\rho_{td}^2/\hat\omega_0^2$, and eqs. (4)–(6) give the times
//! ([`GeyerTrajectory::with_radial_motion`]). In the phase from the bottom, $y = \hat\omega_0 s$,
//! $\rho = a - b\cos y$ for $y \in [-Y, Y]$ with $\cos Y = a/b$, $\sin Y = |\dot\rho_{td}|/(b
//! \hat\omega_0)$ (the harmonic compresses at touchdown), and $\bar q = l_0 (1 + a - b \sin Y / Y)$
//! ([`GeyerTrajectory::mean_leg_length`]).
//!
//! *(iv) Angle.* $\dot\theta = p/(I(1+\rho)^2)$ is integrated without eq. (7)'s
//! linearisation for the main part $p_b$ of the momentum. With $c = 1 + a$ and $c > b$
//! (the leg stays longer than zero), by the reduction
//! $\frac{d}{dy}\frac{\sin y}{c - b\cos y} = \frac{c^2 - b^2}{b (c - b\cos y)^2} - \frac{c}{b (c - b\cos y)}$:
//! $$J(y) = \int_0^y \frac{d\sigma}{(c - b\cos\sigma)^2} = \frac{b \sin y}{(c^2 - b^2)(c - b\cos y)} + \frac{2c}{(c^2 - b^2)^{3/2}} \arctan\left(\sqrt{\frac{c+b}{c-b}} \tan\frac y2\right), \qquad |y| < \pi.$$
//! The small variation $p(s) - p_b = \alpha_1 y + \alpha_2 y^2 + \alpha_3 y^3$ ($\alpha_1 =
//! \tau_b/\hat\omega_0$, $\alpha_2 = \tau_1/(2\hat\omega_0^2)$, $\alpha_3 =
//! \tau_2/(3\hat\omega_0^3)$) is integrated with eq. (7)'s $1/(1+\rho)^2 \approx (1 - 2a) + 2b
//! \cos y$, through $M_n(y) = \int y^n ((1-2a) + 2b\cos y)\,dy$ in closed form:
//! $$\theta(y) = \theta_{td} + \frac{1}{I \hat\omega_0}\Big[p_b \big(J(y) + J(Y)\big) + \sum_{n=1}^{3} \alpha_n \big(M_n(y) - M_n(-Y)\big)\Big].$$
//! The bottom angle is $\theta_b = \theta(0)$, the liftoff angle $\theta_{lo} = \theta(Y)$
//! (where the odd terms cancel: $r$ is symmetric about the bottom). At $y = Y$ the kernel's
//! $c - b\cos Y = 1$ and $\tan(Y/2) = \sin Y/(1 + \cos Y)$ with $\sin Y$, $\cos Y$ of the
//! harmonic ([`GeyerTrajectory::with_radial_motion`]), so no further trigonometry is needed.
//!
//! **Liftoff.** $\theta_{lo}$ of the last pass; the angular momentum at its final value,
//! $p_{lo} = p_{td} + P_c$ from the last torque estimate, $\dot\theta_{lo} = p_{lo}/I$; and
//! $\dot r_{lo}$ from the exact energy $E = \frac m2 (\dot r^2 + r^2\dot\theta^2) + \frac k2
//! (l_0 - r)^2 + m g r \cos\theta$ at $r = l_0$ at both ends:
//! $$\dot r_{lo} = \sqrt{\dot r_{td}^2 + l_0^2 (\dot\theta_{td}^2 - \dot\theta_{lo}^2) + 2 g l_0 (\cos\theta_{td} - \cos\theta_{lo})}.$$
//! Geyer's $\dot r_{lo} = -\dot r_{td}$ (`liftoff-rate = "harmonic"`) breaks energy
//! conservation as soon as $\theta_{lo} \ne -\theta_{td}$ or $p_{lo} \ne p_{td}$. Stance time
//! and maximum compression are those of the last pass.
//!
//! # Known cases
//!
//! Hopping in place ($\theta_{td} = 0$, $\dot\theta_{td} = 0$): no torque, $\bar\omega = 0$,
//! $g_s = g$, $K = \omega_0^2$, $a = -g/(l_0\omega_0^2)$ and $\dot r_{lo} = -\dot r_{td}$: Geyer's
//! map, which is then exact. With the options of [`GravityAveragedOptions::paper`] the map
//! is the paper's gravity correction ([`super::GravityCorrected`]).
//!
//! # Outcomes
//!
//! - `no_solution`: pass 0 (Geyer) or a pass has no real harmonic ($b = 0$, $|a/b| > 1$), a
//!   non-positive linearised stiffness (only by overflow), or $\dot r_{lo}^2 < 0$ (the
//!   predicted liftoff angle and momentum leave too little energy to reach $l_0$).
//! - `falls`: a pass's bottom at or below zero leg length ($c \le b$), a previous pass's
//!   (Geyer's included) likewise, or the body below the toe ($|\theta| \ge \pi/2$) at the
//!   bottom or at liftoff.
//!
//! # Cost
//!
//! One Geyer evaluation; per full pass one harmonic (with its arctangent), the kernel's
//! arctangent, and the sines and (for `mean-cos`) cosines of the previous bottom and liftoff
//! angles; per momentum pass their two sines; and one `sin_cos` of the liftoff angle, shared
//! by the energy and the Cartesian liftoff state. With the defaults, `cargo bench -p slipmap-benches --bench
//! maps` measures it at 1.4–1.8 times the cost of the gravity-corrected map
//! (`docs/improved-map.md`).

use super::geyer::{approximate_stance_result, GeyerTrajectory};
use super::gravity_corrected::paper_correction;
use super::method::{check_count, variant_name};
use super::{LiftoffResult, NoLiftoff, PathResult, StanceMap, StanceResult};
use crate::error::SlipError;
use crate::model::{PolarState, SlipParams};

mod switches;

pub use switches::{
    AngleMomentum, AngleRate, GravityAveragedOptions, LiftoffRate, RadialGravity,
    RadialLinearisation, TorqueRule, TrajectoryMomentum,
};

/// The gravity-averaged stance map (see the [module docs](self)).
///
/// Its [`name`](StanceMap::name) is `gravity-averaged` with the default options; each
/// non-default option appends its value (full passes as `p2`, momentum passes as `m0`), in
/// the order of the fields: `gravity-averaged-p2-m0`, `gravity-averaged-trapezoid-linear`.
/// Study files written for the first version, whose default was two full passes, get that
/// schedule with `passes = 2` and `momentum-passes = 0`.
///
/// ```
/// use slipmap::stance::{stance, ExactStance, GravityAveraged, GravityCorrected};
/// use slipmap::{PolarState, SlipParams};
///
/// let params = SlipParams::paper(500.0)?;
/// // Leg placed well ahead: gravity slows the sweep during the whole stance.
/// let td = PolarState { length: 1.0, angle: 0.5, length_rate: -1.5, angle_rate: -2.5 };
/// let truth = stance(&ExactStance::default(), &params, &td)?.liftoff().unwrap();
/// let paper = stance(&GravityCorrected, &params, &td)?.liftoff().unwrap();
/// let averaged = stance(&GravityAveraged::default(), &params, &td)?.liftoff().unwrap();
/// let error = |lo: PolarState| (lo.angle - truth.angle).abs();
/// assert!(error(averaged) < error(paper) / 5.0);
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GravityAveraged {
    options: GravityAveragedOptions,
    name: String,
}

impl Default for GravityAveraged {
    fn default() -> Self {
        GravityAveraged {
            options: GravityAveragedOptions::default(),
            name: "gravity-averaged".to_string(),
        }
    }
}

/// The torque model of step (i): $\tau(s) = \tau_b + \tau_1 s + \tau_2 s^2$ over a stance of
/// duration $T$, $s$ from the bottom.
#[derive(Debug, Clone, Copy)]
struct Torque {
    p_td: f64,
    tau_b: f64,
    tau1: f64,
    tau2: f64,
    duration: f64,
}

impl Torque {
    /// $P_c = p(T/2) - p_{td}$.
    fn correction(&self) -> f64 {
        // Step (i): T (τ_td + 4 τ_b + τ_lo)/6, Simpson's rule in place of eq. (9).
        let t = self.duration;
        self.tau_b * t + self.tau2 * t * t * t / 12.0
    }

    /// $\bar p$, the time mean of $p(s)$.
    fn mean(&self) -> f64 {
        // Step (i): p_td + T (τ_td + 2 τ_b)/6.
        let t = self.duration;
        self.p_td + self.tau_b * t / 2.0 - self.tau1 * t * t / 12.0 + self.tau2 * t * t * t / 24.0
    }

    /// $p_b = p(0)$.
    fn at_bottom(&self) -> f64 {
        let t = self.duration;
        self.p_td + self.tau_b * t / 2.0 - self.tau1 * t * t / 8.0 + self.tau2 * t * t * t / 24.0
    }
}

/// What a pass hands to the next: the summary of its stance.
#[derive(Debug, Clone, Copy)]
struct Sweep {
    duration: f64,
    bottom_length: f64,
    mean_length: f64,
    bottom_angle: f64,
    liftoff_angle: f64,
}

impl Sweep {
    fn of_geyer(trajectory: &GeyerTrajectory) -> Self {
        Sweep {
            duration: trajectory.stance_time(),
            bottom_length: trajectory.bottom_length(),
            mean_length: trajectory.mean_leg_length(),
            bottom_angle: trajectory.bottom_angle(),
            liftoff_angle: trajectory.liftoff().angle,
        }
    }
}

/// One corrected pass: the harmonic radial motion and the angle model on it.
#[derive(Debug, Clone, Copy)]
struct Pass {
    radial: GeyerTrajectory,
    angle_rate: AngleRate,
    /// $1/(I \hat\omega_0)$, the scale of step (iv)'s bracket.
    angle_scale: f64,
    touchdown_angle: f64,
    /// $p_b$ and $\alpha_{1,2,3}$ of step (iv) ($\alpha = 0$ for a constant momentum).
    p_b: f64,
    alpha: [f64; 3],
    /// $J(Y)$ and $M_n(-Y)$.
    j_half: f64,
    m_td: [f64; 3],
    /// The stance summary, for the next pass.
    sweep: Sweep,
}

/// $J(y)$ of step (iv) given $\sin y$, $\cos y$, or eq. (7)'s $\int_0^y (1 - 2a + 2b\cos)$.
/// `None` when $c = 1 + a \le b$ (the leg would pass through zero length).
fn kernel(rate: AngleRate, a: f64, b: f64, y: f64, sin_y: f64, cos_y: f64) -> Option<f64> {
    match rate {
        AngleRate::Linear => Some((1.0 - 2.0 * a) * y + 2.0 * b * sin_y),
        AngleRate::Exact => {
            let c = 1.0 + a;
            if !(c > b) {
                return None;
            }
            // d = √(c² − b²).
            let inv_d = 1.0 / ((c - b) * (c + b)).sqrt();
            let inv_d_sq = inv_d * inv_d;
            // tan(y/2) = sin y / (1 + cos y), finite for |y| < π; √((c+b)/(c−b)) = (c+b)/d.
            let half_tan = sin_y / (1.0 + cos_y);
            Some(
                b * sin_y * inv_d_sq / (c - b * cos_y)
                    + 2.0 * c * inv_d_sq * inv_d * ((c + b) * inv_d * half_tan).atan(),
            )
        }
    }
}

/// $M_n(y) = \int y^n ((1-2a) + 2b\cos y)\,dy$ for $n = 1, 2, 3$, given $\sin y$, $\cos y$.
fn moments(a: f64, b: f64, y: f64, s: f64, c: f64) -> [f64; 3] {
    let (c0, c1, y2) = (1.0 - 2.0 * a, 2.0 * b, y * y);
    [
        c0 * y2 / 2.0 + c1 * (y * s + c),
        c0 * y2 * y / 3.0 + c1 * (y2 * s + 2.0 * y * c - 2.0 * s),
        c0 * y2 * y2 / 4.0 + c1 * (y2 * y * s + 3.0 * y2 * c - 6.0 * y * s - 6.0 * c),
    ]
}

impl Pass {
    /// $\theta(y)$ of step (iv), $y = \hat\omega_0 s$ from the bottom, given $\sin y$, $\cos y$.
    fn angle(&self, y: f64, sin_y: f64, cos_y: f64) -> Option<f64> {
        let (a, b) = (self.radial.a(), self.radial.b());
        let j = kernel(self.angle_rate, a, b, y, sin_y, cos_y)?;
        Some(self.angle_from(j, moments(a, b, y, sin_y, cos_y)))
    }

    /// $\theta(y)$ given $J(y)$ and $M_n(y)$.
    fn angle_from(&self, j: f64, m: [f64; 3]) -> f64 {
        let variation: f64 = (0..3).map(|n| self.alpha[n] * (m[n] - self.m_td[n])).sum();
        self.touchdown_angle + (self.p_b * (j + self.j_half) + variation) * self.angle_scale
    }

    /// Step (iv) with the momentum model `(p_b, α)`: the sweep's bottom and liftoff angles,
    /// $\theta(y) = \theta_{td} + [p_b (J(y) + J(Y)) + \sum \alpha_n (M_n(y) - M_n(-Y))]/(I \hat\omega_0)$
    /// at $y = 0$ and $y = Y$.
    fn set_momentum(&mut self, (p_b, alpha): (f64, [f64; 3])) {
        self.p_b = p_b;
        self.alpha = alpha;
        let (a, b) = (self.radial.a(), self.radial.b());
        // J(0) = 0; at Y, J(Y) and M_n(Y) follow from −Y by parity (M_1, M_3 even, M_2 odd).
        let m_td = self.m_td;
        self.sweep.bottom_angle = self.angle_from(0.0, moments(a, b, 0.0, 0.0, 1.0));
        self.sweep.liftoff_angle = self.angle_from(self.j_half, [m_td[0], -m_td[1], m_td[2]]);
    }

    /// $p(y)$ of step (i).
    fn momentum(&self, y: f64) -> f64 {
        self.p_b + y * (self.alpha[0] + y * (self.alpha[1] + y * self.alpha[2]))
    }
}

impl GravityAveraged {
    /// Full correction passes by default.
    pub const DEFAULT_PASSES: usize = 1;
    /// Momentum passes by default.
    pub const DEFAULT_MOMENTUM_PASSES: usize = 1;
    /// Most passes of either kind accepted (more change nothing measurable).
    pub const MAX_PASSES: usize = 4;

    /// The map with `options`; errors on a number of full passes outside 1 to
    /// [`MAX_PASSES`](Self::MAX_PASSES) or of momentum passes above it.
    pub fn new(options: GravityAveragedOptions) -> Result<Self, SlipError> {
        check_count("passes", options.passes, 1, Self::MAX_PASSES)?;
        check_count(
            "momentum-passes",
            options.momentum_passes,
            0,
            Self::MAX_PASSES,
        )?;
        let d = GravityAveragedOptions::default();
        let switches = [
            (options.torque.as_str(), d.torque.as_str()),
            (
                options.trajectory_momentum.as_str(),
                d.trajectory_momentum.as_str(),
            ),
            (options.angle_momentum.as_str(), d.angle_momentum.as_str()),
            (options.angle_rate.as_str(), d.angle_rate.as_str()),
            (options.radial_gravity.as_str(), d.radial_gravity.as_str()),
            (
                options.radial_linearisation.as_str(),
                d.radial_linearisation.as_str(),
            ),
            (options.liftoff_rate.as_str(), d.liftoff_rate.as_str()),
        ];
        let counts = [
            (options.passes != d.passes).then(|| format!("p{}", options.passes)),
            (options.momentum_passes != d.momentum_passes)
                .then(|| format!("m{}", options.momentum_passes)),
        ];
        let name = variant_name(
            "gravity-averaged",
            counts.into_iter().chain(
                switches.map(|(value, default)| (value != default).then(|| value.to_string())),
            ),
        );
        Ok(GravityAveraged { options, name })
    }

    /// The options.
    pub fn options(&self) -> GravityAveragedOptions {
        self.options
    }

    /// Step (i) on the previous pass's stance.
    /// `sines` holds $\sin\theta$ at touchdown and at the previous pass's bottom and liftoff.
    fn torque(
        &self,
        params: &SlipParams,
        td: &PolarState,
        [sin_td, sin_b, sin_lo]: [f64; 3],
        prev: &Sweep,
    ) -> Torque {
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let p_td = m * l0 * l0 * td.angle_rate;
        let duration = prev.duration;
        match self.options.torque {
            // The paper's Sec. III P_c, as a constant torque P_c/T.
            TorqueRule::Trapezoid => Torque {
                p_td,
                tau_b: paper_correction(
                    params,
                    duration,
                    prev.mean_length,
                    td.angle,
                    prev.liftoff_angle,
                ) / duration,
                tau1: 0.0,
                tau2: 0.0,
                duration,
            },
            TorqueRule::Simpson => {
                let tau_td = m * g * l0 * sin_td;
                let tau_b = m * g * prev.bottom_length * sin_b;
                let tau_lo = m * g * l0 * sin_lo;
                let inv_duration = 1.0 / duration;
                Torque {
                    p_td,
                    tau_b,
                    tau1: (tau_lo - tau_td) * inv_duration,
                    tau2: 2.0 * (tau_lo + tau_td - 2.0 * tau_b) * inv_duration * inv_duration,
                    duration,
                }
            }
        }
    }

    /// Steps (ii)–(iv): one corrected pass. `Err` is the outcome when there is none.
    fn pass(
        &self,
        params: &SlipParams,
        td: &PolarState,
        cos_td: f64,
        torque: &Torque,
        prev: &Sweep,
    ) -> Result<Pass, NoLiftoff> {
        let o = &self.options;
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let inertia = m * l0 * l0;
        let omega0_sq = params.stiffness() / m;
        let omega = self.trajectory_momentum(torque) / inertia;
        let g_s = match o.radial_gravity {
            RadialGravity::Vertical => g,
            RadialGravity::MeanCos => {
                // Step (ii): Simpson's mean of cos θ over the previous pass.
                // The only cosines of a pass: a momentum pass keeps the radial gravity.
                let (cos_b, cos_lo) = (prev.bottom_angle.cos(), prev.liftoff_angle.cos());
                g * (cos_td + 4.0 * cos_b + cos_lo) / 6.0
            }
        };
        // Step (iii): F(ρ) ≈ F(ρ*) − K (ρ − ρ*), so a = ρ* + F(ρ*)/K.
        let w2 = omega * omega;
        // F(ρ) from its centrifugal term ω̄²/(1+ρ)³.
        let force_with = |rho: f64, centrifugal: f64| centrifugal - omega0_sq * rho - g_s / l0;
        let force = |rho: f64| force_with(rho, w2 / (1.0 + rho).powi(3));
        let tangent = |rho: f64| {
            let inv = 1.0 / (1.0 + rho);
            let centrifugal = w2 * inv * inv * inv;
            let k = omega0_sq + 3.0 * centrifugal * inv;
            (k, rho + force_with(rho, centrifugal) / k)
        };
        let prev_bottom = prev.bottom_length / l0 - 1.0;
        let (k, a) = match o.radial_linearisation {
            RadialLinearisation::Touchdown => tangent(0.0),
            RadialLinearisation::Midpoint => tangent(prev_bottom / 2.0),
            RadialLinearisation::Mean => tangent(prev.mean_length / l0 - 1.0),
            RadialLinearisation::Secant => {
                if !(prev_bottom < 0.0) {
                    return Err(NoLiftoff::NoSolution);
                }
                let k = (force(prev_bottom) - force(0.0)) / -prev_bottom;
                (k, force(0.0) / k)
            }
        };
        // A previous stance through zero leg length has fallen: nothing to correct.
        if !(prev.mean_length > 0.0 && prev.bottom_length > 0.0) {
            return Err(NoLiftoff::Falls);
        }
        if !(k > 0.0) {
            return Err(NoLiftoff::NoSolution);
        }
        let omega_hat0 = k.sqrt();
        // b² = a² + ρ̇_td²/ω̂0², times of eqs. (4) and (6).
        let radial = GeyerTrajectory::with_radial_motion(params, td, omega, omega_hat0, a)
            .ok_or(NoLiftoff::NoSolution)?;
        let (a, b) = (radial.a(), radial.b());
        if !(radial.bottom_length() > 0.0) {
            return Err(NoLiftoff::Falls);
        }
        let (half_phase, sin_y, cos_y) = radial.half_phase();
        let mut pass = Pass {
            radial,
            angle_rate: o.angle_rate,
            angle_scale: radial.inverse_omega_hat0() / inertia,
            touchdown_angle: td.angle,
            // The momentum model and the angles are set by `set_momentum` below.
            p_b: f64::NAN,
            alpha: [f64::NAN; 3],
            j_half: kernel(o.angle_rate, a, b, half_phase, sin_y, cos_y).ok_or(NoLiftoff::Falls)?,
            m_td: moments(a, b, -half_phase, -sin_y, cos_y),
            sweep: Sweep {
                duration: radial.stance_time(),
                bottom_length: radial.bottom_length(),
                mean_length: radial.mean_leg_length(),
                bottom_angle: f64::NAN,
                liftoff_angle: f64::NAN,
            },
        };
        pass.set_momentum(self.momentum_model(torque, &radial));
        Ok(pass)
    }

    /// The momentum of the radial motion (step iii): the final $p_{td} + P_c$ or the mean
    /// $\bar p$.
    fn trajectory_momentum(&self, torque: &Torque) -> f64 {
        match self.options.trajectory_momentum {
            TrajectoryMomentum::Corrected => torque.p_td + torque.correction(),
            TrajectoryMomentum::Mean => torque.mean(),
        }
    }

    /// $p_b$ and $\alpha_{1,2,3}$ of step (iv) on a radial motion of frequency $\hat\omega_0$;
    /// a constant momentum is eq. (8) with the exact kernel (or eq. 8 itself with `linear`).
    fn momentum_model(&self, torque: &Torque, radial: &GeyerTrajectory) -> (f64, [f64; 3]) {
        let inv = radial.inverse_omega_hat0();
        match self.options.angle_momentum {
            AngleMomentum::Constant => (self.trajectory_momentum(torque), [0.0; 3]),
            AngleMomentum::Profile => (
                torque.at_bottom(),
                [
                    torque.tau_b * inv,
                    torque.tau1 * inv * inv / 2.0,
                    torque.tau2 * inv * inv * inv / 3.0,
                ],
            ),
        }
    }

    /// Pass 0, the full and the momentum passes: the last pass, the liftoff state and
    /// $(\sin\theta_{lo}, \cos\theta_{lo})$.
    fn predict(
        &self,
        params: &SlipParams,
        td: &PolarState,
    ) -> Result<(Pass, PolarState, (f64, f64)), NoLiftoff> {
        let geyer = GeyerTrajectory::with_angular_rate(params, td, td.angle_rate)
            .ok_or(NoLiftoff::NoSolution)?;
        let mut sweep = Sweep::of_geyer(&geyer);
        let (sin_td, cos_td) = td.angle.sin_cos();
        let mut last: Option<(Pass, Torque)> = None;
        for i in 0..self.options.passes + self.options.momentum_passes {
            let sines = [sin_td, sweep.bottom_angle.sin(), sweep.liftoff_angle.sin()];
            let torque = self.torque(params, td, sines, &sweep);
            let pass = match last {
                // A momentum pass: the previous pass's radial motion, whose stance time the
                // torque model already spans.
                Some((mut pass, _)) if i >= self.options.passes => {
                    pass.set_momentum(self.momentum_model(&torque, &pass.radial));
                    pass
                }
                _ => self.pass(params, td, cos_td, &torque, &sweep)?,
            };
            sweep = pass.sweep;
            last = Some((pass, torque));
        }
        let (pass, torque) = last.ok_or(NoLiftoff::NoSolution)?;
        let (l0, g) = (params.leg_length(), params.gravity());
        let liftoff_sin_cos = sweep.liftoff_angle.sin_cos();
        // p_lo = p_td + P_c: the momentum at its final value.
        let angle_rate = td.angle_rate + torque.correction() / (params.mass() * l0 * l0);
        let length_rate = match self.options.liftoff_rate {
            LiftoffRate::Harmonic => pass.radial.liftoff().length_rate,
            LiftoffRate::Energy => {
                // E at r = l0 at touchdown and liftoff (SPEC §1 stance energy).
                let sq = td.length_rate * td.length_rate
                    + l0 * l0 * (td.angle_rate * td.angle_rate - angle_rate * angle_rate)
                    + 2.0 * g * l0 * (cos_td - liftoff_sin_cos.1);
                if !(sq >= 0.0) {
                    return Err(NoLiftoff::NoSolution);
                }
                sq.sqrt()
            }
        };
        let liftoff = PolarState {
            length: l0,
            angle: sweep.liftoff_angle,
            length_rate,
            angle_rate,
        };
        Ok((pass, liftoff, liftoff_sin_cos))
    }

    fn result(&self, params: &SlipParams, td: &PolarState) -> StanceResult {
        match self.predict(params, td) {
            Ok((pass, liftoff, liftoff_sin_cos)) => approximate_stance_result(
                params.leg_length(),
                liftoff,
                liftoff_sin_cos,
                pass.sweep.bottom_length,
                Some(pass.sweep.bottom_angle),
                pass.sweep.duration,
            ),
            Err(outcome) => StanceResult::without_liftoff(outcome),
        }
    }
}

impl StanceMap for GravityAveraged {
    /// Closed form: one stance at a time is as fast.
    fn computes_stances_together(&self) -> bool {
        false
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reference(&self) -> &str {
        "slipmap gravity-averaged map (docs/improved-map.md): Geyer, Seyfarth, Blickhan, \
         J. Theor. Biol. 232 (2005) 315-328 with the gravity correction of Arslan, Saranli, \
         Morgul, Proc. IEEE ICRA 2009, the momentum averaged, Simpson torque, exact angle \
         kernel, radial force linearised at the mean compression, energy-consistent liftoff"
    }

    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        Ok(self.result(params, touchdown))
    }

    /// Samples of the last pass, evenly in time: $r$, $\dot r$ of its harmonic, $\theta$ and
    /// $\dot\theta = p/(m r^2)$ of steps (i) and (iv); the last sample is the predicted liftoff
    /// state (with the energy's $\dot r_{lo}$).
    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        let Ok((pass, liftoff, _)) = self.predict(params, touchdown) else {
            return Ok(None);
        };
        let radial = &pass.radial;
        let (t_td, duration) = (radial.touchdown_time(), radial.stance_time());
        let mut path = Vec::with_capacity(samples);
        for i in 0..samples {
            let s = duration * i as f64 / (samples - 1).max(1) as f64;
            if i + 1 == samples && i > 0 {
                path.push((duration, liftoff));
                break;
            }
            let t = t_td + s;
            let y = radial.omega_hat0() * (t - radial.bottom_time());
            let (sin_y, cos_y) = y.sin_cos();
            let length = radial.leg_length_at(t);
            let Some(angle) = pass.angle(y, sin_y, cos_y) else {
                return Ok(None);
            };
            let state = PolarState {
                length,
                angle,
                length_rate: radial.leg_length_rate_at(t),
                angle_rate: pass.momentum(y) / (params.mass() * length * length),
            };
            path.push((s, state));
        }
        Ok(Some(path))
    }
}

#[cfg(test)]
mod tests;
