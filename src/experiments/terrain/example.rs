//! The example trial drawn in `terrain_example`: its body path over the ground, the leg at
//! each touchdown and the apex heights.

use super::Experiment;
use crate::control::closed_loop::Trial;
use crate::error::SlipError;
use crate::simulate::{sample_stride, WorldApex};
use crate::terrain::{Landing, Terrain};

/// Strides of the example drawn with their body path (the apex heights show them all).
pub const DRAWN_STRIDES: usize = 8;
/// Sampling interval of the body path (s).
const SAMPLE_DT: f64 = 0.005;

/// What `terrain_example` draws.
#[derive(Debug, Clone, PartialEq)]
pub struct TerrainExample {
    /// Controller key.
    pub controller: String,
    /// Roughness of the trial (fraction of `l0`).
    pub roughness: f64,
    /// How the trial ended (`completed` or the end).
    pub outcome: String,
    /// The apex height target (m).
    pub target: f64,
    /// The ground under the drawn strides, as a polyline `(x, h)`.
    pub ground: Vec<(f64, f64)>,
    /// Body path `(x, y)` of the drawn strides, one polyline per phase.
    pub path: Vec<Vec<(f64, f64)>>,
    /// The leg at each drawn touchdown: `(toe, hip)`.
    pub legs: Vec<[(f64, f64); 2]>,
    /// Height above the ground of the start apex and of every apex reached.
    pub apex_heights: Vec<f64>,
}

impl TerrainExample {
    /// The figure data of `trial` (recorded) over `terrain`.
    pub fn new(
        experiment: &Experiment,
        trial: &Trial,
        terrain: &Terrain,
    ) -> Result<Self, SlipError> {
        let params = &experiment.params;
        let l0 = params.leg_length();
        let mut path = Vec::new();
        let mut legs = Vec::new();
        let mut x_end: f64 = 0.0;
        for (i, s) in trial.strides.iter().take(DRAWN_STRIDES).enumerate() {
            x_end = x_end.max(s.start.x);
            let (Landing::On { level, angle }, Some(step)) = (s.step.landing, s.step.step) else {
                continue;
            };
            let start = WorldApex {
                t: s.start.t,
                x: s.start.x,
                height: s.start.height - level,
                speed: s.start.speed,
            };
            let mut points = Vec::new();
            sample_stride(
                &experiment.plant,
                params,
                i,
                &start,
                &step,
                SAMPLE_DT,
                &mut points,
            )?;
            let mut phase = None;
            for p in points {
                if phase != Some(p.phase) {
                    path.push(Vec::new());
                    phase = Some(p.phase);
                }
                let y = p.body.y + level;
                path.last_mut().expect("pushed").push((p.body.x, y));
                x_end = x_end.max(p.body.x);
            }
            let toe = (s.start.x + step.touchdown.toe_x, level);
            legs.push([toe, (toe.0 - l0 * angle.sin(), level + l0 * angle.cos())]);
            x_end = x_end.max(toe.0);
        }
        let mut ground = vec![(-0.5 * l0, terrain.height_at(-0.5 * l0))];
        for (x, h) in terrain.steps().take_while(|&(x, _)| x < x_end + l0) {
            if x > ground[0].0 {
                let before = ground.last().expect("one point").1;
                ground.push((x, before));
                ground.push((x, h));
            }
        }
        let last = ground.last().expect("one point").1;
        ground.push((x_end + l0, last));
        let mut apex_heights = Vec::with_capacity(trial.strides.len() + 1);
        if let Some(first) = trial.strides.first() {
            apex_heights.push(first.start.height_above(terrain));
        }
        apex_heights.extend(
            trial
                .strides
                .iter()
                .filter_map(|s| s.step.next.map(|n| n.height_above(terrain))),
        );
        let config = experiment.config();
        Ok(TerrainExample {
            controller: config.example.controller.clone(),
            roughness: experiment.roughness()
                [super::nearest(experiment.roughness(), config.example.roughness)],
            outcome: trial.outcome.as_str().to_string(),
            target: experiment.target_height(),
            ground,
            path,
            legs,
            apex_heights,
        })
    }
}
