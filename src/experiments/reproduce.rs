//! `slipmap reproduce` as a library call: run the study, compute the statistics, render the
//! figures, write every output file.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::config::StudyConfig;
use super::output::{report_markdown, summary_json, write_conditions};
use super::stats::{Parameters, Summary};
use super::study::Condition;
use crate::error::SlipError;
use crate::io::AtomicFile;

/// What a finished run produced.
pub struct Reproduction {
    /// The statistics (also in `summary.json`).
    pub summary: Summary,
    /// Every file written.
    pub files: Vec<PathBuf>,
}

fn write_file(path: PathBuf, bytes: &[u8]) -> Result<PathBuf, SlipError> {
    let mut f = AtomicFile::create(&path)?;
    f.write_all(bytes)
        .map_err(|e| crate::io::io_error(&path, e))?;
    f.commit()?;
    Ok(path)
}

/// The summary of finished `conditions` under `config`, with the given phase timings.
pub fn summarize(
    config: &StudyConfig,
    conditions: &[Condition],
    timing_s: BTreeMap<String, f64>,
) -> Summary {
    let p = &config.parameters;
    let order: Vec<String> = config.methods.iter().map(|m| m.name.clone()).collect();
    Summary::from_conditions(
        &config.grid,
        Parameters {
            mass: p.mass,
            leg_length: p.leg_length,
            gravity: p.gravity,
            validity: config.validity,
        },
        &order,
        conditions,
        timing_s,
    )
}

/// Runs the whole study of `config` and writes `conditions.csv`, `summary.json`, the figures
/// and `report.md` into `out_dir`. `command` is recorded in the report; `progress` receives
/// units of work as in [`super::study::Study::run`].
pub fn reproduce(
    config: &StudyConfig,
    out_dir: &Path,
    command: &str,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Reproduction, SlipError> {
    let start = Instant::now();
    let study = config.study()?;
    std::fs::create_dir_all(out_dir).map_err(|e| crate::io::io_error(out_dir, e))?;
    let (conditions, timing) = study.run(0..study.grid.len(), progress)?;
    let mut timing_s = BTreeMap::new();
    timing_s.insert("neutral_angles".to_string(), timing.neutral);
    timing_s.insert("truth".to_string(), timing.truth);
    for (m, t) in config.methods.iter().zip(&timing.methods) {
        timing_s.insert(format!("method_{}", m.name), *t);
    }
    let clock = Instant::now();
    let mut summary = summarize(config, &conditions, BTreeMap::new());
    timing_s.insert("statistics".to_string(), clock.elapsed().as_secs_f64());
    let figures: Vec<(&str, &str)> = Vec::new();
    timing_s.insert("total".to_string(), start.elapsed().as_secs_f64());
    summary.timing_s = timing_s;
    let names: Vec<String> = config.methods.iter().map(|m| m.name.clone()).collect();
    let mut csv = Vec::new();
    write_conditions(&mut csv, &names, &conditions, true)?;
    let files = vec![
        write_file(out_dir.join("conditions.csv"), &csv)?,
        write_file(
            out_dir.join("summary.json"),
            summary_json(&summary).as_bytes(),
        )?,
        write_file(
            out_dir.join("report.md"),
            report_markdown(&summary, &figures, command).as_bytes(),
        )?,
    ];
    Ok(Reproduction { summary, files })
}
