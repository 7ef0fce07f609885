//! Strides in a row (`simulate`) and the predicted path of one stance (`stance_path`).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use slipmap::flight::apex_to_touchdown;
use slipmap::simulate::{simulate as run_strides, Controls, Phase};
use slipmap::stance::{stance, stance_path as predicted_path};
use slipmap::ApexState;

use crate::{body, build_map, outcome_code, put, value_error, LossArgs};

/// Strides of the apex return map from one apex; `touchdown_angles`, `stiffnesses` and
/// `energy_inputs` give one value per stride (each replaces the body's `losses.energy_input`).
/// Returns a dict of arrays: the apexes reached (`t`, `x`, `apex_height`, `apex_speed`; the
/// last is the final apex when `final_apex` is true), the strides' controls and outcome codes
/// and, with `sample_dt`, the sampled trajectory (`trajectory_*`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (method, options, apex_height, apex_speed, touchdown_angles, stiffnesses, energy_inputs, mass, leg_length, gravity, losses, sample_dt=None))]
fn simulate<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    apex_height: f64,
    apex_speed: f64,
    touchdown_angles: Vec<f64>,
    stiffnesses: Vec<f64>,
    energy_inputs: Vec<f64>,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    losses: LossArgs,
    sample_dt: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let map = build_map(method, options)?;
    let count = touchdown_angles.len();
    if stiffnesses.len() != count || energy_inputs.len() != count {
        return Err(value_error(
            "touchdown_angles, stiffnesses and energy_inputs must have one value per stride",
        ));
    }
    let first_stiffness = stiffnesses.first().copied().unwrap_or(f64::NAN);
    let losses = losses.losses()?;
    let params = body(first_stiffness, mass, leg_length, gravity, &losses)?;
    let apex = ApexState::new(apex_height, apex_speed).map_err(value_error)?;
    let controls = Controls::per_stride(&touchdown_angles, &stiffnesses);
    let controls = Controls::with_energy_inputs(&controls, &energy_inputs);
    let sim = py
        .detach(|| run_strides(&*map, &params, &apex, &controls, sample_dt))
        .map_err(value_error)?;
    let apexes: Vec<_> = sim
        .strides
        .iter()
        .map(|s| s.start)
        .chain(sim.final_apex)
        .collect();
    let out = PyDict::new(py);
    put(&out, "t", apexes.iter().map(|a| a.t).collect())?;
    put(&out, "x", apexes.iter().map(|a| a.x).collect())?;
    put(
        &out,
        "apex_height",
        apexes.iter().map(|a| a.height).collect(),
    )?;
    put(&out, "apex_speed", apexes.iter().map(|a| a.speed).collect())?;
    let strides = &sim.strides;
    let angles = strides.iter().map(|s| s.controls.touchdown_angle).collect();
    put(&out, "touchdown_angle", angles)?;
    put(
        &out,
        "stiffness",
        strides
            .iter()
            .map(|s| s.controls.stiffness.unwrap_or(params.stiffness()))
            .collect(),
    )?;
    let energy = strides
        .iter()
        .map(|s| s.controls.energy_input.unwrap_or(params.energy_input()));
    put(&out, "energy_input", energy.collect())?;
    let codes = strides.iter().map(|s| outcome_code(s.outcome.as_str()));
    put(&out, "outcome", codes.collect())?;
    out.set_item("final_apex", sim.final_apex.is_some())?;
    if sample_dt.is_some() {
        let points = &sim.trajectory;
        put(
            &out,
            "trajectory_stride",
            points.iter().map(|p| p.stride as u64).collect(),
        )?;
        let phase = |p: Phase| u8::from(p == Phase::Stance);
        put(
            &out,
            "trajectory_phase",
            points.iter().map(|p| phase(p.phase)).collect(),
        )?;
        put(&out, "trajectory_t", points.iter().map(|p| p.t).collect())?;
        put(
            &out,
            "trajectory_x",
            points.iter().map(|p| p.body.x).collect(),
        )?;
        put(
            &out,
            "trajectory_y",
            points.iter().map(|p| p.body.y).collect(),
        )?;
        put(
            &out,
            "trajectory_vx",
            points.iter().map(|p| p.body.vx).collect(),
        )?;
        put(
            &out,
            "trajectory_vy",
            points.iter().map(|p| p.body.vy).collect(),
        )?;
        let toe = points.iter().map(|p| p.toe_x.unwrap_or(f64::NAN));
        put(&out, "trajectory_toe_x", toe.collect())?;
    }
    Ok(out)
}

/// The stance that follows one apex: its outcome, the toe's position and, for maps that
/// predict a path, about `samples` states from touchdown to liftoff (polar about the toe and
/// Cartesian relative to it; none when the stance does not lift off). `path` is false when
/// the map predicts only the liftoff state.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn stance_path<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    apex_height: f64,
    apex_speed: f64,
    touchdown_angle: f64,
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    losses: LossArgs,
    samples: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let map = build_map(method, options)?;
    let params = body(stiffness, mass, leg_length, gravity, &losses.losses()?)?;
    let apex = ApexState::new(apex_height, apex_speed).map_err(value_error)?;
    let touchdown = apex_to_touchdown(&params, &apex, touchdown_angle).map_err(value_error)?;
    let (result, path) = py
        .detach(|| {
            let result = stance(&*map, &params, &touchdown.state)?;
            let path = predicted_path(&*map, &params, &touchdown.state, samples)?;
            Ok::<_, slipmap::SlipError>((result, path))
        })
        .map_err(value_error)?;
    // A stance that does not lift off has an empty path; a map without paths, none.
    let lifts_off = result.liftoff().is_some();
    let path = if lifts_off { path } else { Some(Vec::new()) };
    let out = PyDict::new(py);
    out.set_item("outcome", outcome_code(result.outcome().as_str()))?;
    out.set_item("fall_time", touchdown.fall_time)?;
    out.set_item("toe_x", touchdown.toe_x)?;
    out.set_item("path", path.is_some())?;
    let path = path.unwrap_or_default();
    put(&out, "t", path.iter().map(|(t, _)| *t).collect())?;
    put(
        &out,
        "leg_length",
        path.iter().map(|(_, s)| s.length).collect(),
    )?;
    put(
        &out,
        "leg_angle",
        path.iter().map(|(_, s)| s.angle).collect(),
    )?;
    let rates = path.iter().map(|(_, s)| s.length_rate);
    put(&out, "leg_length_rate", rates.collect())?;
    put(
        &out,
        "leg_angle_rate",
        path.iter().map(|(_, s)| s.angle_rate).collect(),
    )?;
    let body: Vec<_> = path.iter().map(|(_, s)| s.to_cartesian()).collect();
    put(&out, "x", body.iter().map(|c| c.x).collect())?;
    put(&out, "y", body.iter().map(|c| c.y).collect())?;
    put(&out, "vx", body.iter().map(|c| c.vx).collect())?;
    put(&out, "vy", body.iter().map(|c| c.vy).collect())?;
    Ok(out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(stance_path, m)?)?;
    Ok(())
}
