use std::io::{BufReader, Read, Write};
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use slipmap::io::batch::OnMalformed;
use slipmap::io::{batch, resumable, AtomicFile};

pub const EXAMPLE: &str = "Example:
  printf 'apex_height,apex_speed,touchdown_angle,stiffness\\n1.2,3,0.25,500\\n' > in.csv
  slipmap map --method exact --input in.csv --output out.csv

Input columns: apex_height, apex_speed, touchdown_angle (rad), stiffness, and optionally
mass, leg_length, gravity (defaults 1, 1, 9.81) and the leg's losses damping (N·s/m) or
damping_ratio, energy_input (J) and liftoff (rest-length or zero-force), whose defaults are
--damping, --damping-ratio, --energy-input and --liftoff (SPEC §7; a row's damping replaces a
default damping ratio and the other way round). Other columns are copied through. Only the
exact method models losses: another method gives invalid_input rows for them.
'-' means stdin or stdout.

A malformed row (a cell that is not a number, an empty required cell, a ragged row, invalid
UTF-8) stops the run with its line and column and leaves no output. With
--on-malformed invalid it is written as outcome invalid_input, its message giving the line,
column and reason, and the run goes on (the row keeps the header's width).";

#[derive(Args)]
pub struct MapArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    #[command(flatten)]
    losses: super::LossArgs,
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0, help = super::ENERGY_INPUT_HELP)]
    energy_input: f64,
    /// Input CSV ('-' for stdin).
    #[arg(long)]
    input: PathBuf,
    /// Output CSV ('-' for stdout); written under a temporary name and renamed when complete.
    #[arg(long)]
    output: PathBuf,
    /// What to do with a malformed row: fail (stop, write nothing) or invalid (write it as
    /// invalid_input with the line and reason, and go on).
    #[arg(long, default_value = "fail", value_parser = str::parse::<OnMalformed>)]
    on_malformed: OnMalformed,
    /// Rows read, evaluated in parallel and written at a time.
    #[arg(long, default_value_t = batch::DEFAULT_CHUNK_ROWS)]
    chunk_rows: usize,
    /// Continue an interrupted run into the same --output, redoing only unfinished chunks.
    #[arg(long)]
    resume: bool,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: MapArgs) -> Result<()> {
    let spec = args.method.spec()?;
    let map = spec.build()?;
    anyhow::ensure!(args.chunk_rows >= 1, "--chunk-rows must be at least 1");
    let to_stdout = args.output.as_os_str() == "-";
    let options = batch::BatchOptions {
        chunk_rows: args.chunk_rows,
        on_malformed: args.on_malformed,
        losses: args.losses.losses(args.energy_input),
    };
    anyhow::ensure!(
        options.losses.is_lossless() || map.models_losses(),
        "method {} does not model leg damping or an energy input (--damping, --damping-ratio, \
         --energy-input); use a method that does, e.g. --method exact",
        spec.name()
    );
    let progress = super::progress::counter(args.quiet, "rows");
    // A device or a pipe as the output (`/dev/null`) is written as it comes: it has no chunks
    // to keep and must not be replaced by a file.
    let in_place = to_stdout || AtomicFile::writes_in_place(&args.output);
    if args.input.as_os_str() != "-" && !in_place {
        let summary = resumable::map_file(
            &*map,
            &spec,
            &args.input,
            &args.output,
            options,
            args.resume,
            &mut |rows| progress.set_position(rows),
        )
        .with_context(|| format!("mapping {}", args.input.display()))?;
        progress.finish_and_clear();
        print_summary(args.quiet, &summary);
        return Ok(());
    }
    anyhow::ensure!(
        !args.resume,
        "--resume needs regular files for both --input and --output (not '-', a device, a pipe or a directory)"
    );
    let input: Box<dyn Read> = if args.input.as_os_str() == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(&args.input)
            .with_context(|| format!("opening {}", args.input.display()))?;
        Box::new(BufReader::new(file))
    };
    let tick = |rows| progress.set_position(rows);
    let summary = if to_stdout {
        let stdout = std::io::BufWriter::new(std::io::stdout().lock());
        batch::map_csv(&*map, input, stdout, &options, tick)
            .with_context(|| format!("mapping {}", args.input.display()))?
    } else {
        let mut out = AtomicFile::create(&args.output)?;
        let summary = batch::map_csv(&*map, input, &mut out, &options, tick)
            .with_context(|| format!("mapping {}", args.input.display()))?;
        out.flush()?;
        out.commit()?;
        summary
    };
    progress.finish_and_clear();
    print_summary(args.quiet, &summary);
    Ok(())
}

fn print_summary(quiet: bool, summary: &batch::BatchSummary) {
    if quiet {
        return;
    }
    let counts: Vec<String> = summary
        .outcomes
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    let resumed = if summary.resumed_rows > 0 {
        format!(" ({} rows done before and kept)", summary.resumed_rows)
    } else {
        String::new()
    };
    eprintln!("{} rows: {}{resumed}", summary.rows, counts.join(", "));
}
