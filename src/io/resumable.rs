//! `slipmap map` on files, interruptible: every finished chunk of output rows is kept in
//! `OUTPUT.chunks/` until the whole output is assembled, so `--resume` redoes only the chunks
//! that were not finished.

use std::fs::File;
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::batch::{map_chunks, BatchOptions, BatchSink, BatchSummary, OnMalformed};
use super::checkpoint::{open_chunk_dir, write_atomic};
use super::{io_error, AtomicFile};
use crate::error::SlipError;
use crate::model::Losses;
use crate::stance::StanceMap;

/// What an interrupted run must share with its resumption.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Manifest {
    version: String,
    input: PathBuf,
    input_bytes: u64,
    input_modified_ns: u128,
    method: serde_json::Value,
    chunk_rows: usize,
    on_malformed: OnMalformed,
    #[serde(default, skip_serializing_if = "Losses::is_default")]
    losses: Losses,
}

fn chunk_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("chunk-{index:08}.csv"))
}

/// The directory of finished chunks for `output`.
pub fn chunk_dir(output: &Path) -> PathBuf {
    let name = output
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    output.with_file_name(format!("{name}.chunks"))
}

struct ChunkFiles<'a> {
    dir: &'a Path,
    on_chunk: &'a mut dyn FnMut(u64),
    rows: u64,
}

impl BatchSink for ChunkFiles<'_> {
    fn header(&mut self, bytes: &[u8]) -> Result<(), SlipError> {
        write_atomic(&self.dir.join("header.csv"), bytes)
    }

    fn chunk(&mut self, index: usize, bytes: &[u8], rows: u64) -> Result<(), SlipError> {
        write_atomic(&chunk_path(self.dir, index), bytes)?;
        self.rows += rows;
        (self.on_chunk)(self.rows);
        Ok(())
    }
}

/// Maps the CSV file `input` into `output` through `map`, `options.chunk_rows` rows per
/// chunk. `method` describes the map (it must match on `resume`, as must `options`);
/// `on_chunk` receives the rows done after each chunk is on disk.
///
/// With `resume`, the chunks an interrupted run with the same input, method and chunk size
/// finished are kept and not recomputed; the final file is identical to an uninterrupted
/// run's. A malformed input leaves nothing behind.
pub fn map_file<M: StanceMap + ?Sized>(
    map: &M,
    method: &impl Serialize,
    input: &Path,
    output: &Path,
    options: BatchOptions,
    resume: bool,
    on_chunk: &mut dyn FnMut(u64),
) -> Result<BatchSummary, SlipError> {
    let meta = std::fs::metadata(input).map_err(|e| io_error(input, e))?;
    let BatchOptions {
        chunk_rows,
        on_malformed,
        losses,
    } = options;
    let chunk_rows = chunk_rows.max(1);
    let manifest = Manifest {
        version: env!("CARGO_PKG_VERSION").to_string(),
        input: std::fs::canonicalize(input).map_err(|e| io_error(input, e))?,
        input_bytes: meta.len(),
        input_modified_ns: meta
            .modified()
            .ok()
            .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
            .map_or(0, |d| d.as_nanos()),
        method: serde_json::to_value(method).map_err(|e| io_error(output, e))?,
        chunk_rows,
        on_malformed,
        losses,
    };
    let dir = chunk_dir(output);
    let resumed = open_chunk_dir(
        &dir,
        &manifest,
        resume,
        "input, method, chunk size, --on-malformed or losses",
    )?;
    let skip = if resumed {
        (0..).take_while(|&i| chunk_path(&dir, i).exists()).count()
    } else {
        0
    };
    let file = File::open(input).map_err(|e| io_error(input, e))?;
    let mut sink = ChunkFiles {
        dir: &dir,
        on_chunk,
        rows: 0,
    };
    let summary = match map_chunks(map, BufReader::new(file), &options, skip, &mut sink) {
        Ok(s) => s,
        Err(e @ SlipError::MalformedInput { .. }) => {
            // Bad input is not resumable: leave nothing behind.
            let _ = std::fs::remove_dir_all(&dir);
            return Err(e);
        }
        Err(e) => return Err(e),
    };
    let mut out = AtomicFile::create(output)?;
    let chunks = (0..).take_while(|&i| chunk_path(&dir, i).exists()).count();
    for path in
        std::iter::once(dir.join("header.csv")).chain((0..chunks).map(|i| chunk_path(&dir, i)))
    {
        let mut f = File::open(&path).map_err(|e| io_error(&path, e))?;
        std::io::copy(&mut f, &mut out).map_err(|e| io_error(output, e))?;
    }
    out.flush().map_err(|e| io_error(output, e))?;
    out.commit()?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    Ok(summary)
}
