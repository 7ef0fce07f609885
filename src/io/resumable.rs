//! `slipmap map` on files, interruptible: the output rows go chunk by chunk to
//! `OUTPUT.chunks/rows.csv`, and after each chunk `progress.json` records how many chunks and
//! bytes are finished, so `--resume` cuts the file back to its last finished chunk and goes on
//! from there. The complete file is renamed to `OUTPUT`: the rows are written once, never
//! copied.

use std::fs::{File, OpenOptions};
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::atomic::follow_links;
use super::batch::{map_chunks, BatchOptions, BatchSink, BatchSummary, OnMalformed};
use super::checkpoint::{open_chunk_dir, read_json, write_chunk};
use super::io_error;
use super::AtomicFile;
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

/// How much of `rows.csv` is finished.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Progress {
    chunks: usize,
    bytes: u64,
}

const ROWS: &str = "rows.csv";
const PROGRESS: &str = "progress.json";

/// The directory of finished chunks for `output`.
pub fn chunk_dir(output: &Path) -> PathBuf {
    let name = output
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    output.with_file_name(format!("{name}.chunks"))
}

/// The output file under construction.
struct Rows<'a> {
    dir: &'a Path,
    file: File,
    done: Progress,
    on_chunk: &'a mut dyn FnMut(u64),
    rows: u64,
}

impl Rows<'_> {
    fn write(&mut self, bytes: &[u8]) -> Result<(), SlipError> {
        let path = self.dir.join(ROWS);
        self.file.write_all(bytes).map_err(|e| io_error(&path, e))?;
        self.done.bytes += bytes.len() as u64;
        Ok(())
    }
}

impl BatchSink for Rows<'_> {
    fn header(&mut self, bytes: &[u8]) -> Result<(), SlipError> {
        // A resumed file starts with the header already.
        if self.done.bytes == 0 {
            self.write(bytes)?;
        }
        Ok(())
    }

    fn chunk(&mut self, index: usize, pieces: &[Vec<u8>], rows: u64) -> Result<(), SlipError> {
        for piece in pieces {
            self.write(piece)?;
        }
        self.done.chunks = index + 1;
        // The rows are written before the record that says so; a killed run leaves both, and
        // a resumed run checks the file's length against it.
        let text = serde_json::to_string(&self.done).map_err(|e| io_error(self.dir, e))?;
        write_chunk(&self.dir.join(PROGRESS), text.as_bytes())?;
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
/// run's. A malformed input leaves nothing behind. `output` must be a regular file or not
/// exist yet (a symbolic link to one is followed); write a device or a pipe with
/// [`super::batch::map_csv`].
pub fn map_file<M: StanceMap + ?Sized>(
    map: &M,
    method: &impl Serialize,
    input: &Path,
    output: &Path,
    options: BatchOptions,
    resume: bool,
    on_chunk: &mut dyn FnMut(u64),
) -> Result<BatchSummary, SlipError> {
    if AtomicFile::writes_in_place(output) {
        return Err(io_error(
            output,
            "not a regular file: the finished rows are renamed over the output",
        ));
    }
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
    // The chunks go beside the file a link points to, which the finished rows replace.
    let output = &follow_links(output)?;
    let dir = chunk_dir(output);
    let resumed = open_chunk_dir(
        &dir,
        &manifest,
        resume,
        "input, method, chunk size, --on-malformed or losses",
    )?;
    let rows_path = dir.join(ROWS);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&rows_path)
        .map_err(|e| io_error(&rows_path, e))?;
    let length = file.metadata().map_err(|e| io_error(&rows_path, e))?.len();
    let done = match resumed {
        // A record that cannot be read, or a file shorter than it says (a crash of the
        // machine can leave either), means starting over.
        true => read_json::<Progress>(&dir.join(PROGRESS))
            .unwrap_or(None)
            .filter(|done| done.bytes <= length)
            .unwrap_or_default(),
        false => Progress::default(),
    };
    // Anything after the last finished chunk is cut off and redone.
    file.set_len(done.bytes)
        .and_then(|()| file.seek(SeekFrom::End(0)).map(drop))
        .map_err(|e| io_error(&rows_path, e))?;
    let input_file = File::open(input).map_err(|e| io_error(input, e))?;
    let mut sink = Rows {
        dir: &dir,
        file,
        done,
        on_chunk,
        rows: 0,
    };
    let summary = match map_chunks(map, input_file, &options, done.chunks, &mut sink) {
        Ok(s) => s,
        Err(e @ SlipError::MalformedInput { .. }) => {
            // Bad input is not resumable: leave nothing behind.
            drop(sink);
            let _ = std::fs::remove_dir_all(&dir);
            return Err(e);
        }
        Err(e) => return Err(e),
    };
    sink.file.sync_all().map_err(|e| io_error(&rows_path, e))?;
    std::fs::rename(&rows_path, output).map_err(|e| io_error(output, e))?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    Ok(summary)
}
