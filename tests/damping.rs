//! The exact stance with leg damping, an energy input and both liftoff rules, against an
//! independent polar RK4 integration and the energy balance
//! `E_lo = E_td + ΔE − ∫ c ṙ² dt`.

use crate::common;

use common::reference::{self, Reference};
use common::Rng;
use proptest::prelude::*;
use slipmap::apex_map::apex_return_map;
use slipmap::flight::apex_to_touchdown;
use slipmap::stance::{stance, ExactStance};
use slipmap::{ApexState, CartesianState, LiftoffRule, Outcome, PolarState, SlipParams};

/// A damped, actuated body: m 0.2–100 kg, l0 0.3–1.5 m, g 3–25 m/s², k l0/(m g) 10–100,
/// damping ratio ζ, energy input `input` in units of `m g l0`.
fn body(
    rng: &mut Rng,
    zeta: f64,
    input: f64,
    liftoff: LiftoffRule,
) -> (SlipParams, ApexState, f64) {
    let m = rng.log_uniform(0.2, 100.0);
    let l0 = rng.uniform(0.3, 1.5);
    let g = rng.uniform(3.0, 25.0);
    let kappa = rng.log_uniform(10.0, 100.0);
    let params = SlipParams::builder(kappa * m * g / l0)
        .mass(m)
        .leg_length(l0)
        .gravity(g)
        .damping_ratio(zeta)
        .energy_input(input * m * g * l0)
        .liftoff(liftoff)
        .build()
        .unwrap();
    let apex = ApexState::new(
        l0 * rng.uniform(1.05, 1.5),
        rng.uniform(0.3, 2.0) * (g * l0).sqrt(),
    )
    .unwrap();
    // Touchdown angles around the neutral ones of these speeds.
    (params, apex, rng.uniform(0.1, 0.5))
}

/// Total energy in stance: kinetic, gravitational (from the ground) and the spring's, with the
/// leg stiffness `stiffness` at that moment.
fn energy(params: &SlipParams, stiffness: f64, c: &CartesianState) -> f64 {
    let m = params.mass();
    let r = c.x.hypot(c.y);
    0.5 * m * (c.vx * c.vx + c.vy * c.vy)
        + m * params.gravity() * c.y
        + 0.5 * stiffness * (params.leg_length() - r).powi(2)
}

/// What one sampled exact stance shows about its energy.
struct Balance {
    /// `E_td + ΔE − E_lo` (J), the energy the stance lost.
    lost: f64,
    /// `∫ c ṙ² dt` by Simpson's rule on the dense samples (J).
    dissipated: f64,
    /// `E_td` (J), the scale of both.
    scale: f64,
    liftoff: PolarState,
}

/// Runs the exact stance with `intervals` (even) equal sampling intervals and checks the
/// sampled trajectory; `None` when the stance does not lift off.
fn balance(params: &SlipParams, td: &PolarState, intervals: usize) -> Option<Balance> {
    let exact = ExactStance::default();
    let first = exact.run(params, td, None).unwrap();
    let duration = first.result.stance_time()?;
    let dt = duration / intervals as f64;
    let run = exact.run(params, td, Some(dt)).unwrap();
    assert_eq!(
        run.result, first.result,
        "sampling does not change the stance"
    );
    let mut samples = run.samples;
    // The grid's last point may coincide with the liftoff up to rounding: keep the liftoff.
    if samples.len() == intervals + 2 {
        samples.remove(intervals);
    }
    assert_eq!(samples.len(), intervals + 1);
    let c = params.damping();
    let f: Vec<f64> = samples
        .iter()
        .map(|(_, s)| {
            let rd = (s.x * s.vx + s.y * s.vy) / s.x.hypot(s.y);
            c * rd * rd
        })
        .collect();
    let dissipated = dt / 3.0
        * (f[0]
            + f[intervals]
            + (1..intervals)
                .map(|i| if i % 2 == 1 { 4.0 } else { 2.0 } * f[i])
                .sum::<f64>());
    let k = params.stiffness();
    // The stiffness after the switch at the (first and only) bottom.
    let k_d = match run.bottom {
        Some((_, b)) if params.energy_input() != 0.0 => {
            k + 2.0 * params.energy_input() / (params.leg_length() - b.length).powi(2)
        }
        _ => k,
    };
    let e_td = energy(params, k, &td.to_cartesian());
    let e_lo = energy(params, k_d, &samples[intervals].1);
    Some(Balance {
        lost: e_td + params.energy_input() - e_lo,
        dissipated,
        scale: e_td,
        liftoff: run.result.liftoff().unwrap(),
    })
}

fn touchdown(params: &SlipParams, apex: &ApexState, angle: f64) -> PolarState {
    apex_to_touchdown(params, apex, angle).unwrap().state
}

#[test]
fn damped_and_actuated_stances_agree_with_an_independent_polar_rk4() {
    let exact = ExactStance::default();
    let mut rng = Rng::new(2010);
    let (mut compared, mut switched, mut early) = (0, 0, 0);
    for i in 0..60 {
        let rule = LiftoffRule::ALL[i % 2];
        let zeta = rng.uniform(0.0, 0.4);
        let input = rng.uniform(-0.02, 0.2);
        let (params, apex, angle) = body(&mut rng, zeta, input, rule);
        let td = touchdown(&params, &apex, angle);
        let ours = match stance(&exact, &params, &td) {
            Ok(ours) => ours,
            Err(e) => {
                // Only a negative input can remove more than the spring stores.
                assert!(input < 0.0 && e.to_string().contains("energy_input"), "{e}");
                continue;
            }
        };
        let l0 = params.leg_length();
        let v_scale = (params.gravity() * l0).sqrt();
        // Dimensionless RK4 step 2e-4: global error ~1e-14, far below the 1e-9 checked.
        match reference::stance(&params, &td, 2e-4) {
            Reference::Falls => assert_eq!(ours.outcome(), Outcome::Falls, "{params:?}"),
            Reference::Liftoff(lo, t, r_min) => {
                let got = ours.liftoff().expect("lifts off like the reference");
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale;
                let (vx, vy) = lo.velocity();
                let (ovx, ovy) = got.velocity();
                assert!(close(got.angle, lo.angle, 1.0), "θ {got:?} {lo:?}");
                assert!(close(got.length, lo.length, l0), "r {got:?} {lo:?}");
                assert!(
                    close(ovx, vx, v_scale) && close(ovy, vy, v_scale),
                    "{got:?} {lo:?}"
                );
                let t_unit = (l0 / params.gravity()).sqrt();
                assert!(close(ours.stance_time().unwrap(), t, t_unit));
                assert!(close(
                    ours.max_compression().unwrap(),
                    1.0 - r_min / l0,
                    1.0
                ));
                compared += 1;
                switched += usize::from(params.energy_input() != 0.0);
                early += usize::from(got.length < l0 * (1.0 - 1e-6));
            }
        }
    }
    assert!(
        compared >= 50 && switched >= 40 && early >= 20,
        "{compared} {switched} {early}"
    );
}

#[test]
fn the_energy_lost_is_the_energy_the_damper_dissipates() {
    let mut rng = Rng::new(62);
    let mut checked = 0;
    for i in 0..24 {
        let rule = LiftoffRule::ALL[i % 2];
        let (params, apex, angle) = body(&mut rng, rng_zeta(i), 0.0, rule);
        let td = touchdown(&params, &apex, angle);
        let Some(b) = balance(&params, &td, 20_000) else {
            continue;
        };
        assert!(
            b.dissipated > 1e-3 * b.scale,
            "{} {}",
            b.dissipated,
            b.scale
        );
        assert!(
            (b.lost - b.dissipated).abs() <= 1e-9 * b.dissipated,
            "lost {} dissipated {} ({params:?})",
            b.lost,
            b.dissipated
        );
        // The reference integrates ∫ c ṙ² dt along: the same dissipation by another method.
        let reference = reference::stance_losses(&params, &td, 2e-4);
        assert!((reference.dissipated - b.dissipated).abs() <= 1e-9 * b.dissipated);
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
}

/// Damping ratios 0.02–0.3, spread over the cases.
fn rng_zeta(i: usize) -> f64 {
    0.02 + 0.28 * (i as f64 / 23.0)
}

#[test]
fn an_energy_input_on_a_lossless_leg_adds_exactly_that_energy() {
    let mut rng = Rng::new(2010);
    for input in [0.1, 0.02, -0.005] {
        let (params, apex, angle) = body(&mut rng, 0.0, input, LiftoffRule::RestLength);
        let td = touchdown(&params, &apex, angle);
        let b = balance(&params, &td, 2).unwrap();
        assert_eq!(b.dissipated, 0.0);
        // E_lo − E_td = ΔE: the integrator conserves energy to ~1e-12 of E.
        assert!(b.lost.abs() <= 1e-10 * b.scale, "{} of {}", b.lost, b.scale);
        let lossless = params.with_energy_input(0.0).unwrap();
        let speed = |p: &PolarState| p.length_rate;
        let plain = stance(&ExactStance::default(), &lossless, &td).unwrap();
        let faster = speed(&b.liftoff) > speed(&plain.liftoff().unwrap());
        assert_eq!(faster, input > 0.0, "{input}");
    }
}

#[test]
fn the_two_liftoff_rules_differ_with_damping_and_both_keep_the_balance() {
    let params = SlipParams::builder(4000.0)
        .mass(2.0)
        .damping_ratio(0.2)
        .energy_input(3.0)
        .build()
        .unwrap();
    let zero_force = SlipParams::builder(4000.0)
        .mass(2.0)
        .damping_ratio(0.2)
        .energy_input(3.0)
        .liftoff(LiftoffRule::ZeroForce)
        .build()
        .unwrap();
    let apex = ApexState::new(1.1, 3.0).unwrap();
    let td = touchdown(&params, &apex, 0.3);
    let at_rest = balance(&params, &td, 20_000).unwrap();
    let early = balance(&zero_force, &td, 20_000).unwrap();
    for b in [&at_rest, &early] {
        assert!((b.lost - b.dissipated).abs() <= 1e-9 * b.dissipated);
    }
    // Zero force comes first: a shorter leg, still extending, and less energy dissipated.
    assert_eq!(at_rest.liftoff.length, 1.0);
    assert!(early.liftoff.length < 0.999, "{:?}", early.liftoff);
    assert!(early.liftoff.length_rate > 0.0 && early.dissipated < at_rest.dissipated);
    // The leg force there is zero: k (l0 − r) = c ṙ (with the stiffness after the switch).
    let exact = ExactStance::default();
    let run = exact.run(&zero_force, &td, None).unwrap();
    let r_b = run.bottom.unwrap().1.length;
    let k_d = 4000.0 + 2.0 * 3.0 / (1.0 - r_b).powi(2);
    let lo = early.liftoff;
    let spring = k_d * (1.0 - lo.length);
    assert!((spring - zero_force.damping() * lo.length_rate).abs() <= 1e-9 * spring);
}

#[test]
fn without_damping_the_liftoff_rules_and_the_lossless_model_agree_to_the_bit() {
    let exact = ExactStance::default();
    let mut rng = Rng::new(1986);
    for _ in 0..20 {
        let (params, apex, angle) = body(&mut rng, 0.0, 0.0, LiftoffRule::RestLength);
        let zero_force = SlipParams::builder(params.stiffness())
            .mass(params.mass())
            .leg_length(params.leg_length())
            .gravity(params.gravity())
            .damping(0.0)
            .liftoff(LiftoffRule::ZeroForce)
            .build()
            .unwrap();
        assert_eq!(
            apex_return_map(&exact, &params, &apex, angle).unwrap(),
            apex_return_map(&exact, &zero_force, &apex, angle).unwrap()
        );
    }
}

#[test]
fn an_overdamped_leg_reaches_no_apex_and_one_that_never_lifts_off_falls() {
    let exact = ExactStance::default();
    for zeta in [1.5, 4.0] {
        let params = SlipParams::builder(2000.0)
            .damping_ratio(zeta)
            .build()
            .unwrap();
        // Hopping in place: the leg settles at its static compression and never extends back.
        let hop = ApexState::new(1.05, 0.0).unwrap();
        let step = apex_return_map(&exact, &params, &hop, 0.0).unwrap();
        assert_eq!(step.outcome, Outcome::Falls, "ζ = {zeta}");
        assert!(step.next_apex.is_none() && step.stance.liftoff().is_none());
        // Running: the body vaults over the leg, which comes back to rest length only as the
        // body descends.
        for (speed, angle) in [(1.0, 0.1), (3.0, 0.3), (5.0, 0.4)] {
            let apex = ApexState::new(1.1, speed).unwrap();
            let step = apex_return_map(&exact, &params, &apex, angle).unwrap();
            assert!(!step.outcome.reaches_apex(), "ζ = {zeta}: {step:?}");
        }
    }
}

#[test]
fn an_input_that_removes_more_than_the_spring_stores_is_an_error_naming_it() {
    let exact = ExactStance::default();
    let params = SlipParams::paper(2000.0).unwrap();
    let apex = ApexState::new(1.1, 3.0).unwrap();
    let td = touchdown(&params, &apex, 0.3);
    let run = exact.run(&params, &td, None).unwrap();
    let r_b = run.bottom.unwrap().1.length;
    let stored = 0.5 * 2000.0 * (1.0 - r_b).powi(2);
    // Just below what is stored: the leg extends, slowly; just above: an error.
    let ok = params.with_energy_input(-0.99 * stored).unwrap();
    assert!(stance(&exact, &ok, &td).is_ok());
    let too_much = params.with_energy_input(-1.01 * stored).unwrap();
    let e = stance(&exact, &too_much, &td).unwrap_err().to_string();
    assert!(
        e.starts_with("invalid energy_input = -") && e.contains("more than the spring stores"),
        "{e}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_energy_balance_holds_on_random_damped_conditions(
        seed in any::<u64>(),
        zeta in 0.01f64..0.5,
        input in 0.0f64..0.3,
        zero_force in any::<bool>(),
    ) {
        let mut rng = Rng::new(seed);
        let rule = if zero_force { LiftoffRule::ZeroForce } else { LiftoffRule::RestLength };
        let (params, apex, angle) = body(&mut rng, zeta, input, rule);
        let td = touchdown(&params, &apex, angle);
        if let Some(b) = balance(&params, &td, 20_000) {
            prop_assert!(
                (b.lost - b.dissipated).abs() <= 1e-9 * b.dissipated,
                "lost {} dissipated {}", b.lost, b.dissipated
            );
        }
    }
}
