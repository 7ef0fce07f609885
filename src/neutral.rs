//! The neutral touchdown angle: the angle whose stance is symmetric, `θ_lo = −θ_td` (SPEC §4).
//!
//! For `ẋ_a = 0` it is `0` by symmetry. For `ẋ_a > 0` it is the root of
//! $f(\theta) = \theta_{lo}(\theta) + \theta$ nearest the vertical with the toe ahead: the
//! search scans outward from `θ = 0` in steps of [`SCAN_STEP`] until `f` changes sign between
//! two angles at which the stance lifts off, then polishes the bracket with Brent's method.
//! Any [`StanceMap`] can be used: with [`crate::stance::ExactStance`] this is the true neutral
//! angle; with an approximation it is the angle at which *that* map predicts a symmetric
//! stance.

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
    let last = std::f64::consts::FRAC_PI_2 - SCAN_MARGIN;
    let Some(first) = first_touchdown_angle(params, apex, last)? else {
        return Ok(Neutral::None(format!(
            "the apex height {} m is too low to touch down with the leg less than {last} rad \
             from the vertical",
            apex.height()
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
                    (angle, f),
                    ANGLE_TOLERANCE,
                    200,
                );
                return Ok(match (root, undefined_at) {
                    (Ok(root), None) => Neutral::Angle(root),
                    (_, at) => Neutral::None(format!(
                        "θ_lo + θ_td changes sign in [{a}, {angle}] rad but the stance does not \
                         lift off at {} rad inside it",
                        at.unwrap_or(a)
                    )),
                });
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
