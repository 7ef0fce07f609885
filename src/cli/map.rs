use std::io::{BufReader, Read, Write};
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use slipmap::io::{batch, AtomicFile};

pub const EXAMPLE: &str = "Example:
  printf 'apex_height,apex_speed,touchdown_angle,stiffness\\n1.2,3,0.25,500\\n' > in.csv
  slipmap map --method exact --input in.csv --output out.csv

Input columns: apex_height, apex_speed, touchdown_angle (rad), stiffness, and optionally
mass, leg_length, gravity (defaults 1, 1, 9.81); other columns are copied through.
'-' means stdin or stdout.";

#[derive(Args)]
pub struct MapArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    /// Input CSV ('-' for stdin).
    #[arg(long)]
    input: PathBuf,
    /// Output CSV ('-' for stdout); written under a temporary name and renamed when complete.
    #[arg(long)]
    output: PathBuf,
    /// Rows read, evaluated in parallel and written at a time.
    #[arg(long, default_value_t = batch::DEFAULT_CHUNK_ROWS)]
    chunk_rows: usize,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: MapArgs) -> Result<()> {
    let map = args.method.build()?;
    let input: Box<dyn Read> = if args.input.as_os_str() == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(&args.input)
            .with_context(|| format!("opening {}", args.input.display()))?;
        Box::new(BufReader::new(file))
    };
    let progress = super::progress::counter(args.quiet, "rows");
    let tick = |rows| progress.set_position(rows);
    let summary = if args.output.as_os_str() == "-" {
        let stdout = std::io::BufWriter::new(std::io::stdout().lock());
        batch::map_csv(&*map, input, stdout, args.chunk_rows, tick)
            .with_context(|| format!("reading {}", args.input.display()))?
    } else {
        let mut out = AtomicFile::create(&args.output)?;
        let summary = batch::map_csv(&*map, input, &mut out, args.chunk_rows, tick)
            .with_context(|| format!("reading {}", args.input.display()))?;
        out.flush()?;
        out.commit()?;
        summary
    };
    progress.finish_and_clear();
    if !args.quiet {
        let counts: Vec<String> = summary
            .outcomes
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        eprintln!("{} rows: {}", summary.rows, counts.join(", "));
    }
    Ok(())
}
