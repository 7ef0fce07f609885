//! The strides of a simulation (`slipmap simulate --plot`), drawn like the stride example.

use std::path::Path;

use super::stride::StridePaths;
use super::style::Palette;
use super::{register_dejavu, write_png, write_svg, Fig, SIZE};
use crate::error::SlipError;
use crate::experiments::example::{Curve, Path as Points};
use crate::simulate::{Phase, Simulation};

/// Pixels per metre are the same on both axes, so a long run gets a wider image, up to this.
const MAX_WIDTH: u32 = 3000;

/// Draws the strides of `sim` (simulated by the map `method` with a sampled trajectory) into
/// `path`, as SVG when its extension is `svg` and as PNG otherwise: for each stride the flight
/// to touchdown, the leg at touchdown and at liftoff, the stance (maps that predict only the
/// liftoff state have none), the flight to the next apex and the apexes. The file appears
/// complete or not at all.
pub fn render_simulation(
    sim: &Simulation,
    method: &str,
    leg_length: f64,
    path: &Path,
) -> Result<(), SlipError> {
    register_dejavu()?;
    let pieces = pieces(sim, method);
    let strides: Vec<StridePaths> = pieces
        .iter()
        .map(|p| StridePaths {
            toe_x: p.toe_x,
            approach: &p.approach,
            touchdown: p.approach.last().copied().unwrap_or((p.toe_x, leg_length)),
            truth: &p.curve,
            methods: &[],
        })
        .collect();
    let palette = Palette(vec![method.to_string()]);
    let fig = Fig::Strides(&strides, method, leg_length, &palette);
    let title = title(sim, method);
    // A width that keeps about the stride example's scale for a long run.
    let (x0, x1) = sim.trajectory.iter().fold((0.0f64, 0.0f64), |(a, b), p| {
        (a.min(p.body.x), b.max(p.body.x))
    });
    let top = sim
        .trajectory
        .iter()
        .fold(leg_length, |a, p| a.max(p.body.y));
    let aspect = (x1 - x0) / (1.3 * top);
    let width = ((SIZE.1 as f64 * 0.75 * aspect) as u32).clamp(SIZE.0, MAX_WIDTH);
    let size = (width, SIZE.1);
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => write_svg(path, size, &title, &fig),
        _ => write_png(path, size, &title, &fig),
    }
}

/// One stride of the simulation as drawn: its toe, its flight to touchdown and its curve.
struct Piece {
    toe_x: f64,
    approach: Points,
    curve: Curve,
}

/// Each stride's piece, from the sampled trajectory.
fn pieces(sim: &Simulation, method: &str) -> Vec<Piece> {
    sim.strides
        .iter()
        .enumerate()
        // A stride that falls before touchdown (its apex too low for its angle) draws nothing.
        .filter_map(|(i, s)| Some((i, s, s.step?)))
        .map(|(i, s, step)| {
            let toe_x = s.start.x + step.touchdown.toe_x;
            let touchdown_t = s.start.t + step.touchdown.fall_time;
            let points = sim.trajectory.iter().filter(|p| p.stride == i);
            let (mut approach, mut stance, mut flight) = (Vec::new(), Vec::new(), Vec::new());
            for p in points {
                let xy = (p.body.x, p.body.y);
                match p.phase {
                    Phase::Stance => stance.push(xy),
                    Phase::Flight if p.t <= touchdown_t => approach.push(xy),
                    Phase::Flight => flight.push(xy),
                }
            }
            let liftoff = step.stance.liftoff().map(|lo| {
                let c = lo.to_cartesian();
                (c.x + toe_x, c.y)
            });
            let next_apex = step.next_apex.map(|a| (s.start.x + a.x, a.height));
            let curve = Curve {
                key: method.to_string(),
                outcome: s.outcome,
                stance,
                liftoff,
                flight,
                next_apex,
                step,
            };
            Piece {
                toe_x,
                approach,
                curve,
            }
        })
        .collect()
}

/// The method, the start and the controls (one value, or the range over the strides).
fn title(sim: &Simulation, method: &str) -> String {
    let range = |values: Vec<f64>, unit: &str| {
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        if lo == hi {
            format!("{lo} {unit}")
        } else {
            format!("{lo}–{hi} {unit}")
        }
    };
    let angles = sim
        .strides
        .iter()
        .map(|s| s.controls.touchdown_angle)
        .collect();
    let stiffness = sim
        .strides
        .iter()
        .filter_map(|s| s.controls.stiffness)
        .collect();
    let start = sim.strides.first().map(|s| s.start);
    let (height, speed) = start.map_or((f64::NAN, f64::NAN), |a| (a.height, a.speed));
    format!(
        "{method} · {} strides from y_a = {height} m, ẋ_a = {speed} m/s; θ_td = {}, k = {}; {}",
        sim.strides.len(),
        range(angles, "rad"),
        range(stiffness, "N/m"),
        sim.outcome()
    )
}
