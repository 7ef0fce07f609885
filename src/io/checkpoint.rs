//! Directories of finished chunks that let an interrupted run resume: shared by
//! `slipmap map` ([`super::resumable`]) and `slipmap reproduce`
//! ([`crate::experiments::reproduce`]).

use std::io::Write;
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{io_error, AtomicFile};
use crate::error::SlipError;

const MANIFEST: &str = "manifest.json";

/// Writes `bytes` to `path` atomically ([`AtomicFile`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SlipError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes).map_err(|e| io_error(path, e))?;
    f.commit()
}

/// Writes the chunk file `path` atomically but without a sync
/// ([`AtomicFile::commit_without_sync`]): cheap enough for thousands of chunks, and a killed
/// run still leaves whole chunks only. A reader must check a chunk before trusting it, since a
/// crash of the machine can leave one incomplete.
pub fn write_chunk(path: &Path, bytes: &[u8]) -> Result<(), SlipError> {
    stage_chunk(path, bytes)?.commit_without_sync()
}

/// The chunk file `path` with `bytes` written under its temporary name, to be put in place by
/// [`AtomicFile::commit_without_sync`] (as [`write_chunk`] does): the slow part, the writing,
/// can then run in parallel while the cheap commits are made one at a time, in an order the
/// caller chooses.
pub fn stage_chunk(path: &Path, bytes: &[u8]) -> Result<AtomicFile, SlipError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes).map_err(|e| io_error(path, e))?;
    Ok(f)
}

/// The manifest of the chunk directory `dir`, if it has one.
pub fn read_manifest<M: DeserializeOwned>(dir: &Path) -> Result<Option<M>, SlipError> {
    read_json(&dir.join(MANIFEST))
}

/// The JSON file `path`, if it exists.
pub fn read_json<M: DeserializeOwned>(path: &Path) -> Result<Option<M>, SlipError> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| io_error(path, e)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_error(path, e)),
    }
}

fn not_ours(dir: &Path, why: &str) -> SlipError {
    SlipError::file(
        dir.display(),
        format!(
            "exists but is not a chunk directory of this kind of run ({why}); it is left \
             untouched: move it away or choose another output"
        ),
    )
}

/// Prepares `dir` for a run described by `manifest`. With `resume` and a directory left by a
/// run with the same manifest, its chunks are kept (returns `true`); with `resume` and another
/// manifest, it is an error saying that `what` must match; otherwise the directory starts
/// empty. The manifest is written either way. A directory at `dir` without a manifest of type
/// `M` is never removed: that is an error.
pub fn open_chunk_dir<M>(
    dir: &Path,
    manifest: &M,
    resume: bool,
    what: &str,
) -> Result<bool, SlipError>
where
    M: Serialize + DeserializeOwned + PartialEq,
{
    // Only a directory that holds our manifest is ever removed: anything else at that path
    // belongs to someone else.
    let previous: Option<M> = match read_manifest(dir) {
        Ok(None) if dir.exists() => return Err(not_ours(dir, "it has no manifest.json")),
        Ok(previous) => previous,
        Err(_) => return Err(not_ours(dir, "its manifest.json is not one of ours")),
    };
    let resumed = match previous {
        Some(p) if resume && p == *manifest => true,
        Some(_) if resume => {
            return Err(SlipError::InvalidOption {
                name: "resume",
                value: dir.display().to_string(),
                rule: format!(
                    "the interrupted run there had another {what}; remove it or run without \
                     --resume"
                ),
            })
        }
        _ => {
            if dir.exists() {
                std::fs::remove_dir_all(dir).map_err(|e| io_error(dir, e))?;
            }
            false
        }
    };
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let text = serde_json::to_string_pretty(manifest).map_err(|e| io_error(dir, e))?;
    write_atomic(&dir.join(MANIFEST), text.as_bytes())?;
    Ok(resumed)
}
