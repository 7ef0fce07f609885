//! Terrain and controllers: closed-loop trials over piecewise-constant ground, and the seeded
//! random terrain of the terrain study.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use slipmap::control::closed_loop::run_trial as closed_loop_trial;
use slipmap::control::spec::Nominal;
use slipmap::control::{Aim, ControllerSpec, Target};
use slipmap::error::{finite, positive};
use slipmap::terrain::{Landing, RandomTerrain, SplitMix64, StrideEnd, Terrain, WorldApex};
use slipmap::ApexState;

use crate::{body, build_map, put, value_error, LOSSLESS};

/// The ground at `first_level` before the first edge, then at `levels[i]` from `edges[i]` on.
fn ground(first_level: f64, edges: &[f64], levels: &[f64]) -> PyResult<Terrain> {
    if edges.len() != levels.len() {
        return Err(value_error(
            "the terrain needs one level per step edge (step_x and step_height differ in length)",
        ));
    }
    let steps: Vec<(f64, f64)> = edges.iter().copied().zip(levels.iter().copied()).collect();
    Terrain::from_steps(first_level, &steps).map_err(value_error)
}

/// A terrain's first level, edges and levels.
type Steps = (f64, Vec<f64>, Vec<f64>);

fn steps(terrain: &Terrain) -> Steps {
    let (edges, levels) = terrain.steps().unzip();
    (terrain.first_level(), edges, levels)
}

/// Checks a terrain given by its steps (the library's rules: finite, strictly increasing
/// edges).
#[pyfunction]
fn check_terrain(first_level: f64, edges: Vec<f64>, levels: Vec<f64>) -> PyResult<()> {
    ground(first_level, &edges, &levels).map(|_| ())
}

/// A terrain profile read from a CSV file with the columns `x` and `height`.
#[pyfunction]
fn read_terrain(path: std::path::PathBuf) -> PyResult<Steps> {
    let file =
        std::fs::File::open(&path).map_err(|e| value_error(format!("{}: {e}", path.display())))?;
    let terrain = Terrain::from_csv(std::io::BufReader::new(file))
        .map_err(|e| value_error(format!("{}: {e}", path.display())))?;
    Ok(steps(&terrain))
}

/// The random terrain of the stream `(seed, keys)`: the terrain study's trial `t` at roughness
/// index `r` is the stream `keys = [r, t]`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn random_terrain(
    roughness: f64,
    shortest_step: f64,
    longest_step: f64,
    run_up: f64,
    length: f64,
    leg_length: f64,
    seed: u64,
    keys: Vec<u64>,
) -> PyResult<Steps> {
    positive("leg_length", leg_length).map_err(value_error)?;
    let random = RandomTerrain {
        roughness,
        step_length: [shortest_step, longest_step],
        run_up,
        length,
    };
    let terrain = random
        .generate(leg_length, &mut SplitMix64::stream(seed, &keys))
        .map_err(value_error)?;
    Ok(steps(&terrain))
}

/// The names of the stride ends, in the order of their codes.
fn stride_ends() -> Vec<&'static str> {
    StrideEnd::ALL.iter().map(|e| e.as_str()).collect()
}

/// One closed-loop trial: the controller `controller` (a JSON object, a terrain study's
/// `[[controllers]]` table) against the plant `method` from the apex `apex_height` above the
/// ground at `x = 0`, over the ground `(first_level, edges, levels)`, for at most `strides`
/// strides. The controllers' defaults refer to the start apex's neutral angle (exact map);
/// the deadbeat controllers aim at `target` (`"apex_height"` or `"speed"`, `target_value`).
/// Returns a dict: per stride the columns of the study's `strides.csv` and the decision's
/// wall-clock time, and the trial's summary.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn run_trial<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    controller: &str,
    apex_height: f64,
    apex_speed: f64,
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    first_level: f64,
    edges: Vec<f64>,
    levels: Vec<f64>,
    strides: usize,
    target: &str,
    target_value: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let plant = build_map(method, options)?;
    let spec: ControllerSpec =
        serde_json::from_str(controller).map_err(|e| value_error(format!("controller: {e}")))?;
    let params = body(stiffness, mass, leg_length, gravity, &LOSSLESS)?;
    let terrain = ground(first_level, &edges, &levels)?;
    let start_apex = ApexState::new(apex_height, apex_speed).map_err(value_error)?;
    // Checked as the deadbeat controller checks it: every controller's errors are measured
    // against it.
    let target = match target {
        "apex_height" => {
            Target::ApexHeight(finite("target_apex_height", target_value).map_err(value_error)?)
        }
        "speed" => Target::Speed(finite("target_speed", target_value).map_err(value_error)?),
        other => return Err(value_error(format!("unknown target {other:?}"))),
    };
    // As the terrain study: errors are of the apex height, against the start's when the
    // controllers aim at a speed.
    let target_height = match target {
        Target::ApexHeight(h) => h,
        Target::Speed(_) => apex_height,
    };
    let start = WorldApex {
        t: 0.0,
        x: 0.0,
        height: terrain.height_at(0.0) + apex_height,
        speed: apex_speed,
    };
    let trial = py
        .detach(|| {
            let nominal = Nominal::of(&params, &start_apex)?;
            let mut controller = spec.build(&nominal, target)?;
            closed_loop_trial(
                &*plant,
                controller.as_mut(),
                &params,
                &terrain,
                &start,
                strides,
                target_height,
                true,
            )
        })
        .map_err(value_error)?;
    let out = PyDict::new(py);
    let records = &trial.strides;
    let column = |f: &dyn Fn(&slipmap::control::closed_loop::StrideRecord) -> f64| -> Vec<f64> {
        records.iter().map(f).collect()
    };
    let nan = f64::NAN;
    put(&out, "t", column(&|s| s.start.t))?;
    put(&out, "x", column(&|s| s.start.x))?;
    put(
        &out,
        "apex_height",
        column(&|s| s.start.height_above(&terrain)),
    )?;
    put(
        &out,
        "ground_under_apex",
        column(&|s| terrain.height_at(s.start.x)),
    )?;
    put(&out, "apex_speed", column(&|s| s.start.speed))?;
    put(
        &out,
        "touchdown_angle",
        column(&|s| s.touchdown_angle().unwrap_or(nan)),
    )?;
    put(
        &out,
        "landing_level",
        column(&|s| match s.step.landing {
            Landing::On { level, .. } => level,
            _ => nan,
        }),
    )?;
    put(
        &out,
        "toe_x",
        column(&|s| s.step.step.map_or(nan, |st| s.start.x + st.touchdown.toe_x)),
    )?;
    let aim = |a: Aim| match a {
        Aim::None => (0u8, nan),
        Aim::Reached { predicted_miss } => (1, predicted_miss),
        Aim::Unreachable { predicted_miss } => (2, predicted_miss),
    };
    put(
        &out,
        "aim",
        records.iter().map(|s| aim(s.command.aim).0).collect(),
    )?;
    put(&out, "predicted_miss", column(&|s| aim(s.command.aim).1))?;
    let evaluations = records.iter().map(|s| s.command.model_evaluations);
    put(&out, "model_evaluations", evaluations.collect())?;
    let ends = stride_ends();
    let end = |e: StrideEnd| ends.iter().position(|&n| n == e.as_str()).expect("listed") as u8;
    put(
        &out,
        "end",
        records.iter().map(|s| end(s.step.end)).collect(),
    )?;
    let next = |s: &slipmap::control::closed_loop::StrideRecord| {
        s.step.next.map_or(nan, |n| n.height_above(&terrain))
    };
    put(&out, "next_apex_height", column(&next))?;
    put(
        &out,
        "apex_height_error",
        column(&|s| next(s) - target_height),
    )?;
    put(&out, "decision_seconds", column(&|s| s.decision_seconds))?;
    out.set_item("survived", trial.survived)?;
    out.set_item("outcome", trial.outcome.as_str())?;
    out.set_item("rms_error", trial.rms_error())?;
    out.set_item("reachable_rms_error", trial.reachable_rms_error())?;
    out.set_item("reachable_apexes", trial.reachable_apexes)?;
    out.set_item("unreachable", trial.unreachable)?;
    out.set_item("total_model_evaluations", trial.model_evaluations)?;
    out.set_item("controller", spec.key())?;
    Ok(out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("STRIDE_ENDS", stride_ends())?;
    m.add_function(wrap_pyfunction!(check_terrain, m)?)?;
    m.add_function(wrap_pyfunction!(read_terrain, m)?)?;
    m.add_function(wrap_pyfunction!(random_terrain, m)?)?;
    m.add_function(wrap_pyfunction!(run_trial, m)?)?;
    Ok(())
}
