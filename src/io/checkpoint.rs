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

/// The manifest of the chunk directory `dir`, if it has one.
pub fn read_manifest<M: DeserializeOwned>(dir: &Path) -> Result<Option<M>, SlipError> {
    let path = dir.join(MANIFEST);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| io_error(&path, e)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_error(&path, e)),
    }
}

/// Prepares `dir` for a run described by `manifest`. With `resume` and a directory left by a
/// run with the same manifest, its chunks are kept (returns `true`); with `resume` and another
/// manifest, it is an error saying that `what` must match; otherwise the directory starts
/// empty. The manifest is written either way.
pub fn open_chunk_dir<M>(
    dir: &Path,
    manifest: &M,
    resume: bool,
    what: &str,
) -> Result<bool, SlipError>
where
    M: Serialize + DeserializeOwned + PartialEq,
{
    // An unreadable manifest is treated like a different one.
    let previous: Option<M> = read_manifest(dir).unwrap_or(None);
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
