//! Periodic gaits and their stability (fixed points, the stability grid with the survival
//! count) and viability (vibly's `compute_QV`), over arrays.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use slipmap::analysis::fixed_points::fixed_points_at_speed;
use slipmap::analysis::viability::kernel;
use slipmap::analysis::{
    fixed_points as search, touchdown_angle, EnergyLevel, Failure, FailureRule, FixedPoint,
    FixedPointOptions, StabilityGrid, ViabilityGrid,
};
use slipmap::experiments::gaits::GaitsConfig;
use slipmap::{ApexState, Outcome, SlipError, SlipParams};

use crate::maps::columns;
use crate::{body, build_map, put, slip_params, value_error, RowError, LOSSLESS};

/// The total energy `m g y_a + m ẋ_a² / 2` (J) per row of `apex_height, apex_speed, mass,
/// gravity`, computed as the studies compute it from their `[energy]` apex.
#[pyfunction]
fn apex_energy<'py>(
    py: Python<'py>,
    columns4: [numpy::PyReadonlyArray1<'py, f64>; 4],
) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, RowError)> {
    let (cols, rows) = columns(&columns4)?;
    let mut first_error = None;
    let mut energies = Vec::with_capacity(rows);
    for i in 0..rows {
        let [height, speed, mass, gravity] = cols.map(|c| c[i]);
        // The energy does not depend on the leg: any valid stiffness builds the body.
        let level = SlipParams::builder(1.0)
            .mass(mass)
            .gravity(gravity)
            .build()
            .and_then(|p| EnergyLevel::of_apex(p, &ApexState::new(height, speed)?));
        match level {
            Ok(level) => energies.push(level.energy()),
            Err(e) => {
                first_error.get_or_insert((i, e.to_string()));
                energies.push(f64::NAN);
            }
        }
    }
    Ok((energies.into_pyarray(py), first_error))
}

/// The search settings, checked.
fn search_options(
    scan_points: usize,
    height_tolerance: f64,
    derivative_step: f64,
) -> PyResult<FixedPointOptions> {
    let options = FixedPointOptions {
        scan_points,
        height_tolerance,
        derivative_step,
    };
    options.check().map_err(value_error)?;
    Ok(options)
}

/// Puts the gaits of every cell into `out` as one flat table: `count` per cell, and per gait
/// its `cell` (flat index), apex, residual, multiplier with its error (NaN where it could not
/// be computed) and stability.
fn put_gaits(out: &Bound<'_, PyDict>, cells: &[Vec<FixedPoint>]) -> PyResult<()> {
    put(out, "count", cells.iter().map(|c| c.len() as u64).collect())?;
    let gaits = || cells.iter().flatten();
    let cell = cells
        .iter()
        .enumerate()
        .flat_map(|(i, c)| std::iter::repeat_n(i as u64, c.len()));
    put(out, "cell", cell.collect())?;
    put(
        out,
        "apex_height",
        gaits().map(|g| g.apex.height()).collect(),
    )?;
    put(out, "apex_speed", gaits().map(|g| g.apex.speed()).collect())?;
    put(out, "residual", gaits().map(|g| g.residual).collect())?;
    let multiplier = |f: fn(&slipmap::analysis::Derivative) -> f64| {
        gaits()
            .map(|g| g.multiplier.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    put(out, "multiplier", multiplier(|m| m.value))?;
    put(out, "multiplier_error", multiplier(|m| m.error))?;
    put(out, "stable", gaits().map(FixedPoint::is_stable).collect())
}

/// Every periodic gait per row of `touchdown_angle, stiffness, level, max_height, mass,
/// leg_length, gravity`: at the total energy `level` (J), or with `at_speed` at the apex speed
/// `level` (m/s) for heights up to `max_height`. Returns a dict of the gaits' table (see
/// `put_gaits`) and the first invalid row with its message.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn fixed_points<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    columns7: [numpy::PyReadonlyArray1<'py, f64>; 7],
    at_speed: bool,
    scan_points: usize,
    height_tolerance: f64,
    derivative_step: f64,
) -> PyResult<(Bound<'py, PyDict>, RowError)> {
    let map = build_map(method, options)?;
    let search_options = search_options(scan_points, height_tolerance, derivative_step)?;
    let (cols, rows) = columns(&columns7)?;
    let results: Vec<Result<Vec<FixedPoint>, SlipError>> = py.detach(|| {
        (0..rows)
            .into_par_iter()
            .map(|i| {
                let [angle, stiffness, level, max_height, mass, leg_length, gravity] =
                    cols.map(|c| c[i]);
                let params = slip_params(stiffness, mass, leg_length, gravity, &LOSSLESS)?;
                if at_speed {
                    fixed_points_at_speed(&*map, &params, level, max_height, angle, &search_options)
                } else {
                    let level = EnergyLevel::new(params, level)?;
                    search(&*map, &level, angle, &search_options)
                }
            })
            .collect()
    });
    let first_error = results
        .iter()
        .enumerate()
        .find_map(|(i, r)| r.as_ref().err().map(|e| (i, e.to_string())));
    let cells: Vec<Vec<FixedPoint>> = results.into_iter().map(Result::unwrap_or_default).collect();
    let out = PyDict::new(py);
    put_gaits(&out, &cells)?;
    Ok((out, first_error))
}

/// Seyfarth's stability grid at the energy of the apex `apex_height, apex_speed` (which also
/// starts the survival count): every gait of every `(stiffness, angle of attack)` cell,
/// stiffness-major, and the strides survived (at most `survival_limit`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn stability_grid<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    stiffness: Vec<f64>,
    angle_of_attack_deg: Vec<f64>,
    apex_height: f64,
    apex_speed: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    scan_points: usize,
    height_tolerance: f64,
    derivative_step: f64,
    survival_limit: usize,
    backwards_is_failure: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let map = build_map(method, options)?;
    let first = stiffness.first().copied().unwrap_or(f64::NAN);
    let params = body(first, mass, leg_length, gravity, &LOSSLESS)?;
    // Every value checked before the grid runs, so that an error names the first bad one.
    for &k in &stiffness {
        params.with_stiffness(k).map_err(value_error)?;
    }
    let angles: Vec<f64> = angle_of_attack_deg
        .iter()
        .map(|&a| touchdown_angle(a))
        .collect();
    for &theta in &angles {
        slipmap::flight::check_touchdown_angle(theta).map_err(value_error)?;
    }
    let grid = StabilityGrid {
        params,
        start: ApexState::new(apex_height, apex_speed).map_err(value_error)?,
        stiffness,
        angle_of_attack_deg,
        options: search_options(scan_points, height_tolerance, derivative_step)?,
        survival_limit,
        rule: FailureRule {
            backwards_is_failure,
        },
    };
    let cells = py
        .detach(|| grid.cells(&*map, 0..grid.len(), &|_| {}))
        .map_err(value_error)?;
    let out = PyDict::new(py);
    put(&out, "touchdown_angle", angles)?;
    let survived = cells.iter().map(|c| c.survived_strides as u64).collect();
    put(&out, "survived_strides", survived)?;
    let gaits: Vec<Vec<FixedPoint>> = cells.into_iter().map(|c| c.fixed_points).collect();
    put_gaits(&out, &gaits)?;
    Ok(out)
}

/// The names of the failure codes of `viability`: none, then the failure set's reasons.
fn failure_names() -> impl Iterator<Item = &'static str> {
    ["", "backwards", "toe_in_ground"]
        .into_iter()
        .chain(Outcome::ALL.iter().map(|o| o.as_str()))
}

/// The code of a failure (see [`failure_names`]); 0 for a step that does not fail.
fn failure_code(failure: Option<Failure>) -> u8 {
    let name = match failure {
        None => "",
        Some(Failure::Backwards) => "backwards",
        Some(Failure::ToeInGround) => "toe_in_ground",
        Some(Failure::Outcome(o)) => o.as_str(),
    };
    failure_names()
        .position(|n| n == name)
        .expect("every failure has a code") as u8
}

/// The state–action grid of Heim & Spröwitz at the energy `energy` (J): per (state, action)
/// the failure code, the next state and its bin (NaN and −1 for a failure) and whether the
/// pair is viable; per state whether it is viable and its measure (vibly's `Q_F`, `Q_map`,
/// `Q_V`, `S_V`, `S_M`), all row-major over `(states, actions)`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn viability<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    states: Vec<f64>,
    actions: Vec<f64>,
    energy: f64,
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    backwards_is_failure: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let map = build_map(method, options)?;
    let params = body(stiffness, mass, leg_length, gravity, &LOSSLESS)?;
    let grid = ViabilityGrid {
        level: EnergyLevel::new(params, energy).map_err(value_error)?,
        states,
        actions,
        rule: FailureRule {
            backwards_is_failure,
        },
    };
    let (rows, k) = py
        .detach(|| {
            let rows = grid.rows(&*map, 0..grid.states.len(), &|_| {})?;
            let k = kernel(&grid.states, &rows);
            Ok::<_, SlipError>((rows, k))
        })
        .map_err(value_error)?;
    let transitions = || rows.iter().flatten();
    let out = PyDict::new(py);
    put(
        &out,
        "failure",
        transitions().map(|t| failure_code(t.failure)).collect(),
    )?;
    let next = transitions().map(|t| t.next_state.unwrap_or(f64::NAN));
    put(&out, "next_state", next.collect())?;
    let bins = k.next_bin.iter().flatten();
    put(
        &out,
        "next_bin",
        bins.map(|b| b.map_or(-1, |b| b as i64)).collect(),
    )?;
    put(&out, "viable", k.viable.into_iter().flatten().collect())?;
    put(&out, "viable_states", k.viable_states)?;
    put(&out, "measure", k.measure)?;
    Ok(out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("FAILURES", failure_names().collect::<Vec<_>>())?;
    let search = FixedPointOptions::default();
    m.add("SCAN_POINTS", search.scan_points)?;
    m.add("HEIGHT_TOLERANCE", search.height_tolerance)?;
    m.add("DERIVATIVE_STEP", search.derivative_step)?;
    // Seyfarth's count, as `slipmap gaits` runs it.
    m.add("SURVIVAL_LIMIT", GaitsConfig::default().survival_limit)?;
    m.add_function(wrap_pyfunction!(apex_energy, m)?)?;
    m.add_function(wrap_pyfunction!(fixed_points, m)?)?;
    m.add_function(wrap_pyfunction!(stability_grid, m)?)?;
    m.add_function(wrap_pyfunction!(viability, m)?)?;
    Ok(())
}
