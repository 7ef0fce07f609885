//! The neutral touchdown angle: the angle whose stance is symmetric, `θ_lo = −θ_td` (SPEC §4).
//!
//! For `ẋ_a = 0` it is `0` by symmetry. For `ẋ_a > 0` it is the root of
//! $f(\theta) = \theta_{lo}(\theta) + \theta$ nearest the vertical with the toe ahead: the
//! search scans outward from `θ = 0` in steps of [`SCAN_STEP`] until `f` changes sign between
//! two angles at which the stance lifts off, then polishes the bracket with Brent's method.
//! Any [`StanceMap`] can be used: with [`crate::stance::ExactStance`] this is the true neutral
//! angle; with an approximation it is the angle at which *that* map predicts a symmetric
//! stance.
//!
//! [`neutral_angle_seeded`] finds the same root with far fewer evaluations of an expensive map
//! by starting from the neutral angle of a cheap, accurate one (the study seeds the exact map
//! with [`crate::stance::GravityAveraged`]): secant steps from the seed until the sign changes,
//! then Brent's method on that small bracket. Where the seed gives no bracket it falls back to
//! the scan.

use crate::apex_map::apex_return_map;
use crate::error::SlipError;
use crate::flight::touchdown_height;
use crate::math::brent::brent;
use crate::model::{ApexState, SlipParams};
use crate::stance::StanceMap;

/// Step of the outward scan (rad): fine enough not to step over a pair of roots on the
/// paper's grid, coarse enough to bracket in a few dozen evaluations.
pub const SCAN_STEP: f64 = 0.02;
/// The scan stops this far from the horizontal (rad).
const SCAN_MARGIN: f64 = 0.02;
/// Root tolerance in angle (rad); the exact map's own error adds about `1e-12`.
const ANGLE_TOLERANCE: f64 = 1e-13;

/// First step from the seed (rad): about the seed map's error in the neutral angle.
const SEED_STEP: f64 = 1e-3;
/// Secant steps from the seed before falling back to the scan.
const SEED_TRIES: usize = 8;

/// The result of a neutral-angle search.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Neutral {
    /// The neutral angle (rad).
    Angle(f64),
    /// No neutral angle exists in `[0, π/2)`; the text says why.
    None(String),
}

impl Neutral {
    /// The angle, if one was found.
    pub fn angle(&self) -> Option<f64> {
        match self {
            Neutral::Angle(a) => Some(*a),
            Neutral::None(_) => None,
        }
    }
}

/// `θ_lo(θ) + θ`, or `None` when the stance does not lift off.
fn symmetry_defect<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    angle: f64,
) -> Result<Option<f64>, SlipError> {
    let step = apex_return_map(map, params, apex, angle)?;
    Ok(step.stance.liftoff().map(|lo| lo.angle + angle))
}

/// The range of touchdown angles searched, from the first at which the body touches down;
/// `None` when it touches down at none.
fn search_range(params: &SlipParams, apex: &ApexState) -> Result<Option<(f64, f64)>, SlipError> {
    let last = std::f64::consts::FRAC_PI_2 - SCAN_MARGIN;
    Ok(first_touchdown_angle(params, apex, last)?.map(|first| (first, last)))
}

/// Brent's method on the bracket `lo < hi` with `f(lo) < 0 < f(hi)`; `None` inside it means the
/// stance does not lift off there.
fn polish<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
) -> Neutral {
    let mut undefined_at = None;
    let root = brent(
        |x| match symmetry_defect(map, params, apex, x) {
            Ok(Some(v)) => v,
            _ => {
                undefined_at = Some(x);
                f64::NAN
            }
        },
        (a, fa),
        (b, fb),
        ANGLE_TOLERANCE,
        200,
    );
    match (root, undefined_at) {
        (Ok(root), None) => Neutral::Angle(root),
        (_, at) => Neutral::None(format!(
            "θ_lo + θ_td changes sign in [{a}, {b}] rad but the stance does not lift off at {} \
             rad inside it",
            at.unwrap_or(a)
        )),
    }
}

/// The neutral touchdown angle of `map`, searched from the neutral angle of `seed`, a cheaper
/// map that approximates it well (see the module documentation). Falls back to
/// [`neutral_angle`] when the seed has no neutral angle or gives no bracket.
///
/// The root is the same as [`neutral_angle`]'s to within the root tolerance and the map's own
/// error (about `1e-12` rad for the exact map) wherever the two maps' roots lie in the same
/// scan interval, which a test checks over the paper's grid.
pub fn neutral_angle_seeded<M, S>(
    map: &M,
    seed: &S,
    params: &SlipParams,
    apex: &ApexState,
) -> Result<Neutral, SlipError>
where
    M: StanceMap + ?Sized,
    S: StanceMap + ?Sized,
{
    if apex.speed() == 0.0 {
        return Ok(Neutral::Angle(0.0));
    }
    let Some((first, last)) = search_range(params, apex)? else {
        return neutral_angle(map, params, apex);
    };
    let inside = |x: f64| (first..=last).contains(&x);
    let start = match neutral_angle(seed, params, apex) {
        Ok(Neutral::Angle(s)) if inside(s) => s,
        _ => return neutral_angle(map, params, apex),
    };
    let Some(f0) = symmetry_defect(map, params, apex, start)? else {
        return neutral_angle(map, params, apex);
    };
    if f0 == 0.0 {
        return Ok(Neutral::Angle(start));
    }
    // f rises through the root: it lies above the seed where f < 0.
    let (mut x0, mut f0) = (start, f0);
    let mut x1 = start + SEED_STEP.copysign(-f0);
    for _ in 0..SEED_TRIES {
        if !inside(x1) {
            break;
        }
        let Some(f1) = symmetry_defect(map, params, apex, x1)? else {
            break;
        };
        if f1 == 0.0 {
            return Ok(Neutral::Angle(x1));
        }
        if f1.signum() != f0.signum() {
            let (lo, hi) = if x0 < x1 {
                ((x0, f0), (x1, f1))
            } else {
                ((x1, f1), (x0, f0))
            };
            if lo.1 < 0.0 {
                if let found @ Neutral::Angle(_) = polish(map, params, apex, lo, hi) {
                    return Ok(found);
                }
            }
            break; // a root where f falls (not the neutral angle), or no liftoff near it
        }
        // Past the secant's root by half a step again, to bracket it; never farther than a
        // scan step, and always onward.
        let secant = -f1 * (x1 - x0) / (f1 - f0);
        let step = if secant.is_finite() && secant.signum() == (x1 - x0).signum() {
            1.5 * secant
        } else {
            2.0 * (x1 - x0)
        };
        (x0, f0) = (x1, f1);
        x1 += step.clamp(-SCAN_STEP, SCAN_STEP);
    }
    neutral_angle(map, params, apex)
}

/// The smallest angle in `[0, last]` at which the body touches down from `apex`
/// (`y_a > l0 cos θ`), or `None` when it touches down at none.
fn first_touchdown_angle(
    params: &SlipParams,
    apex: &ApexState,
    last: f64,
) -> Result<Option<f64>, SlipError> {
    let l0 = params.leg_length();
    let height = apex.height();
    let mut angle = if height > l0 {
        0.0
    } else {
        (height / l0).acos()
    };
    // acos rounds, and near the vertical cos θ rounds to 1: step out until the apex is above
    // the touchdown height, doubling the step from 1e-12 rad.
    let mut step = 1e-12;
    while angle <= last && !(height > touchdown_height(params, angle)?) {
        angle += step;
        step *= 2.0;
    }
    Ok((angle <= last).then_some(angle))
}

/// The neutral touchdown angle of `map` for `apex` and the stiffness in `params`.
///
/// Errors only on invalid input or a numerical failure of the map.
pub fn neutral_angle<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
) -> Result<Neutral, SlipError> {
    if apex.speed() == 0.0 {
        return Ok(Neutral::Angle(0.0));
    }
    let Some((first, last)) = search_range(params, apex)? else {
        return Ok(Neutral::None(format!(
            "the apex height {} m is too low to touch down with the leg less than {} rad \
             from the vertical",
            apex.height(),
            std::f64::consts::FRAC_PI_2 - SCAN_MARGIN
        )));
    };
    let mut previous: Option<(f64, f64)> = None;
    let mut lifted_off = false;
    let mut k = 0;
    loop {
        let angle = first + SCAN_STEP * k as f64;
        if angle > last {
            break;
        }
        k += 1;
        let Some(f) = symmetry_defect(map, params, apex, angle)? else {
            previous = None;
            continue;
        };
        lifted_off = true;
        if f == 0.0 {
            return Ok(Neutral::Angle(angle));
        }
        if let Some((a, fa)) = previous {
            if fa < 0.0 && f > 0.0 {
                return Ok(polish(map, params, apex, (a, fa), (angle, f)));
            }
        }
        previous = Some((angle, f));
    }
    Ok(Neutral::None(if lifted_off {
        format!(
            "θ_lo + θ_td never changes sign from negative to positive for θ_td in [{first}, \
             {last}] rad"
        )
    } else {
        format!("the stance never lifts off for θ_td in [{first}, {last}] rad")
    }))
}
