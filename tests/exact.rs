//! The exact stance and apex return map against invariants and an independent integrator.

use crate::common;

use common::reference::{self, Reference};
use common::Rng;
use slipmap::apex_map::apex_return_map;
use slipmap::experiments::config::StudyConfig;
use slipmap::flight::{apex_to_touchdown, liftoff_to_apex};
use slipmap::stance::{stance, stance_path, stances, ExactStance};
use slipmap::{ApexState, Outcome, PolarState, SlipParams};

/// A random condition in the robustness ranges: m 0.2–100 kg, l0 0.1–1.5 m, g 1–25 m/s²,
/// k l0/(m g) 8–120, y_a 1.02–1.7 l0, ẋ_a 0–2.6 sqrt(g l0), θ_td −0.5–1.0 rad.
fn condition(rng: &mut Rng) -> (SlipParams, ApexState, f64) {
    let m = rng.log_uniform(0.2, 100.0);
    let l0 = rng.uniform(0.1, 1.5);
    let g = rng.uniform(1.0, 25.0);
    let kappa = rng.log_uniform(8.0, 120.0);
    let params = common::slip_with_dimensionless_stiffness(m, l0, g, kappa);
    let apex = ApexState::new(
        l0 * rng.uniform(1.02, 1.7),
        rng.uniform(0.0, 2.6) * (g * l0).sqrt(),
    )
    .unwrap();
    (params, apex, rng.uniform(-0.5, 1.0))
}

/// `|a − b| ≤ tol · max(|b|, scale)`: relative, with a floor at the problem's own scale so
/// that quantities that vanish (a speed of zero) are compared absolutely.
fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(scale)
}

#[test]
fn agrees_with_an_independent_polar_rk4_on_random_conditions() {
    let exact = ExactStance::default();
    let mut rng = Rng::new(2009);
    let mut seen = std::collections::BTreeSet::new();
    let mut compared = 0;
    for _ in 0..150 {
        let (params, apex, angle) = condition(&mut rng);
        let Ok(step) = apex_return_map(&exact, &params, &apex, angle) else {
            continue; // apex below the touchdown height: invalid input, tested elsewhere
        };
        seen.insert(step.outcome);
        let td = apex_to_touchdown(&params, &apex, angle).unwrap();
        if td.state.length_rate >= 0.0 {
            assert_eq!(step.outcome, Outcome::NoStance);
            continue;
        }
        let l0 = params.leg_length();
        let v_scale = (params.gravity() * l0).sqrt();
        // Dimensionless RK4 step 2e-4: global error ~1e-14, far below the 1e-9 checked.
        match reference::stance(&params, &td.state, 2e-4) {
            Reference::Falls => {
                assert_eq!(step.outcome, Outcome::Falls, "{params:?} {apex:?} {angle}")
            }
            Reference::Liftoff(lo, t, r_min) => {
                let ours = step.stance.liftoff().expect("lifts off like the reference");
                let (vx, vy) = lo.velocity();
                // Outcomes agree away from the boundaries ẏ_lo = 0 (ok/descending) and
                // ẋ_lo = 0 (ok/reverses).
                if vy.abs() > 1e-9 * v_scale && vx.abs() > 1e-9 * v_scale {
                    let expected = match (vy > 0.0, vx < 0.0) {
                        (false, _) => Outcome::DescendingLiftoff,
                        (true, true) => Outcome::Reverses,
                        (true, false) => Outcome::Ok,
                    };
                    assert_eq!(step.outcome, expected);
                }
                let (ovx, ovy) = step.liftoff_velocity.unwrap();
                assert!(
                    close(ours.angle, lo.angle, 1e-9, 1.0),
                    "θ_lo {} vs {}",
                    ours.angle,
                    lo.angle
                );
                assert!(close(ovx, vx, 1e-9, v_scale), "ẋ_lo {ovx} vs {vx}");
                assert!(close(ovy, vy, 1e-9, v_scale), "ẏ_lo {ovy} vs {vy}");
                let t_unit = (l0 / params.gravity()).sqrt();
                assert!(close(step.stance.stance_time().unwrap(), t, 1e-9, t_unit));
                let compression = (l0 - r_min) / l0;
                assert!(close(
                    step.stance.max_compression().unwrap(),
                    compression,
                    1e-9,
                    1.0
                ));
                if let (Some(next), Some(ascent)) = (step.next_apex, liftoff_to_apex(&params, &lo))
                {
                    let x_ref = td.toe_x - l0 * lo.angle.sin() + ascent.distance;
                    assert!(close(next.x, x_ref, 1e-9, l0), "x_a' {} vs {x_ref}", next.x);
                    assert!(close(next.height, ascent.height, 1e-9, l0));
                    assert!(close(next.speed, ascent.speed, 1e-9, v_scale));
                }
                compared += 1;
            }
        }
    }
    for o in [
        Outcome::Ok,
        Outcome::Reverses,
        Outcome::DescendingLiftoff,
        Outcome::Falls,
        Outcome::NoStance,
    ] {
        assert!(
            seen.contains(&o),
            "the conditions never produced {o}: {seen:?}"
        );
    }
    assert!(compared > 60, "only {compared} liftoffs compared");
}

#[test]
fn matches_itself_at_a_much_tighter_tolerance_on_many_conditions() {
    // The default tolerance 1e-12 against 1e-15 (the tightest accepted) over 2000 conditions:
    // the reported quantities agree to 1e-9 relative (SPEC §2).
    let exact = ExactStance::default();
    let tight = ExactStance::new(1e-15).unwrap();
    let mut rng = Rng::new(7);
    let mut checked = 0;
    for _ in 0..2000 {
        let (params, apex, angle) = condition(&mut rng);
        let (Ok(a), Ok(b)) = (
            apex_return_map(&exact, &params, &apex, angle),
            apex_return_map(&tight, &params, &apex, angle),
        ) else {
            continue;
        };
        let l0 = params.leg_length();
        let vs = (params.gravity() * l0).sqrt();
        if let (Some(va), Some(vb)) = (a.liftoff_velocity, b.liftoff_velocity) {
            if vb.1.abs() > 1e-9 * vs {
                assert_eq!(a.outcome, b.outcome);
            }
            assert!(close(va.0, vb.0, 1e-9, vs) && close(va.1, vb.1, 1e-9, vs));
            let (la, lb) = (a.stance.liftoff().unwrap(), b.stance.liftoff().unwrap());
            assert!(close(la.angle, lb.angle, 1e-9, 1.0));
            checked += 1;
        } else {
            assert_eq!(a.outcome, b.outcome);
        }
        if let (Some(na), Some(nb)) = (a.next_apex, b.next_apex) {
            assert!(close(na.x, nb.x, 1e-9, l0), "{na:?} {nb:?}");
            assert!(close(na.height, nb.height, 1e-9, l0));
            assert!(close(na.speed, nb.speed, 1e-9, vs));
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn energy_is_conserved_through_a_stance() {
    let exact = ExactStance::default();
    let mut rng = Rng::new(11);
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let (params, apex, angle) = condition(&mut rng);
        let Ok(td) = apex_to_touchdown(&params, &apex, angle) else {
            continue;
        };
        let Ok(result) = stance(&exact, &params, &td.state) else {
            continue;
        };
        if let Some(lo) = result.liftoff() {
            let e0 = td.state.stance_energy(&params);
            let rel = ((lo.stance_energy(&params) - e0) / e0).abs();
            worst = worst.max(rel);
        }
    }
    assert!(worst < 1e-10, "worst relative energy error {worst:e}");
}

#[test]
fn time_reversal_returns_to_the_touchdown_state() {
    // The dynamics are reversible: from the liftoff state with velocities reversed the stance
    // runs backwards and lifts off in the touchdown state with velocities reversed.
    let exact = ExactStance::default();
    let mut rng = Rng::new(3);
    let mut checked = 0;
    for _ in 0..300 {
        let (params, apex, angle) = condition(&mut rng);
        let Ok(td) = apex_to_touchdown(&params, &apex, angle) else {
            continue;
        };
        let Ok(forward) = stance(&exact, &params, &td.state) else {
            continue;
        };
        let Some(lo) = forward.liftoff() else {
            continue;
        };
        let reversed = PolarState {
            length_rate: -lo.length_rate,
            angle_rate: -lo.angle_rate,
            ..lo
        };
        let back = stance(&exact, &params, &reversed).unwrap();
        let end = back.liftoff().expect("the reversed stance lifts off");
        let l0 = params.leg_length();
        let rate = (params.gravity() / l0).sqrt();
        assert!(
            close(end.angle, td.state.angle, 1e-9, 1.0),
            "{} vs {}",
            end.angle,
            td.state.angle
        );
        assert!(close(
            -end.length_rate,
            td.state.length_rate,
            1e-9,
            rate * l0
        ));
        assert!(close(-end.angle_rate, td.state.angle_rate, 1e-9, rate));
        assert!(close(
            back.stance_time().unwrap(),
            forward.stance_time().unwrap(),
            1e-9,
            1.0 / rate
        ));
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn hopping_in_place_returns_to_the_same_apex() {
    let exact = ExactStance::default();
    for (k, h) in [(125.0, 1.1), (500.0, 1.3), (1000.0, 1.5), (20000.0, 1.02)] {
        let params = SlipParams::paper(k).unwrap();
        let apex = ApexState::new(h, 0.0).unwrap();
        let step = apex_return_map(&exact, &params, &apex, 0.0).unwrap();
        assert_eq!(step.outcome, Outcome::Ok);
        let next = step.next_apex.unwrap();
        assert!(
            (next.height - h).abs() < 1e-10 * h,
            "{k}: {} vs {h}",
            next.height
        );
        assert!(next.x.abs() < 1e-12 && next.speed.abs() < 1e-12);
        // The vertical bounce has θ ≡ 0 and ṙ_lo = −ṙ_td.
        let lo = step.stance.liftoff().unwrap();
        assert!(lo.angle.abs() < 1e-15);
        assert!(close(
            lo.length_rate,
            -step.touchdown.state.length_rate,
            1e-10,
            1.0
        ));
    }
}

#[test]
fn vertical_bounce_matches_the_closed_form_stance_time() {
    // For θ ≡ 0 the stance is a shifted harmonic oscillator, r = l0 − mg/k + A sin(ω0 t + φ):
    // the stance time is (π + 2 asin(δ/A))/ω0 with δ = mg/k the static sag and
    // A = sqrt(δ² + (ṙ_td/ω0)²), and the maximum compression is (δ + A)/l0.
    let exact = ExactStance::default();
    let params = SlipParams::builder(800.0)
        .mass(2.0)
        .leg_length(0.9)
        .build()
        .unwrap();
    let td = apex_to_touchdown(&params, &ApexState::new(1.2, 0.0).unwrap(), 0.0).unwrap();
    let w0 = params.spring_frequency();
    let delta = params.mass() * params.gravity() / params.stiffness();
    let amp = (delta * delta + (td.state.length_rate / w0).powi(2)).sqrt();
    let t = (std::f64::consts::PI + 2.0 * (delta / amp).asin()) / w0;
    let result = stance(&exact, &params, &td.state).unwrap();
    assert!(
        close(result.stance_time().unwrap(), t, 1e-10, 0.0),
        "{:?} vs {t}",
        result.stance_time()
    );
    assert!(close(
        result.max_compression().unwrap(),
        (delta + amp) / 0.9,
        1e-10,
        0.0
    ));
}

#[test]
fn path_samples_run_from_touchdown_to_liftoff() {
    let exact = ExactStance::default();
    let params = SlipParams::paper(500.0).unwrap();
    let td = apex_to_touchdown(&params, &ApexState::new(1.2, 3.0).unwrap(), 0.25).unwrap();
    let path = stance_path(&exact, &params, &td.state, 50)
        .unwrap()
        .unwrap();
    let result = stance(&exact, &params, &td.state).unwrap();
    assert!(path.len() >= 50 && path.len() <= 52, "{}", path.len());
    assert_eq!(path[0].0, 0.0);
    assert!((path[0].1.angle - 0.25).abs() < 1e-15);
    let (t_end, last) = path.last().unwrap();
    assert!(close(*t_end, result.stance_time().unwrap(), 1e-12, 0.0));
    assert!(close(
        last.angle,
        result.liftoff().unwrap().angle,
        1e-12,
        1.0
    ));
    assert!(path.windows(2).all(|w| w[1].0 > w[0].0));
    assert!(path.iter().all(|(_, s)| s.length <= 1.0 + 1e-12));
}

#[test]
fn a_stance_much_shorter_than_a_step_is_still_found() {
    // A fast sweep flings the leg off almost at once: the centrifugal pull r θ̇² beats the
    // compression rate within a dip of 6e-11 l0, which the integrator finds by sampling its
    // first step. Against the polar RK4 reference with a step far below the dip's 4e-8 s.
    let exact = ExactStance::default();
    let params = SlipParams::builder(1.0)
        .leg_length(0.6151032453437112)
        .gravity(68.19541743281995)
        .build()
        .unwrap();
    let td = PolarState {
        length: params.leg_length(),
        angle: -0.9526355186327053,
        length_rate: -0.003293066006489443,
        angle_rate: 496.96828727813005,
    };
    let ours = stance(&exact, &params, &td).unwrap();
    let lo = ours.liftoff().expect("lifts off");
    assert!(lo.length_rate > 0.0, "{lo:?}");
    let Reference::Liftoff(reference, t, _) = reference::stance(&params, &td, 1e-10) else {
        panic!("the reference falls");
    };
    // ṙ_lo is tiny beside the sweep speed l0 θ̇ that sets the integrator's error scale, so it
    // is compared on that scale; the rest to 1e-9 as everywhere.
    let speed = params.leg_length() * td.angle_rate;
    let t_unit = (params.leg_length() / params.gravity()).sqrt();
    assert!(
        close(lo.length_rate, reference.length_rate, 1e-9, speed),
        "{lo:?} vs {reference:?}"
    );
    assert!(
        close(lo.angle, reference.angle, 1e-9, 1.0),
        "{lo:?} vs {reference:?}"
    );
    assert!(
        close(lo.angle_rate, reference.angle_rate, 1e-9, 0.0),
        "{lo:?} vs {reference:?}"
    );
    assert!(close(ours.stance_time().unwrap(), t, 1e-9, t_unit));
}

#[test]
fn a_dip_below_resolution_is_expanded_at_touchdown() {
    // Here the dip, ṙ²/(2 r̈) ≈ 8e-17 l0, is below the resolution of a double: no integrator
    // (the RK4 reference included) sees the leg compress. The limit of the exact dynamics for a
    // vanishing dip is a mirror bounce: ṙ_lo = −ṙ_td after τ = −2ṙ_td/r̈_td, energy kept.
    let exact = ExactStance::default();
    let params = SlipParams::builder(1.0).gravity(1.0).build().unwrap();
    let td = PolarState {
        length: 1.0,
        angle: 0.0,
        length_rate: -1.1308828543663705e-5,
        angle_rate: 912.3434301985967,
    };
    let result = stance(&exact, &params, &td).unwrap();
    let lo = result.liftoff().expect("lifts off");
    let r_ddot = td.angle_rate.powi(2) - 1.0; // r θ̇² − g cos θ at r = l0 = g = 1
    assert!(close(lo.length_rate, -td.length_rate, 1e-9, 0.0), "{lo:?}");
    assert!(close(
        result.stance_time().unwrap(),
        -2.0 * td.length_rate / r_ddot,
        1e-9,
        0.0
    ));
    let e0 = td.stance_energy(&params);
    assert!(close(lo.stance_energy(&params), e0, 1e-14, 0.0));
}

#[test]
fn lockstep_liftoffs_equal_one_at_a_time_on_the_default_study() {
    // Every true step of the default study (its grid at the true neutral angles), stance by
    // stance through the scalar integrator and all together through the lockstep one. The
    // tolerance would allow differences of about 1e-12 in each dimensionless liftoff
    // component, but the lockstep integrator performs each lane's operations in the scalar
    // order, so the measured difference is zero and the test asks for that.
    let mut study = StudyConfig::default().study().unwrap();
    study.methods.clear();
    let (conditions, _) = study.run(0..study.grid.len(), &|_| {}).unwrap();
    let exact = ExactStance::default();
    let touchdowns: Vec<(SlipParams, PolarState)> = conditions
        .iter()
        .filter_map(|c| {
            let params = SlipParams::paper(c.stiffness).ok()?;
            let apex = ApexState::new(c.apex_height, c.apex_speed).ok()?;
            let td = apex_to_touchdown(&params, &apex, c.touchdown_angle?).ok()?;
            Some((params, td.state))
        })
        .collect();
    assert!(touchdowns.len() > 20_000, "{}", touchdowns.len());
    let together = stances(&exact, &touchdowns);
    // Largest difference per liftoff component, stance time and compression.
    let mut max_difference = [0.0f64; 6];
    let mut lifted_off = 0;
    for ((params, td), lockstep) in touchdowns.iter().zip(&together) {
        let alone = stance(&exact, params, td).unwrap();
        let lockstep = lockstep.as_ref().unwrap();
        assert_eq!(alone.outcome(), lockstep.outcome(), "{td:?}");
        let (Some(a), Some(b)) = (alone.liftoff(), lockstep.liftoff()) else {
            continue;
        };
        lifted_off += 1;
        let pairs = [
            (a.length, b.length),
            (a.angle, b.angle),
            (a.length_rate, b.length_rate),
            (a.angle_rate, b.angle_rate),
            (
                alone.stance_time().unwrap(),
                lockstep.stance_time().unwrap(),
            ),
            (
                alone.max_compression().unwrap(),
                lockstep.max_compression().unwrap(),
            ),
        ];
        for (m, (x, y)) in max_difference.iter_mut().zip(pairs) {
            *m = m.max((x - y).abs());
        }
    }
    assert!(lifted_off > 20_000, "{lifted_off}");
    assert_eq!(max_difference, [0.0; 6], "largest differences");
}
