//! Multi-step simulation: strides of the apex return map from an apex, with a fixed or
//! per-stride touchdown angle and stiffness, stopping at the first step that does not reach a
//! next apex.

use crate::apex_map::{apex_return_map, Step};
use crate::error::SlipError;
use crate::flight::ballistic;
use crate::model::{ApexState, CartesianState, Outcome, SlipParams};
use crate::stance::{stance_path, StanceMap};

/// Controls of one stride.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Controls {
    /// Touchdown angle `θ_td` (rad).
    pub touchdown_angle: f64,
    /// Leg stiffness `k` (N/m).
    pub stiffness: f64,
}

impl Controls {
    /// The controls of consecutive strides: the `i`-th touchdown angle with the `i`-th
    /// stiffness (as many strides as the shorter list has values).
    pub fn per_stride(touchdown_angles: &[f64], stiffnesses: &[f64]) -> Vec<Controls> {
        touchdown_angles
            .iter()
            .zip(stiffnesses)
            .map(|(&touchdown_angle, &stiffness)| Controls {
                touchdown_angle,
                stiffness,
            })
            .collect()
    }
}

/// An apex reached in the simulation, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorldApex {
    /// Time since the first apex (s).
    pub t: f64,
    /// Horizontal position, the first apex at `x = 0` (m).
    pub x: f64,
    /// The apex state.
    pub apex: ApexState,
}

/// One stride: its starting apex, its controls and the step that followed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stride {
    /// The apex the stride starts from.
    pub start: WorldApex,
    /// Its controls.
    pub controls: Controls,
    /// The step.
    pub step: Step,
}

/// Flight or stance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Ballistic flight.
    Flight,
    /// Stance on the leg.
    Stance,
}

/// A sampled state of the trajectory, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrajectoryPoint {
    /// Stride index.
    pub stride: usize,
    /// Phase.
    pub phase: Phase,
    /// Time since the first apex (s).
    pub t: f64,
    /// Body state.
    pub body: CartesianState,
    /// Toe position in stance.
    pub toe_x: Option<f64>,
}

impl TrajectoryPoint {
    /// The leg in stance: its length `r` (m) and angle `θ` (rad, from the vertical, positive
    /// with the toe ahead), from the toe to the body; `None` in flight, where the model has
    /// no leg state (the massless leg is only placed at its touchdown angle).
    pub fn leg(&self) -> Option<(f64, f64)> {
        let toe_x = self.toe_x?;
        let (dx, y) = (toe_x - self.body.x, self.body.y);
        Some((dx.hypot(y), dx.atan2(y)))
    }
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The strides taken; the last one is the first whose outcome is not `Ok`, if any.
    pub strides: Vec<Stride>,
    /// The apex after the last stride, when that stride was `Ok`.
    pub final_apex: Option<WorldApex>,
    /// Sampled trajectory, when asked for.
    pub trajectory: Vec<TrajectoryPoint>,
    /// Why a later stride could not start (its apex is too low for its touchdown angle).
    pub stop_reason: Option<String>,
}

impl Simulation {
    /// The outcome that ended the simulation (`Ok` when every stride succeeded).
    pub fn outcome(&self) -> Outcome {
        self.strides.last().map_or(Outcome::Ok, |s| s.step.outcome)
    }
}

/// Runs `controls.len()` strides of `map` from `apex`, stopping at the first stride that is
/// not `Ok`, or before a stride whose apex is too low for its touchdown angle
/// ([`Simulation::stop_reason`]). With `sample_dt`, the trajectory is sampled every `sample_dt` seconds in flight
/// and along the map's predicted stance path (maps without a path contribute only flight).
pub fn simulate<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    controls: &[Controls],
    sample_dt: Option<f64>,
) -> Result<Simulation, SlipError> {
    if let Some(dt) = sample_dt {
        crate::error::positive("sample_dt", dt)?;
    }
    let mut sim = Simulation {
        strides: Vec::with_capacity(controls.len()),
        final_apex: None,
        trajectory: Vec::new(),
        stop_reason: None,
    };
    let mut current = WorldApex {
        t: 0.0,
        x: 0.0,
        apex: *apex,
    };
    for (index, c) in controls.iter().enumerate() {
        let p = params.with_stiffness(c.stiffness)?;
        let step = match apex_return_map(map, &p, &current.apex, c.touchdown_angle) {
            Ok(step) => step,
            // A reached apex below the next touchdown height is a physical end, not bad input.
            Err(
                e @ SlipError::InvalidValue {
                    name: "apex_height",
                    ..
                },
            ) if index > 0 => {
                sim.stop_reason = Some(format!("stride {index}: {e}"));
                sim.final_apex = Some(current);
                return Ok(sim);
            }
            Err(e) => return Err(e),
        };
        if let Some(dt) = sample_dt {
            sample_stride(map, &p, index, &current, &step, dt, &mut sim.trajectory)?;
        }
        sim.strides.push(Stride {
            start: current,
            controls: *c,
            step,
        });
        let (Outcome::Ok, Some(next), Some(t_stance)) =
            (step.outcome, step.next_apex, step.stance.stance_time())
        else {
            return Ok(sim);
        };
        // A next apex that runs backwards (ẋ < 0) is not an apex the model steps from: the
        // run ends there, with that step recorded.
        let Ok(apex) = ApexState::new(next.height, next.speed) else {
            return Ok(sim);
        };
        let vy_lo = step.liftoff_velocity.map_or(0.0, |v| v.1);
        current = WorldApex {
            t: current.t + step.touchdown.fall_time + t_stance + vy_lo / p.gravity(),
            x: current.x + next.x,
            apex,
        };
    }
    sim.final_apex = Some(current);
    Ok(sim)
}

fn sample_stride<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    stride: usize,
    start: &WorldApex,
    step: &Step,
    dt: f64,
    out: &mut Vec<TrajectoryPoint>,
) -> Result<(), SlipError> {
    let g = params.gravity();
    let apex_state = CartesianState {
        x: start.x,
        y: start.apex.height(),
        vx: start.apex.speed(),
        vy: 0.0,
    };
    let flight = |from: &CartesianState, t0: f64, duration: f64, out: &mut Vec<_>| {
        let n = (duration / dt).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = duration * i as f64 / n as f64;
            out.push(TrajectoryPoint {
                stride,
                phase: Phase::Flight,
                t: t0 + t,
                body: ballistic(from, g, t),
                toe_x: None,
            });
        }
    };
    let fall = step.touchdown.fall_time;
    flight(&apex_state, start.t, fall, out);
    let (Some(t_stance), Some(liftoff)) = (step.stance.stance_time(), step.stance.liftoff()) else {
        return Ok(());
    };
    let toe_x = start.x + step.touchdown.toe_x;
    let samples = (t_stance / dt).ceil().max(1.0) as usize + 1;
    if let Some(path) = stance_path(map, params, &step.touchdown.state, samples)? {
        for (t, s) in path {
            let mut body = s.to_cartesian();
            body.x += toe_x;
            out.push(TrajectoryPoint {
                stride,
                phase: Phase::Stance,
                t: start.t + fall + t,
                body,
                toe_x: Some(toe_x),
            });
        }
    }
    if step.outcome == Outcome::Ok {
        let mut lo = liftoff.to_cartesian();
        lo.x += toe_x;
        flight(&lo, start.t + fall + t_stance, lo.vy / g, out);
    }
    Ok(())
}
