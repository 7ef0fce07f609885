//! Deadbeat control over rough terrain with an approximate map as the model and the exact
//! simulator as the plant, next to the exact oracle and the fixed neutral angle.
//!
//! `cargo run --release --example rough_terrain`

use slipmap::control::closed_loop::run_trial;
use slipmap::control::spec::Nominal;
use slipmap::control::{Controller, Deadbeat, DeadbeatOptions, FixedAngle, Target};
use slipmap::stance::{ExactStance, GravityCorrected};
use slipmap::terrain::{RandomTerrain, SplitMix64, WorldApex};
use slipmap::{ApexState, SlipError, SlipParams};

fn main() -> Result<(), SlipError> {
    let params = SlipParams::builder(20_000.0)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .build()?; // m, l0, k, g
    let nominal = Nominal::of(&params, &ApexState::new(1.0, 5.0)?)?;
    // Steps 0.5–1.5 m long with levels within ±7.5 cm (15 % roughness), after 1 m of flat.
    let ground = RandomTerrain {
        roughness: 0.15,
        step_length: [0.5, 1.5],
        run_up: 1.0,
        length: 400.0,
    }
    .generate(params.leg_length(), &mut SplitMix64::new(7))?;
    let start = WorldApex {
        t: 0.0,
        x: 0.0,
        height: 1.0,
        speed: 5.0,
    };
    let target = Target::ApexHeight(1.0);
    let options = DeadbeatOptions::default();
    let mut controllers: Vec<(&str, Box<dyn Controller>)> = vec![
        (
            "fixed neutral angle",
            Box::new(FixedAngle::new(nominal.angle)?),
        ),
        (
            "deadbeat, gravity-corrected model",
            Box::new(Deadbeat::new(
                GravityCorrected::new(),
                target,
                nominal.angle,
                options,
            )?),
        ),
        (
            "deadbeat, exact model (oracle)",
            Box::new(Deadbeat::new(
                ExactStance::default(),
                target,
                nominal.angle,
                options,
            )?),
        ),
    ];
    for (label, controller) in &mut controllers {
        let trial = run_trial(
            &ExactStance::default(),
            controller.as_mut(),
            &params,
            &ground,
            &start,
            100,
            1.0,
            false,
        )?;
        println!(
            "{label:<36} {:>3} strides, {:<18} RMS apex error {:.2} mm ({:.2} mm where reachable)",
            trial.survived,
            trial.outcome.as_str(),
            1e3 * trial.rms_error().unwrap_or(f64::NAN),
            1e3 * trial.reachable_rms_error().unwrap_or(f64::NAN),
        );
    }
    Ok(())
}
