use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use slipmap::experiments::config::{ConfigFile, StudyConfig};
use slipmap::experiments::output::paper_valid;
use slipmap::experiments::reproduce::{merge, reproduce, ChunkedRun, RunOptions, Shard};
use slipmap::experiments::stats::Summary;

pub const EXAMPLE: &str = "Examples:
  slipmap reproduce                        # the paper's study, into results/
  slipmap reproduce --config study.toml --out my-study/
  slipmap reproduce --resume               # continue an interrupted run
  slipmap reproduce --shard 0/3 --out shard-0/   # one third of the grid (then: slipmap merge)

Writes conditions.csv, summary.json, report.md, study.toml and the figures (PNG and SVG).

Study file (TOML; every section and key optional, defaults shown; docs/study-file.md):
  [grid]                 # count values from min to max, both included
  apex_height    = { min = 1.1,   max = 1.5,    count = 5 }   # m
  apex_speed     = { min = 0.0,   max = 8.0,    count = 17 }  # m/s
  stiffness      = { min = 125.0, max = 1000.0, count = 15 }  # N/m
  relative_angle = { min = -0.4,  max = 0.4,    count = 20 }  # rad from neutral
  damping_ratio  = { min = 0.0,   max = 0.0,    count = 1 }   # leg ζ (docs/damped-study.toml)
  [parameters]
  mass = 1.0
  leg_length = 1.0
  gravity = 9.81
  truth_tolerance = 1e-12
  # damping = 0.0        # N·s/m, or damping_ratio = ζ (SPEC §7; only exact models losses)
  energy_input = 0.0     # J per stance
  liftoff = \"rest-length\" # or \"zero-force\"
  [validity]
  max_compression = 0.25 # of l0
  min_next_apex = 1.0    # in l0
  [example]              # the stride of stride_example
  apex_height = 1.2
  apex_speed = 4.0
  stiffness = 500.0
  relative_angle = 0.2
  [[methods]]            # one per map; none given: the paper's maps and gravity-averaged
  name = \"schwind-3\"     # key in every output (default: the method)
  method = \"schwind\"     # exact, geyer, gravity-corrected, schwind, gravity-averaged, damped
  iterations = 3         # the method's options, as for --option
Errors name the line. Grid points that break a rule (apex height <= 0, speed < 0,
stiffness <= 0) are conditions with invalid_reason = invalid_input. With damping_ratio > 0 the
maps that do not model leg losses are evaluated on the damping_ratio = 0 conditions only.";

pub const MERGE_EXAMPLE: &str = "Example:
  for i in 0 1 2; do slipmap reproduce --shard $i/3 --out shard-$i; done
  slipmap merge shard-0 shard-1 shard-2 --out results/";

#[derive(Args)]
pub struct ReproduceArgs {
    /// Study configuration (TOML); default: the paper's study.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    #[command(flatten)]
    run: ChunkedRunArgs,
}

/// How a long, chunked computation runs: resumed, sharded, quiet.
#[derive(Args)]
pub struct ChunkedRunArgs {
    /// Continue an interrupted run in --out, redoing only its unfinished chunks.
    #[arg(long)]
    resume: bool,
    /// Compute only slice I of N (0-based) and leave it for `slipmap merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl ChunkedRunArgs {
    /// The library's run options.
    pub fn options(&self) -> RunOptions {
        RunOptions {
            resume: self.resume,
            shard: self.shard,
        }
    }
}

#[derive(Args)]
pub struct MergeArgs {
    /// Shard output directories (from `reproduce --shard` or `terrain --shard`).
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
}

/// The configuration in the TOML file `path`, or the built-in one without a file.
pub(super) fn read_config<T: ConfigFile + Default>(path: Option<&Path>) -> Result<T> {
    match path {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            T::from_toml(&text).with_context(|| format!("in {}", path.display()))
        }
        None => Ok(T::default()),
    }
}

pub fn run(args: ReproduceArgs) -> Result<()> {
    let config: StudyConfig = read_config(args.config.as_deref())?;
    let study = config.study()?;
    let work = study.work(&(0..study.grid.len()));
    let bar = super::progress::bar(args.run.quiet, work, "reproduce");
    let options = args.run.options();
    // A hidden bar still reads the clock on every increment: skip it altogether.
    let shown = |n| bar.inc(n);
    let progress: &(dyn Fn(u64) + Sync) = if bar.is_hidden() { &|_| {} } else { &shown };
    let done = reproduce(&config, &args.out, options, progress, &mut |_| {})?;
    bar.finish_and_clear();
    report(&done, "chunks", &args.out, print_summary);
    Ok(())
}

pub fn run_merge(args: MergeArgs) -> Result<()> {
    if args
        .shards
        .iter()
        .all(|d| slipmap::experiments::terrain::is_shard(d))
    {
        return super::terrain::run_merge(&args.shards, &args.out);
    }
    let done = merge(&args.shards, &args.out)?;
    report(&done, "chunks", &args.out, print_summary);
    Ok(())
}

/// Prints a finished run's summary with `print`, or for a shard how many chunks it computed,
/// counted in `unit`s (what one chunk holds); then the files written to `out`.
pub(super) fn report<S>(done: &ChunkedRun<S>, unit: &str, out: &Path, print: impl FnOnce(&S)) {
    match &done.summary {
        Some(s) => print(s),
        None => println!("shard: {} {unit} computed", done.computed_chunks),
    }
    println!("wrote {} files to {}", done.files.len(), out.display());
}

fn print_summary(s: &Summary) {
    match paper_valid(s) {
        Some((valid, total)) => println!(
            "{} of {} conditions valid (paper: {valid} of {total})",
            s.valid, s.total
        ),
        None => println!("{} of {} conditions valid", s.valid, s.total),
    }
    println!(
        "{:<24} {:>8} {:>11} {:>11} {:>11} {:>11}",
        "method", "failures", "PE_ap mean", "PE_ap max", "PE_lov mean", "PE_lov max"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    for key in &s.method_order {
        let m = &s.methods[key];
        println!(
            "{key:<24} {:>8} {:>11} {:>11} {:>11} {:>11}",
            m.failures,
            f(m.pe_ap.mean),
            f(m.pe_ap.max),
            f(m.pe_lov.mean),
            f(m.pe_lov.max)
        );
    }
    let t = |k: &str| s.timing_s.get(k).copied().unwrap_or(0.0);
    println!(
        "compute {:.2} s (neutral angles {:.2} s, truth {:.2} s)",
        t("total"),
        t("neutral_angles"),
        t("truth")
    );
}
