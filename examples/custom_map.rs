//! A stance map of your own, outside the crate, compared with the exact map through the same
//! door as the built-in ones.
//!
//! `cargo run --release --example custom_map`
//!
//! The map here is the classic "spring-only" approximation: gravity is ignored during stance,
//! so angular momentum and energy without gravity are conserved and the stance is symmetric
//! about the bottom: the leg lifts off mirrored, `θ_lo = −θ_td`, `ṙ_lo = −ṙ_td`,
//! `θ̇_lo = θ̇_td`. Exact only for symmetric stances; its error grows with the asymmetry.

use slipmap::apex_map::apex_return_map;
use slipmap::neutral::neutral_angle;
use slipmap::stance::{ExactStance, StanceMap, StanceResult};
use slipmap::{ApexState, PolarState, SlipError, SlipParams};

struct Mirror;

impl StanceMap for Mirror {
    fn name(&self) -> &str {
        "mirror"
    }

    fn reference(&self) -> &str {
        "symmetric (gravity-free) stance: the liftoff state mirrors the touchdown state"
    }

    fn liftoff(&self, _params: &SlipParams, td: &PolarState) -> Result<StanceResult, SlipError> {
        let liftoff = PolarState {
            angle: -td.angle,
            length_rate: -td.length_rate,
            ..*td
        };
        Ok(StanceResult::lifted_off(liftoff, None, None))
    }
}

fn main() -> Result<(), SlipError> {
    let params = SlipParams::paper(500.0)?;
    let apex = ApexState::new(1.2, 4.0)?;
    let exact = ExactStance::default();
    let neutral = neutral_angle(&exact, &params, &apex)?
        .angle()
        .expect("this condition has a neutral angle");
    println!("true neutral angle {neutral:.6} rad");
    println!(
        "{:>10} {:>12} {:>12} {:>10}",
        "θ_rel", "true y_a'", "mirror y_a'", "PE_ap %"
    );
    for relative in [-0.2, -0.1, 0.0, 0.1, 0.2] {
        let angle = neutral + relative;
        let truth = apex_return_map(&exact, &params, &apex, angle)?;
        let ours = apex_return_map(&Mirror, &params, &apex, angle)?;
        if let (Some(t), Some(m)) = (truth.next_apex, ours.next_apex) {
            let pe = slipmap::apex_map::apex_error(&t, &m);
            println!(
                "{relative:>10.2} {:>12.6} {:>12.6} {pe:>10.3}",
                t.height, m.height
            );
        }
    }
    Ok(())
}
