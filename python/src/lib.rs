//! The native half of the Python package `slipmap`: thin functions over the library that take
//! flat NumPy arrays, release the GIL and split the rows over rayon's threads.
//!
//! The pure-Python half (`slipmap/`) broadcasts the arguments, names the results and writes the
//! documentation; each area of the library has one Rust module here and one Python module
//! there (`maps.rs` ↔ `slipmap/_maps.py`, `strides.rs` ↔ `slipmap/_strides.py`, `gaits.rs` ↔
//! `slipmap/_gaits.py`, `terrain.rs` ↔ `slipmap/_terrain.py`).

use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use slipmap::io::batch::{FAILED, INVALID_INPUT, OUTPUT_COLUMNS};
use slipmap::model::Losses;
use slipmap::stance::{MethodSpec, StanceMap};
use slipmap::{LiftoffRule, Outcome, SlipParams};

mod gaits;
mod maps;
mod strides;
mod terrain;

/// A library error as the `ValueError` Python users expect, with the library's message.
fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The leg's losses as the Python keywords give them (SPEC §7): `damping` and `damping_ratio`
/// (`None` when not given), `energy_input` (J) and the `liftoff` rule's name.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct LossArgs {
    damping: Option<f64>,
    damping_ratio: Option<f64>,
    energy_input: f64,
    liftoff: String,
}

impl LossArgs {
    /// The losses, with the library's message for an unknown liftoff rule.
    fn losses(&self) -> PyResult<Losses> {
        Ok(Losses {
            damping: self.damping,
            damping_ratio: self.damping_ratio,
            energy_input: self.energy_input,
            liftoff: self.liftoff.parse().map_err(value_error)?,
        })
    }
}

/// The losses of the row-wise functions: the columns `damping`, `damping_ratio` and
/// `energy_input` (the first two only where given), as a CSV row's loss cells for `slipmap map`.
struct RowLosses<'a> {
    columns: [&'a [f64]; 3],
    given: (bool, bool),
    liftoff: LiftoffRule,
}

impl<'a> RowLosses<'a> {
    /// The loss columns of `columns` and the rest of the arguments' `losses` (whose
    /// `damping` and `damping_ratio` say only whether each is given).
    fn new(columns: [&'a [f64]; 3], losses: &LossArgs) -> PyResult<Self> {
        Ok(RowLosses {
            columns,
            given: (losses.damping.is_some(), losses.damping_ratio.is_some()),
            liftoff: losses.liftoff.parse().map_err(value_error)?,
        })
    }

    /// The losses of row `i`.
    fn row(&self, i: usize) -> Losses {
        let [damping, ratio, energy] = self.columns;
        Losses {
            damping: self.given.0.then(|| damping[i]),
            damping_ratio: self.given.1.then(|| ratio[i]),
            energy_input: energy[i],
            liftoff: self.liftoff,
        }
    }
}

/// The lossless leg of the areas built on it: the gaits and viability at an energy level (which
/// a damped or actuated stance does not keep) and the terrain's controllers, as in `slipmap
/// gaits` and `slipmap terrain`.
const LOSSLESS: Losses = Losses {
    damping: None,
    damping_ratio: None,
    energy_input: 0.0,
    liftoff: LiftoffRule::RestLength,
};

/// The body's parameters: the one place where a body is built from the Python arguments.
fn slip_params(
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    losses: &Losses,
) -> Result<SlipParams, slipmap::SlipError> {
    let builder = SlipParams::builder(stiffness)
        .mass(mass)
        .leg_length(leg_length)
        .gravity(gravity);
    losses.apply(builder)?.build()
}

/// The body's parameters, checked: a `ValueError` with the library's message.
fn body(
    stiffness: f64,
    mass: f64,
    leg_length: f64,
    gravity: f64,
    losses: &Losses,
) -> PyResult<SlipParams> {
    slip_params(stiffness, mass, leg_length, gravity, losses).map_err(value_error)
}

/// Puts `values` into `dict` under `key` as a NumPy array.
fn put<T: numpy::Element>(dict: &Bound<'_, PyDict>, key: &str, values: Vec<T>) -> PyResult<()> {
    dict.set_item(key, values.into_pyarray(dict.py()))
}

/// The stance map `method` with the options of `options_json` (a JSON object whose keys are
/// the study files' kebab-case option names).
fn build_map(method: &str, options_json: &str) -> PyResult<Box<dyn StanceMap>> {
    // The name first, for the library's own message on an unknown method.
    let spec = MethodSpec::from_name(method).map_err(value_error)?;
    let options: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(options_json).map_err(value_error)?;
    let spec = if options.is_empty() {
        spec
    } else {
        let mut table = options;
        table.insert("method".into(), method.into());
        serde_json::from_value(table.into())
            .map_err(|e| value_error(format!("options of method {method:?}: {e}")))?
    };
    spec.build().map_err(value_error)
}

/// The outcome names in the order of their codes: the library's outcomes, then the batch
/// format's `invalid_input` and `error` for rows that raise.
fn outcome_names() -> impl Iterator<Item = &'static str> {
    Outcome::ALL
        .iter()
        .map(|o| o.as_str())
        .chain([INVALID_INPUT, FAILED])
}

/// The code of outcome `name` (one of [`outcome_names`]).
fn outcome_code(name: &str) -> u8 {
    outcome_names()
        .position(|n| n == name)
        .expect("every outcome has a code") as u8
}

/// The batch format's result columns between `outcome` and `message`: apex_map's fields.
const FIELD_COUNT: usize = OUTPUT_COLUMNS.len() - 2;

/// Rows computed per rayon task: enough to amortise scheduling, few enough to balance.
const ROWS_PER_TASK: usize = 256;

/// The first failing row (flat index) and the library's message.
type RowError = Option<(usize, String)>;

/// Runs `row(i, values)` for every row `i < rows` in parallel, `tasks_rows` rows per task;
/// `row` fills the row's `width` values and returns its outcome code and, when the row fails,
/// the library's message. Returns the codes, the values (row-major) and the first failure.
fn par_rows(
    rows: usize,
    width: usize,
    task_rows: usize,
    row: impl Fn(usize, &mut [f64]) -> (u8, Option<String>) + Sync,
) -> (Vec<u8>, Vec<f64>, RowError) {
    par_tasks(rows, width, task_rows, |first, codes, values| {
        let mut failure = None;
        for (j, (code, out)) in codes.iter_mut().zip(values.chunks_mut(width)).enumerate() {
            let (c, error) = row(first + j, out);
            *code = c;
            if failure.is_none() {
                failure = error.map(|e| (first + j, e));
            }
        }
        failure
    })
}

/// Runs `task(first, codes, values)` on the rows `first..first + codes.len()` in parallel,
/// `task_rows` rows per task, for maps that evaluate a task's rows together: `task` fills
/// each row's outcome code and `width` values and returns the first failing row. Returns the
/// codes, the values (row-major) and the first failure.
fn par_tasks(
    rows: usize,
    width: usize,
    task_rows: usize,
    task: impl Fn(usize, &mut [u8], &mut [f64]) -> RowError + Sync,
) -> (Vec<u8>, Vec<f64>, RowError) {
    let mut codes = vec![0u8; rows];
    let mut values = vec![f64::NAN; rows * width];
    let first_error = codes
        .par_chunks_mut(task_rows)
        .zip(values.par_chunks_mut(task_rows * width))
        .enumerate()
        .map(|(i, (codes, values))| task(i * task_rows, codes, values))
        .reduce(|| None, |a, b| a.or(b));
    (codes, values, first_error)
}

/// The names and references of the stance maps, and each one's options with their defaults
/// (a JSON object, kebab-case keys as in study files).
#[pyfunction]
fn methods() -> PyResult<Vec<(&'static str, String, String)>> {
    MethodSpec::NAMES
        .iter()
        .map(|&name| {
            let spec = MethodSpec::from_name(name).map_err(value_error)?;
            let reference = spec.build().map_err(value_error)?.reference().to_string();
            let mut table = match serde_json::to_value(&spec).map_err(value_error)? {
                serde_json::Value::Object(table) => table,
                other => return Err(value_error(format!("{name}: options are {other}"))),
            };
            table.remove("method");
            Ok((
                name,
                reference,
                serde_json::Value::Object(table).to_string(),
            ))
        })
        .collect()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("OUTCOMES", outcome_names().collect::<Vec<_>>())?;
    // The names of apex_map's result fields: the batch format's columns after `outcome`.
    m.add("FIELDS", OUTPUT_COLUMNS[1..=FIELD_COUNT].to_vec())?;
    m.add("PAPER_MASS", slipmap::SlipParams::PAPER_MASS)?;
    m.add("PAPER_LEG_LENGTH", slipmap::SlipParams::PAPER_LEG_LENGTH)?;
    m.add("PAPER_GRAVITY", slipmap::SlipParams::PAPER_GRAVITY)?;
    m.add(
        "LIFTOFF_RULES",
        LiftoffRule::ALL.map(LiftoffRule::as_str).to_vec(),
    )?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    maps::register(m)?;
    strides::register(m)?;
    gaits::register(m)?;
    terrain::register(m)?;
    Ok(())
}
