//! The apex return map: apex `(y_a, ẋ_a)` and controls `(θ_td, k)` → next apex, through any
//! [`StanceMap`].
//!
//! Flight is closed form ([`crate::flight`]) and shared by every map, so two maps differ only
//! in their stance.

use crate::error::SlipError;
use crate::flight::{apex_to_touchdown, ascent, Touchdown};
use crate::model::{ApexState, Outcome, SlipParams};
use crate::stance::{stance, stances, StanceMap, StanceResult};

/// The apex after a step, with the previous apex at `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct NextApex {
    /// Horizontal distance from the previous apex, `x_a'` (m).
    pub x: f64,
    /// Apex height `y_a'` (m).
    pub height: f64,
    /// Horizontal speed `ẋ_a'` (m/s); negative when the step [`Outcome::Reverses`].
    pub speed: f64,
}

/// Percentage error of `approx` against `truth`, `100 ‖truth − approx‖ / ‖truth‖`: the
/// measure of the paper's Sec. IV-B, applied to the next apex position ([`apex_error`],
/// PE_ap) and to the liftoff velocity ([`Step::liftoff_velocity`], PE_lov).
#[inline]
pub fn percentage_error(truth: (f64, f64), approx: (f64, f64)) -> f64 {
    100.0 * (truth.0 - approx.0).hypot(truth.1 - approx.1) / truth.0.hypot(truth.1)
}

/// PE_ap: the percentage error of the next apex position `(x_a', y_a')`.
#[inline]
pub fn apex_error(truth: &NextApex, approx: &NextApex) -> f64 {
    percentage_error((truth.x, truth.height), (approx.x, approx.height))
}

/// One step of the apex return map.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Step {
    /// The outcome of the step (that of the stance).
    pub outcome: Outcome,
    /// The touchdown reached from the apex.
    pub touchdown: Touchdown,
    /// The stance map's prediction.
    pub stance: StanceResult,
    /// Cartesian body velocity at liftoff `(ẋ_lo, ẏ_lo)`, when the leg lifts off.
    pub liftoff_velocity: Option<(f64, f64)>,
    /// The next apex, when the body lifts off rising (`Ok`, or `Reverses` with a negative
    /// speed).
    pub next_apex: Option<NextApex>,
}

/// One step: falls from `apex` to touchdown at `touchdown_angle`, runs the stance through
/// `map` with the leg stiffness of `params`, and rises to the next apex.
///
/// Errors only on invalid input (see [`apex_to_touchdown`] and [`stance`]) or a numerical
/// failure of the map; physical outcomes are in [`Step::outcome`].
#[inline]
pub fn apex_return_map<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    touchdown_angle: f64,
) -> Result<Step, SlipError> {
    let touchdown = apex_to_touchdown(params, apex, touchdown_angle)?;
    return_map_from_touchdown(map, params, touchdown)
}

/// [`apex_return_map`] after its flight: the stance of `map` from `touchdown` (as
/// [`apex_to_touchdown`] gives it) and the rise to the next apex. Maps compared on one
/// condition share the touchdown.
#[inline]
pub fn return_map_from_touchdown<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    touchdown: Touchdown,
) -> Result<Step, SlipError> {
    let result = stance(map, params, &touchdown.state)?;
    step(params, touchdown, result)
}

/// [`apex_return_map`] on every `(params, apex, touchdown_angle)` of `steps`, in order: the
/// same results, with the stances computed together ([`crate::stance::stances`]; the exact
/// map integrates them in lockstep).
pub fn apex_return_maps<M: StanceMap + ?Sized>(
    map: &M,
    steps: &[(SlipParams, ApexState, f64)],
) -> Vec<Result<Step, SlipError>> {
    let touchdowns: Vec<Result<Touchdown, SlipError>> = steps
        .iter()
        .map(|(params, apex, angle)| apex_to_touchdown(params, apex, *angle))
        .collect();
    let mut pending: Vec<(SlipParams, crate::model::PolarState)> = Vec::with_capacity(steps.len());
    pending.extend(
        steps
            .iter()
            .zip(&touchdowns)
            .filter_map(|((params, ..), td)| td.as_ref().ok().map(|td| (*params, td.state))),
    );
    let mut results = stances(map, &pending).into_iter();
    steps
        .iter()
        .zip(touchdowns)
        .map(|((params, ..), touchdown)| {
            let touchdown = touchdown?;
            let result = results.next().expect("one stance per touchdown")?;
            step(params, touchdown, result)
        })
        .collect()
}

/// The step from its touchdown and the stance map's `result`.
#[inline]
fn step(
    params: &SlipParams,
    touchdown: Touchdown,
    result: StanceResult,
) -> Result<Step, SlipError> {
    let liftoff = result.liftoff_cartesian();
    let liftoff_velocity = liftoff.map(|c| (c.vx, c.vy));
    let next_apex = match (result.outcome(), liftoff) {
        (outcome, Some(c)) if outcome.reaches_apex() => ascent(params, &c).map(|ascent| NextApex {
            // The body at liftoff is −l0 sin θ_lo ahead of the toe.
            x: touchdown.toe_x + c.x + ascent.distance,
            height: ascent.height,
            speed: ascent.speed,
        }),
        _ => None,
    };
    if next_apex.is_some_and(|a| !(a.x.is_finite() && a.height.is_finite() && a.speed.is_finite()))
    {
        return Err(SlipError::Overflow {
            quantity: "the next apex",
        });
    }
    Ok(Step {
        outcome: result.outcome(),
        touchdown,
        stance: result,
        liftoff_velocity,
        next_apex,
    })
}
