use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;
use slipmap::experiments::figures::render_simulation;
use slipmap::flight::touchdown_height;
use slipmap::io::AtomicFile;
use slipmap::simulate::{simulate, Controls, Simulation};
use slipmap::Outcome;

pub const EXAMPLE: &str = "Examples:
  slipmap simulate --apex-height 1.2 --apex-speed 3 --touchdown-angle 0.25 --stiffness 500 \\
      --strides 10 --output apexes.csv
  slipmap simulate --apex-height 1.2 --apex-speed 3 --touchdown-angle 0.25,0.2,0.3 \\
      --stiffness 500 --output - --trajectory path.csv --sample-dt 0.002
  slipmap simulate --apex-height 1.2 --apex-speed 3 --touchdown-angle 0.25 --stiffness 500 \\
      --damping-ratio 0.1 --energy-input 0.6 --strides 10 --output apexes.csv

A single --touchdown-angle, --stiffness or --energy-input is used for every stride; a
comma-separated list gives one value per stride (then --strides defaults to its length).
The leg may be damped (--damping or --damping-ratio) and lift off at rest length or at zero
force (--liftoff); see SPEC §7.

The run stops after the first stride that is not `ok`: it falls (also when its apex is too low
to touch down at its angle), lifts off descending, reverses (bounces backwards: its next apex,
with a negative speed, is the last row), has no stance or no solution. The outcome is in the
stride's row and on stderr; both files are still written in full. Exit status: 0 when every
stride is `ok`, 3 when the run ended early with another outcome, 1 on an error.

--trajectory columns: stride, phase (flight|stance), t, x, y, vx, vy (the body, world frame,
first apex at x = 0), toe_x, leg_length, leg_angle (rad from the vertical, positive with the
toe ahead). The last three are empty in flight, where the massless leg has no state.";

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    #[command(flatten)]
    apex: super::ApexArgs,
    /// Touchdown angle(s) (rad from the vertical, positive with the toe ahead).
    #[arg(long, value_delimiter = ',', num_args = 1.., required = true, allow_negative_numbers = true)]
    touchdown_angle: Vec<f64>,
    /// Leg stiffness(es) (N/m).
    #[arg(long, value_delimiter = ',', num_args = 1.., required = true, allow_negative_numbers = true)]
    stiffness: Vec<f64>,
    /// Energy input(s) ΔE (J) the leg actuator adds in each stance (negative: removes), by a
    /// stiffness switch at maximum compression; default 0. Only the exact method models it.
    #[arg(long, value_delimiter = ',', num_args = 1.., allow_negative_numbers = true)]
    energy_input: Vec<f64>,
    /// Number of strides.
    #[arg(long)]
    strides: Option<usize>,
    #[command(flatten)]
    body: super::BodyArgs,
    /// Apex sequence CSV ('-' for stdout).
    #[arg(long, default_value = "-")]
    output: PathBuf,
    /// Also write the sampled trajectory (flight and stance) to this CSV.
    #[arg(long)]
    trajectory: Option<PathBuf>,
    /// Also draw the strides, like the study's stride example, into this PNG or SVG file
    /// (by its extension).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Sampling interval of the trajectory and the plot (s).
    #[arg(long, default_value_t = 0.005, allow_negative_numbers = true)]
    sample_dt: f64,
}

fn per_stride(name: &str, values: &[f64], strides: usize) -> Result<Vec<f64>> {
    match values.len() {
        1 => Ok(vec![values[0]; strides]),
        n if n >= strides => Ok(values[..strides].to_vec()),
        n => bail!("--{name} lists {n} values but {strides} strides were asked for"),
    }
}

pub fn run(args: SimulateArgs) -> Result<super::Status> {
    let map = args.method.build()?;
    let params = args.body.params(args.stiffness[0], 0.0)?;
    let apex = args.apex.apex()?;
    let listed = args
        .touchdown_angle
        .len()
        .max(args.stiffness.len())
        .max(args.energy_input.len());
    let strides = match (args.strides, listed) {
        (Some(n), _) => n,
        (None, n) if n > 1 => n,
        (None, _) => {
            bail!("--strides is required when a single angle, stiffness and energy input are given")
        }
    };
    anyhow::ensure!(strides >= 1, "--strides must be at least 1");
    let angles = per_stride("touchdown-angle", &args.touchdown_angle, strides)?;
    let stiffnesses = per_stride("stiffness", &args.stiffness, strides)?;
    let mut controls = Controls::per_stride(&angles, &stiffnesses);
    if !args.energy_input.is_empty() {
        let inputs = per_stride("energy-input", &args.energy_input, strides)?;
        controls = Controls::with_energy_inputs(&controls, &inputs);
    }
    let sampled = args.trajectory.is_some() || args.plot.is_some();
    let sample_dt = sampled.then_some(args.sample_dt);
    let sim = simulate(&*map, &params, &apex, &controls, sample_dt)?;
    // The plot first (its directory or format may be wrong), then the trajectory, so that a
    // failure leaves none of the CSV files behind.
    if let Some(path) = &args.plot {
        render_simulation(&sim, &args.method.method, params.leg_length(), path)?;
    }
    let trajectory = match &args.trajectory {
        Some(path) => Some(write_file(path, |w| write_trajectory(&sim, w))?),
        None => None,
    };
    if args.output.as_os_str() == "-" {
        write_apexes(&sim, &mut std::io::stdout().lock())?;
    } else {
        write_file(&args.output, |w| write_apexes(&sim, w))?.commit()?;
    }
    if let Some(t) = trajectory {
        t.commit()?;
    }
    let ok = sim
        .strides
        .iter()
        .take_while(|s| s.outcome == Outcome::Ok)
        .count();
    match sim.strides.last() {
        Some(last) if last.outcome != Outcome::Ok => {
            let why = match last.step {
                None => format!(
                    " (its apex height {} m is not above the touchdown height {} m at \
                     touchdown angle {} rad)",
                    last.start.height,
                    touchdown_height(&params, last.controls.touchdown_angle)?,
                    last.controls.touchdown_angle
                ),
                Some(_) => String::new(),
            };
            eprintln!(
                "{ok} of {strides} strides ok; stride {ok} {}{why}",
                last.outcome
            );
            Ok(super::Status::NoResult)
        }
        _ => {
            eprintln!("{ok} of {strides} strides ok");
            Ok(super::Status::Success)
        }
    }
}

fn write_file(
    path: &PathBuf,
    body: impl FnOnce(&mut AtomicFile) -> Result<()>,
) -> Result<AtomicFile> {
    let mut file = AtomicFile::create(path)?;
    body(&mut file).with_context(|| format!("writing {}", path.display()))?;
    file.flush()?;
    Ok(file)
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

fn write_apexes(sim: &Simulation, out: &mut impl Write) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "stride",
        "t",
        "x",
        "apex_height",
        "apex_speed",
        "touchdown_angle",
        "stiffness",
        "outcome",
    ])?;
    for (i, s) in sim.strides.iter().enumerate() {
        w.write_record([
            i.to_string(),
            s.start.t.to_string(),
            s.start.x.to_string(),
            s.start.height.to_string(),
            s.start.speed.to_string(),
            s.controls.touchdown_angle.to_string(),
            cell(s.controls.stiffness),
            s.outcome.to_string(),
        ])?;
    }
    if let Some(a) = sim.final_apex {
        w.write_record([
            sim.strides.len().to_string(),
            a.t.to_string(),
            a.x.to_string(),
            a.height.to_string(),
            a.speed.to_string(),
            String::new(),
            String::new(),
            String::new(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

fn write_trajectory(sim: &Simulation, out: &mut impl Write) -> Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "stride",
        "phase",
        "t",
        "x",
        "y",
        "vx",
        "vy",
        "toe_x",
        "leg_length",
        "leg_angle",
    ])?;
    for p in &sim.trajectory {
        let leg = p.leg();
        w.write_record([
            p.stride.to_string(),
            format!("{:?}", p.phase).to_lowercase(),
            p.t.to_string(),
            p.body.x.to_string(),
            p.body.y.to_string(),
            p.body.vx.to_string(),
            p.body.vy.to_string(),
            cell(p.toe_x),
            cell(leg.map(|l| l.0)),
            cell(leg.map(|l| l.1)),
        ])?;
    }
    w.flush()?;
    Ok(())
}
