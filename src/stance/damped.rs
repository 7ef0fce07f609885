//! The damped approximate stance map: the stance of a leg with linear viscous damping and an
//! energy input, as two damped linear oscillators (compression and decompression) about
//! gravity-shifted equilibria, with the gravity torque and the radial gravity averaged over
//! the stance. CLI and study name: `damped`.
//!
//! **References.** U. Saranlı, Ö. Arslan, M. M. Ankaralı, Ö. Morgül, "Approximate analytic
//! solutions to non-symmetric stance trajectories of the passive spring-loaded inverted
//! pendulum with damping", *Nonlinear Dynamics* 62 (2010) 729–742: the damped radial motion in
//! closed form with a gravity correction of the angular momentum. The averaging of the gravity
//! torque, of the radial gravity and of the angular momentum over the stance, and the
//! linearisation about the mean compression, are those of the gravity-averaged map
//! ([`super::gravity_averaged`], `docs/improved-map.md`), which build on H. Geyer,
//! A. Seyfarth, R. Blickhan, *J. Theor. Biol.* 232 (2005) 315–328 and Ö. Arslan, U. Saranlı,
//! Ö. Morgül, IEEE ICRA 2009 (equation numbers `eq. (n)` are the latter's). Gauss–Legendre
//! quadrature: e.g. M. Abramowitz, I. A. Stegun, *Handbook of Mathematical Functions* (1964),
//! 25.4.29 and Table 25.4.
//!
//! # Model
//!
//! The stance of SPEC "Losses and actuation": with $\rho = r/l_0 - 1$, $p = m r^2 \dot\theta$,
//! $I = m l_0^2$, $\omega_0^2 = k/m$ and $\beta = c/(2m) = \zeta\omega_0$,
//! $$\ddot\rho = \frac{p^2}{I^2 (1+\rho)^3} - \omega_0^2 \rho - 2\beta\dot\rho - \frac{g}{l_0}\cos\theta, \qquad \dot p = m g r \sin\theta, \qquad \dot\theta = \frac{p}{I (1+\rho)^2}.$$
//! The energy input $\Delta E$ switches the stiffness at the bottom ($\dot r = 0$, leg length
//! $r_b$) to $k_d = k + 2\Delta E/(l_0 - r_b)^2$ for the decompression ($\omega_{0}^2 \to
//! \omega_{0d}^2 = k_d/m$). The stance ends at $r = l_0$ (`rest-length`) or where the leg force
//! $k_d (l_0 - r) - c\dot r$ vanishes (`zero-force`).
//!
//! # Assumptions
//!
//! 1. Each of the two segments of the stance (compression to the bottom, decompression to
//!    liftoff) is a damped *linear* oscillator: the radial force is linearised about the
//!    segment's mean compression, with the angular momentum and the radial gravity at their
//!    means over the segment. Damping stays linear ($c\dot r$ is exact).
//! 2. The gravity torque $\tau = m g r \sin\theta$ is a quadratic in time through its values at
//!    touchdown, bottom and liftoff of the previous pass (the bottom is no longer mid-stance:
//!    damping makes the stance non-symmetric).
//! 3. Each linear oscillator is underdamped ($K > \beta^2$ below); otherwise the map has no
//!    solution. Since the centrifugal term only stiffens the leg, $K \ge \omega_0^2$ and the
//!    linearised leg is underdamped whenever $\zeta < 1$ (unless $\Delta E < 0$ softens the
//!    decompression).
//! 4. The liftoff radial rate follows from the energy balance, with the energy the damper
//!    dissipates taken from the linear oscillators, and from the decompression oscillator
//!    itself, weighted by how much of the radial energy the damper takes.
//!
//! # Equations
//!
//! **A segment.** $\ddot\rho + 2\beta\dot\rho + K(\rho - a) = 0$ from $(\rho_0, \dot\rho_0)$
//! at $s = 0$. With $\omega^2 = K - \beta^2 > 0$,
//! $C(s) = e^{-\beta s}\cos\omega s$, $S(s) = e^{-\beta s}\sin(\omega s)/\omega$ (so
//! $S' = C - \beta S$, $C' = -\beta C - \omega^2 S$):
//! $$\rho(s) = a + (\rho_0 - a)\,(C + \beta S) + \dot\rho_0\, S, \qquad \dot\rho(s) = -K(\rho_0 - a)\, S + \dot\rho_0\,(C - \beta S).$$
//! Its first turning point ($\dot\rho = 0$, from $\dot\rho_0 < 0$) is
//! $\omega s_b = \operatorname{atan2}\big(-\omega\dot\rho_0,\ -K(\rho_0 - a) - \beta\dot\rho_0\big) \in (0, \pi)$.
//! Integrating the equation once gives the mean,
//! $\int_0^s \rho = a s - [\dot\rho(s) - \dot\rho_0 + 2\beta(\rho(s) - \rho_0)]/K$, and
//! multiplying it by $\dot\rho$ the dissipated energy: with $e = \frac12\dot\rho^2 + \frac K2
//! (\rho - a)^2$, $\dot e = -2\beta\dot\rho^2$, so $\int_0^s 2\beta\dot\rho^2 = e(0) - e(s)$.
//!
//! **Release.** From rest ($\dot\rho_0 = 0$, $\rho_0 < a$), the stance ends at the first zero
//! of $f = \rho + \lambda\dot\rho$, with $\lambda = 0$ (`rest-length`) or $\lambda = c/k_d$
//! (`zero-force`: $k_d l_0(-\rho) - c l_0\dot\rho = 0$). Here $f = a + (\rho_0 - a)\,h$,
//! $h = C + (\beta - \lambda K) S$, $h' = -K[\lambda C + (1 - \lambda\beta) S]$: $f$ rises
//! from $\rho_0 < 0$ to its first maximum at
//! $\omega s^* = \operatorname{atan2}\big(\lambda\omega,\ -(1 - \lambda\beta)\big)$, and every
//! later maximum is lower by $e^{-2\pi\beta/\omega}$. So the leg lifts off iff $f(s^*) \ge 0$,
//! at the one root in $[0, s^*]$, found by Brent's method ([`crate::math::brent`]) to
//! rounding; otherwise it never does (`falls`).
//!
//! **A pass.** It takes from the previous pass its bottom time $s_b$, stance time $T$, bottom
//! length $r_b$, segment mean compressions $\bar\rho_c$, $\bar\rho_d$ and the angles
//! $\theta_b$, $\theta_{lo}$, and computes:
//!
//! *(i) Torque and momentum.* $\tau(s) = \tau_0 + \tau_1 s + \tau_2 s^2$ through
//! $\tau_{td} = m g l_0 \sin\theta_{td}$ at $0$, $\tau_b = m g r_b \sin\theta_b$ at $s_b$ and
//! $\tau_{lo} = m g r_{lo} \sin\theta_{lo}$ at $T$ (Newton's divided differences), and
//! $p(s) = p_{td} + \int_0^s \tau$, a cubic. Each segment's mean momentum $\bar p$ is the
//! exact mean of that cubic over the segment, $\bar\omega = \bar p / I$.
//!
//! *(ii) Radial gravity.* $g_s = g\langle\cos\theta\rangle$ over each segment, with
//! $\cos\theta$ the quadratic through its values at the same three points.
//!
//! *(iii) Radial motion.* The conservative radial force of the segment,
//! $F(\rho) = \bar\omega^2 (1+\rho)^{-3} - \omega_{0}^2 \rho - g_s/l_0$ (with $\omega_{0d}$ in
//! the decompression), linearised about $\bar\rho$:
//! $$K = \omega_0^2 + \frac{3\bar\omega^2}{(1+\bar\rho)^4}, \qquad a = \bar\rho + \frac{F(\bar\rho)}{K}.$$
//! The compression starts at $(0, \dot\rho_{td})$ and ends at its turning point $s_b$,
//! $\rho_b = \rho(s_b)$; then $k_d$ follows from the predicted $r_b = l_0(1 + \rho_b)$, and the
//! decompression starts at $(\rho_b, 0)$ and ends at its release.
//!
//! *(iv) Angle.* $\theta = \theta_{td} + \int_0^s p/(I(1+\rho)^2)$ on the closed-form $\rho(s)$
//! and the cubic $p(s)$, by 8-point Gauss–Legendre quadrature over each segment (the kernel is
//! smooth and the segments are at most half an oscillation, so the quadrature error is far
//! below the model's). This gives $\theta_b$ and $\theta_{lo}$.
//!
//! **Pass 0** is the same pass without torque ($p = p_{td}$), with $g_s = g$ and $\bar\rho =
//! 0$: the damped Geyer map (eq. 3's linearisation at touchdown). `passes` more (default 2)
//! follow.
//!
//! **Liftoff.** $r_{lo} = l_0(1 + \rho_{lo})$ ($= l_0$ exactly with `rest-length`), $\theta_{lo}$
//! of the last pass, $p_{lo} = p(T)$, $\dot\theta_{lo} = p_{lo}/(m r_{lo}^2)$. The radial rate has
//! two estimates. The energy balance $E_{lo} = E_{td} + \Delta E - W$, with
//! $E = \frac m2(\dot r^2 + r^2\dot\theta^2) + \frac{k_d}{2}(l_0 - r)^2 + m g r\cos\theta$ and the
//! damper's work on the linear segments $W = I \sum_{\text{segments}} [e(0) - e(s_{end})]$, gives
//! $$\dot r_E^2 = \frac 2m\Big(E_{td} + \Delta E - W - \frac{k_d}{2}(l_0 - r_{lo})^2 - m g r_{lo}\cos\theta_{lo}\Big) - r_{lo}^2\dot\theta_{lo}^2,$$
//! exact in its conservative part (without damping it is the gravity-averaged map's liftoff
//! rate), but any error of $W$ is an absolute error of $\dot r_E^2$, which dominates once the
//! damper has taken most of the radial energy and $\dot r_{lo}$ is small. The decompression
//! oscillator's own rate $\dot r_O = l_0\dot\rho(s_{lo})$ has an error relative to $\dot r_{lo}$
//! instead. The map (`liftoff-rate = "blend"`) weights them by the share of the radial
//! touchdown energy the damper takes:
//! $$\dot r_{lo}^2 = (1 - w)\,\dot r_E^2 + w\,\dot r_O^2, \qquad w = \min\Big(1, \frac{W}{\frac m2 \dot r_{td}^2}\Big),$$
//! so $\dot r_{lo} = \dot r_E$ without damping. `energy` and `oscillator` use one estimate
//! alone; the README's damped study compares the three (the blend is the most accurate at every
//! damping ratio of it).
//!
//! # Known cases
//!
//! Hopping in place ($\theta_{td} = 0$, $\dot\theta_{td} = 0$): no torque, no centrifugal term
//! and $\cos\theta = 1$, so the linear oscillators *are* the model: the map is exact (to
//! rounding), damping, energy input and either liftoff rule included. Without damping and
//! energy input it is a lossless map of the gravity-averaged kind (its accuracy is compared
//! with the others in the README's damped study).
//!
//! # Outcomes
//!
//! - `no_solution`: a linearised segment is not underdamped ($K \le \beta^2$) or not finite,
//!   or the predicted $\dot r_{lo}^2 < 0$.
//! - `falls`: the leg passes through zero length ($\rho_b \le -1$), the decompression
//!   equilibrium lies at or below the bottom (the leg does not extend), the release condition
//!   is never met ($f(s^*) < 0$: too much damping or too little energy), or the body is below
//!   the toe ($|\theta| \ge \pi/2$) at the bottom or at liftoff.
//! - An energy input that removes more than the spring holds at the predicted bottom
//!   ($k_d \le 0$) is an error naming `energy_input`, as for the exact stance.

use super::geyer::approximate_stance_result;
use super::method::{check_count, variant_name};
use super::{LiftoffResult, NoLiftoff, PathResult, StanceMap, StanceResult};
use crate::error::SlipError;
use crate::math::brent::brent;
use crate::model::{LiftoffRule, PolarState, SlipParams};
use crate::names::named_enum;

named_enum! {
    /// Where the liftoff radial rate $\dot r_{lo}$ comes from.
    pub enum LiftoffRate as "liftoff_rate" {
        /// The energy balance with the damper's work of the linear segments.
        Energy => "energy",
        /// The decompression oscillator's own rate at the release, $l_0 \dot\rho(s_{lo})$.
        Oscillator => "oscillator",
        /// The two squared rates weighted by the share of the radial touchdown energy the
        /// damper takes (see the [module docs](self)).
        Blend => "blend",
    }
}

/// The options of [`Damped`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(default, rename_all = "kebab-case", deny_unknown_fields)]
pub struct DampedOptions {
    /// Passes after pass 0 (1 to [`Damped::MAX_PASSES`]; default 2).
    pub passes: usize,
    /// The liftoff radial rate (default `blend`).
    pub liftoff_rate: LiftoffRate,
}

impl Default for DampedOptions {
    fn default() -> Self {
        DampedOptions {
            passes: Damped::DEFAULT_PASSES,
            liftoff_rate: LiftoffRate::Blend,
        }
    }
}

/// The damped stance map (see the [module docs](self)).
///
/// Its [`name`](StanceMap::name) is `damped` with the default options, `damped-p3` with three
/// passes.
///
/// ```
/// use slipmap::stance::{stance, Damped};
/// use slipmap::{PolarState, SlipParams};
///
/// let lossless = SlipParams::paper(500.0)?;
/// let damped = SlipParams::builder(500.0).damping_ratio(0.2).build()?;
/// let td = PolarState { length: 1.0, angle: 0.3, length_rate: -1.5, angle_rate: -2.5 };
/// let free = stance(&Damped::default(), &lossless, &td)?.liftoff().unwrap();
/// let lossy = stance(&Damped::default(), &damped, &td)?.liftoff().unwrap();
/// // The damper takes energy: the leg extends more slowly at liftoff.
/// assert!(lossy.length_rate < free.length_rate);
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damped {
    options: DampedOptions,
    name: String,
}

impl Default for Damped {
    fn default() -> Self {
        Damped {
            options: DampedOptions::default(),
            name: "damped".to_string(),
        }
    }
}

/// Gauss–Legendre abscissae (the positive half) and weights of the 8-point rule on
/// $[-1, 1]$ (Abramowitz & Stegun, Table 25.4).
const GAUSS_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GAUSS_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// $\int_0^{length} f$ by the 8-point Gauss–Legendre rule.
fn gauss(length: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let half = 0.5 * length;
    let sum: f64 = GAUSS_NODES
        .iter()
        .zip(GAUSS_WEIGHTS)
        .map(|(x, w)| w * (f(half * (1.0 - x)) + f(half * (1.0 + x))))
        .sum();
    half * sum
}

/// The damped linear oscillator $\ddot\rho + 2\beta\dot\rho + K(\rho - a) = 0$ from
/// $(\rho_0, \dot\rho_0)$ at $s = 0$, underdamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Oscillator {
    stiffness: f64,
    beta: f64,
    omega: f64,
    offset: f64,
    rho0: f64,
    rho_dot0: f64,
}

impl Oscillator {
    /// `None` unless $\omega^2 = K - \beta^2 > 0$ and everything is finite.
    pub(crate) fn new(
        stiffness: f64,
        beta: f64,
        offset: f64,
        rho0: f64,
        rho_dot0: f64,
    ) -> Option<Self> {
        let omega_sq = stiffness - beta * beta;
        let oscillator = Oscillator {
            stiffness,
            beta,
            omega: omega_sq.sqrt(),
            offset,
            rho0,
            rho_dot0,
        };
        let finite = [stiffness, beta, offset, rho0, rho_dot0]
            .iter()
            .all(|v| v.is_finite());
        (finite && omega_sq > 0.0).then_some(oscillator)
    }

    /// $(\rho, \dot\rho)$ at time `s`.
    pub(crate) fn state(&self, s: f64) -> (f64, f64) {
        let decay = (-self.beta * s).exp();
        let (sin, cos) = (self.omega * s).sin_cos();
        let (c, sn) = (decay * cos, decay * sin / self.omega);
        let x0 = self.rho0 - self.offset;
        (
            self.offset + x0 * (c + self.beta * sn) + self.rho_dot0 * sn,
            -self.stiffness * x0 * sn + self.rho_dot0 * (c - self.beta * sn),
        )
    }

    /// $\int_0^s \rho$ given the state at `s`.
    pub(crate) fn integral(&self, s: f64, (rho, rho_dot): (f64, f64)) -> f64 {
        self.offset * s
            - (rho_dot - self.rho_dot0 + 2.0 * self.beta * (rho - self.rho0)) / self.stiffness
    }

    /// $e = \frac12\dot\rho^2 + \frac K2(\rho - a)^2$, which the damper drains at
    /// $2\beta\dot\rho^2$.
    pub(crate) fn energy(&self, (rho, rho_dot): (f64, f64)) -> f64 {
        let x = rho - self.offset;
        0.5 * (rho_dot * rho_dot + self.stiffness * x * x)
    }

    /// The first turning point ($\dot\rho = 0$) from $\dot\rho_0 < 0$.
    pub(crate) fn turning_time(&self) -> f64 {
        let x0 = self.rho0 - self.offset;
        (-self.omega * self.rho_dot0).atan2(-self.stiffness * x0 - self.beta * self.rho_dot0)
            / self.omega
    }

    /// From rest below the offset, the first zero of $\rho + \lambda\dot\rho$ (`lag` $=
    /// \lambda \ge 0$); `None` when there is none.
    pub(crate) fn release_time(&self, lag: f64) -> Option<f64> {
        let f = |s: f64| {
            let (rho, rho_dot) = self.state(s);
            rho + lag * rho_dot
        };
        let peak = (lag * self.omega).atan2(-(1.0 - lag * self.beta)) / self.omega;
        let (f0, f_peak) = (self.rho0, f(peak));
        if !(f0 < 0.0 && f_peak >= 0.0) {
            return None;
        }
        brent(f, (0.0, f0), (peak, f_peak), 0.0, 100).ok()
    }
}

/// A quadratic $q_0 + q_1 s + q_2 s^2$ in the time $s$ from touchdown.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Quadratic([f64; 3]);

impl Quadratic {
    const ZERO: Quadratic = Quadratic([0.0; 3]);

    /// Through `values` at $0$, $s_b$ and $T$ (Newton's divided differences).
    fn through(bottom: f64, end: f64, [v0, vb, v1]: [f64; 3]) -> Self {
        let first = (vb - v0) / bottom;
        let second = ((v1 - vb) / (end - bottom) - first) / end;
        Quadratic([v0, first - second * bottom, second])
    }

    /// $\int_0^s q$.
    fn integral(&self, s: f64) -> f64 {
        let [q0, q1, q2] = self.0;
        s * (q0 + s * (q1 / 2.0 + s * q2 / 3.0))
    }

    /// $\int_0^s \int_0^\sigma q$.
    fn double_integral(&self, s: f64) -> f64 {
        let [q0, q1, q2] = self.0;
        s * s * (q0 / 2.0 + s * (q1 / 6.0 + s * q2 / 12.0))
    }

    /// The mean of $q$ over $[s_1, s_2]$.
    fn mean(&self, s1: f64, s2: f64) -> f64 {
        (self.integral(s2) - self.integral(s1)) / (s2 - s1)
    }
}

/// $p(s) = p_{td} + \int_0^s \tau$ for a quadratic torque $\tau$ (step i).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Momentum {
    touchdown: f64,
    torque: Quadratic,
}

impl Momentum {
    fn at(&self, s: f64) -> f64 {
        self.touchdown + self.torque.integral(s)
    }

    fn mean(&self, s1: f64, s2: f64) -> f64 {
        self.touchdown
            + (self.torque.double_integral(s2) - self.torque.double_integral(s1)) / (s2 - s1)
    }
}

/// What a pass hands to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sweep {
    bottom_time: f64,
    duration: f64,
    /// $\rho_b$ and $\rho_{lo}$.
    bottom: f64,
    release: f64,
    /// $\bar\rho$ of the compression and of the decompression.
    mean_compression: f64,
    mean_decompression: f64,
    bottom_angle: f64,
    liftoff_angle: f64,
}

/// One pass: both segments and the angles on them.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pass {
    compression: Oscillator,
    decompression: Oscillator,
    momentum: Momentum,
    decompression_stiffness: f64,
    sweep: Sweep,
}

/// The averages a segment is linearised with (steps ii–iii).
#[derive(Debug, Clone, Copy)]
struct SegmentMeans {
    angular_rate: f64,
    radial_gravity: f64,
    compression: f64,
}

impl SegmentMeans {
    /// Step (iii): $K$ and $a$ for the spring frequency² `omega0_sq`.
    fn linearise(&self, omega0_sq: f64, l0: f64) -> (f64, f64) {
        let (w2, rho) = (self.angular_rate * self.angular_rate, self.compression);
        let inv = 1.0 / (1.0 + rho);
        let centrifugal = w2 * inv * inv * inv;
        let k = omega0_sq + 3.0 * centrifugal * inv;
        let force = centrifugal - omega0_sq * rho - self.radial_gravity / l0;
        (k, rho + force / k)
    }
}

impl Damped {
    /// Passes after pass 0 by default.
    pub const DEFAULT_PASSES: usize = 2;
    /// Most passes accepted.
    pub const MAX_PASSES: usize = 6;

    /// The map with `options`; errors on a number of passes outside 1 to
    /// [`MAX_PASSES`](Self::MAX_PASSES).
    pub fn new(options: DampedOptions) -> Result<Self, SlipError> {
        check_count("passes", options.passes, 1, Self::MAX_PASSES)?;
        let d = DampedOptions::default();
        let name = variant_name(
            "damped",
            [
                (options.passes != d.passes).then(|| format!("p{}", options.passes)),
                (options.liftoff_rate != d.liftoff_rate).then(|| options.liftoff_rate.to_string()),
            ],
        );
        Ok(Damped { options, name })
    }

    /// The options.
    pub fn options(&self) -> DampedOptions {
        self.options
    }

    /// Steps (iii)–(iv) for the means of both segments and the momentum. `Err` is the
    /// outcome when there is no pass.
    fn pass(
        params: &SlipParams,
        td: &PolarState,
        [compression, decompression]: [SegmentMeans; 2],
        momentum: Momentum,
    ) -> Result<Pass, Outcome> {
        let (m, l0) = (params.mass(), params.leg_length());
        let inertia = m * l0 * l0;
        let beta = params.damping() / (2.0 * m);
        let (k_c, a_c) = compression.linearise(params.stiffness() / m, l0);
        let first = Oscillator::new(k_c, beta, a_c, 0.0, td.length_rate / l0)
            .ok_or(Outcome::No(NoLiftoff::NoSolution))?;
        let bottom_time = first.turning_time();
        let bottom_state = first.state(bottom_time);
        let rho_b = bottom_state.0;
        if !(rho_b > -1.0) {
            return Err(Outcome::No(NoLiftoff::Falls));
        }
        let depth = -rho_b * l0;
        // Without an energy input there is no switch (and no 0/0 at a vanishing depth).
        let k_d = if params.energy_input() == 0.0 {
            params.stiffness()
        } else {
            params.stiffness() + 2.0 * params.energy_input() / (depth * depth)
        };
        if k_d.is_nan() {
            // The predicted bottom itself is not a number: no prediction, not a bad command.
            return Err(Outcome::No(NoLiftoff::NoSolution));
        }
        if !(k_d > 0.0) {
            return Err(Outcome::Error(k_d));
        }
        let (k_dd, a_d) = decompression.linearise(k_d / m, l0);
        if !(a_d > rho_b) {
            return Err(Outcome::No(NoLiftoff::Falls));
        }
        let second = Oscillator::new(k_dd, beta, a_d, rho_b, 0.0)
            .ok_or(Outcome::No(NoLiftoff::NoSolution))?;
        let lag = match params.liftoff() {
            LiftoffRule::RestLength => 0.0,
            LiftoffRule::ZeroForce => params.damping() / k_d,
        };
        let release_time = second
            .release_time(lag)
            .ok_or(Outcome::No(NoLiftoff::Falls))?;
        let release_state = second.state(release_time);
        // Step (iv): θ̇ = p/(I (1+ρ)²) over each segment.
        let rate = |p: f64, rho: f64| p / (inertia * (1.0 + rho) * (1.0 + rho));
        let bottom_angle =
            td.angle + gauss(bottom_time, |s| rate(momentum.at(s), first.state(s).0));
        let liftoff_angle = bottom_angle
            + gauss(release_time, |s| {
                rate(momentum.at(bottom_time + s), second.state(s).0)
            });
        let sweep = Sweep {
            bottom_time,
            duration: bottom_time + release_time,
            bottom: rho_b,
            release: match params.liftoff() {
                LiftoffRule::RestLength => 0.0,
                LiftoffRule::ZeroForce => release_state.0,
            },
            mean_compression: first.integral(bottom_time, bottom_state) / bottom_time,
            mean_decompression: second.integral(release_time, release_state) / release_time,
            bottom_angle,
            liftoff_angle,
        };
        Ok(Pass {
            compression: first,
            decompression: second,
            momentum,
            decompression_stiffness: k_d,
            sweep,
        })
    }

    /// Steps (i)–(ii) on the previous pass's sweep: the momentum and the segment means.
    fn means(params: &SlipParams, td: &PolarState, prev: &Sweep) -> ([SegmentMeans; 2], Momentum) {
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let (t_b, t) = (prev.bottom_time, prev.duration);
        let (sin_td, cos_td) = td.angle.sin_cos();
        let (sin_b, cos_b) = prev.bottom_angle.sin_cos();
        let (sin_lo, cos_lo) = prev.liftoff_angle.sin_cos();
        let torque = Quadratic::through(
            t_b,
            t,
            [
                m * g * l0 * sin_td,
                m * g * l0 * (1.0 + prev.bottom) * sin_b,
                m * g * l0 * (1.0 + prev.release) * sin_lo,
            ],
        );
        let cos = Quadratic::through(t_b, t, [cos_td, cos_b, cos_lo]);
        let momentum = Momentum {
            touchdown: m * l0 * l0 * td.angle_rate,
            torque,
        };
        let inertia = m * l0 * l0;
        let segment = |s1: f64, s2: f64, compression: f64| SegmentMeans {
            angular_rate: momentum.mean(s1, s2) / inertia,
            radial_gravity: g * cos.mean(s1, s2),
            compression,
        };
        (
            [
                segment(0.0, t_b, prev.mean_compression),
                segment(t_b, t, prev.mean_decompression),
            ],
            momentum,
        )
    }

    /// Pass 0 and the passes after it: the last pass and the liftoff state.
    fn predict(&self, params: &SlipParams, td: &PolarState) -> Result<(Pass, PolarState), Outcome> {
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let at_touchdown = SegmentMeans {
            angular_rate: td.angle_rate,
            radial_gravity: g,
            compression: 0.0,
        };
        let no_torque = Momentum {
            touchdown: m * l0 * l0 * td.angle_rate,
            torque: Quadratic::ZERO,
        };
        let mut pass = Self::pass(params, td, [at_touchdown; 2], no_torque)?;
        for _ in 0..self.options.passes {
            let (means, momentum) = Self::means(params, td, &pass.sweep);
            pass = Self::pass(params, td, means, momentum)?;
        }
        let sweep = &pass.sweep;
        let r_lo = l0 * (1.0 + sweep.release);
        let angle_rate = pass.momentum.at(sweep.duration) / (m * r_lo * r_lo);
        let release_state = pass.decompression.state(sweep.duration - sweep.bottom_time);
        // W = I Σ [e(0) − e(end)]: the work of the damper on the linear segments (without
        // damping exactly 0, not the rounding of a conserved e).
        let dissipated = if params.damping() == 0.0 {
            0.0
        } else {
            m * l0
                * l0
                * (pass.compression.energy((0.0, td.length_rate / l0))
                    - pass
                        .compression
                        .energy(pass.compression.state(sweep.bottom_time))
                    + pass.decompression.energy((sweep.bottom, 0.0))
                    - pass.decompression.energy(release_state))
        };
        let energy_td = 0.5 * m * (td.length_rate.powi(2) + (l0 * td.angle_rate).powi(2))
            + m * g * l0 * td.angle.cos();
        let stretch = l0 - r_lo;
        let energy_sq = 2.0 / m
            * (energy_td + params.energy_input()
                - dissipated
                - 0.5 * pass.decompression_stiffness * stretch * stretch
                - m * g * r_lo * sweep.liftoff_angle.cos())
            - (r_lo * angle_rate).powi(2);
        let oscillator_rate = l0 * release_state.1;
        let sq = match self.options.liftoff_rate {
            LiftoffRate::Energy => energy_sq,
            LiftoffRate::Oscillator => oscillator_rate * oscillator_rate,
            LiftoffRate::Blend => {
                // The share of the touchdown radial kinetic energy the damper takes.
                let w = (dissipated / (0.5 * m * td.length_rate * td.length_rate)).min(1.0);
                (1.0 - w) * energy_sq + w * oscillator_rate * oscillator_rate
            }
        };
        if !(sq >= 0.0) {
            return Err(Outcome::No(NoLiftoff::NoSolution));
        }
        let length_rate = match self.options.liftoff_rate {
            LiftoffRate::Oscillator => oscillator_rate,
            _ => sq.sqrt(),
        };
        let liftoff = PolarState {
            length: r_lo,
            angle: sweep.liftoff_angle,
            length_rate,
            angle_rate,
        };
        Ok((pass, liftoff))
    }

    fn result(&self, params: &SlipParams, td: &PolarState) -> LiftoffResult {
        match self.predict(params, td) {
            Ok((pass, liftoff)) => Ok(approximate_stance_result(
                params.leg_length(),
                liftoff,
                liftoff.angle.sin_cos(),
                params.leg_length() * (1.0 + pass.sweep.bottom),
                Some(pass.sweep.bottom_angle),
                pass.sweep.duration,
            )),
            Err(Outcome::No(reason)) => Ok(StanceResult::without_liftoff(reason)),
            Err(Outcome::Error(k_d)) => Err(SlipError::invalid(
                "energy_input",
                params.energy_input(),
                format!(
                    "removes more energy than the spring stores at the predicted bottom \
                     (decompression stiffness k_d = {k_d} must be positive)"
                ),
            )),
        }
    }
}

/// Why a pass has no liftoff: an outcome, or an energy input the spring cannot give
/// (the decompression stiffness $k_d \le 0$ it would need).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    No(NoLiftoff),
    Error(f64),
}

impl StanceMap for Damped {
    /// Closed form: one stance at a time is as fast.
    fn computes_stances_together(&self) -> bool {
        false
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn reference(&self) -> &str {
        "slipmap damped map: the damped radial motion in closed form with gravity correction \
         after U. Saranli, O. Arslan, M. M. Ankarali, O. Morgul, Approximate analytic solutions \
         to non-symmetric stance trajectories of the passive spring-loaded inverted pendulum \
         with damping, Nonlinear Dynamics 62 (2010), with the torque, radial gravity and \
         momentum averaged over each segment as in the gravity-averaged map"
    }

    fn models_losses(&self) -> bool {
        true
    }

    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        self.result(params, touchdown)
    }

    /// Samples of the last pass, evenly in time: $r$, $\dot r$ of its oscillators, $\theta$ by
    /// the quadrature of step (iv) up to each sample, $\dot\theta = p/(m r^2)$; the last sample
    /// is the predicted liftoff state (with the energy's $\dot r_{lo}$).
    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        let Ok((pass, liftoff)) = self.predict(params, touchdown) else {
            return Ok(None);
        };
        let (m, l0) = (params.mass(), params.leg_length());
        let inertia = m * l0 * l0;
        let sweep = &pass.sweep;
        let rate = |p: f64, rho: f64| p / (inertia * (1.0 + rho) * (1.0 + rho));
        let mut path = Vec::with_capacity(samples);
        for i in 0..samples {
            if i + 1 == samples && i > 0 {
                path.push((sweep.duration, liftoff));
                break;
            }
            let s = sweep.duration * i as f64 / (samples - 1).max(1) as f64;
            let ((rho, rho_dot), angle) = if s <= sweep.bottom_time {
                let angle = touchdown.angle
                    + gauss(s, |u| {
                        rate(pass.momentum.at(u), pass.compression.state(u).0)
                    });
                (pass.compression.state(s), angle)
            } else {
                let u = s - sweep.bottom_time;
                let angle = sweep.bottom_angle
                    + gauss(u, |v| {
                        rate(
                            pass.momentum.at(sweep.bottom_time + v),
                            pass.decompression.state(v).0,
                        )
                    });
                (pass.decompression.state(u), angle)
            };
            let length = l0 * (1.0 + rho);
            path.push((
                s,
                PolarState {
                    length,
                    angle,
                    length_rate: l0 * rho_dot,
                    angle_rate: pass.momentum.at(s) / (m * length * length),
                },
            ));
        }
        Ok(Some(path))
    }
}

#[cfg(test)]
mod tests;
