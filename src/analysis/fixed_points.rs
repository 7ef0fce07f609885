//! Periodic gaits: fixed points of the reduced apex map and their multipliers.
//!
//! # Fixed points
//! At fixed energy $E$ and touchdown angle $\theta_{td}$ the reduced map $P_E(y)$ is defined on
//! the heights between touchdown and standstill, $l_0\cos\theta_{td} < y < E/(m g)$ (where the
//! step does not fail). Its fixed points $P_E(y^*) = y^*$ are found by scanning
//! $f(y) = P_E(y) - y$ on [`FixedPointOptions::scan_points`] heights
//! $y_i = y_{lo} + (y_{hi} - y_{lo})(i/N)^2$ (dense near touchdown, where the stable gaits of
//! steep legs sit just above it), and
//! polishing every sign change between two heights where the map is defined with Brent's
//! method. A pair of fixed points closer than the scan step (near a fold, where they are born
//! together) can be missed; refining the scan shows whether the set is complete.
//!
//! # Multipliers
//! $\lambda = P_E'(y^*)$ is the one non-trivial Floquet multiplier of the periodic orbit (the
//! other is 1, along the flow, and energy is conserved); the gait is self-stable when
//! $|\lambda| < 1$. It is computed by Richardson extrapolation of central differences
//! $D(h) = (P_E(y+h) - P_E(y-h))/(2h)$ at $h$, $h/2$, $h/4$, which removes the $h^2$ and $h^4$
//! error terms:
//! $$ R_1(h) = \frac{4 D(h/2) - D(h)}{3}, \qquad
//!    \lambda = \frac{16 R_1(h/2) - R_1(h)}{15} + O(h^6). $$
//! The step $h$ balances truncation against the map's own error $\varepsilon$, which a
//! difference amplifies by $1/h$: with the exact map's $\varepsilon \approx 10^{-12}\,l_0$ the
//! default $h = 4\cdot 10^{-3}\,l_0$ leaves both near $10^{-10}$ (the extrapolated truncation
//! error is $O(h^6)$, the noise at the smallest step $\varepsilon/(h/4)$). The estimate
//! [`Derivative::error`] is the difference between the last two extrapolants: it estimates the
//! truncation error (of the less accurate one, so it overestimates that), not the map's own
//! error amplified by the difference. At the touchdown height
//! $P_E$ has a square-root singularity (the fall time $\sqrt{2(y - l_0\cos\theta_{td})/g}$), so
//! its Taylor series converges only within the distance $d$ to it: the step is at most
//! $d/32$, which brought the stable gaits of steep legs (often within $0.01\,l_0$ of
//! touchdown) from errors of $10^{-4}$ at $h = d/2$ to $10^{-9}$.
//!
//! # Fixed apex speed
//! [`fixed_points_at_speed`] finds the fixed points of $y \mapsto y'(y, \dot x_a)$ at a
//! given apex speed instead; each gait's multiplier is still the derivative at fixed energy
//! through it (the energy of the gait), because that is what decides its stability.

use serde::Serialize;

use super::{next_height, EnergyLevel};
use crate::apex_map::apex_return_map;
use crate::error::{positive, SlipError};
use crate::math::brent::brent;
use crate::model::{ApexState, Outcome, SlipParams};
use crate::stance::StanceMap;

/// How fixed points are searched for and differentiated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FixedPointOptions {
    /// Heights scanned for sign changes of `P(y) − y` (default 64).
    pub scan_points: usize,
    /// Root tolerance in height, in units of `l0` (default `1e-13`).
    pub height_tolerance: f64,
    /// Largest difference step `h` of the multiplier, in units of `l0` (default `4e-3`).
    pub derivative_step: f64,
}

impl Default for FixedPointOptions {
    fn default() -> Self {
        FixedPointOptions {
            scan_points: 64,
            height_tolerance: 1e-13,
            derivative_step: 4e-3,
        }
    }
}

impl FixedPointOptions {
    /// Checks every value.
    pub fn check(&self) -> Result<(), SlipError> {
        if self.scan_points < 2 {
            return Err(SlipError::invalid(
                "scan_points",
                self.scan_points as f64,
                "must be at least 2",
            ));
        }
        positive("height_tolerance", self.height_tolerance)?;
        positive("derivative_step", self.derivative_step)?;
        Ok(())
    }
}

/// A derivative and an estimate of its error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derivative {
    /// The value.
    pub value: f64,
    /// Estimated absolute error (the difference of the last two Richardson extrapolants).
    pub error: f64,
}

/// A periodic gait: a fixed point of the reduced apex map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FixedPoint {
    /// The apex of the gait.
    pub apex: ApexState,
    /// `y' − y` of that apex fed back through the map (m).
    pub residual: f64,
    /// `λ = dy'/dy` at the gait's energy; `None` when the map fails within the difference
    /// step of the fixed point.
    pub multiplier: Option<Derivative>,
}

impl FixedPoint {
    /// Self-stable: `|λ| < 1`.
    pub fn is_stable(&self) -> bool {
        self.multiplier.is_some_and(|m| m.value.abs() < 1.0)
    }
}

/// The heights `(lo, hi)` strictly inside which an apex on `level` can touch down at
/// `touchdown_angle`.
fn admissible(level: &EnergyLevel, touchdown_angle: f64) -> (f64, f64) {
    (
        level.params().leg_length() * touchdown_angle.cos(),
        level.max_height(),
    )
}

/// The fixed points of the map `f(y) = P(y) − y` (`None` where `P` fails) strictly inside
/// `(lo, hi)`, in increasing height.
fn roots(
    mut f: impl FnMut(f64) -> Result<Option<f64>, SlipError>,
    (lo, hi): (f64, f64),
    leg_length: f64,
    options: &FixedPointOptions,
) -> Result<Vec<f64>, SlipError> {
    options.check()?;
    let n = options.scan_points;
    let mut found = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    for i in 1..n {
        // Denser near the touchdown height, where the stable gaits of steep legs sit.
        let u = i as f64 / n as f64;
        let y = lo + (hi - lo) * u * u;
        let Some(fy) = f(y)? else {
            previous = None;
            continue;
        };
        if fy == 0.0 {
            found.push(y);
        } else if let Some((a, fa)) = previous.filter(|(_, fa)| fa * fy < 0.0) {
            let mut failure = None;
            let root = brent(
                |x| match f(x) {
                    Ok(Some(v)) => v,
                    Ok(None) => f64::NAN,
                    Err(e) => {
                        failure.get_or_insert(e);
                        f64::NAN
                    }
                },
                (a, fa),
                (y, fy),
                options.height_tolerance * leg_length,
                200,
            );
            if let Some(e) = failure {
                return Err(e);
            }
            // A bracket across which the map fails somewhere has no certain root.
            if let Ok(root) = root {
                found.push(root);
            }
        }
        previous = Some((y, fy));
    }
    Ok(found)
}

/// Every fixed point of `map` at the energy `level` and touchdown angle `touchdown_angle`, in
/// increasing height, each with its multiplier.
///
/// Errors only on invalid input or a numerical failure of the map.
pub fn fixed_points<M: StanceMap + ?Sized>(
    map: &M,
    level: &EnergyLevel,
    touchdown_angle: f64,
    options: &FixedPointOptions,
) -> Result<Vec<FixedPoint>, SlipError> {
    crate::flight::check_touchdown_angle(touchdown_angle)?;
    let l0 = level.params().leg_length();
    let heights = roots(
        |y| Ok(next_height(map, level, y, touchdown_angle)?.map(|next| next - y)),
        admissible(level, touchdown_angle),
        l0,
        options,
    )?;
    heights
        .into_iter()
        .map(|y| gait(map, level, y, touchdown_angle, options))
        .collect()
}

/// Every fixed point of `y ↦ y'(y, ẋ_a)` at the apex speed `speed`, for heights between the
/// touchdown height and `max_height`, in increasing height.
pub fn fixed_points_at_speed<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    speed: f64,
    max_height: f64,
    touchdown_angle: f64,
    options: &FixedPointOptions,
) -> Result<Vec<FixedPoint>, SlipError> {
    crate::flight::check_touchdown_angle(touchdown_angle)?;
    positive("apex_speed", speed)?;
    let lo = params.leg_length() * touchdown_angle.cos();
    if !(crate::error::finite("max_height", max_height)? > lo) {
        return Err(SlipError::invalid(
            "max_height",
            max_height,
            format!("must be above the touchdown height l0 cos θ_td = {lo}"),
        ));
    }
    let heights = roots(
        |y| {
            let step = apex_return_map(map, params, &ApexState::new(y, speed)?, touchdown_angle)?;
            Ok(match (step.outcome, step.next_apex) {
                (Outcome::Ok, Some(next)) if next.speed > 0.0 => Some(next.height - y),
                _ => None,
            })
        },
        (lo, max_height),
        params.leg_length(),
        options,
    )?;
    heights
        .into_iter()
        .map(|y| {
            let level = EnergyLevel::of_apex(*params, &ApexState::new(y, speed)?)?;
            gait(map, &level, y, touchdown_angle, options)
        })
        .collect()
}

/// The gait at the fixed point `height` of `level`: its residual and multiplier.
fn gait<M: StanceMap + ?Sized>(
    map: &M,
    level: &EnergyLevel,
    height: f64,
    touchdown_angle: f64,
    options: &FixedPointOptions,
) -> Result<FixedPoint, SlipError> {
    let apex = level.apex(height)?;
    let step = apex_return_map(map, level.params(), &apex, touchdown_angle)?;
    let residual = step.next_apex.map_or(f64::NAN, |next| next.height - height);
    Ok(FixedPoint {
        apex,
        residual,
        multiplier: multiplier(map, level, height, touchdown_angle, options)?,
    })
}

/// `dy'/dy` of the reduced map of `level` at `height` (see the module documentation), or
/// `None` when the map fails within every step tried.
pub fn multiplier<M: StanceMap + ?Sized>(
    map: &M,
    level: &EnergyLevel,
    height: f64,
    touchdown_angle: f64,
    options: &FixedPointOptions,
) -> Result<Option<Derivative>, SlipError> {
    options.check()?;
    let (lo, hi) = admissible(level, touchdown_angle);
    let room = (height - lo).min(hi - height);
    if !(room > 0.0) {
        return Ok(None);
    }
    let p = |y: f64| next_height(map, level, y, touchdown_angle);
    // P has a square-root singularity at the touchdown height (the fall time), so its Taylor
    // series converges only within `room`: the stencil keeps well inside it.
    let mut h = (options.derivative_step * level.params().leg_length()).min(room / 32.0);
    // A failure inside the stencil (a fold or a fall nearby): retry with smaller steps.
    for _ in 0..4 {
        let mut d = [0.0; 3];
        let mut defined = true;
        for (i, di) in d.iter_mut().enumerate() {
            let hi = h / f64::from(1 << i);
            match (p(height + hi)?, p(height - hi)?) {
                (Some(up), Some(down)) => *di = (up - down) / (2.0 * hi),
                _ => defined = false,
            }
        }
        if defined {
            let r1 = [(4.0 * d[1] - d[0]) / 3.0, (4.0 * d[2] - d[1]) / 3.0];
            let value = (16.0 * r1[1] - r1[0]) / 15.0;
            return Ok(Some(Derivative {
                value,
                error: (value - r1[1]).abs(),
            }));
        }
        h /= 8.0;
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::super::tests::seyfarth;
    use super::*;
    use crate::stance::{ExactStance, Geyer};

    #[test]
    fn exact_fixed_points_are_fixed_to_1e_9_l0() {
        let exact = ExactStance::default();
        let level = seyfarth(20_000.0);
        let angle = super::super::touchdown_angle(68.0);
        let gaits = fixed_points(&exact, &level, angle, &FixedPointOptions::default()).unwrap();
        assert!(!gaits.is_empty());
        for g in &gaits {
            // Fed back through the map: the residual is recomputed, not the root finder's.
            let next = next_height(&exact, &level, g.apex.height(), angle)
                .unwrap()
                .unwrap();
            assert!((next - g.apex.height()).abs() <= 1e-9, "{g:?}");
            assert_eq!(next - g.apex.height(), g.residual);
        }
        assert!(gaits.iter().any(FixedPoint::is_stable), "{gaits:?}");
    }

    #[test]
    fn refusals_name_the_value() {
        let level = seyfarth(20_000.0);
        let bad = FixedPointOptions {
            scan_points: 1,
            ..Default::default()
        };
        let e = fixed_points(&Geyer::new(), &level, 0.3, &bad).unwrap_err();
        assert!(e.to_string().contains("scan_points = 1"), "{e}");
        let e =
            fixed_points_at_speed(&Geyer::new(), level.params(), 5.0, 0.5, 0.3, &bad).unwrap_err();
        assert!(e.to_string().contains("max_height = 0.5"), "{e}");
    }
}
