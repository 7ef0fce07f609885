//! One stride through every map, for the `stride_example` figure: the true stance and each
//! method's prediction from the same non-symmetric touchdown.

use serde::{Deserialize, Serialize};

use super::study::Study;
use crate::apex_map::apex_return_map;
use crate::error::SlipError;
use crate::flight::ballistic;
use crate::model::{ApexState, CartesianState, Outcome};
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
}

/// The stride of the example, through the truth and every method.
#[derive(Debug, Clone, PartialEq)]
pub struct StrideExample {
    /// The condition.
    pub condition: ExampleCondition,
    /// True neutral angle (rad).
    pub neutral_angle: f64,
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
    /// Each method's stride, in the study's order.
    pub methods: Vec<Curve>,
}

/// Samples along the stance and each flight.
const SAMPLES: usize = 80;

fn flight_path(from: &CartesianState, g: f64, duration: f64) -> Path {
    (0..=SAMPLES)
        .map(|i| {
            let s = ballistic(from, g, duration * i as f64 / SAMPLES as f64);
            (s.x, s.y)
        })
        .collect()
}

fn curve<M: StanceMap + ?Sized>(
    key: &str,
    map: &M,
    study: &Study,
    apex: &ApexState,
    stiffness: f64,
    angle: f64,
) -> Result<Curve, SlipError> {
    let params = crate::SlipParams::builder(stiffness)
        .mass(study.mass)
        .leg_length(study.leg_length)
        .gravity(study.gravity)
        .build()?;
    let step = apex_return_map(map, &params, apex, angle)?;
    let toe = step.touchdown.toe_x;
    let world = |c: CartesianState| CartesianState { x: c.x + toe, ..c };
    let stance = stance_path(map, &params, &step.touchdown.state, SAMPLES)?
        .unwrap_or_default()
        .iter()
        .map(|(_, s)| {
            let c = world(s.to_cartesian());
            (c.x, c.y)
        })
        .collect();
    let lo = step.stance.liftoff().map(|lo| world(lo.to_cartesian()));
    let flight = match (lo, step.outcome) {
        (Some(lo), outcome) if outcome.reaches_apex() => {
            flight_path(&lo, study.gravity, lo.vy / study.gravity)
        }
        _ => Vec::new(),
    };
    Ok(Curve {
        key: key.to_string(),
        outcome: step.outcome,
        stance,
        liftoff: lo.map(|c| (c.x, c.y)),
        flight,
        next_apex: step.next_apex.map(|a| (a.x, a.height)),
    })
}

impl Study {
    /// The example stride: `Ok(None)` when the condition has no true neutral angle.
    pub fn stride_example(
        &self,
        condition: &ExampleCondition,
    ) -> Result<Option<StrideExample>, SlipError> {
        let apex = ApexState::new(condition.apex_height, condition.apex_speed)?;
        let params = crate::SlipParams::builder(condition.stiffness)
            .mass(self.mass)
            .leg_length(self.leg_length)
            .gravity(self.gravity)
            .build()?;
        let Some(neutral) = neutral_angle(&*self.truth, &params, &apex)?.angle() else {
            return Ok(None);
        };
        let angle = neutral + condition.relative_angle;
        let td = crate::flight::apex_to_touchdown(&params, &apex, angle)?;
        let start = CartesianState {
            x: 0.0,
            y: apex.height(),
            vx: apex.speed(),
            vy: 0.0,
        };
        let truth = curve(
            "exact",
            &*self.truth,
            self,
            &apex,
            condition.stiffness,
            angle,
        )?;
        let methods = self
            .methods
            .iter()
            .map(|m| curve(&m.key, &*m.map, self, &apex, condition.stiffness, angle))
            .collect::<Result<_, _>>()?;
        let touch = ballistic(&start, self.gravity, td.fall_time);
        Ok(Some(StrideExample {
            condition: *condition,
            neutral_angle: neutral,
            touchdown_angle: angle,
            leg_length: self.leg_length,
            toe_x: td.toe_x,
            approach: flight_path(&start, self.gravity, td.fall_time),
            touchdown: (touch.x, touch.y),
            truth,
            methods,
        }))
    }
}
