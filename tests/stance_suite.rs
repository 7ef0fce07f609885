//! The shared stance-map suite ([`suite`]) applied to every approximate map.
//!
//! The asymmetry tolerance of each map is its accuracy on neutral steps: the worst error
//! measured on the suite's neutral conditions (printed with `--nocapture`), rounded up by
//! about half again so that the bound catches regressions without flagging rounding:
//!
//! | map | worst measured (θ, ṙ, θ̇), fraction of the mirror image | tolerance |
//! |---|---|---|
//! | `geyer` | 0.062, 0, 0 (ṙ and θ̇ mirrored by construction) | 0.1 |
//! | `gravity-corrected` | 0.104, 0, 0.041 | 0.15 |
//! | `schwind` | 0.352, 0.011, 0.232: the printed mean point sits near each half's start, far from the bottom where `1/p_r` is singular, so the stance time and sweep come out short | 0.5 |
//! | `schwind-turning-point` | 0.149, 0.010, 0.033 | 0.25 |
//! | `schwind-geyer` | 0.274, 0.009, 0.211 (one condition has no solution) | 0.4 |
//! | `gravity-averaged` | 0.0099, 0.0016, 0.0014 | 0.015 |
//! | `damped` | 0.0068, 0.0028, 0.0072 | 0.011 |
//! | `exact` | 9.5e-13, 4.7e-12, 4.3e-13 (integration and the suite's own RK4 neutral angles) | 1e-11 |
//!
//! The energy bound of each map is its liftoff energy error `|ΔE/E|` on the suite's moderate
//! steps (also printed), measured, then raised by a quarter and rounded up to two digits. Maps
//! whose liftoff rate is solved from the energy sit at rounding level; for them the bound is
//! a few units of rounding (`ε = 2.2e-16`: mean 4ε, worst 16ε) rather than a fraction of the
//! measurement, so that it does not hinge on the last bit:
//!
//! | map | measured mean, worst | bound mean, worst |
//! |---|---|---|
//! | `geyer` | 1.39e-2, 5.33e-2 | 1.8e-2, 6.7e-2 |
//! | `gravity-corrected` | 5.58e-3, 7.43e-2 | 7.0e-3, 9.3e-2 |
//! | `gravity-averaged` | 5.9e-17, 3.1e-16 | 4ε, 16ε |
//! | `damped` | 4.2e-17, 2.6e-16 | 4ε, 16ε |
//! | `schwind`, `schwind-turning-point`, `schwind-geyer` | ≤ 1.2e-17, 1.8e-16 | 4ε, 16ε |
//! | `exact` | 7.06e-13, 2.92e-12 (integrator tolerance 1e-12) | 8.9e-13, 3.7e-12 |

use crate::suite;

use suite::EnergyBound;

use slipmap::stance::{
    BottomRule, Damped, ExactStance, Geyer, GravityAveraged, GravityCorrected, MeanPoint, Schwind,
    SchwindOptions,
};

fn schwind(bottom: BottomRule, mean_point: MeanPoint) -> Schwind {
    Schwind::new(SchwindOptions {
        bottom,
        mean_point,
        ..Default::default()
    })
    .unwrap()
}

/// The bound of the maps whose liftoff energy is exact up to rounding.
const ROUNDING: EnergyBound = EnergyBound {
    mean: 4.0 * f64::EPSILON,
    worst: 16.0 * f64::EPSILON,
};

stance_suite! {
    exact => (ExactStance::default(), 1e-11, EnergyBound { mean: 8.9e-13, worst: 3.7e-12 }),
    geyer => (Geyer, 0.1, EnergyBound { mean: 1.8e-2, worst: 6.7e-2 }),
    gravity_corrected => (GravityCorrected, 0.15, EnergyBound { mean: 7.0e-3, worst: 9.3e-2 }),
    gravity_averaged => (GravityAveraged::default(), 0.015, ROUNDING),
    damped => (Damped::default(), 0.011, ROUNDING),
    schwind_default => (Schwind::default(), 0.5, ROUNDING),
    schwind_turning_point => (schwind(BottomRule::Quartic, MeanPoint::TurningPoint), 0.25, ROUNDING),
    schwind_geyer_bottom => (schwind(BottomRule::Geyer, MeanPoint::Printed), 0.4, ROUNDING),
}
