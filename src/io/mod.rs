//! File formats and safe output: the batch `map` CSV format and files that appear only when
//! complete. No physics here; the CLI is a thin layer over these.

mod atomic;
pub mod batch;
pub(crate) mod checkpoint;
pub(crate) mod number;
pub mod resumable;
mod rows;

pub use atomic::AtomicFile;
pub(crate) use atomic::{io_error, IoSource};

/// The cells `next_apex_x, next_apex_height, next_apex_speed, liftoff_vx, liftoff_vy` of a
/// step's next apex and liftoff velocity, as the batch and the study's `conditions.csv`
/// write them (empty where the step has none).
pub(crate) fn next_apex_cells(
    next: Option<crate::apex_map::NextApex>,
    liftoff_velocity: Option<(f64, f64)>,
) -> [Option<f64>; 5] {
    [
        next.map(|a| a.x),
        next.map(|a| a.height),
        next.map(|a| a.speed),
        liftoff_velocity.map(|v| v.0),
        liftoff_velocity.map(|v| v.1),
    ]
}

/// A cell of an optional number: empty for `None`.
pub(crate) fn optional_cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// The CSV text of the file `name`: `header`, then one record per row.
pub(crate) fn csv_text<R: IntoIterator<Item = String>>(
    name: &'static str,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> Result<String, crate::error::SlipError> {
    let error = |e: &dyn std::fmt::Display| crate::error::SlipError::file(name, e);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(|e| error(&e))?;
    for row in rows {
        w.write_record(row).map_err(|e| error(&e))?;
    }
    let bytes = w.into_inner().map_err(|e| error(&e))?;
    String::from_utf8(bytes).map_err(|e| error(&e))
}
