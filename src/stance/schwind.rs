//! The iterative approximate stance map of Schwind and Koditschek (SPEC §3.3; paper
//! Sec. II-C), in the touchdown-to-liftoff form of Arslan, Saranlı and Morgül.
//!
//! **Reference.** W. J. Schwind, D. E. Koditschek, "Approximating the stance map of a 2-DOF
//! monoped runner", *Journal of Nonlinear Science* 10 (2000) 533–568. The original gives the
//! bottom-to-liftoff map; Ö. Arslan, U. Saranlı, Ö. Morgül, "An approximate stance map of the
//! spring mass hopper with gravity correction for nonsymmetric locomotions", IEEE ICRA 2009,
//! Sec. II-C, adds the touchdown-to-bottom half and a bottom leg length to make it a stance
//! map.
//!
//! # Assumptions
//!
//! - The full Hamiltonian of the stance is kept, with gravity *not* linearised; the energy
//!   $E$ is conserved, so the radial momentum is $p_r = \pm H^\dagger(r, \theta, p_\theta)$.
//! - Time, leg angle and angular momentum are written as integrals over the leg length $r$
//!   ($dt/dr = m/p_r$, $d\theta/dr = p_\theta/(r^2 p_r)$, $dp_\theta/dr = m^2 g r \sin\theta/p_r$,
//!   from $\dot p_\theta = m g r \sin\theta$), and each integral is replaced by the
//!   *mean-value theorem for integrals*: the integrand is taken at one mean point $\xi(r)$.
//!   The unknown $\theta$ and $p_\theta$ inside the integrands come from the previous
//!   iterate, starting from constants; Schwind and Koditschek show convergence when the
//!   gravity torque is a small perturbation, which non-symmetric steps violate.
//! - The bottom leg length is not part of the method. The `quartic` rule takes the bottom of
//!   the energy relation with $\dot r = 0$, $\cos\theta = 1$ and $p_\theta = p_{td}$; the
//!   `geyer` rule takes $r_b = l_0 (1 + a - b)$ of [`super::geyer`].
//!
//! # Equations (SPEC §3.3)
//!
//! $$E = \tfrac12 m \left( \dot r_{td}^2 + l_0^2 \dot\theta_{td}^2 \right) + m g l_0 \cos\theta_{td}, \qquad p_{td} = m l_0^2 \dot\theta_{td}$$
//!
//! $$H^\dagger(r, \theta, p) = \sqrt{2m \left( E - \tfrac12 k (l_0 - r)^2 - m g r \cos\theta \right) - p^2 / r^2}$$
//!
//! Bottom (`quartic`): the largest real root in $(0, l_0]$ of
//! $$\tfrac12 k r^4 + (m g - k l_0) r^3 + \left( \tfrac12 k l_0^2 - E \right) r^2 + \frac{p_{td}^2}{2m} = 0.$$
//!
//! Each half starts at $(r_s, \theta_s, p_s)$ — $(l_0, \theta_{td}, p_{td})$ from touchdown to
//! the bottom, evaluated at $r = r_b$ with $\sigma = -1$; $(r_b, \theta_b, p_b)$ from the
//! bottom to liftoff, evaluated at $r = l_0$ with $\sigma = +1$ — and is iterated $n$ times
//! from the constant zeroth iterate $\theta_0 \equiv \theta_s$, $p_0 \equiv p_s$:
//!
//! $$\theta_{n+1}(r) = \theta_s + \sigma \frac{p_n(\xi) (r - r_s)}{\xi^2 H_n}, \qquad p_{n+1}(r) = p_s + \sigma \frac{m^2 g \xi \sin\theta_n(\xi) (r - r_s)}{H_n}, \qquad t_{n+1}(r) = \sigma \frac{m (r - r_s)}{H_n},$$
//!
//! with $\xi = \xi(r)$ and $H_n = H^\dagger(\xi, \theta_n(\xi), p_n(\xi))$; $t$ is the time
//! since the start of the half. The mean-value point is, in each half,
//! - `printed` (default): $\xi = \tfrac34 r_s + \tfrac14 r$ (the paper prints
//!   $3 q_{r_{td}}/4 + q_r/4$ once; SPEC reads it per half with its own start);
//! - `turning-point`: the weight $\tfrac34$ on the bottom, where $1/p_r$ has its
//!   square-root singularity: $\xi = \tfrac34 r_b + \tfrac14 r$ from the bottom,
//!   $\xi = \tfrac34 r + \tfrac14 l_0$ towards it.
//!
//! Liftoff: $\theta_{lo}$, $p_{lo}$ from the second half,
//! $$\dot r_{lo} = \sqrt{2 (E - m g l_0 \cos\theta_{lo})/m - \left( p_{lo}/(m l_0) \right)^2}, \qquad \dot\theta_{lo} = p_{lo} / (m l_0^2);$$
//! stance time $t_n(r_b) + t_n(l_0)$ of the two halves; maximum compression $(l_0 - r_b)/l_0$.
//!
//! # Evaluation
//!
//! Iterate $n$ at $r$ needs iterate $n - 1$ at $\xi(r)$ only, which needs iterate $n - 2$ at
//! $\xi(\xi(r))$: a chain of points, not a tree. Both rules are affine maps with fixed point
//! $r_s$, $\xi(r) - r_s = w (r - r_s)$ with $w = \tfrac14$ or $\tfrac34$, so the chain is
//! $r_s + w^j (r - r_s)$ and is evaluated from its innermost point outwards in $O(n)$ time,
//! without recursion or allocation.
//!
//! # Outcomes
//!
//! - `no_solution`: $H^\dagger$ imaginary anywhere in the chain (or zero, which would divide
//!   by zero), no real root of the quartic in $(0, l_0]$, or $\dot r_{lo}$ imaginary.
//! - `falls`: $r_b \le 0$ (possible with the `geyer` rule), or the body below the toe
//!   ($|\theta| \ge \pi/2$) at the bottom or at liftoff.

use super::geyer::{approximate_stance_result, GeyerTrajectory};
use super::method::variant_name;
use super::{check_touchdown, LiftoffResult, NoLiftoff, PathResult, StanceMap, StanceResult};
use crate::error::SlipError;
use crate::math::{quartic_real_roots, sin_cos};
use crate::model::{PolarState, SlipParams};
use crate::names::named_enum;

named_enum! {
    /// How the bottom leg length $r_b$ is found (SPEC §3.3).
    #[derive(Default)]
    pub enum BottomRule as "bottom" {
        /// The largest real root in $(0, l_0]$ of the energy quartic.
        #[default]
        Quartic => "quartic",
        /// Geyer's approximate bottom $r_b = l_0 (1 + a - b)$.
        Geyer => "geyer",
    }
}

named_enum! {
    /// The mean-value point $\xi(r)$ of the iterates (SPEC §3.3).
    #[derive(Default)]
    pub enum MeanPoint as "mean_point" {
        /// $\xi = \tfrac34 r_s + \tfrac14 r$ in each half, as printed.
        #[default]
        Printed => "printed",
        /// The weight $\tfrac34$ on the bottom in both halves.
        TurningPoint => "turning-point",
    }
}

/// The options of [`Schwind`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(default, rename_all = "kebab-case", deny_unknown_fields)]
pub struct SchwindOptions {
    /// Iterations $n$ of each half (≥ 1; default 10, as in the paper).
    pub iterations: usize,
    /// How the bottom leg length is found.
    pub bottom: BottomRule,
    /// The mean-value point rule.
    pub mean_point: MeanPoint,
}

impl Default for SchwindOptions {
    fn default() -> Self {
        SchwindOptions {
            iterations: Schwind::DEFAULT_ITERATIONS,
            bottom: BottomRule::default(),
            mean_point: MeanPoint::default(),
        }
    }
}

/// The iterative stance map of Schwind and Koditschek (2000) (see the [module docs](self)).
///
/// Its [`name`](StanceMap::name) is `schwind` with the default options; each non-default
/// option appends its value, in the order iterations, bottom, mean point: `schwind-n3`,
/// `schwind-geyer`, `schwind-turning-point`, `schwind-n20-geyer-turning-point`.
///
/// ```
/// use slipmap::stance::{stance, BottomRule, Schwind, SchwindOptions, StanceMap};
/// use slipmap::{PolarState, SlipParams};
///
/// let map = Schwind::new(SchwindOptions { iterations: 4, ..Default::default() })?;
/// assert_eq!(map.name(), "schwind-n4");
/// let params = SlipParams::paper(500.0)?;
/// let td = PolarState { length: 1.0, angle: 0.2, length_rate: -1.0, angle_rate: -3.0 };
/// let liftoff = stance(&map, &params, &td)?.liftoff().unwrap();
/// assert!(liftoff.angle < 0.0 && liftoff.length_rate > 0.0);
/// assert_eq!("geyer".parse::<BottomRule>()?, BottomRule::Geyer);
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schwind {
    options: SchwindOptions,
    name: String,
}

impl Default for Schwind {
    fn default() -> Self {
        Schwind {
            options: SchwindOptions::default(),
            name: "schwind".to_string(),
        }
    }
}

/// The prediction of one stance, before it is checked for a fall.
#[derive(Debug, Clone, Copy)]
struct Prediction {
    energy: Energy,
    /// Touchdown → bottom, and bottom → liftoff (which starts at $r_b$, $\theta_b$, $p_b$).
    down: Half,
    up: Half,
    /// Durations of the two halves.
    compression_time: f64,
    decompression_time: f64,
    liftoff: PolarState,
    /// $(\sin\theta_{lo}, \cos\theta_{lo})$.
    liftoff_sin_cos: (f64, f64),
}

impl Schwind {
    /// The paper's number of iterations (Sec. IV-A: "the 10th iterate").
    pub const DEFAULT_ITERATIONS: usize = 10;

    /// The map with `options`; errors when `options.iterations` is 0.
    pub fn new(options: SchwindOptions) -> Result<Self, SlipError> {
        if options.iterations < 1 {
            return Err(SlipError::invalid(
                "iterations",
                options.iterations as f64,
                "must be at least 1 (iterate 0 is the constant start)",
            ));
        }
        let name = variant_name(
            "schwind",
            [
                (options.iterations != Self::DEFAULT_ITERATIONS)
                    .then(|| format!("n{}", options.iterations)),
                (options.bottom != BottomRule::default()).then(|| options.bottom.to_string()),
                (options.mean_point != MeanPoint::default())
                    .then(|| options.mean_point.to_string()),
            ],
        );
        Ok(Schwind { options, name })
    }

    /// The options.
    pub fn options(&self) -> SchwindOptions {
        self.options
    }

    /// The bottom leg length $r_b$ by the map's [`BottomRule`], for a touchdown state.
    ///
    /// Errors on an invalid touchdown state (as [`super::stance`]); `None` when the leg does
    /// not compress at touchdown or the rule has no real solution.
    pub fn bottom_length(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<Option<f64>, SlipError> {
        check_touchdown(params, touchdown)?;
        Ok(if touchdown.length_rate < 0.0 {
            self.bottom(&Energy::new(params, touchdown), params, touchdown)
        } else {
            None
        })
    }

    /// The predicted stance as pairs (time since touchdown, state), for plotting: evenly
    /// spaced in `r` on each half, touchdown, bottom and liftoff included
    /// (`2⌊(samples − 1)/2⌋ + 1` states, at least 3). At the bottom, where the halves meet,
    /// `ṙ = 0`; elsewhere `ṙ = ∓H†/m` at the sample's iterates, and samples where that is
    /// imaginary (near the bottom, when the iterates' energy balance is off) are left out.
    fn samples(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        let Ok(prediction) = self.predict(params, touchdown) else {
            return Ok(None);
        };
        let Prediction {
            energy, down, up, ..
        } = prediction;
        let (l0, r_b) = (energy.l0, up.r_start);
        let per_half = (samples.saturating_sub(1) / 2).max(1);
        let fraction = |j: usize| j as f64 / per_half as f64;
        let mut out = Vec::with_capacity(2 * per_half + 1);
        for j in 0..per_half {
            out.extend(self.sample(&energy, &down, l0 + (r_b - l0) * fraction(j), 0.0));
        }
        let t_b = prediction.compression_time;
        out.push((
            t_b,
            PolarState {
                length: r_b,
                angle: up.theta_start,
                length_rate: 0.0,
                angle_rate: up.p_start / (energy.m * r_b * r_b),
            },
        ));
        for j in 1..per_half {
            out.extend(self.sample(&energy, &up, r_b + (l0 - r_b) * fraction(j), t_b));
        }
        out.push((t_b + prediction.decompression_time, prediction.liftoff));
        Ok(Some(out))
    }

    /// One path sample at leg length `r` of `half`.
    fn sample(
        &self,
        energy: &Energy,
        half: &Half,
        r: f64,
        time_offset: f64,
    ) -> Option<(f64, PolarState)> {
        let it = self.iterate(energy, half, r)?;
        let h = energy.radial_momentum(r, it.angle.cos(), it.momentum)?;
        Some((
            time_offset + it.time,
            PolarState {
                length: r,
                angle: it.angle,
                length_rate: half.sign * h / energy.m,
                angle_rate: it.momentum / (energy.m * r * r),
            },
        ))
    }

    /// $r_b$ by the bottom rule.
    fn bottom(&self, energy: &Energy, params: &SlipParams, touchdown: &PolarState) -> Option<f64> {
        match self.options.bottom {
            BottomRule::Quartic => energy.quartic_bottom(),
            BottomRule::Geyer => {
                GeyerTrajectory::with_angular_rate(params, touchdown, touchdown.angle_rate)
                    .map(|t| t.bottom_length())
            }
        }
    }

    /// The stance from touchdown to liftoff, or why there is none.
    fn predict(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<Prediction, NoLiftoff> {
        let energy = Energy::new(params, touchdown);
        let (m, l0, g) = (energy.m, energy.l0, energy.g);
        let r_b = self
            .bottom(&energy, params, touchdown)
            .ok_or(NoLiftoff::NoSolution)?;
        if !(r_b > 0.0) {
            return Err(NoLiftoff::Falls);
        }
        let down = Half {
            r_start: l0,
            theta_start: touchdown.angle,
            sin_cos_start: energy.touchdown_sin_cos,
            p_start: energy.p_td,
            sign: -1.0,
            weight: match self.options.mean_point {
                MeanPoint::Printed => 0.25,
                MeanPoint::TurningPoint => 0.75,
            },
        };
        let bottom = self
            .iterate(&energy, &down, r_b)
            .ok_or(NoLiftoff::NoSolution)?;
        let up = Half {
            r_start: r_b,
            theta_start: bottom.angle,
            sin_cos_start: sin_cos(bottom.angle),
            p_start: bottom.momentum,
            sign: 1.0,
            weight: 0.25,
        };
        let lift = self
            .iterate(&energy, &up, l0)
            .ok_or(NoLiftoff::NoSolution)?;
        let (theta_lo, p_lo) = (lift.angle, lift.momentum);
        let liftoff_sin_cos = sin_cos(theta_lo);
        let radicand =
            2.0 * (energy.energy - m * g * l0 * liftoff_sin_cos.1) / m - (p_lo / (m * l0)).powi(2);
        if !(radicand >= 0.0) {
            return Err(NoLiftoff::NoSolution);
        }
        Ok(Prediction {
            energy,
            down,
            up,
            compression_time: bottom.time,
            decompression_time: lift.time,
            liftoff: PolarState {
                length: l0,
                angle: theta_lo,
                length_rate: radicand.sqrt(),
                angle_rate: p_lo / (m * l0 * l0),
            },
            liftoff_sin_cos,
        })
    }

    /// Iterate `n` of `half` at leg length `r`, along the chain of mean points.
    #[inline]
    fn iterate(&self, energy: &Energy, half: &Half, r: f64) -> Option<Iterate> {
        let n = self.options.iterations;
        let (w, r_s) = (half.weight, half.r_start);
        let m2g = energy.m * energy.m * energy.g;
        let dr_top = r - r_s;
        let (mut theta, mut p, mut time) = (half.theta_start, half.p_start, 0.0);
        // The constant iterate 0 has the half's start angle, whose sine and cosine are known.
        let mut start_sin_cos = Some(half.sin_cos_start);
        // Iterate `level` at the chain point `point = r_s + dr`, from iterate `level − 1` at its
        // mean point ξ, the next point inwards; levels 1..n lie at depths n − 1 .. 0.
        let mut advance = |point: f64, dr: f64| {
            let xi = (1.0 - w) * r_s + w * point;
            let (sin, cos) = start_sin_cos.take().unwrap_or_else(|| sin_cos(theta));
            let h = energy.radial_momentum(xi, cos, p)?; // H_{level−1}
            let step = half.sign * dr / h;
            theta = half.theta_start + p * step / (xi * xi);
            p = half.p_start + m2g * xi * sin * step;
            time = energy.m * step;
            Some(())
        };
        let power = |depth: usize| w.powi(i32::try_from(depth).unwrap_or(i32::MAX));
        for depth in (EXACT_DEPTH + 1..n).rev() {
            let dr = dr_top * power(depth);
            advance(r_s + dr, dr)?;
        }
        // The powers of 1/4 and 3/4 up to EXACT_DEPTH are exact: each is the one before it
        // divided by w, which is what powi gives, without its loop.
        let shallow = n.saturating_sub(1).min(EXACT_DEPTH);
        let mut scale = power(shallow);
        for _ in 0..shallow {
            let dr = dr_top * scale;
            scale /= w;
            advance(r_s + dr, dr)?;
        }
        advance(r, dr_top)?;
        Some(Iterate {
            angle: theta,
            momentum: p,
            time,
        })
    }
}

/// The deepest chain point whose weight `w^depth` is exact for both weights, 1/4 and 3/4
/// (`3^33 < 2^53`).
const EXACT_DEPTH: usize = 33;

/// One half of the stance: its start $(r_s, \theta_s, p_s)$, the sign $\sigma$ of
/// $r - r_s$ against $p_r$, and the weight $w$ of $r$ in $\xi(r) = (1 - w) r_s + w r$.
#[derive(Debug, Clone, Copy)]
struct Half {
    r_start: f64,
    theta_start: f64,
    /// $(\sin\theta_s, \cos\theta_s)$.
    sin_cos_start: (f64, f64),
    p_start: f64,
    sign: f64,
    weight: f64,
}

/// An iterate at one leg length: angle, angular momentum, time since the half's start.
#[derive(Debug, Clone, Copy)]
struct Iterate {
    angle: f64,
    momentum: f64,
    time: f64,
}

/// The conserved energy of the stance and what $H^\dagger$ needs.
#[derive(Debug, Clone, Copy)]
struct Energy {
    m: f64,
    k: f64,
    l0: f64,
    g: f64,
    energy: f64,
    p_td: f64,
    /// $(\sin\theta_{td}, \cos\theta_{td})$.
    touchdown_sin_cos: (f64, f64),
}

impl Energy {
    fn new(params: &SlipParams, touchdown: &PolarState) -> Self {
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let (r_dot, theta_dot) = (touchdown.length_rate, touchdown.angle_rate);
        let touchdown_sin_cos = sin_cos(touchdown.angle);
        Energy {
            m,
            k: params.stiffness(),
            l0,
            g,
            energy: 0.5 * m * (r_dot * r_dot + l0 * l0 * theta_dot * theta_dot)
                + m * g * l0 * touchdown_sin_cos.1,
            p_td: m * l0 * l0 * theta_dot,
            touchdown_sin_cos,
        }
    }

    /// $H^\dagger(r, \theta, p)$ given $\cos\theta$; `None` when it is not real and positive.
    #[inline]
    fn radial_momentum(&self, r: f64, cos_theta: f64, p: f64) -> Option<f64> {
        let spring = 0.5 * self.k * (self.l0 - r) * (self.l0 - r);
        let radicand = 2.0 * self.m * (self.energy - spring - self.m * self.g * r * cos_theta)
            - p * p / (r * r);
        (radicand > 0.0).then(|| radicand.sqrt())
    }

    /// The largest real root in $(0, l_0]$ of the energy quartic.
    fn quartic_bottom(&self) -> Option<f64> {
        let (m, k, l0) = (self.m, self.k, self.l0);
        let roots = quartic_real_roots(
            0.5 * k,
            m * self.g - k * l0,
            0.5 * k * l0 * l0 - self.energy,
            0.0,
            self.p_td * self.p_td / (2.0 * m),
        );
        roots
            .as_slice()
            .iter()
            .rev()
            .copied()
            .find(|&r| r > 0.0 && r <= l0)
    }
}

impl StanceMap for Schwind {
    fn name(&self) -> &str {
        &self.name
    }

    fn reference(&self) -> &str {
        "W. J. Schwind, D. E. Koditschek, Approximating the stance map of a 2-DOF monoped \
         runner, J. Nonlinear Sci. 10 (2000) 533-568; touchdown-to-liftoff form of Arslan, \
         Saranli, Morgul, ICRA 2009, Sec. II-C"
    }

    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        Ok(match self.predict(params, touchdown) {
            Ok(p) => approximate_stance_result(
                params.leg_length(),
                p.liftoff,
                p.liftoff_sin_cos,
                p.up.r_start,
                Some(p.up.theta_start),
                p.compression_time + p.decompression_time,
            ),
            Err(outcome) => StanceResult::without_liftoff(outcome),
        })
    }

    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        self.samples(params, touchdown, samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Outcome;
    use crate::stance::test_support::touchdown;
    use crate::stance::{stance, stance_path};
    use approx::assert_relative_eq;

    fn schwind(iterations: usize, bottom: BottomRule, mean_point: MeanPoint) -> Schwind {
        Schwind::new(SchwindOptions {
            iterations,
            bottom,
            mean_point,
        })
        .unwrap()
    }

    #[test]
    fn options_parse_and_display_as_on_the_command_line() {
        for rule in BottomRule::ALL {
            assert_eq!(rule.to_string().parse::<BottomRule>().unwrap(), rule);
        }
        for rule in MeanPoint::ALL {
            assert_eq!(rule.to_string().parse::<MeanPoint>().unwrap(), rule);
        }
        assert_eq!(
            "turning-point".parse::<MeanPoint>().unwrap(),
            MeanPoint::TurningPoint
        );
        let err = "cubic".parse::<BottomRule>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid bottom = \"cubic\": must be one of quartic, geyer"
        );
        let err = "Printed".parse::<MeanPoint>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid mean_point = \"Printed\": must be one of printed, turning-point"
        );
        // Study files use the same spellings.
        let options: SchwindOptions =
            serde_json::from_str(r#"{"iterations": 3, "mean-point": "turning-point"}"#).unwrap();
        assert_eq!(
            options,
            SchwindOptions {
                iterations: 3,
                bottom: BottomRule::Quartic,
                mean_point: MeanPoint::TurningPoint,
            }
        );
        assert!(serde_json::from_str::<SchwindOptions>(r#"{"bottom": "cubic"}"#).is_err());
    }

    #[test]
    fn iterations_are_validated_and_names_show_non_defaults() {
        let err = Schwind::new(SchwindOptions {
            iterations: 0,
            ..Default::default()
        })
        .unwrap_err();
        assert!(
            err.to_string().starts_with("invalid iterations = 0: "),
            "{err}"
        );
        assert_eq!(Schwind::default().name(), "schwind");
        assert_eq!(
            Schwind::new(SchwindOptions::default()).unwrap(),
            Schwind::default()
        );
        use {BottomRule::*, MeanPoint::*};
        assert_eq!(schwind(3, Quartic, Printed).name(), "schwind-n3");
        assert_eq!(schwind(10, Geyer, Printed).name(), "schwind-geyer");
        assert_eq!(
            schwind(10, Quartic, TurningPoint).name(),
            "schwind-turning-point"
        );
        assert_eq!(
            schwind(20, Geyer, TurningPoint).name(),
            "schwind-n20-geyer-turning-point"
        );
    }

    #[test]
    fn hopping_in_place_is_symmetric_for_every_option() {
        let params = SlipParams::builder(3000.0)
            .mass(2.0)
            .leg_length(0.8)
            .build()
            .unwrap();
        let td = PolarState {
            length: 0.8,
            angle: 0.0,
            length_rate: -1.7,
            angle_rate: 0.0,
        };
        for bottom in BottomRule::ALL {
            for mean_point in MeanPoint::ALL {
                let map = schwind(7, bottom, mean_point);
                let r = stance(&map, &params, &td).unwrap();
                let lo = r.liftoff.unwrap();
                // No torque without a sweep: θ and p stay exactly zero; ṙ_lo from the energy.
                assert_eq!((lo.angle, lo.angle_rate), (0.0, 0.0));
                assert_relative_eq!(lo.length_rate, 1.7, max_relative = 1e-14);
                assert!(r.stance_time.unwrap() > 0.0);
            }
        }
    }

    #[test]
    fn quartic_has_no_root_when_the_leg_starts_far_from_vertical() {
        // θ_td = 1 rad with a slow compression: m g l0 (1 − cos θ_td) > ½ m ṙ_td², so the
        // energy relation with cos θ = 1 has no solution r ≤ l0.
        let params = SlipParams::paper(500.0).unwrap();
        let td = touchdown(1.0, -0.1, 0.0);
        assert_eq!(
            Schwind::default().bottom_length(&params, &td).unwrap(),
            None
        );
        let r = stance(&Schwind::default(), &params, &td).unwrap();
        assert_eq!(r.outcome, Outcome::NoSolution);
        // Geyer's bottom exists there.
        let map = schwind(10, BottomRule::Geyer, MeanPoint::Printed);
        assert!(map.bottom_length(&params, &td).unwrap().is_some());
    }

    #[test]
    fn an_imaginary_radial_momentum_is_no_solution() {
        // Running fast on a soft leg, Geyer's bottom is deeper than the energy quartic's:
        // below the quartic's root, H†(r, 0, p_td) is imaginary, and with Geyer's bottom the
        // second half starts where the energy cannot reach.
        let params = SlipParams::paper(500.0).unwrap();
        let apex = crate::ApexState::new(1.3, 5.0).unwrap();
        let td = crate::flight::apex_to_touchdown(&params, &apex, 0.4)
            .unwrap()
            .state;
        let energy = Energy::new(&params, &td);
        let geyer = schwind(10, BottomRule::Geyer, MeanPoint::Printed);
        let geyer_bottom = geyer.bottom_length(&params, &td).unwrap().unwrap();
        let quartic_bottom = energy.quartic_bottom().unwrap();
        assert!(geyer_bottom < quartic_bottom);
        assert!(energy
            .radial_momentum(geyer_bottom, 1.0, energy.p_td)
            .is_none());
        assert_eq!(
            stance(&geyer, &params, &td).unwrap().outcome,
            Outcome::NoSolution
        );
        assert_eq!(
            stance(&Schwind::default(), &params, &td).unwrap().outcome,
            Outcome::Ok
        );
    }

    #[test]
    fn samples_join_the_halves_at_the_bottom() {
        let params = SlipParams::paper(500.0).unwrap();
        let td = touchdown(0.2, -1.0, -3.0);
        let map = Schwind::default();
        let samples = map.samples(&params, &td, 11).unwrap().unwrap();
        let result = stance(&map, &params, &td).unwrap();
        let lo = result.liftoff.unwrap();
        assert!(samples.len() <= 11 && samples.len() >= 3);
        let (t0, first) = samples[0];
        assert_eq!(t0, 0.0);
        assert_eq!(first.angle, td.angle);
        assert_relative_eq!(first.length_rate, td.length_rate, max_relative = 1e-12);
        let (t_end, last) = *samples.last().unwrap();
        assert_eq!(last, lo);
        assert_relative_eq!(t_end, result.stance_time.unwrap(), max_relative = 1e-15);
        let bottom = samples
            .iter()
            .find(|(_, s)| s.length_rate == 0.0)
            .unwrap()
            .1;
        assert_relative_eq!(
            bottom.length,
            map.bottom_length(&params, &td).unwrap().unwrap(),
            max_relative = 1e-15
        );
        assert!(samples.windows(2).all(|w| w[0].0 <= w[1].0));
        let path = stance_path(&map, &params, &td, 11).unwrap().unwrap();
        assert_eq!(path.len(), samples.len());
    }

    /// The chain of mean points as the module documentation writes it: iterate `level` at
    /// `r_s + w^(n − level) (r − r_s)`, each weight by `powi`.
    fn iterate_by_powi(n: usize, energy: &Energy, half: &Half, r: f64) -> Option<(f64, f64, f64)> {
        let (w, r_s) = (half.weight, half.r_start);
        let (mut theta, mut p, mut time) = (half.theta_start, half.p_start, 0.0);
        for level in 1..=n {
            let depth = (n - level) as i32;
            let (point, dr) = if depth == 0 {
                (r, r - r_s)
            } else {
                let dr = (r - r_s) * w.powi(depth);
                (r_s + dr, dr)
            };
            let xi = (1.0 - w) * r_s + w * point;
            let h = energy.radial_momentum(xi, theta.cos(), p)?;
            let step = half.sign * dr / h;
            let sin = theta.sin();
            theta = half.theta_start + p * step / (xi * xi);
            p = half.p_start + energy.m * energy.m * energy.g * xi * sin * step;
            time = energy.m * step;
        }
        Some((theta, p, time))
    }

    #[test]
    fn chain_weights_are_powi_to_the_bit_at_every_depth() {
        // Within EXACT_DEPTH the weights are divided down from the deepest; beyond it, powi.
        let params = SlipParams::paper(500.0).unwrap();
        let td = touchdown(0.2, -1.0, -3.0);
        for mean_point in MeanPoint::ALL {
            let map = schwind(10, BottomRule::Quartic, mean_point);
            let Prediction {
                energy, down, up, ..
            } = map.predict(&params, &td).unwrap();
            for (half, r) in [(down, up.r_start), (up, energy.l0)] {
                for n in [1, 2, 10, EXACT_DEPTH, EXACT_DEPTH + 1, EXACT_DEPTH + 2, 60] {
                    let it = schwind(n, BottomRule::Quartic, mean_point)
                        .iterate(&energy, &half, r)
                        .unwrap();
                    let (angle, momentum, time) = iterate_by_powi(n, &energy, &half, r).unwrap();
                    assert_eq!(
                        [it.angle, it.momentum, it.time].map(f64::to_bits),
                        [angle, momentum, time].map(f64::to_bits),
                        "n = {n}, w = {}",
                        half.weight
                    );
                }
            }
        }
    }
}
