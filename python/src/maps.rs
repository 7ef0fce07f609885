//! The apex return map and the neutral angle over arrays of conditions.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use slipmap::io::batch::{evaluate_all, Inputs};
use slipmap::model::Losses;
use slipmap::neutral::neutral_angle as neutral_search;
use slipmap::ApexState;

use crate::{
    build_map, outcome_code, par_rows, par_tasks, slip_params, value_error, LossArgs, RowError,
    RowLosses, FIELD_COUNT,
};

/// The columns of one condition, as flat slices of equal length.
pub(crate) fn columns<'a, const N: usize>(
    arrays: &'a [PyReadonlyArray1<'_, f64>; N],
) -> PyResult<([&'a [f64]; N], usize)> {
    let mut slices = [&[][..]; N];
    for (slice, array) in slices.iter_mut().zip(arrays) {
        *slice = array.as_slice().map_err(value_error)?;
    }
    let rows = slices[0].len();
    if slices.iter().any(|s| s.len() != rows) {
        return Err(value_error("every column must have the same length"));
    }
    Ok((slices, rows))
}

type ApexMapOutput<'py> = (
    Bound<'py, PyArray1<u8>>,
    Bound<'py, PyArray2<f64>>,
    RowError,
);

/// One apex return map per row of `apex_height, apex_speed, touchdown_angle, stiffness, mass,
/// leg_length, gravity, damping, damping_ratio, energy_input` (the batch format's row with its
/// loss cells, evaluated by the same function as `slipmap map`; `losses` says which damping is
/// given and the liftoff rule). Returns the outcome codes, the batch format's result columns
/// per row (NaN where undefined) and the first row that is invalid or failed, with its message.
#[pyfunction]
fn apex_map<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    columns10: [PyReadonlyArray1<'py, f64>; 10],
    losses: LossArgs,
) -> PyResult<ApexMapOutput<'py>> {
    let map = build_map(method, options)?;
    let (cols, rows) = columns(&columns10)?;
    let losses = RowLosses::new([cols[7], cols[8], cols[9]], &losses)?;
    let (codes, values, first_error) = py.detach(|| {
        // A task's rows are evaluated together, as `slipmap map` does (the exact map
        // integrates their stances in lockstep).
        par_tasks(
            rows,
            FIELD_COUNT,
            crate::ROWS_PER_TASK,
            |first, codes, out| {
                let task: Vec<(Inputs, Losses)> = (first..first + codes.len())
                    .map(|i| (std::array::from_fn(|c| cols[c][i]), losses.row(i)))
                    .collect();
                let mut failure = None;
                let results = evaluate_all(&*map, &task);
                for (j, ((code, out), result)) in codes
                    .iter_mut()
                    .zip(out.chunks_mut(FIELD_COUNT))
                    .zip(results)
                    .enumerate()
                {
                    for (o, v) in out.iter_mut().zip(result.values) {
                        *o = v.unwrap_or(f64::NAN);
                    }
                    *code = outcome_code(result.outcome);
                    if failure.is_none() && !result.message.is_empty() {
                        failure = Some((first + j, result.message));
                    }
                }
                failure
            },
        )
    });
    let values = Array2::from_shape_vec((rows, FIELD_COUNT), values).expect("a full table");
    Ok((codes.into_pyarray(py), values.into_pyarray(py), first_error))
}

/// Neutral-angle searches per task: each is a few dozen stance maps.
const SEARCHES_PER_TASK: usize = 4;

/// The neutral touchdown angle per row of `apex_height, apex_speed, stiffness, mass,
/// leg_length, gravity, damping, damping_ratio, energy_input` (losses as in [`apex_map`]; NaN
/// where none exists), and the first invalid row with its message.
#[pyfunction]
fn neutral_angle<'py>(
    py: Python<'py>,
    method: &str,
    options: &str,
    columns9: [PyReadonlyArray1<'py, f64>; 9],
    losses: LossArgs,
) -> PyResult<(Bound<'py, PyArray1<f64>>, RowError)> {
    let map = build_map(method, options)?;
    let (cols, rows) = columns(&columns9)?;
    let losses = RowLosses::new([cols[6], cols[7], cols[8]], &losses)?;
    let (_, angles, first_error) = py.detach(|| {
        par_rows(rows, 1, SEARCHES_PER_TASK, |i, out| {
            let [height, speed, stiffness, mass, leg_length, gravity, ..] = cols.map(|c| c[i]);
            let body = slip_params(stiffness, mass, leg_length, gravity, &losses.row(i));
            let search = body.and_then(|p| {
                let apex = ApexState::new(height, speed)?;
                neutral_search(&*map, &p, &apex)
            });
            match search {
                Ok(neutral) => {
                    out[0] = neutral.angle().unwrap_or(f64::NAN);
                    (0, None)
                }
                Err(e) => (0, Some(e.to_string())),
            }
        })
    });
    Ok((angles.into_pyarray(py), first_error))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(apex_map, m)?)?;
    m.add_function(wrap_pyfunction!(neutral_angle, m)?)?;
    Ok(())
}
