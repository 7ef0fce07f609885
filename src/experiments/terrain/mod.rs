//! `slipmap terrain` as library calls: closed-loop runs of every controller over random (or
//! given) terrain, against the exact plant (SPEC §6).
//!
//! The experiment has one point per controller and roughness, each of `trials` trials of
//! `strides` strides; trial `t` at roughness index `r` runs over the terrain of the stream
//! `(seed, r, t)`, the same for every controller. Each point is one chunk, written to
//! `OUT/terrain-chunks/` as soon as it is done, so that `--resume` redoes only the missing
//! points and `--shard I/N` computes a contiguous slice of them for [`merge`], with the
//! machinery of `reproduce` (its checkpointed chunks and [`Shard`]). Every output is a function
//! of the configuration alone, except the wall-clock column `controller_us_per_stride` of
//! `runs.csv` and `summary.csv`.

pub mod config;
pub mod example;
pub mod output;

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use self::config::{TerrainConfig, TerrainSpec};
#[cfg(feature = "figures")]
use self::example::TerrainExample;
use self::output::{
    read_runs, report_markdown, strides_csv, summarize, summary_csv, write_runs, PointSummary,
    RunRow,
};
use super::chunks::{common_config, write_outputs};
use super::config::ConfigFile;
use super::reproduce::{ChunkedRun, RunOptions, Shard};
use crate::control::closed_loop::{run_trial, Trial};
use crate::control::spec::Nominal;
use crate::error::SlipError;
use crate::io::checkpoint::{open_chunk_dir, read_manifest, write_atomic};
use crate::io::io_error;
use crate::model::SlipParams;
use crate::stance::ExactStance;
use crate::terrain::{SplitMix64, Terrain, WorldApex};

/// Name of the directory of finished chunks inside the output directory.
pub const CHUNK_DIR: &str = "terrain-chunks";

/// The record of a chunk directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Manifest {
    terrain_experiment: TerrainConfig,
    shard: Option<Shard>,
}

/// A validated experiment, ready to run.
pub struct Experiment {
    config: TerrainConfig,
    params: SlipParams,
    nominal: Nominal,
    roughness: Vec<f64>,
    keys: Vec<String>,
    /// The given ground of a `steps` or `profile` experiment.
    fixed: Option<Terrain>,
    plant: ExactStance,
}

impl Experiment {
    /// Validates `config` and finds the nominal gait (the start apex's neutral angle).
    pub fn new(config: &TerrainConfig) -> Result<Self, SlipError> {
        config.check()?;
        let params = config.body.params()?;
        let nominal = Nominal::of(&params, &config.start.apex()?)?;
        let fixed = match config.terrain {
            TerrainSpec::Random { .. } => None,
            _ => Some(config.fixed_terrain()?),
        };
        Ok(Experiment {
            roughness: config.roughness_points()?,
            keys: config.keys(),
            config: config.clone(),
            params,
            nominal,
            fixed,
            plant: ExactStance::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &TerrainConfig {
        &self.config
    }

    /// The body's parameters.
    pub fn params(&self) -> &SlipParams {
        &self.params
    }

    /// The nominal gait the controllers' defaults refer to.
    pub fn nominal(&self) -> Nominal {
        self.nominal
    }

    /// The roughness of each point (fractions of `l0`).
    pub fn roughness(&self) -> &[f64] {
        &self.roughness
    }

    /// Points (= chunks): controllers × roughness values.
    pub fn chunk_count(&self) -> usize {
        self.keys.len() * self.roughness.len()
    }

    /// Units of progress: one per trial.
    pub fn work(&self) -> u64 {
        (self.chunk_count() * self.config.trials) as u64
    }

    /// `(controller index, roughness index)` of a chunk: controller-major, so that
    /// `runs.csv` lists each controller's points together.
    fn point(&self, chunk: usize) -> (usize, usize) {
        (chunk / self.roughness.len(), chunk % self.roughness.len())
    }

    /// The ground of trial `trial` at roughness index `r`.
    pub fn terrain(&self, r: usize, trial: usize) -> Result<Terrain, SlipError> {
        match &self.fixed {
            Some(t) => Ok(t.clone()),
            None => self.config.random_terrain(self.roughness[r])?.generate(
                self.params.leg_length(),
                &mut SplitMix64::stream(self.config.seed, &[r as u64, trial as u64]),
            ),
        }
    }

    /// The start apex, over flat ground at `x = 0`... or over the given ground there.
    fn start(&self, terrain: &Terrain) -> WorldApex {
        WorldApex {
            t: 0.0,
            x: 0.0,
            height: terrain.height_at(0.0) + self.config.start.apex_height,
            speed: self.config.start.apex_speed,
        }
    }

    /// Runs one trial of controller `c` at roughness index `r`.
    pub fn trial(
        &self,
        c: usize,
        r: usize,
        trial: usize,
        record: bool,
    ) -> Result<Trial, SlipError> {
        let terrain = self.terrain(r, trial)?;
        let mut controller = self.config.controllers[c].build(&self.nominal, self.config.target)?;
        run_trial(
            &self.plant,
            controller.as_mut(),
            &self.params,
            &terrain,
            &self.start(&terrain),
            self.config.strides,
            self.target_height(),
            record,
        )
    }

    /// The apex height errors are measured against: the height target, or the start's
    /// apex height when the deadbeat controllers aim at a speed.
    pub fn target_height(&self) -> f64 {
        match self.config.target {
            crate::control::Target::ApexHeight(h) => h,
            crate::control::Target::Speed(_) => self.config.start.apex_height,
        }
    }

    /// The rows of one chunk, its trials in parallel; `progress` gets one unit per trial.
    pub fn run_chunk(
        &self,
        chunk: usize,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<RunRow>, SlipError> {
        let (c, r) = self.point(chunk);
        let spec = &self.config.controllers[c];
        (0..self.config.trials)
            .into_par_iter()
            .map(|t| {
                let trial = self.trial(c, r, t, false)?;
                progress(1);
                Ok(RunRow::new(
                    &self.keys[c],
                    spec,
                    self.roughness[r],
                    t,
                    &trial,
                ))
            })
            .collect()
    }

    /// The example trial, stride by stride, and its figure data.
    pub fn example(&self) -> Result<(Trial, Terrain), SlipError> {
        let e = &self.config.example;
        let c = self
            .keys
            .iter()
            .position(|k| *k == e.controller)
            .expect("validated");
        let r = nearest(&self.roughness, e.roughness);
        Ok((self.trial(c, r, e.trial, true)?, self.terrain(r, e.trial)?))
    }
}

fn nearest(values: &[f64], v: f64) -> usize {
    (0..values.len())
        .min_by(|&a, &b| (values[a] - v).abs().total_cmp(&(values[b] - v).abs()))
        .unwrap_or(0)
}

fn chunk_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("point-{chunk:05}.csv"))
}

/// What a finished [`run`] or [`merge`] produced: the summary per point.
pub type TerrainRun = ChunkedRun<Vec<PointSummary>>;

/// Runs the experiment of `config` into `out_dir`: its chunks and then (unless a shard)
/// `runs.csv`, `summary.csv`, `strides.csv`, the figures, `report.md` and `terrain.toml`
/// (which `slipmap terrain --config terrain.toml` reruns). `progress` gets one unit per
/// trial; `on_chunk` is called after each chunk is on disk.
pub fn run(
    config: &TerrainConfig,
    out_dir: &Path,
    options: RunOptions,
    progress: &(dyn Fn(u64) + Sync),
    on_chunk: &mut dyn FnMut(usize),
) -> Result<TerrainRun, SlipError> {
    let experiment = Experiment::new(config)?;
    let dir = out_dir.join(CHUNK_DIR);
    let manifest = Manifest {
        terrain_experiment: config.clone(),
        shard: options.shard,
    };
    open_chunk_dir(&dir, &manifest, options.resume, "configuration or shard")?;
    let mut computed = 0;
    for chunk in Shard::slice(options.shard, experiment.chunk_count()) {
        if chunk_path(&dir, chunk).exists() {
            progress(config.trials as u64);
            continue;
        }
        let rows = experiment.run_chunk(chunk, progress)?;
        let mut csv = Vec::new();
        write_runs(&mut csv, &rows)?;
        write_atomic(&chunk_path(&dir, chunk), &csv)?;
        computed += 1;
        on_chunk(chunk);
    }
    if options.shard.is_some() {
        return Ok(TerrainRun {
            summary: None,
            files: vec![dir],
            computed_chunks: computed,
        });
    }
    let mut done = assemble(&experiment, std::slice::from_ref(&dir), out_dir)?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    done.computed_chunks = computed;
    Ok(done)
}

/// Whether `dir` holds (or is) the chunk directory of a terrain shard (and not, say, of a
/// `reproduce` shard).
pub fn is_shard(dir: &Path) -> bool {
    read_manifest::<serde_json::Value>(&shard_dir(dir))
        .ok()
        .flatten()
        .is_some_and(|m| m.get("terrain_experiment").is_some())
}

fn shard_dir(dir: &Path) -> PathBuf {
    if dir.join(CHUNK_DIR).is_dir() {
        dir.join(CHUNK_DIR)
    } else {
        dir.to_path_buf()
    }
}

/// Combines the shards of `run --shard` (their output directories or chunk directories)
/// into the final files in `out_dir`, as a single run would have written them.
pub fn merge(dirs: &[PathBuf], out_dir: &Path) -> Result<TerrainRun, SlipError> {
    let chunk_dirs: Vec<PathBuf> = dirs.iter().map(|d| shard_dir(d)).collect();
    let config = common_config(&chunk_dirs, "terrain experiment", |d| {
        let m: Manifest = read_manifest(d)?
            .ok_or_else(|| io_error(d, "no manifest.json: not the output of `terrain --shard`"))?;
        Ok(m.terrain_experiment)
    })?;
    assemble(&Experiment::new(&config)?, &chunk_dirs, out_dir)
}

/// Reads every chunk from `dirs` and writes the final files.
fn assemble(
    experiment: &Experiment,
    dirs: &[PathBuf],
    out_dir: &Path,
) -> Result<TerrainRun, SlipError> {
    let config = experiment.config();
    let mut rows = Vec::with_capacity(experiment.chunk_count() * config.trials);
    for chunk in 0..experiment.chunk_count() {
        let dir = dirs
            .iter()
            .find(|d| chunk_path(d, chunk).exists())
            .ok_or_else(|| {
                io_error(
                    &chunk_path(Path::new("<shards>"), chunk),
                    "missing: no shard directory holds this point",
                )
            })?;
        let path = chunk_path(dir, chunk);
        let file = std::fs::File::open(&path).map_err(|e| io_error(&path, e))?;
        let mut chunk_rows = read_runs(std::io::BufReader::new(file))
            .map_err(|e| SlipError::file(path.display(), e))?;
        let (c, r) = experiment.point(chunk);
        let expected =
            (0..config.trials).map(|t| (experiment.keys[c].as_str(), experiment.roughness[r], t));
        if chunk_rows
            .iter()
            .map(|row| (row.controller.as_str(), row.roughness, row.trial))
            .ne(expected)
        {
            return Err(io_error(
                &path,
                "does not hold this point of this experiment",
            ));
        }
        rows.append(&mut chunk_rows);
    }
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    let summary = summarize(&experiment.keys, experiment.roughness(), &rows);
    let (trial, terrain) = experiment.example()?;
    #[cfg(feature = "figures")]
    let figures = {
        let example = TerrainExample::new(experiment, &trial, &terrain)?;
        crate::experiments::figures::terrain::render_terrain(&summary, &example, out_dir)?
    };
    #[cfg(not(feature = "figures"))]
    let figures: Vec<(&str, &str)> = Vec::new();
    let mut runs = Vec::new();
    write_runs(&mut runs, &rows)?;
    let command = config.rerun_command(
        "slipmap terrain   # or: cargo run --release -- terrain",
        "slipmap terrain --config terrain.toml",
    );
    let files = write_outputs(
        out_dir,
        figures.iter().map(|(stem, _)| stem),
        &[
            ("runs.csv", runs),
            ("summary.csv", summary_csv(&summary)?.into_bytes()),
            (
                "strides.csv",
                strides_csv(experiment, &trial, &terrain)?.into_bytes(),
            ),
            ("terrain.toml", config.to_toml().into_bytes()),
            (
                "report.md",
                report_markdown(experiment, &summary, &figures, command).into_bytes(),
            ),
        ],
    )?;
    Ok(TerrainRun {
        summary: Some(summary),
        files,
        computed_chunks: 0,
    })
}
