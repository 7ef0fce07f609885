//! `slipmap reproduce` and `slipmap merge` as library calls.
//!
//! The grid is cut into chunks of whole neutral-angle triples (so no neutral search is shared
//! between chunks). Each finished chunk is written to `OUT/chunks/chunk-NNNNN.csv` at once, so
//! an interrupted run loses at most the chunks in progress: `--resume` redoes only the missing
//! ones. A shard (`--shard I/N`) computes a contiguous slice of the chunks and stops there;
//! [`merge`] assembles shards. A complete run assembles its chunks into the final files and
//! removes the chunk directory. Because every file is a function of the condition records
//! alone (the timings in `summary.json` aside), resumed, sharded and uninterrupted runs give
//! the same bytes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::config::StudyConfig;
use super::figures::render_all;
use super::output::{read_conditions, report_markdown, summary_json, write_conditions};
use super::stats::{Parameters, Summary};
use super::study::{Condition, Study};
use crate::error::SlipError;
use crate::io::checkpoint::{open_chunk_dir, read_manifest, write_atomic};
use crate::io::io_error;
use crate::stance::MethodSpec;

/// Neutral-angle triples per chunk: 64 × 20 = 1280 conditions on the paper's grid, 20 chunks.
pub const CHUNK_TRIPLES: usize = 64;

/// Name of the directory of finished chunks inside the output directory.
pub const CHUNK_DIR: &str = "chunks";

/// One of `count` slices of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = SlipError;

    /// Parses `I/N` with `0 ≤ I < N`.
    fn from_str(s: &str) -> Result<Self, SlipError> {
        let bad = |rule: &str| SlipError::InvalidOption {
            name: "shard",
            value: s.to_string(),
            rule: rule.to_string(),
        };
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| bad("must be I/N, e.g. 0/3"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I must be a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N must be a whole number"))?;
        if count == 0 || index >= count {
            return Err(bad("needs 0 ≤ I < N"));
        }
        Ok(Shard { index, count })
    }
}

/// How to run.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Continue from the chunks an earlier, interrupted run left in the output directory.
    pub resume: bool,
    /// Compute only this slice and leave its chunks for [`merge`].
    pub shard: Option<Shard>,
}

/// The record of a chunk directory: which study, which chunks belong to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Manifest {
    config: StudyConfig,
    chunk_triples: usize,
    shard: Option<Shard>,
}

/// Seconds per phase of one chunk.
type PhaseTimes = BTreeMap<String, f64>;

/// What a finished call produced.
pub struct Reproduction {
    /// The statistics (also in `summary.json`); `None` for a shard.
    pub summary: Option<Summary>,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Chunks computed by this call (not resumed or merged).
    pub computed_chunks: usize,
}

fn write_file(path: PathBuf, bytes: &[u8]) -> Result<PathBuf, SlipError> {
    write_atomic(&path, bytes)?;
    Ok(path)
}

fn chunk_count(study: &Study) -> usize {
    study.grid.neutral_len().div_ceil(CHUNK_TRIPLES)
}

fn chunk_range(study: &Study, chunk: usize) -> std::ops::Range<usize> {
    let per = CHUNK_TRIPLES * study.grid.relative_angle.count;
    chunk * per..((chunk + 1) * per).min(study.grid.len())
}

fn chunk_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.csv"))
}

fn timing_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.timing.json"))
}

fn method_names(config: &StudyConfig) -> Vec<String> {
    config.methods.iter().map(|m| m.name.clone()).collect()
}

/// The summary of finished `conditions` under `config`, with the given phase timings.
pub fn summarize(
    config: &StudyConfig,
    conditions: &[Condition],
    timing_s: BTreeMap<String, f64>,
) -> Summary {
    let p = &config.parameters;
    Summary::from_conditions(
        &config.grid,
        Parameters {
            mass: p.mass,
            leg_length: p.leg_length,
            gravity: p.gravity,
            validity: config.validity,
        },
        &method_names(config),
        conditions,
        timing_s,
    )
}

/// The chunks of `shard` (all of them without a shard).
fn owned_chunks(total: usize, shard: Option<Shard>) -> std::ops::Range<usize> {
    match shard {
        None => 0..total,
        Some(s) => s.index * total / s.count..(s.index + 1) * total / s.count,
    }
}

/// Runs the study of `config` into `out_dir`: its chunks, and then (unless a shard) the final
/// `conditions.csv`, `summary.json`, figures, `report.md` and `study.toml` (the configuration,
/// which `slipmap reproduce --config study.toml` reruns). `progress` receives units of
/// [`Study::work`]; `on_chunk` is called after each chunk is safely on disk.
pub fn reproduce(
    config: &StudyConfig,
    out_dir: &Path,
    options: RunOptions,
    progress: &(dyn Fn(u64) + Sync),
    on_chunk: &mut dyn FnMut(usize),
) -> Result<Reproduction, SlipError> {
    let study = config.study()?;
    let dir = out_dir.join(CHUNK_DIR);
    let manifest = Manifest {
        config: config.clone(),
        chunk_triples: CHUNK_TRIPLES,
        shard: options.shard,
    };
    open_chunk_dir(&dir, &manifest, options.resume, "configuration or shard")?;
    let names = method_names(config);
    let mut computed = 0;
    for chunk in owned_chunks(chunk_count(&study), options.shard) {
        if chunk_path(&dir, chunk).exists() {
            progress(study.work(&chunk_range(&study, chunk)));
            continue;
        }
        let (conditions, timing) = study.run(chunk_range(&study, chunk), progress)?;
        let mut times = PhaseTimes::new();
        times.insert("neutral_angles".into(), timing.neutral);
        times.insert("truth".into(), timing.truth);
        for (name, t) in names.iter().zip(&timing.methods) {
            times.insert(format!("method_{name}"), *t);
        }
        let mut csv = Vec::new();
        write_conditions(&mut csv, &names, &conditions, true)?;
        // Timing first: a chunk counts as done once its conditions file exists.
        write_file(
            timing_path(&dir, chunk),
            serde_json::to_string(&times)
                .expect("timings serialize")
                .as_bytes(),
        )?;
        write_file(chunk_path(&dir, chunk), &csv)?;
        computed += 1;
        on_chunk(chunk);
    }
    if options.shard.is_some() {
        return Ok(Reproduction {
            summary: None,
            files: vec![dir],
            computed_chunks: computed,
        });
    }
    let mut done = assemble(config, std::slice::from_ref(&dir), out_dir)?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    done.computed_chunks = computed;
    Ok(done)
}

/// Combines the chunk directories of shards (`DIR/chunks`, or the chunk directories
/// themselves) into the final files in `out_dir`, exactly as a single run would have written
/// them. Errors when the shards are of different studies or chunks are missing.
pub fn merge(dirs: &[PathBuf], out_dir: &Path) -> Result<Reproduction, SlipError> {
    let chunk_dirs: Vec<PathBuf> = dirs
        .iter()
        .map(|d| {
            if d.join("manifest.json").exists() {
                d.clone()
            } else {
                d.join(CHUNK_DIR)
            }
        })
        .collect();
    let mut config: Option<StudyConfig> = None;
    for d in &chunk_dirs {
        let m: Manifest = read_manifest(d)?.ok_or_else(|| SlipError::Io {
            path: d.display().to_string(),
            message: "no manifest.json: not the output of `reproduce --shard`".into(),
        })?;
        if m.chunk_triples != CHUNK_TRIPLES {
            return Err(io_error(d, "written by a version with another chunk size"));
        }
        match &config {
            Some(c) if *c != m.config => {
                return Err(io_error(d, "is a shard of a different study configuration"))
            }
            Some(_) => {}
            None => config = Some(m.config),
        }
    }
    let config = config.ok_or_else(|| SlipError::InvalidOption {
        name: "merge",
        value: String::new(),
        rule: "needs at least one shard directory".into(),
    })?;
    assemble(&config, &chunk_dirs, out_dir)
}

/// Reads every chunk of the study from `dirs` and writes the final files.
fn assemble(
    config: &StudyConfig,
    dirs: &[PathBuf],
    out_dir: &Path,
) -> Result<Reproduction, SlipError> {
    let study = config.study()?;
    let names = method_names(config);
    let mut conditions = Vec::with_capacity(study.grid.len());
    let mut timing_s = BTreeMap::new();
    for chunk in 0..chunk_count(&study) {
        let found = dirs.iter().find(|d| chunk_path(d, chunk).exists());
        let dir = found.ok_or_else(|| {
            io_error(
                &chunk_path(Path::new("<shards>"), chunk),
                "missing: no shard directory holds this chunk",
            )
        })?;
        let path = chunk_path(dir, chunk);
        let file = std::fs::File::open(&path).map_err(|e| io_error(&path, e))?;
        let (methods, mut rows) = read_conditions(std::io::BufReader::new(file))?;
        if methods != names || rows.iter().map(|c| c.index).ne(chunk_range(&study, chunk)) {
            return Err(io_error(&path, "does not hold this chunk of this study"));
        }
        conditions.append(&mut rows);
        let tpath = timing_path(dir, chunk);
        let times: PhaseTimes = std::fs::read_to_string(&tpath)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        for (phase, t) in times {
            *timing_s.entry(phase).or_insert(0.0) += t;
        }
    }
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    let clock = Instant::now();
    let mut summary = summarize(config, &conditions, BTreeMap::new());
    timing_s.insert("statistics".into(), clock.elapsed().as_secs_f64());
    let clock = Instant::now();
    let example = study.stride_example(&config.example)?;
    // The maps that are not the paper's get figures of their own beside the paper's.
    let new_methods: Vec<String> = config
        .methods
        .iter()
        .filter(|m| matches!(m.spec, MethodSpec::GravityAveraged(_)))
        .map(|m| m.name.clone())
        .collect();
    let figures = render_all(&summary, example.as_ref(), &new_methods, out_dir)?;
    timing_s.insert("figures".into(), clock.elapsed().as_secs_f64());
    let computed: f64 = timing_s.values().sum();
    timing_s.insert("total".into(), computed);
    summary.timing_s = timing_s;
    let mut csv = Vec::new();
    write_conditions(&mut csv, &names, &conditions, true)?;
    // The report names the command that reruns this study from its own files, whatever
    // argv produced it (a single run, a resumed one or merged shards).
    let command = if *config == StudyConfig::default() {
        "slipmap reproduce   # or: cargo run --release -- reproduce"
    } else {
        "slipmap reproduce --config study.toml"
    };
    let mut files: Vec<PathBuf> = figures
        .iter()
        .flat_map(|(stem, _)| ["png", "svg"].map(|ext| out_dir.join(format!("{stem}.{ext}"))))
        .collect();
    files.extend([
        write_file(out_dir.join("conditions.csv"), &csv)?,
        write_file(
            out_dir.join("summary.json"),
            summary_json(&summary).as_bytes(),
        )?,
        write_file(out_dir.join("study.toml"), config.to_toml().as_bytes())?,
        write_file(
            out_dir.join("report.md"),
            report_markdown(&summary, &figures, command).as_bytes(),
        )?,
    ]);
    Ok(Reproduction {
        summary: Some(summary),
        files,
        computed_chunks: 0,
    })
}
