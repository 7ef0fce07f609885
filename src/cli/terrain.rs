use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use slipmap::experiments::reproduce::{RunOptions, Shard};
use slipmap::experiments::terrain::config::TerrainConfig;
use slipmap::experiments::terrain::output::PointSummary;
use slipmap::experiments::terrain::{merge, run, Experiment, TerrainRun};

pub const EXAMPLE: &str = "Examples:
  slipmap terrain                          # the built-in experiment, into terrain/
  slipmap terrain --config terrain.toml --out my-run/
  slipmap terrain --resume                 # continue an interrupted run
  slipmap terrain --shard 0/3 --out shard-0/     # a third of the points (then: slipmap merge)

Writes runs.csv, summary.csv, strides.csv, report.md, terrain.toml and the figures (PNG and SVG).
The configuration format is documented in slipmap::experiments::terrain::config.";

#[derive(Args)]
pub struct TerrainArgs {
    /// Experiment configuration (TOML); default: the built-in experiment.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "terrain")]
    out: PathBuf,
    /// Continue an interrupted run in --out, redoing only its unfinished points.
    #[arg(long)]
    resume: bool,
    /// Compute only slice I of N (0-based) and leave it for `slipmap merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Test hook: exit abruptly, as if killed, once this many points are on disk.
const ABORT_AFTER: &str = "SLIPMAP_TEST_ABORT_AFTER_CHUNKS";

pub fn run_terrain(args: TerrainArgs) -> Result<()> {
    let config = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            TerrainConfig::from_toml(&text).with_context(|| format!("in {}", path.display()))?
        }
        None => TerrainConfig::default(),
    };
    let work = Experiment::new(&config)?.work();
    let bar = super::progress::bar(args.quiet, work, "terrain");
    let abort_after: Option<usize> = std::env::var(ABORT_AFTER).ok().and_then(|v| v.parse().ok());
    let mut chunks_done = 0;
    let options = RunOptions {
        resume: args.resume,
        shard: args.shard,
    };
    let done = run(&config, &args.out, options, &|n| bar.inc(n), &mut |_| {
        chunks_done += 1;
        if abort_after == Some(chunks_done) {
            std::process::exit(3);
        }
    })?;
    bar.finish_and_clear();
    report(&done, &args.out);
    Ok(())
}

/// `slipmap merge` of terrain shards.
pub fn run_merge(shards: &[PathBuf], out: &std::path::Path) -> Result<()> {
    let done = merge(shards, out)?;
    report(&done, out);
    Ok(())
}

fn report(done: &TerrainRun, out: &std::path::Path) {
    match &done.summary {
        Some(s) => print_summary(s),
        None => println!("shard: {} points computed", done.computed_chunks),
    }
    println!("wrote {} files to {}", done.files.len(), out.display());
}

fn print_summary(summary: &[PointSummary]) {
    println!(
        "{:<28} {:>9} {:>8} {:>14} {:>9}",
        "controller", "roughness", "success", "RMS error (m)", "us/stride"
    );
    for p in summary {
        println!(
            "{:<28} {:>8.0}% {:>7.0}% {:>14} {:>9.1}",
            p.controller,
            100.0 * p.roughness,
            100.0 * p.success_rate,
            p.rms_apex_error.map_or("-".into(), |e| format!("{e:.3e}")),
            p.controller_us_per_stride
        );
    }
}
