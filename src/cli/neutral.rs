use anyhow::Result;
use clap::Args;
use slipmap::neutral::{neutral_angle, Neutral};

pub const EXAMPLE: &str = "Example:
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500 --method exact

Prints the touchdown angle (rad) whose stance the method predicts symmetric (θ_lo = −θ_td).";

#[derive(Args)]
pub struct NeutralArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    #[command(flatten)]
    apex: super::ApexArgs,
    /// Leg stiffness (N/m).
    #[arg(long, allow_negative_numbers = true)]
    stiffness: f64,
    #[command(flatten)]
    body: super::BodyArgs,
}

pub fn run(args: NeutralArgs) -> Result<()> {
    let map = args.method.build()?;
    let params = args.body.params(args.stiffness)?;
    let apex = args.apex.apex()?;
    match neutral_angle(&*map, &params, &apex)? {
        Neutral::Angle(a) => println!("{a}"),
        Neutral::None(reason) => println!("none: {reason}"),
    }
    Ok(())
}
