use anyhow::Result;
use clap::Args;
use slipmap::neutral::{neutral_angle, Neutral};
use slipmap::{ApexState, SlipParams};

pub const EXAMPLE: &str = "Example:
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500
  slipmap neutral --apex-height 1.2 --apex-speed 4 --stiffness 500 --method exact

Prints the touchdown angle (rad) whose stance the method predicts symmetric (θ_lo = −θ_td).";

#[derive(Args)]
pub struct NeutralArgs {
    #[command(flatten)]
    method: super::MethodArgs,
    /// Apex height (m).
    #[arg(long, allow_negative_numbers = true)]
    apex_height: f64,
    /// Apex horizontal speed (m/s).
    #[arg(long, allow_negative_numbers = true)]
    apex_speed: f64,
    /// Leg stiffness (N/m).
    #[arg(long, allow_negative_numbers = true)]
    stiffness: f64,
    /// Body mass (kg).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    mass: f64,
    /// Rest leg length (m).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    leg_length: f64,
    /// Gravity (m/s²).
    #[arg(long, default_value_t = 9.81, allow_negative_numbers = true)]
    gravity: f64,
}

pub fn run(args: NeutralArgs) -> Result<()> {
    let map = args.method.build()?;
    let params = SlipParams::new(args.mass, args.leg_length, args.stiffness, args.gravity)?;
    let apex = ApexState::new(args.apex_height, args.apex_speed)?;
    match neutral_angle(&*map, &params, &apex)? {
        Neutral::Angle(a) => println!("{a}"),
        Neutral::None(reason) => println!("none: {reason}"),
    }
    Ok(())
}
