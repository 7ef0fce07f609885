//! One stride through every map, for the `stride_example` figure: the true stance and each
//! method's prediction from the same non-symmetric touchdown.

use serde::{Deserialize, Serialize};

use super::study::Study;
use crate::apex_map::{apex_return_map, Step};
use crate::error::SlipError;
use crate::flight::ballistic;
use crate::model::{ApexState, CartesianState, Outcome, SlipParams};
use crate::neutral::neutral_angle;
use crate::stance::{stance_path, StanceMap};

/// Points of a path in the world frame `(x, y)` (m), the apex at `x = 0`.
pub type Path = Vec<(f64, f64)>;

/// Which stride the example shows (every key optional, defaults below).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExampleCondition {
    /// `y_a` (m).
    pub apex_height: f64,
    /// `ẋ_a` (m/s).
    pub apex_speed: f64,
    /// `k` (N/m).
    pub stiffness: f64,
    /// `θ_rel` (rad).
    pub relative_angle: f64,
}

impl Default for ExampleCondition {
    /// A moderate running stride with the leg 0.2 rad ahead of neutral.
    fn default() -> Self {
        ExampleCondition {
            apex_height: 1.2,
            apex_speed: 4.0,
            stiffness: 500.0,
            relative_angle: 0.2,
        }
    }
}

/// One map's prediction of the stride.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Method key (`exact` for the truth).
    pub key: String,
    /// Outcome of the step.
    pub outcome: Outcome,
    /// Body path in stance (empty for maps that predict only the liftoff state).
    pub stance: Path,
    /// Body position at liftoff.
    pub liftoff: Option<(f64, f64)>,
    /// Ballistic path from liftoff to the next apex.
    pub flight: Path,
    /// The next apex `(x_a', y_a')`.
    pub next_apex: Option<(f64, f64)>,
    /// The map's step (liftoff state, next apex speed, stance time …), toe at `toe_x`.
    pub step: Step,
}

/// One stride from an apex at a given touchdown angle, through the truth and other maps.
#[derive(Debug, Clone, PartialEq)]
pub struct StridePaths {
    /// `θ_td` (rad).
    pub touchdown_angle: f64,
    /// Rest leg length (m).
    pub leg_length: f64,
    /// Toe position (m).
    pub toe_x: f64,
    /// Flight from the apex to touchdown.
    pub approach: Path,
    /// Body position at touchdown.
    pub touchdown: (f64, f64),
    /// The exact stride.
    pub truth: Curve,
    /// Each other map's stride, in the order given.
    pub methods: Vec<Curve>,
}

/// The stride of the example, through the truth and every method.
#[derive(Debug, Clone, PartialEq)]
pub struct StrideExample {
    /// The condition.
    pub condition: ExampleCondition,
    /// True neutral angle (rad).
    pub neutral_angle: f64,
    /// The stride, the methods in the study's order.
    pub stride: StridePaths,
}

/// Points per stance and flight path of the study's example.
const SAMPLES: usize = 80;

/// `samples + 1` points of the ballistic flight from `from` over `duration`.
fn flight_path(from: &CartesianState, g: f64, duration: f64, samples: usize) -> Path {
    (0..=samples)
        .map(|i| {
            let s = ballistic(from, g, duration * i as f64 / samples as f64);
            (s.x, s.y)
        })
        .collect()
}

fn curve<M: StanceMap + ?Sized>(
    key: &str,
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    angle: f64,
    samples: usize,
) -> Result<Curve, SlipError> {
    let step = apex_return_map(map, params, apex, angle)?;
    let toe = step.touchdown.toe_x;
    let world = |c: CartesianState| CartesianState { x: c.x + toe, ..c };
    let stance = stance_path(map, params, &step.touchdown.state, samples)?
        .unwrap_or_default()
        .iter()
        .map(|(_, s)| {
            let c = world(s.to_cartesian());
            (c.x, c.y)
        })
        .collect();
    let lo = step.stance.liftoff().map(|lo| world(lo.to_cartesian()));
    let g = params.gravity();
    let flight = match (lo, step.outcome) {
        (Some(lo), outcome) if outcome.reaches_apex() => flight_path(&lo, g, lo.vy / g, samples),
        _ => Vec::new(),
    };
    Ok(Curve {
        key: key.to_string(),
        outcome: step.outcome,
        stance,
        liftoff: lo.map(|c| (c.x, c.y)),
        flight,
        next_apex: step.next_apex.map(|a| (a.x, a.height)),
        step,
    })
}

/// The stride from `apex` with the leg at `touchdown_angle`, through `truth` and each of
/// `methods` (key, map), with about `samples` points per stance and flight path.
///
/// Errors on invalid input (as [`apex_return_map`]) and when `samples < 2`.
pub fn stride_paths(
    truth: &dyn StanceMap,
    methods: &[(&str, &dyn StanceMap)],
    params: &SlipParams,
    apex: &ApexState,
    touchdown_angle: f64,
    samples: usize,
) -> Result<StridePaths, SlipError> {
    if samples < 2 {
        return Err(SlipError::invalid(
            "samples",
            samples as f64,
            "must be at least 2",
        ));
    }
    let td = crate::flight::apex_to_touchdown(params, apex, touchdown_angle)?;
    let start = CartesianState {
        x: 0.0,
        y: apex.height(),
        vx: apex.speed(),
        vy: 0.0,
    };
    let truth = curve("exact", truth, params, apex, touchdown_angle, samples)?;
    let methods = methods
        .iter()
        .map(|(key, map)| curve(key, *map, params, apex, touchdown_angle, samples))
        .collect::<Result<_, _>>()?;
    let touch = ballistic(&start, params.gravity(), td.fall_time);
    Ok(StridePaths {
        touchdown_angle,
        leg_length: params.leg_length(),
        toe_x: td.toe_x,
        approach: flight_path(&start, params.gravity(), td.fall_time, samples),
        touchdown: (touch.x, touch.y),
        truth,
        methods,
    })
}

impl Study {
    /// The example stride: `Ok(None)` when the condition has no true neutral angle.
    pub fn stride_example(
        &self,
        condition: &ExampleCondition,
    ) -> Result<Option<StrideExample>, SlipError> {
        let apex = ApexState::new(condition.apex_height, condition.apex_speed)?;
        let params = self.params(condition.stiffness, self.grid.damping_ratio.min)?;
        let Some(neutral) = neutral_angle(&*self.truth, &params, &apex)?.angle() else {
            return Ok(None);
        };
        let methods: Vec<(&str, &dyn StanceMap)> = self
            .methods
            .iter()
            .map(|m| (m.key.as_str(), &*m.map))
            .collect();
        let angle = neutral + condition.relative_angle;
        Ok(Some(StrideExample {
            condition: *condition,
            neutral_angle: neutral,
            stride: stride_paths(&*self.truth, &methods, &params, &apex, angle, SAMPLES)?,
        }))
    }
}
