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
