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
//! | `exact` | 9.5e-13, 4.7e-12, 4.3e-13 (integration and the suite's own RK4 neutral angles) | 1e-11 |

mod suite;

use slipmap::stance::{
    BottomRule, ExactStance, Geyer, GravityAveraged, GravityCorrected, MeanPoint, Schwind,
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

stance_suite! {
    exact => (ExactStance::default(), 1e-11),
    geyer => (Geyer, 0.1),
    gravity_corrected => (GravityCorrected, 0.15),
    gravity_averaged => (GravityAveraged::default(), 0.015),
    schwind_default => (Schwind::default(), 0.5),
    schwind_turning_point => (schwind(BottomRule::Quartic, MeanPoint::TurningPoint), 0.25),
    schwind_geyer_bottom => (schwind(BottomRule::Geyer, MeanPoint::Printed), 0.4),
}
