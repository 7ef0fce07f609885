//! Multi-step simulation: strides of the apex return map from an apex, with a fixed or
//! per-stride touchdown angle, stiffness and energy input, stopping at the first stride that is not `ok`
//! (a fall, a backward bounce, …) with that stride's outcome.

use crate::apex_map::{apex_return_map, Step};
use crate::error::SlipError;
use crate::flight::{ballistic, touchdown_height};
use crate::model::{ApexState, CartesianState, Outcome, SlipParams};
use crate::stance::{stance_path, StanceMap};

/// Controls of one stride.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Controls {
    /// Touchdown angle `θ_td` (rad).
    pub touchdown_angle: f64,
    /// Leg stiffness `k` (N/m) of this stride; `None` keeps the stiffness of the
    /// [`SlipParams`] given to [`simulate`]. This is the only rule: a stride runs with its own
    /// stiffness when it names one and with the body's otherwise.
    pub stiffness: Option<f64>,
    /// Energy input `ΔE` (J) of this stride's stance (SPEC §7), by the same rule: `None`
    /// keeps the energy input of the [`SlipParams`] given to [`simulate`].
    #[serde(skip_serializing_if = "no_energy_input")]
    pub energy_input: Option<f64>,
}

// A run without energy input serializes its controls as before energy inputs existed.
fn no_energy_input(energy_input: &Option<f64>) -> bool {
    energy_input.is_none_or(|e| e == 0.0)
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
                stiffness: Some(stiffness),
                energy_input: None,
            })
            .collect()
    }

    /// The same controls with the `i`-th energy input for the `i`-th stride (as many strides
    /// as the shorter list has values).
    pub fn with_energy_inputs(controls: &[Controls], energy_inputs: &[f64]) -> Vec<Controls> {
        controls
            .iter()
            .zip(energy_inputs)
            .map(|(c, &e)| Controls {
                energy_input: Some(e),
                ..*c
            })
            .collect()
    }
}

/// An apex in world coordinates: of a simulation over flat ground or of a stride over a
/// [`crate::terrain::Terrain`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WorldApex {
    /// Time since the first apex (s).
    pub t: f64,
    /// Horizontal position (m); a simulation puts its first apex at `x = 0`.
    pub x: f64,
    /// Absolute height `Y` (m), in the frame of the ground levels: over flat ground, the apex
    /// height.
    pub height: f64,
    /// Horizontal speed (m/s); negative only for the apex after a stride that
    /// [`Outcome::Reverses`], which ends a simulation.
    pub speed: f64,
}

/// One stride: its starting apex, its controls and what happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stride {
    /// The apex the stride starts from.
    pub start: WorldApex,
    /// Its controls, with the stiffness actually used.
    pub controls: Controls,
    /// The outcome of the stride.
    pub outcome: Outcome,
    /// The step, or `None` when the starting apex is not above the touchdown height
    /// `l0 cos θ_td`: the leg cannot reach its touchdown angle before the ground, and the
    /// stride's outcome is [`Outcome::Falls`].
    pub step: Option<Step>,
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
    /// The apex after the last stride, when that stride reached one (`Ok`, or `Reverses`
    /// with a negative speed).
    pub final_apex: Option<WorldApex>,
    /// Sampled trajectory, when asked for.
    pub trajectory: Vec<TrajectoryPoint>,
}

impl Simulation {
    /// The outcome that ended the simulation: that of the last stride (`Ok` when every
    /// stride succeeded, or when there were no strides).
    pub fn outcome(&self) -> Outcome {
        self.strides.last().map_or(Outcome::Ok, |s| s.outcome)
    }
}

/// Runs `controls.len()` strides of `map` from `apex`, stopping after the first stride that
/// is not `Ok`. Each stride uses its own [`Controls::stiffness`] and
/// [`Controls::energy_input`] when it names them, and those of `params` otherwise.
///
/// A later stride whose starting apex is not above its touchdown height `l0 cos θ_td` is a
/// fall ([`Stride::step`] is `None`); for the first stride that is invalid input, as in
/// [`apex_return_map`]. With `sample_dt`, the trajectory is sampled every `sample_dt` seconds
/// in flight and along the map's predicted stance path (maps without a path contribute only
/// flight).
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
    };
    let mut start = *apex;
    let mut current = WorldApex {
        t: 0.0,
        x: 0.0,
        height: apex.height(),
        speed: apex.speed(),
    };
    for (index, c) in controls.iter().enumerate() {
        let p = match c.stiffness {
            Some(k) => params.with_stiffness(k)?,
            None => *params,
        };
        let p = match c.energy_input {
            Some(e) => p.with_energy_input(e)?,
            None => p,
        };
        let controls = Controls {
            touchdown_angle: c.touchdown_angle,
            stiffness: Some(p.stiffness()),
            energy_input: Some(p.energy_input()),
        };
        let too_low = index > 0 && !(start.height() > touchdown_height(&p, c.touchdown_angle)?);
        if too_low {
            sim.strides.push(Stride {
                start: current,
                controls,
                outcome: Outcome::Falls,
                step: None,
            });
            return Ok(sim);
        }
        let step = apex_return_map(map, &p, &start, c.touchdown_angle)?;
        if let Some(dt) = sample_dt {
            sample_stride(map, &p, index, &current, &step, dt, &mut sim.trajectory)?;
        }
        sim.strides.push(Stride {
            start: current,
            controls,
            outcome: step.outcome,
            step: Some(step),
        });
        let (Some(next), Some(t_stance)) = (step.next_apex, step.stance.stance_time()) else {
            return Ok(sim);
        };
        let vy_lo = step.liftoff_velocity.map_or(0.0, |v| v.1);
        current = WorldApex {
            t: current.t + step.touchdown.fall_time + t_stance + vy_lo / p.gravity(),
            x: current.x + next.x,
            height: next.height,
            speed: next.speed,
        };
        if step.outcome != Outcome::Ok {
            sim.final_apex = Some(current);
            return Ok(sim);
        }
        start = ApexState::new(next.height, next.speed)?;
    }
    sim.final_apex = Some(current);
    Ok(sim)
}

/// Samples one stride's flight and stance (along the map's path) into `out`.
pub(crate) fn sample_stride<M: StanceMap + ?Sized>(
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
        y: start.height,
        vx: start.speed,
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
    if step.outcome.reaches_apex() {
        let mut lo = liftoff.to_cartesian();
        lo.x += toe_x;
        flight(&lo, start.t + fall + t_stance, lo.vy / g, out);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stance::ExactStance;

    fn run(apex: (f64, f64), angle: f64, stiffness: Option<f64>, strides: usize) -> Simulation {
        let params = SlipParams::paper(500.0).unwrap();
        let apex = ApexState::new(apex.0, apex.1).unwrap();
        let controls = vec![
            Controls {
                touchdown_angle: angle,
                stiffness,
                energy_input: None,
            };
            strides
        ];
        simulate(&ExactStance::default(), &params, &apex, &controls, None).unwrap()
    }

    #[test]
    fn a_fall_ends_the_run_with_that_outcome() {
        // Fixed controls that lose height every stride: the apex after stride 6 is below the
        // touchdown height l0 cos 0.2, so the leg cannot reach its angle before the ground.
        let sim = run((1.2, 3.0), 0.2, None, 10);
        assert_eq!(sim.outcome(), Outcome::Falls);
        assert_eq!(sim.strides.len(), 8);
        assert!(sim.final_apex.is_none());
        let (last, before) = (sim.strides[7], sim.strides[6]);
        assert!(last.step.is_none());
        assert!(last.start.height <= 0.2f64.cos(), "{:?}", last.start);
        // Its start is the apex the previous stride reached.
        let next = before.step.unwrap().next_apex.unwrap();
        assert_eq!(last.start.height, next.height);
        assert!(sim.strides[..7].iter().all(|s| s.outcome == Outcome::Ok));
    }

    #[test]
    fn a_backward_bounce_ends_the_run_with_its_apex() {
        // Hopping in place with the toe ahead pushes the body backwards.
        let sim = run((1.2, 0.0), 0.1, None, 3);
        assert_eq!(sim.outcome(), Outcome::Reverses);
        assert_eq!(sim.strides.len(), 1);
        let step = sim.strides[0].step.unwrap();
        let last = sim.final_apex.unwrap();
        assert!(last.speed < 0.0 && last.x < 0.0, "{last:?}");
        assert_eq!(last.speed, step.next_apex.unwrap().speed);
        assert_eq!(last.speed, step.liftoff_velocity.unwrap().0);
        // No apex a stride could start from: the model rejects negative apex speeds.
        assert!(ApexState::new(last.height, last.speed).is_err());
    }

    #[test]
    fn a_stride_uses_its_own_stiffness_or_the_bodys() {
        let params = SlipParams::paper(500.0).unwrap();
        let apex = ApexState::new(1.2, 3.0).unwrap();
        let exact = ExactStance::default();
        let once = |params: &SlipParams, stiffness| {
            let c = [Controls {
                touchdown_angle: 0.25,
                stiffness,
                energy_input: None,
            }];
            simulate(&exact, params, &apex, &c, None).unwrap()
        };
        let stiffer = params.with_stiffness(800.0).unwrap();
        let direct = |p: &SlipParams| {
            let step = apex_return_map(&exact, p, &apex, 0.25).unwrap();
            step.next_apex.unwrap().height
        };
        let body = once(&params, None);
        assert_eq!(body.strides[0].controls.stiffness, Some(500.0));
        assert_eq!(body.final_apex.unwrap().height, direct(&params));
        // A stride's own stiffness wins over the body's, whatever the body's is.
        let own = once(&params, Some(800.0));
        assert_eq!(own.strides[0].controls.stiffness, Some(800.0));
        assert_eq!(own.final_apex.unwrap().height, direct(&stiffer));
        assert_eq!(once(&stiffer, Some(800.0)), own);
        assert_ne!(direct(&stiffer), direct(&params));
    }

    #[test]
    fn a_stride_uses_its_own_energy_input_or_the_bodys() {
        let params = SlipParams::builder(500.0)
            .damping_ratio(0.1)
            .energy_input(0.5)
            .build()
            .unwrap();
        let apex = ApexState::new(1.2, 3.0).unwrap();
        let exact = ExactStance::default();
        let base = Controls::per_stride(&[0.25, 0.25], &[500.0, 500.0]);
        let body = simulate(&exact, &params, &apex, &base, None).unwrap();
        assert!(body
            .strides
            .iter()
            .all(|s| s.controls.energy_input == Some(0.5)));
        let own = Controls::with_energy_inputs(&base, &[1.0, 0.0]);
        let sim = simulate(&exact, &params, &apex, &own, None).unwrap();
        let used: Vec<_> = sim
            .strides
            .iter()
            .map(|s| s.controls.energy_input)
            .collect();
        assert_eq!(used, [Some(1.0), Some(0.0)]);
        let direct = |e: f64| {
            let p = params.with_energy_input(e).unwrap();
            apex_return_map(&exact, &p, &apex, 0.25)
                .unwrap()
                .next_apex
                .unwrap()
        };
        let first = sim.strides[1].start;
        assert_eq!(
            (first.height, first.speed),
            (direct(1.0).height, direct(1.0).speed)
        );
        assert!(direct(1.0).height > direct(0.5).height);
        let e = simulate(
            &exact,
            &params,
            &apex,
            &Controls::with_energy_inputs(&base, &[f64::NAN]),
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("invalid energy_input = NaN"), "{e}");
    }
}
