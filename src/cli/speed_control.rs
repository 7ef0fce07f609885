use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use slipmap::experiments::speed_control::{run, SpeedControlConfig};

pub const EXAMPLE: &str = "Examples:
  slipmap speed-control                    # the built-in run (docs/speed-control.toml), into speed-control/
  slipmap speed-control --config my-run.toml --out my-run/

Writes strides.csv, report.md, speed-control.toml and the figure speed_control (PNG and SVG).
The configuration format is documented in slipmap::experiments::speed_control.";

#[derive(Args)]
pub struct SpeedControlArgs {
    /// Run configuration (TOML); default: the built-in run.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "speed-control")]
    out: PathBuf,
}

pub fn run_speed_control(args: SpeedControlArgs) -> Result<()> {
    let config: SpeedControlConfig = super::reproduce::read_config(args.config.as_deref())?;
    let done = run(&config, &args.out)?;
    println!(
        "{:<10} {:>14} {:>16} {:>14} {:>16}",
        "strides", "speed (m/s)", "strides to 1 %", "overshoot %", "height err (mm)"
    );
    for r in &done.responses {
        println!(
            "{:<10} {:>14} {:>16} {:>14} {:>16.3}",
            format!("{}-{}", r.stride, r.stride + r.strides - 1),
            format!("{} -> {}", r.from_speed, r.target.speed),
            r.strides_to_within
                .map_or_else(|| "not reached".into(), |n| n.to_string()),
            r.overshoot_percent
                .map_or_else(|| "-".into(), |o| format!("{o:.2}")),
            1e3 * r.max_height_error
        );
    }
    println!("wrote {} files to {}", done.files.len(), args.out.display());
    Ok(())
}
