//! The damped approximate map against the exact damped stance ([`ExactStance`]): liftoff
//! states and next apexes on moderate running steps, with damping, an energy input and both
//! liftoff rules, and on the lossless model against the gravity-corrected map.
//!
//! Each bound is the worst error measured on these steps (printed with `--nocapture`), raised
//! by about half again, so that it catches regressions without flagging rounding.

use slipmap::apex_map::{apex_error, apex_return_map};
use slipmap::stance::{stance, Damped, ExactStance, GravityCorrected, StanceMap};
use slipmap::{ApexState, LiftoffRule, PolarState, SlipParams};

/// Moderate running steps of the paper's body: touchdown angle, radial and angular rates.
const STEPS: [(f64, f64, f64); 6] = [
    (0.35, -1.2, -2.8),
    (0.2, -0.8, -4.0),
    (0.45, -2.0, -1.5),
    (0.3, -0.5, -5.0),
    (0.25, -1.0, -3.5),
    (0.4, -1.5, -2.0),
];

fn params(k: f64, zeta: f64, energy: f64, liftoff: LiftoffRule) -> SlipParams {
    SlipParams::builder(k)
        .damping_ratio(zeta)
        .energy_input(energy)
        .liftoff(liftoff)
        .build()
        .unwrap()
}

/// The worst liftoff errors of the damped map over the steps: angle (rad), and the Cartesian
/// liftoff velocity relative to the true speed.
fn worst_liftoff_errors(params: &SlipParams) -> (f64, f64) {
    let (exact, map) = (ExactStance::default(), Damped::default());
    let mut worst = (0.0_f64, 0.0_f64);
    for (angle, length_rate, angle_rate) in STEPS {
        let td = PolarState {
            length: 1.0,
            angle,
            length_rate,
            angle_rate,
        };
        let truth = stance(&exact, params, &td).unwrap();
        let predicted = stance(&map, params, &td).unwrap();
        let (Some(t), Some(p)) = (truth.liftoff_cartesian(), predicted.liftoff_cartesian()) else {
            panic!(
                "{td:?}: {:?} against {:?}",
                predicted.outcome(),
                truth.outcome()
            );
        };
        let angle_error =
            (predicted.liftoff().unwrap().angle - truth.liftoff().unwrap().angle).abs();
        let speed_error = (p.vx - t.vx).hypot(p.vy - t.vy) / t.vx.hypot(t.vy);
        worst = (worst.0.max(angle_error), worst.1.max(speed_error));
    }
    worst
}

#[test]
fn damped_liftoffs_follow_the_exact_stance() {
    // (ζ, ΔE, rule, bound on the angle error, bound on the velocity error); measured worst:
    // 1.26e-3, 2.43e-3 | 1.97e-3, 1.52e-2 | 5.62e-4, 2.57e-3 | 4.14e-4, 1.87e-3 |
    // 1.11e-3, 4.07e-3 | 7.80e-4, 2.70e-3.
    let cases = [
        (0.1, 0.0, LiftoffRule::RestLength, 1.9e-3, 3.6e-3),
        (0.3, 0.0, LiftoffRule::RestLength, 3.0e-3, 2.3e-2),
        (0.2, 1.5, LiftoffRule::RestLength, 8.5e-4, 3.9e-3),
        (0.1, 0.5, LiftoffRule::RestLength, 6.2e-4, 2.8e-3),
        (0.2, 0.0, LiftoffRule::ZeroForce, 1.7e-3, 6.1e-3),
        (0.3, 1.0, LiftoffRule::ZeroForce, 1.2e-3, 4.1e-3),
    ];
    for (zeta, energy, rule, angle_bound, speed_bound) in cases {
        let (angle, speed) = worst_liftoff_errors(&params(500.0, zeta, energy, rule));
        println!("ζ = {zeta}, ΔE = {energy} J, {rule}: worst angle {angle:.2e} rad, velocity {speed:.2e}");
        assert!(
            angle < angle_bound && speed < speed_bound,
            "{angle} {speed}"
        );
    }
}

/// Mean apex position error (%) of `map` over a small grid of running apexes at the
/// neutral-ish touchdown angles of the paper's study, against the exact map.
fn mean_apex_error(map: &dyn StanceMap, params: &SlipParams) -> f64 {
    let exact = ExactStance::default();
    let mut errors = Vec::new();
    for height in [1.1, 1.3] {
        for speed in [2.0, 3.0, 4.0, 5.0] {
            for angle in [0.15, 0.25, 0.35] {
                let apex = ApexState::new(height, speed).unwrap();
                let truth = apex_return_map(&exact, params, &apex, angle).unwrap();
                let step = apex_return_map(map, params, &apex, angle).unwrap();
                if let (Some(t), Some(a)) = (truth.next_apex, step.next_apex) {
                    errors.push(apex_error(&t, &a));
                }
            }
        }
    }
    assert!(errors.len() > 12, "{} steps reach an apex", errors.len());
    errors.iter().sum::<f64>() / errors.len() as f64
}

#[test]
fn without_losses_the_damped_map_beats_the_gravity_corrected_map() {
    // Measured: 0.069 % against 1.556 % (k = 300), 0.014 % against 0.714 % (k = 800).
    for k in [300.0, 800.0] {
        let lossless = SlipParams::paper(k).unwrap();
        let damped = mean_apex_error(&Damped::default(), &lossless);
        let corrected = mean_apex_error(&GravityCorrected, &lossless);
        println!("k = {k}: mean PE_ap damped {damped:.3} %, gravity-corrected {corrected:.3} %");
        assert!(damped < corrected / 5.0, "{damped} {corrected}");
    }
}

#[test]
fn damped_apexes_stay_within_the_studys_target() {
    // The shipped study's target is a mean PE_ap of at most 0.5 % (docs/damped-study.toml);
    // measured 0.073, 0.100 and 0.107 %.
    for zeta in [0.1, 0.2, 0.3] {
        let p = params(500.0, zeta, 0.0, LiftoffRule::RestLength);
        let error = mean_apex_error(&Damped::default(), &p);
        println!("ζ = {zeta}: mean PE_ap {error:.3} %");
        assert!(error < 0.5, "{error}");
    }
}
