use super::*;
use crate::model::Outcome;
use crate::stance::stance_path;
use crate::stance::test_support::touchdown;
use crate::stance::{stance, ExactStance, Geyer, GravityCorrected};
use approx::assert_relative_eq;

/// Composite Simpson's rule with `n` (even) panels.
fn simpson(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> f64 {
    let h = (hi - lo) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(lo) + f(hi) + inner) * h / 3.0
}

fn running() -> (SlipParams, PolarState) {
    let params = SlipParams::paper(400.0).unwrap();
    let td = touchdown(0.45, -2.0, -3.5);
    (params, td)
}

#[test]
fn the_angle_kernel_is_the_integral_it_claims() {
    // Deep compression (r_b = 0.6 l0) and a wide phase, where 1 − 2ρ is far off.
    let (a, b): (f64, f64) = (-0.1, 0.3);
    let half = (a / b).acos();
    for y in [0.3, -1.2, half] {
        let (s, c) = y.sin_cos();
        let j = kernel(AngleRate::Exact, a, b, y, s, c).unwrap();
        let numeric = simpson(|x| (1.0 + a - b * x.cos()).powi(-2), 0.0, y, 2000);
        assert_relative_eq!(j, numeric, max_relative = 1e-11);
        let lin = kernel(AngleRate::Linear, a, b, y, s, c).unwrap();
        let numeric = simpson(|x| 1.0 - 2.0 * (a - b * x.cos()), 0.0, y, 2000);
        assert_relative_eq!(lin, numeric, max_relative = 1e-11);
        let m = moments(a, b, y, s, c);
        let m0 = moments(a, b, 0.0, 0.0, 1.0);
        for n in 0..3 {
            let f = |x: f64| x.powi(n as i32 + 1) * (1.0 - 2.0 * (a - b * x.cos()));
            assert_relative_eq!(m[n] - m0[n], simpson(f, 0.0, y, 2000), epsilon = 1e-11);
        }
    }
    // The leg through zero length has no kernel.
    assert!(kernel(AngleRate::Exact, -0.6, 0.5, 1.0, 1f64.sin(), 1f64.cos()).is_none());
}

#[test]
fn the_momentum_model_integrates_the_quadratic_torque() {
    let torque = Torque {
        p_td: -3.0,
        tau_b: 0.4,
        tau1: -20.0,
        tau2: 30.0,
        duration: 0.2,
    };
    let t = torque.duration;
    let tau = |s: f64| torque.tau_b + torque.tau1 * s + torque.tau2 * s * s;
    let p = |s: f64| torque.p_td + simpson(tau, -t / 2.0, s, 200);
    assert_relative_eq!(
        torque.correction(),
        p(t / 2.0) - torque.p_td,
        epsilon = 1e-14
    );
    assert_relative_eq!(torque.at_bottom(), p(0.0), epsilon = 1e-14);
    assert_relative_eq!(
        torque.mean(),
        simpson(p, -t / 2.0, t / 2.0, 200) / t,
        epsilon = 1e-12
    );
}

#[test]
fn hopping_in_place_is_geyers_map_and_exact() {
    let params = SlipParams::paper(700.0).unwrap();
    let td = touchdown(0.0, -2.5, 0.0);
    let map = GravityAveraged::default();
    let ours = stance(&map, &params, &td).unwrap();
    let geyer = stance(&Geyer, &params, &td).unwrap();
    let truth = stance(&ExactStance::default(), &params, &td).unwrap();
    let (lo, g, e) = (
        ours.liftoff.unwrap(),
        geyer.liftoff.unwrap(),
        truth.liftoff.unwrap(),
    );
    assert_eq!((lo.angle, lo.angle_rate), (0.0, 0.0));
    assert_eq!((g.angle, g.angle_rate), (0.0, 0.0));
    assert_relative_eq!(lo.length_rate, g.length_rate, max_relative = 1e-13);
    assert_relative_eq!(lo.length_rate, e.length_rate, max_relative = 1e-9);
    assert_relative_eq!(
        ours.stance_time.unwrap(),
        geyer.stance_time.unwrap(),
        max_relative = 1e-13
    );
    assert_relative_eq!(
        ours.stance_time.unwrap(),
        truth.stance_time.unwrap(),
        max_relative = 1e-9
    );
    assert_relative_eq!(
        ours.max_compression.unwrap(),
        geyer.max_compression.unwrap(),
        max_relative = 1e-13
    );
}

#[test]
fn the_paper_options_are_the_gravity_correction() {
    let map = GravityAveraged::new(GravityAveragedOptions::paper()).unwrap();
    let params = SlipParams::paper(300.0).unwrap();
    for (angle, rate) in [(0.45, -3.5), (0.1, -1.0), (-0.2, -6.0), (0.6, -0.5)] {
        let td = touchdown(angle, -1.5, rate);
        let ours = stance(&map, &params, &td).unwrap().liftoff.unwrap();
        let paper = stance(&GravityCorrected, &params, &td)
            .unwrap()
            .liftoff
            .unwrap();
        assert_relative_eq!(ours.angle, paper.angle, max_relative = 1e-12);
        assert_relative_eq!(ours.length_rate, paper.length_rate, max_relative = 1e-12);
        assert_relative_eq!(ours.angle_rate, paper.angle_rate, max_relative = 1e-12);
    }
}

#[test]
fn the_liftoff_conserves_energy_and_every_component_beats_the_paper() {
    let (params, td) = running();
    let energy = |s: &PolarState| {
        0.5 * (s.length_rate.powi(2) + (s.length * s.angle_rate).powi(2))
            + 0.5 * params.stiffness() * (1.0 - s.length).powi(2)
            + params.gravity() * s.length * s.angle.cos()
    };
    let lo = stance(&GravityAveraged::default(), &params, &td)
        .unwrap()
        .liftoff
        .unwrap();
    assert_relative_eq!(energy(&lo), energy(&td), max_relative = 1e-13);
    let truth = stance(&ExactStance::default(), &params, &td)
        .unwrap()
        .liftoff
        .unwrap();
    let paper = stance(&GravityCorrected, &params, &td)
        .unwrap()
        .liftoff
        .unwrap();
    for (ours, theirs, exact) in [
        (lo.angle, paper.angle, truth.angle),
        (lo.angle_rate, paper.angle_rate, truth.angle_rate),
        (lo.length_rate, paper.length_rate, truth.length_rate),
    ] {
        assert!((ours - exact).abs() < (theirs - exact).abs());
    }
}

#[test]
fn paths_run_from_touchdown_to_liftoff() {
    let (params, td) = running();
    let map = GravityAveraged::default();
    let path = stance_path(&map, &params, &td, 41).unwrap().unwrap();
    let result = stance(&map, &params, &td).unwrap();
    assert_eq!(path.len(), 41);
    let (t0, first) = path[0];
    assert_eq!(t0, 0.0);
    assert_relative_eq!(first.length, 1.0, max_relative = 1e-12);
    assert_relative_eq!(first.angle, td.angle, max_relative = 1e-12);
    assert_relative_eq!(first.length_rate, td.length_rate, max_relative = 1e-12);
    // The momentum model starts at p_td on the stance time of the pass before it. The
    // momentum pass keeps the radial motion whose stance time its torque spans, so p
    // starts at p_td exactly; a full pass as the last one is off by the relative change
    // of the stance time between passes (0.1 % here, so about 3e-5 in p).
    assert_relative_eq!(first.angle_rate, td.angle_rate, max_relative = 1e-12);
    let full_last = GravityAveraged::new(GravityAveragedOptions {
        passes: 2,
        momentum_passes: 0,
        ..Default::default()
    })
    .unwrap();
    let first = stance_path(&full_last, &params, &td, 41).unwrap().unwrap()[0].1;
    let off = (first.angle_rate / td.angle_rate - 1.0).abs();
    assert!(off > 1e-6 && off < 1e-4, "{off}");
    assert_eq!(
        path[40],
        (result.stance_time.unwrap(), result.liftoff.unwrap())
    );
    // The angle is the integral of its rate (Simpson over the samples, with the rate of
    // the second-to-last sample continued: the last one carries the energy's ṙ only).
    let second_last = path[39].1;
    let expected = second_last.angle
        + (path[40].0 - path[39].0) * (second_last.angle_rate + result.liftoff.unwrap().angle_rate)
            / 2.0;
    assert_relative_eq!(path[40].1.angle, expected, max_relative = 1e-3);
    assert!(path.windows(2).all(|w| w[0].1.angle > w[1].1.angle));
    assert_eq!(
        stance_path(&map, &params, &td, 1).unwrap().unwrap().len(),
        1
    );
    let rising = PolarState {
        length_rate: 1.0,
        ..td
    };
    assert_eq!(stance_path(&map, &params, &rising, 9).unwrap(), None);
    assert!(stance_path(&map, &params, &PolarState { length: 0.5, ..td }, 9).is_err());
}

#[test]
fn formulas_without_a_solution_are_explicit() {
    let map = GravityAveraged::default();
    // A very soft leg: the body passes through the toe.
    let params = SlipParams::paper(1.0).unwrap();
    let td = touchdown(0.1, -2.0, -0.5);
    assert_eq!(map.liftoff(&params, &td).unwrap().outcome, Outcome::Falls);
    assert_eq!(stance_path(&map, &params, &td, 5).unwrap(), None);
    // The leg behind the hip, barely compressing: the body falls forward over the toe, and
    // the predicted liftoff angle is so far back that the energy cannot lift the leg to
    // l0 (ṙ_lo² < 0). The truth lifts off while descending; so does the same map with
    // the harmonic's ṙ_lo, which shows that the energy is what has no solution.
    let params = SlipParams::paper(100.0).unwrap();
    let td = touchdown(-0.6, -0.02, -0.8);
    assert_eq!(
        map.liftoff(&params, &td).unwrap().outcome,
        Outcome::NoSolution
    );
    let harmonic = GravityAveraged::new(GravityAveragedOptions {
        liftoff_rate: LiftoffRate::Harmonic,
        ..Default::default()
    })
    .unwrap();
    assert_eq!(
        harmonic.liftoff(&params, &td).unwrap().outcome,
        Outcome::DescendingLiftoff
    );
    // Overflow is no solution either.
    let td = PolarState {
        angle_rate: -1e200,
        ..td
    };
    assert_eq!(
        stance(&map, &params, &td).unwrap().outcome,
        Outcome::NoSolution
    );
}

#[test]
fn names_and_options() {
    assert_eq!(GravityAveraged::default().name(), "gravity-averaged");
    let paper = GravityAveraged::new(GravityAveragedOptions::paper()).unwrap();
    assert_eq!(
        paper.name(),
        "gravity-averaged-m0-trapezoid-corrected-constant-linear-vertical-touchdown-harmonic"
    );
    let two = GravityAveragedOptions {
        passes: 2,
        momentum_passes: 0,
        radial_linearisation: RadialLinearisation::Secant,
        ..Default::default()
    };
    assert_eq!(
        GravityAveraged::new(two).unwrap().name(),
        "gravity-averaged-p2-m0-secant"
    );
    for passes in [0, GravityAveraged::MAX_PASSES + 1] {
        let e = GravityAveraged::new(GravityAveragedOptions {
            passes,
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("passes") && e.contains("1 to 4"), "{e}");
    }
    let e = GravityAveraged::new(GravityAveragedOptions {
        momentum_passes: GravityAveraged::MAX_PASSES + 1,
        ..Default::default()
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("momentum-passes") && e.contains("0 to 4"), "{e}");
    // Study-file spelling is the names' spelling.
    let text = serde_json::to_string(&GravityAveragedOptions::paper()).unwrap();
    for value in [
        "trapezoid",
        "corrected",
        "constant",
        "linear",
        "vertical",
        "touchdown",
    ] {
        assert!(text.contains(&format!("\"{value}\"")), "{text}");
    }
    let back: GravityAveragedOptions = serde_json::from_str(&text).unwrap();
    assert_eq!(back, GravityAveragedOptions::paper());
    assert_eq!(RadialGravity::MeanCos.to_string(), "mean-cos");
}
