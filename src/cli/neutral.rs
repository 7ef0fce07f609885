use anyhow::Result;
use clap::Args;
use slipmap::neutral::{neutral_angle, Neutral};

pub const EXAMPLE: &str = "Example:
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500 --method exact
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500 --damping-ratio 0.1 \\
      --energy-input 0.5

Prints the touchdown angle (rad) whose stance the method predicts symmetric (θ_lo = −θ_td).
When there is none, says why on stderr, prints nothing on stdout and exits with status 3, so
that `TH=$(slipmap neutral …) || …` never captures a message.";

#[derive(Args)]
pub struct NeutralArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    #[command(flatten)]
    apex: super::ApexArgs,
    /// Leg stiffness (N/m).
    #[arg(long, allow_negative_numbers = true)]
    stiffness: f64,
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0, help = super::ENERGY_INPUT_HELP)]
    energy_input: f64,
    #[command(flatten)]
    body: super::BodyArgs,
}

pub fn run(args: NeutralArgs) -> Result<super::Status> {
    let map = args.method.build()?;
    let params = args.body.params(args.stiffness, args.energy_input)?;
    let apex = args.apex.apex()?;
    Ok(match neutral_angle(&*map, &params, &apex)? {
        Neutral::Angle(a) => {
            println!("{a}");
            super::Status::Success
        }
        Neutral::None(reason) => {
            eprintln!("no neutral angle: {reason}");
            super::Status::NoResult
        }
    })
}
