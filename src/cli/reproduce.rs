use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use slipmap::experiments::config::StudyConfig;
use slipmap::experiments::output::PAPER_VALID;
use slipmap::experiments::reproduce::reproduce;

pub const EXAMPLE: &str = "Examples:
  slipmap reproduce                        # the paper's study, into results/
  slipmap reproduce --config study.toml --out my-study/

Writes conditions.csv, summary.json, report.md and the figures (PNG and SVG).
The study file format is documented in slipmap::experiments::config.";

#[derive(Args)]
pub struct ReproduceArgs {
    /// Study configuration (TOML); default: the paper's study.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: ReproduceArgs) -> Result<()> {
    let config = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            StudyConfig::from_toml(&text).with_context(|| format!("in {}", path.display()))?
        }
        None => StudyConfig::default(),
    };
    let study = config.study()?;
    let work = study.work(&(0..study.grid.len()));
    let bar = super::progress::bar(args.quiet, work, "reproduce");
    let command = std::iter::once("slipmap".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let done = reproduce(&config, &args.out, &command, &|n| bar.inc(n))?;
    bar.finish_and_clear();
    let s = &done.summary;
    println!(
        "{} of {} conditions valid (paper: {} of {})",
        s.valid, s.total, PAPER_VALID.0, PAPER_VALID.1
    );
    println!(
        "{:<24} {:>8} {:>10} {:>10} {:>10} {:>10}",
        "method", "failures", "PE_ap mean", "PE_ap max", "PE_lov mean", "PE_lov max"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    for key in &s.method_order {
        let m = &s.methods[key];
        println!(
            "{key:<24} {:>8} {:>10} {:>10} {:>11} {:>10}",
            m.failures,
            f(m.pe_ap.mean),
            f(m.pe_ap.max),
            f(m.pe_lov.mean),
            f(m.pe_lov.max)
        );
    }
    let total = s.timing_s.get("total").copied().unwrap_or(0.0);
    println!(
        "{:.2} s; wrote {} files to {}",
        total,
        done.files.len(),
        args.out.display()
    );
    Ok(())
}
