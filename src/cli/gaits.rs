//! `slipmap gaits` and `slipmap viability`.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use slipmap::experiments::config::ConfigFile;
use slipmap::experiments::gaits::{merge_gaits, run_gaits, GaitsConfig};
use slipmap::experiments::reproduce::{RunOptions, Shard};
use slipmap::experiments::viability::{
    kernel_extent, merge_viability, run_viability, ViabilityConfig,
};
use slipmap::SlipError;

pub const GAITS_EXAMPLE: &str = "Examples:
  slipmap gaits                              # Seyfarth et al. 2002's setup, into results/gaits/
  slipmap gaits --config gaits.toml --out my-gaits/
  slipmap gaits --resume                     # continue an interrupted run
  slipmap gaits --shard 0/2 --out g0/ && slipmap gaits --shard 1/2 --out g1/
  slipmap gaits --merge g0/ g1/ --out results/gaits/

Writes gaits.csv, report.md, gaits.toml and the figures stable_region and multiplier (PNG and
SVG). The file format is documented in slipmap::experiments::gaits.";

pub const VIABILITY_EXAMPLE: &str = "Examples:
  slipmap viability                          # vibly's SLIP demo, into results/viability/
  slipmap viability --config viability.toml --out my-viability/
  slipmap viability --shard 0/2 --out v0/ && slipmap viability --shard 1/2 --out v1/
  slipmap viability --merge v0/ v1/ --out results/viability/

Writes viability.json, report.md, viability.toml and one figure viability_<method> per map
(PNG and SVG). The file format is documented in slipmap::experiments::viability.";

/// The flags shared by both studies.
#[derive(Args)]
pub struct StudyArgs {
    /// Study configuration (TOML); default: the built-in study.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory (default: results/gaits or results/viability).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Continue an interrupted run in --out, redoing only its unfinished chunks.
    #[arg(long)]
    resume: bool,
    /// Compute only slice I of N (0-based) and leave it for --merge.
    #[arg(long, value_name = "I/N", conflicts_with = "merge")]
    shard: Option<Shard>,
    /// Combine these shard directories into --out instead of computing.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with_all = ["config", "resume"])]
    merge: Vec<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Test hook: exit abruptly, as if killed, once this many chunks are on disk.
const ABORT_AFTER: &str = "SLIPMAP_TEST_ABORT_AFTER_CHUNKS";

impl StudyArgs {
    fn out(&self, default: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| Path::new("results").join(default))
    }

    fn options(&self) -> RunOptions {
        RunOptions {
            resume: self.resume,
            shard: self.shard,
        }
    }
}

/// Calls `on_chunk` hooks: the test hook that simulates a kill.
fn chunk_hook() -> impl FnMut(usize) {
    let abort_after: Option<usize> = std::env::var(ABORT_AFTER).ok().and_then(|v| v.parse().ok());
    let mut done = 0;
    move |_| {
        done += 1;
        if abort_after == Some(done) {
            std::process::exit(3);
        }
    }
}

/// A library study run: configuration, output folder, options, progress, chunk hook.
type Runner<C, R> =
    fn(&C, &Path, RunOptions, &(dyn Fn(u64) + Sync), &mut dyn FnMut(usize)) -> Result<R, SlipError>;

/// How a study runs: its default output folder, configuration and progress units.
struct Study<C, R> {
    name: &'static str,
    work: fn(&C) -> u64,
    run: Runner<C, R>,
    merge: fn(&[PathBuf], &Path) -> Result<R, SlipError>,
}

impl<C: ConfigFile + Default, R> Study<C, R> {
    /// Runs (with a progress bar) or merges, as the flags say; returns the output folder.
    fn execute(&self, args: &StudyArgs) -> Result<(PathBuf, R)> {
        let out = args.out(self.name);
        if !args.merge.is_empty() {
            let run = (self.merge)(&args.merge, &out)?;
            return Ok((out, run));
        }
        let config: C = super::reproduce::read_config(args.config.as_deref())?;
        let bar = super::progress::bar(args.quiet, (self.work)(&config), self.name);
        let run = (self.run)(
            &config,
            &out,
            args.options(),
            &|n| bar.inc(n),
            &mut chunk_hook(),
        )?;
        bar.finish_and_clear();
        Ok((out, run))
    }
}

pub fn run_gaits_command(args: StudyArgs) -> Result<()> {
    let (out, run) = Study {
        name: "gaits",
        work: GaitsConfig::work,
        run: run_gaits,
        merge: merge_gaits,
    }
    .execute(&args)?;
    report(&out, run.records.as_ref(), &run.files, |records| {
        let reference = &run.reference;
        let of_reference = records.iter().filter(|r| &r.method == reference);
        println!(
            "{reference}: {} of {} cells hold a self-stable gait",
            of_reference
                .clone()
                .filter(|r| r.stable().is_some())
                .count(),
            of_reference.count()
        );
        println!("{:<24} {:>22}", "method", "classified differently");
        for a in &run.accuracy {
            println!(
                "{:<24} {:>15} of {}",
                a.method, a.classified_differently, a.cells
            );
        }
    });
    Ok(())
}

pub fn run_viability_command(args: StudyArgs) -> Result<()> {
    let (out, run) = Study {
        name: "viability",
        work: ViabilityConfig::work,
        run: run_viability,
        merge: merge_viability,
    }
    .execute(&args)?;
    report(&out, run.result.as_ref(), &run.files, |r| {
        println!(
            "{:<24} {:>14} {:>14}",
            "method", "viable states", "kernel s range"
        );
        for m in &r.methods {
            let (range, count) = kernel_extent(&r.states, &m.kernel.viable_states)
                .map_or(("empty".to_string(), 0), |(a, b, n)| {
                    (format!("{a:.3}–{b:.3}"), n)
                });
            println!("{:<24} {count:>14} {range:>14}", m.name);
        }
    });
    Ok(())
}

/// Prints where a shard left its chunks, or a finished run's summary (`print`) and the files
/// it wrote.
fn report<T>(out: &Path, finished: Option<T>, files: &[PathBuf], print: impl FnOnce(T)) {
    match finished {
        None => println!("shard written to {}", out.join("chunks").display()),
        Some(result) => {
            print(result);
            println!("wrote {} files to {}", files.len(), out.display());
        }
    }
}
