//! Subcommands. Exit codes: 0 success, 1 failure, 2 usage error (clap), 3 no result (the
//! command ran, but the physics has no answer: see [`Status::NoResult`]).

mod gaits;
mod map;
mod neutral;
mod progress;
mod reproduce;
mod serve;
mod simulate;
mod speed_control;
mod terrain;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use slipmap::stance::{BottomRule, MeanPoint, MethodSpec, StanceMap};

#[derive(Parser)]
#[command(
    name = "slipmap",
    version,
    about = "Exact and approximate stance maps of the spring-loaded inverted pendulum (SLIP)",
    long_about = "Exact and approximate stance maps of the spring-loaded inverted pendulum \
                  (SLIP), and the accuracy study of Arslan, Saranli & Morgul (ICRA 2009).\n\n\
                  Conventions: SI units; leg angle from the vertical, positive with the toe \
                  ahead of the hip.\n\n\
                  Exit status: 0 success; 1 error (message on stderr); 2 usage error; 3 no \
                  result: the command ran but the physics has no answer (`neutral` finds no \
                  neutral angle, `simulate` ends before its last stride is `ok`)."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
}

#[derive(Subcommand)]
enum Command {
    /// Apply a stance map to every row of a CSV file (the batch interface).
    #[command(after_help = map::EXAMPLE)]
    Map(map::MapArgs),
    /// Run several strides from an apex and write the apex sequence (and trajectory).
    #[command(after_help = simulate::EXAMPLE)]
    Simulate(simulate::SimulateArgs),
    /// Reproduce the accuracy study of the paper (Section IV).
    #[command(after_help = reproduce::EXAMPLE)]
    Reproduce(reproduce::ReproduceArgs),
    /// Combine the shards of `reproduce --shard I/N` (or `terrain --shard I/N`) into the
    /// final files.
    #[command(after_help = reproduce::MERGE_EXAMPLE)]
    Merge(reproduce::MergeArgs),
    /// The neutral touchdown angle (symmetric stance) of a map.
    #[command(after_help = neutral::EXAMPLE)]
    Neutral(neutral::NeutralArgs),
    /// Periodic gaits, their stability and survival over stiffness and angle of attack.
    #[command(after_help = gaits::GAITS_EXAMPLE)]
    Gaits(gaits::StudyArgs),
    /// Viability kernel and measure on a state-action grid (vibly's definition).
    #[command(after_help = gaits::VIABILITY_EXAMPLE)]
    Viability(gaits::StudyArgs),
    /// Closed-loop running over rough terrain: every controller against the exact plant.
    #[command(after_help = terrain::EXAMPLE)]
    Terrain(terrain::TerrainArgs),
    /// Speed control with energy regulation on a damped leg: a schedule of commanded apex
    /// speeds against the exact plant.
    #[command(after_help = speed_control::EXAMPLE)]
    SpeedControl(speed_control::SpeedControlArgs),
    /// Serve the browser explorer on loopback: one stride through the maps, their errors and a
    /// multi-stride run.
    #[command(after_help = serve::EXAMPLE)]
    Serve(serve::ServeArgs),
}

/// The apex a step starts from.
#[derive(Args, Clone, Debug)]
pub struct ApexArgs {
    /// Apex height (m).
    #[arg(long, allow_negative_numbers = true)]
    apex_height: f64,
    /// Apex horizontal speed (m/s).
    #[arg(long, allow_negative_numbers = true)]
    apex_speed: f64,
}

impl ApexArgs {
    fn apex(&self) -> Result<slipmap::ApexState> {
        Ok(slipmap::ApexState::new(self.apex_height, self.apex_speed)?)
    }
}

/// The body's parameters other than the (per-stride) stiffness.
#[derive(Args, Clone, Debug)]
pub struct BodyArgs {
    /// Body mass (kg).
    #[arg(long, default_value_t = slipmap::SlipParams::PAPER_MASS, allow_negative_numbers = true)]
    mass: f64,
    /// Rest leg length (m).
    #[arg(long, default_value_t = slipmap::SlipParams::PAPER_LEG_LENGTH, allow_negative_numbers = true)]
    leg_length: f64,
    /// Gravity (m/s²).
    #[arg(long, default_value_t = slipmap::SlipParams::PAPER_GRAVITY, allow_negative_numbers = true)]
    gravity: f64,
    #[command(flatten)]
    losses: LossArgs,
}

impl BodyArgs {
    /// The body with leg stiffness `stiffness` and energy input `energy_input` (J).
    fn params(&self, stiffness: f64, energy_input: f64) -> Result<slipmap::SlipParams> {
        let builder = slipmap::SlipParams::builder(stiffness)
            .mass(self.mass)
            .leg_length(self.leg_length)
            .gravity(self.gravity);
        Ok(self.losses.losses(energy_input).apply(builder)?.build()?)
    }
}

/// The leg's damping and liftoff rule (SPEC §7); each command declares its own
/// `--energy-input` (one value, or one per stride).
#[derive(Args, Clone, Debug)]
pub struct LossArgs {
    /// Leg damping c (N·s/m, ≥ 0; default 0): the leg force is k (l0 − r) − c ṙ. Only the exact
    /// method models it.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "damping_ratio")]
    damping: Option<f64>,
    /// Leg damping as the damping ratio ζ = c / (2 sqrt(k m)) (≥ 0), instead of --damping.
    #[arg(long, allow_negative_numbers = true)]
    damping_ratio: Option<f64>,
    /// When the stance ends: rest-length (r = l0) or zero-force (the leg force falls to zero,
    /// before r = l0 with damping).
    #[arg(long, default_value = "rest-length")]
    liftoff: slipmap::LiftoffRule,
}

impl LossArgs {
    fn losses(&self, energy_input: f64) -> slipmap::model::Losses {
        slipmap::model::Losses {
            damping: self.damping,
            damping_ratio: self.damping_ratio,
            energy_input,
            liftoff: self.liftoff,
        }
    }
}

/// Help of every `--energy-input`.
const ENERGY_INPUT_HELP: &str = "Energy ΔE (J) the leg actuator adds in each stance (negative: \
removes), by a stiffness switch at maximum compression; default 0. Only the exact method models it";

/// How to choose and configure a stance map.
#[derive(Args, Clone, Debug)]
pub struct MethodArgs {
    /// Stance map.
    #[arg(long, default_value = "exact", value_parser = MethodSpec::NAMES)]
    method: String,
    /// Integration tolerance (exact; the same as --option tolerance=…).
    #[arg(long, allow_negative_numbers = true)]
    tolerance: Option<f64>,
    /// Iterations of each half (schwind; default 10).
    #[arg(long)]
    iterations: Option<usize>,
    /// Bottom leg length rule (schwind): quartic or geyer.
    #[arg(long)]
    bottom: Option<BottomRule>,
    /// Mean-value point rule (schwind): printed or turning-point.
    #[arg(long)]
    mean_point: Option<MeanPoint>,
    /// An option of the method, as in a study file's [[methods]] table (repeatable), e.g.
    /// --option passes=2 --option torque=trapezoid for gravity-averaged. Each key must be an
    /// option of --method; docs/study-file.md lists them.
    #[arg(long = "option", value_name = "KEY=VALUE")]
    options: Vec<String>,
}

/// A command-line value as the JSON value a study file would hold: a number or a boolean when
/// it reads as one, a string otherwise.
fn option_value(text: &str) -> serde_json::Value {
    serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .filter(|v| v.is_number() || v.is_boolean())
        .unwrap_or_else(|| serde_json::Value::String(text.to_string()))
}

impl MethodArgs {
    /// The method and options the flags name; an option of another method is an error.
    fn spec(&self) -> Result<MethodSpec> {
        let method = &self.method;
        let serde_json::Value::Object(mut table) =
            serde_json::to_value(MethodSpec::from_name(method)?)?
        else {
            unreachable!("a method serializes as a table")
        };
        let known: Vec<String> = table.keys().filter(|k| *k != "method").cloned().collect();
        let flags = [
            (
                "--tolerance",
                "tolerance",
                self.tolerance.map(|t| t.to_string()),
            ),
            (
                "--iterations",
                "iterations",
                self.iterations.map(|n| n.to_string()),
            ),
            ("--bottom", "bottom", self.bottom.map(|b| b.to_string())),
            (
                "--mean-point",
                "mean-point",
                self.mean_point.map(|m| m.to_string()),
            ),
        ];
        let mut given = std::collections::BTreeSet::new();
        for (flag, key, value) in flags {
            let Some(value) = value else { continue };
            anyhow::ensure!(
                known.iter().any(|k| k == key),
                "{flag} is not an option of --method {method}"
            );
            given.insert(key.to_string());
            table.insert(key.to_string(), option_value(&value));
        }
        for option in &self.options {
            let (key, value) = option
                .split_once('=')
                .with_context(|| format!("--option {option}: expected KEY=VALUE"))?;
            let key = key.trim();
            anyhow::ensure!(
                known.iter().any(|k| k == key),
                "--option {option}: {method} has {}",
                if known.is_empty() {
                    "no options".to_string()
                } else {
                    format!("the options {}", known.join(", "))
                }
            );
            anyhow::ensure!(given.insert(key.to_string()), "option {key} is given twice");
            table.insert(key.to_string(), option_value(value.trim()));
        }
        let spec: MethodSpec = serde_json::from_value(serde_json::Value::Object(table))
            .with_context(|| format!("the options of --method {method}"))?;
        spec.build()?;
        Ok(spec)
    }

    fn build(&self) -> Result<Box<dyn StanceMap>> {
        Ok(self.spec()?.build()?)
    }
}

/// How a command that ran to the end finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The answer was computed (exit status 0).
    Success,
    /// The command ran correctly but the physics has no answer: no neutral angle, or a
    /// simulation that ended before its last stride was `ok` (exit status 3). Outputs are
    /// complete and say why.
    NoResult,
}

pub fn run(cli: Cli) -> Result<Status> {
    if let Some(threads) = cli.threads {
        anyhow::ensure!(threads >= 1, "--threads must be at least 1, got {threads}");
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()
            .context("starting the thread pool")?;
    }
    let success = |()| Status::Success;
    match cli.command {
        Command::Map(args) => map::run(args).map(success),
        Command::Simulate(args) => simulate::run(args),
        Command::Reproduce(args) => reproduce::run(args).map(success),
        Command::Merge(args) => reproduce::run_merge(args).map(success),
        Command::Neutral(args) => neutral::run(args),
        Command::Gaits(args) => gaits::run_gaits_command(args).map(success),
        Command::Viability(args) => gaits::run_viability_command(args).map(success),
        Command::Terrain(args) => terrain::run_terrain(args).map(success),
        Command::SpeedControl(args) => speed_control::run_speed_control(args).map(success),
        Command::Serve(args) => serve::run(args).map(success),
    }
}
