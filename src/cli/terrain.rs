use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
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
    #[command(flatten)]
    run: super::reproduce::ChunkedRunArgs,
}

pub fn run_terrain(args: TerrainArgs) -> Result<()> {
    let config: TerrainConfig = super::reproduce::read_config(args.config.as_deref())?;
    let work = Experiment::new(&config)?.work();
    let bar = super::progress::bar(args.run.quiet, work, "terrain");
    let options = args.run.options();
    let done = run(&config, &args.out, options, &|n| bar.inc(n), &mut |_| {})?;
    bar.finish_and_clear();
    report(&done, &args.out);
    Ok(())
}

/// `slipmap merge` of terrain shards.
pub fn run_merge(shards: &[PathBuf], out: &Path) -> Result<()> {
    let done = merge(shards, out)?;
    report(&done, out);
    Ok(())
}

/// A terrain chunk is one (controller, roughness) point.
fn report(done: &TerrainRun, out: &Path) {
    super::reproduce::report(done, "points", out, |s| print_summary(s));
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
