//! Resumable, shardable runs of a grid cut into chunks, for the gaits and viability studies:
//! the chunk directory and its manifest are [`crate::io::checkpoint`]'s, the slices
//! [`Shard`]s as in `reproduce`.
//!
//! Each finished chunk is one JSON file `chunk-NNNNN.json` of its records, so an
//! interrupted run loses only the chunks in progress and `--resume` redoes only those. A
//! record round-trips through JSON exactly (shortest float representation), so resumed,
//! sharded and uninterrupted runs produce the same bytes.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::config::{check_methods, MethodConfig};
use super::reproduce::{RunOptions, Shard, CHUNK_DIR};
use crate::error::SlipError;
use crate::io::checkpoint::{open_chunk_dir, read_manifest, write_atomic};
use crate::io::io_error;
use crate::stance::StanceMap;

/// What a chunk directory belongs to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Manifest<C> {
    /// The study kind (`gaits`, `viability`), so that merging refuses the other's shards.
    study: String,
    config: C,
    chunks: usize,
    shard: Option<Shard>,
}

fn chunk_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.json"))
}

/// Runs the `chunks` chunks of `config` (those of the shard in `options`) in
/// `out_dir/chunks`, computing the missing ones with `compute`, in order; `skipped(chunk)` is
/// called for each chunk found finished, `done(chunk)` after each computed one is on disk.
/// Returns every record of the study, or `None` for a shard (its chunks stay for
/// [`merge_chunks`]). A complete run removes its chunk directory.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_chunks<C, T>(
    study: &str,
    config: &C,
    chunks: usize,
    out_dir: &Path,
    options: RunOptions,
    mut compute: impl FnMut(usize) -> Result<Vec<T>, SlipError>,
    mut skipped: impl FnMut(usize),
    mut done: impl FnMut(usize),
) -> Result<Option<Vec<T>>, SlipError>
where
    C: Serialize + DeserializeOwned + PartialEq + Clone,
    T: Serialize + DeserializeOwned,
{
    let dir = out_dir.join(CHUNK_DIR);
    let manifest = Manifest {
        study: study.to_string(),
        config: config.clone(),
        chunks,
        shard: options.shard,
    };
    open_chunk_dir(&dir, &manifest, options.resume, "configuration or shard")?;
    for chunk in Shard::slice(options.shard, chunks) {
        let path = chunk_path(&dir, chunk);
        if path.exists() {
            skipped(chunk);
            continue;
        }
        let records = compute(chunk)?;
        let json = serde_json::to_string(&records).map_err(|e| io_error(&path, e))?;
        write_atomic(&path, json.as_bytes())?;
        done(chunk);
    }
    if options.shard.is_some() {
        return Ok(None);
    }
    let records = read_chunks(chunks, std::slice::from_ref(&dir))?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    Ok(Some(records))
}

/// The configuration and every record of the shards `dirs` of a `study` (each `DIR/chunks`
/// or the chunk directory itself). Errors when they are of different configurations or a
/// chunk is missing.
pub(crate) fn merge_chunks<C, T>(study: &str, dirs: &[PathBuf]) -> Result<(C, Vec<T>), SlipError>
where
    C: DeserializeOwned + PartialEq,
    T: DeserializeOwned,
{
    let chunk_dirs: Vec<PathBuf> = dirs.iter().map(|d| chunk_dir_of(d)).collect();
    let (config, chunks) = common_config(&chunk_dirs, "configuration", |d| {
        let m: Manifest<C> = read_manifest(d)?
            .filter(|m: &Manifest<C>| m.study == study)
            .ok_or_else(|| {
                SlipError::file(
                    d.display(),
                    format!("not a shard of `slipmap {study} --shard`"),
                )
            })?;
        Ok((m.config, m.chunks))
    })?;
    Ok((config, read_chunks(chunks, &chunk_dirs)?))
}

/// The chunk directory of a shard given as its output directory or as the chunk directory
/// itself (the one with the manifest).
pub(crate) fn chunk_dir_of(dir: &Path) -> PathBuf {
    if dir.join("manifest.json").exists() {
        dir.to_path_buf()
    } else {
        dir.join(CHUNK_DIR)
    }
}

/// The one configuration of the shards `dirs`, each read by `config_of`: an error naming the
/// first shard of a different `what`, or when `dirs` is empty.
pub(crate) fn common_config<C: PartialEq>(
    dirs: &[PathBuf],
    what: &str,
    mut config_of: impl FnMut(&Path) -> Result<C, SlipError>,
) -> Result<C, SlipError> {
    let mut first: Option<C> = None;
    for d in dirs {
        let config = config_of(d)?;
        match &first {
            Some(c) if *c != config => {
                let message = format!("is a shard of a different {what}");
                return Err(io_error(d, message.as_str()));
            }
            Some(_) => {}
            None => first = Some(config),
        }
    }
    first.ok_or_else(|| SlipError::InvalidOption {
        name: "merge",
        value: String::new(),
        rule: "needs at least one shard directory".into(),
    })
}

fn read_chunks<T: DeserializeOwned>(chunks: usize, dirs: &[PathBuf]) -> Result<Vec<T>, SlipError> {
    let mut records = Vec::new();
    for chunk in 0..chunks {
        let path = dirs
            .iter()
            .map(|d| chunk_path(d, chunk))
            .find(|p| p.exists())
            .ok_or_else(|| {
                io_error(
                    &chunk_path(Path::new("<shards>"), chunk),
                    "missing: no shard directory holds this chunk",
                )
            })?;
        let text = std::fs::read_to_string(&path).map_err(|e| io_error(&path, e))?;
        let mut part: Vec<T> = serde_json::from_str(&text).map_err(|e| io_error(&path, e))?;
        records.append(&mut part);
    }
    Ok(records)
}

/// Checks the methods of a comparison: at least one (the reference, first), each valid.
pub(crate) fn check_compared_methods(methods: &[MethodConfig]) -> Result<(), SlipError> {
    if methods.is_empty() {
        return Err(SlipError::InvalidOption {
            name: "methods",
            value: String::new(),
            rule: "needs at least one method (the first is the reference)".into(),
        });
    }
    check_methods(methods)
}

/// The maps of `methods`, in order.
pub(crate) fn build_maps(methods: &[MethodConfig]) -> Result<Vec<Box<dyn StanceMap>>, SlipError> {
    methods.iter().map(|m| m.spec.build()).collect()
}

/// The paths of the figures `stems` in `out_dir`, PNG and SVG each.
pub(crate) fn figure_paths<S: AsRef<str>>(
    out_dir: &Path,
    stems: impl IntoIterator<Item = S>,
) -> Vec<PathBuf> {
    stems
        .into_iter()
        .flat_map(|stem| ["png", "svg"].map(|ext| out_dir.join(format!("{}.{ext}", stem.as_ref()))))
        .collect()
}

/// Writes the files `files` into `out_dir` (atomically) and returns their paths after those
/// of the figures `stems` (PNG and SVG each).
pub(crate) fn write_outputs<S: AsRef<str>, T: AsRef<[u8]>>(
    out_dir: &Path,
    stems: impl IntoIterator<Item = S>,
    files: &[(&str, T)],
) -> Result<Vec<PathBuf>, SlipError> {
    let mut paths = figure_paths(out_dir, stems);
    for (name, text) in files {
        let path = out_dir.join(name);
        write_atomic(&path, text.as_ref())?;
        paths.push(path);
    }
    Ok(paths)
}
