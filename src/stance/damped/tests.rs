use super::*;
use crate::stance::test_support::touchdown;
use crate::stance::{stance, stance_path};
use approx::assert_relative_eq;

/// An underdamped segment from touchdown: `K = 600`, `ζ = 0.2` of `√K`, offset below rest.
fn segment() -> Oscillator {
    let k: f64 = 600.0;
    Oscillator::new(k, 0.2 * k.sqrt(), -0.02, 0.0, -1.5).unwrap()
}

#[test]
fn without_damping_the_segment_is_the_harmonic_oscillator() {
    let (k, a, rho0, rho_dot0) = (400.0_f64, -0.03, -0.1, 0.7);
    let o = Oscillator::new(k, 0.0, a, rho0, rho_dot0).unwrap();
    let w = k.sqrt();
    for s in [0.0, 0.01, 0.07, 0.2] {
        let (rho, rho_dot) = o.state(s);
        let (sin, cos) = (w * s).sin_cos();
        assert_relative_eq!(
            rho,
            a + (rho0 - a) * cos + rho_dot0 * sin / w,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            rho_dot,
            -(rho0 - a) * w * sin + rho_dot0 * cos,
            epsilon = 1e-13
        );
    }
    assert_relative_eq!(
        o.energy(o.state(0.13)),
        o.energy((rho0, rho_dot0)),
        max_relative = 1e-14
    );
}

#[test]
fn the_segment_solves_the_damped_equation() {
    let o = segment();
    let (rho, rho_dot) = o.state(0.0);
    assert_eq!((rho, rho_dot), (0.0, -1.5));
    // Central differences of the closed form against ρ̈ = −2β ρ̇ − K (ρ − a).
    let h = 2e-6;
    for s in [0.01, 0.05, 0.09] {
        let (r_minus, v_minus) = o.state(s - h);
        let (r_plus, v_plus) = o.state(s + h);
        let (rho, rho_dot) = o.state(s);
        assert_relative_eq!((r_plus - r_minus) / (2.0 * h), rho_dot, max_relative = 1e-8);
        let accel = -2.0 * o.beta * rho_dot - o.stiffness * (rho - o.offset);
        assert_relative_eq!((v_plus - v_minus) / (2.0 * h), accel, max_relative = 1e-7);
    }
}

#[test]
fn the_mean_and_the_dissipated_energy_match_their_quadratures() {
    let o = segment();
    let s = o.turning_time();
    let end = o.state(s);
    assert_relative_eq!(
        o.integral(s, end),
        gauss(s, |u| o.state(u).0),
        max_relative = 1e-12
    );
    let dissipated = gauss(s, |u| 2.0 * o.beta * o.state(u).1.powi(2));
    assert_relative_eq!(
        o.energy((0.0, -1.5)) - o.energy(end),
        dissipated,
        max_relative = 1e-10
    );
    assert!(dissipated > 0.0);
}

#[test]
fn the_turning_point_is_where_the_leg_stops() {
    let o = segment();
    let s = o.turning_time();
    assert!(o.state(s).1.abs() < 1e-13, "{:?}", o.state(s));
    assert!(o.state(0.99 * s).1 < 0.0 && o.state(1.01 * s).1 > 0.0);
    // Without damping and without offset the turning point is a quarter period.
    let free = Oscillator::new(100.0, 0.0, 0.0, 0.0, -1.0).unwrap();
    assert_relative_eq!(free.turning_time(), std::f64::consts::FRAC_PI_2 / 10.0);
}

#[test]
fn the_release_is_the_first_zero_or_none() {
    let k: f64 = 600.0;
    let from_rest = |zeta: f64| Oscillator::new(k, zeta * k.sqrt(), -0.05, -0.3, 0.0).unwrap();
    // Rest length: ρ = 0, rising.
    let o = from_rest(0.3);
    let s = o.release_time(0.0).unwrap();
    let (rho, rho_dot) = o.state(s);
    assert!(rho.abs() < 1e-15 && rho_dot > 0.0, "{rho} {rho_dot}");
    assert!(o.state(0.9 * s).0 < 0.0);
    // Zero force (λ = c/k): earlier, with ρ = −λ ρ̇ < 0.
    let lag = 0.01;
    let s_force = o.release_time(lag).unwrap();
    let (rho, rho_dot) = o.state(s_force);
    assert!(s_force < s && rho < 0.0);
    assert!((rho + lag * rho_dot).abs() < 1e-15);
    // Half an oscillation damped by e^{−βπ/ω} below 0.2 cannot lift a leg 0.25 below
    // an equilibrium 0.05 below rest: βπ/ω = 1.81 at ζ = 0.5.
    assert_eq!(from_rest(0.5).release_time(0.0), None);
    assert!(Oscillator::new(k, 1.01 * k.sqrt(), -0.05, -0.3, 0.0).is_none());
}

#[test]
fn divided_differences_fit_the_quadratic_and_its_integrals() {
    let (q0, q1, q2) = (0.3, -1.2, 4.0);
    let q = |s: f64| q0 + q1 * s + q2 * s * s;
    let fit = Quadratic::through(0.1, 0.35, [q(0.0), q(0.1), q(0.35)]);
    for (got, want) in fit.0.iter().zip([q0, q1, q2]) {
        assert_relative_eq!(*got, want, max_relative = 1e-12);
    }
    assert_relative_eq!(fit.integral(0.35), gauss(0.35, q), max_relative = 1e-14);
    assert_relative_eq!(
        fit.double_integral(0.35),
        gauss(0.35, |s| fit.integral(s)),
        max_relative = 1e-14
    );
}

/// Fixed-step RK4 of the damped, actuated polar stance (SPEC "Losses and actuation"), the
/// bottom and the liftoff bisected onto their events: `(liftoff, stance time, bottom length)`.
fn integrated(params: &SlipParams, td: &PolarState) -> (PolarState, f64, f64) {
    let (m, l0, g, c) = (
        params.mass(),
        params.leg_length(),
        params.gravity(),
        params.damping(),
    );
    let rhs = |k: f64, s: [f64; 4]| {
        let [r, th, rd, thd] = s;
        [
            rd,
            thd,
            r * thd * thd + (k * (l0 - r) - c * rd) / m - g * th.cos(),
            (g * th.sin() - 2.0 * rd * thd) / r,
        ]
    };
    let step = |k: f64, s: [f64; 4], h: f64| {
        let add = |a: [f64; 4], b: [f64; 4], f: f64| std::array::from_fn(|i| a[i] + f * b[i]);
        let k1 = rhs(k, s);
        let k2 = rhs(k, add(s, k1, h / 2.0));
        let k3 = rhs(k, add(s, k2, h / 2.0));
        let k4 = rhs(k, add(s, k3, h));
        std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    // The first zero of `event` within a step, by bisection.
    let bisect = |k: f64, s: [f64; 4], h: f64, event: &dyn Fn([f64; 4]) -> f64| {
        let (mut lo, mut hi) = (0.0, h);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if event(step(k, s, mid)) >= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    };
    let h = (m / params.stiffness()).sqrt() / 4000.0;
    let mut s = [td.length, td.angle, td.length_rate, td.angle_rate];
    let mut t = 0.0;
    let k = params.stiffness();
    loop {
        let next = step(k, s, h);
        if next[2] >= 0.0 {
            let dt = bisect(k, s, h, &|x| x[2]);
            s = step(k, s, dt);
            t += dt;
            break;
        }
        s = next;
        t += h;
    }
    let r_b = s[0];
    let k_d = k + 2.0 * params.energy_input() / (l0 - r_b).powi(2);
    let release = |x: [f64; 4]| match params.liftoff() {
        LiftoffRule::RestLength => x[0] - l0,
        LiftoffRule::ZeroForce => -(k_d * (l0 - x[0]) - c * x[2]),
    };
    loop {
        let next = step(k_d, s, h);
        if release(next) >= 0.0 {
            let dt = bisect(k_d, s, h, &release);
            let lo = step(k_d, s, dt);
            let liftoff = PolarState {
                length: lo[0],
                angle: lo[1],
                length_rate: lo[2],
                angle_rate: lo[3],
            };
            return (liftoff, t + dt, r_b);
        }
        s = next;
        t += h;
    }
}

fn hopping(params: &SlipParams) {
    let td = touchdown(0.0, -2.2, 0.0);
    let result = stance(&Damped::default(), params, &td).unwrap();
    let lo = result.liftoff().unwrap();
    let (truth, time, bottom) = integrated(params, &td);
    assert_relative_eq!(lo.length, truth.length, max_relative = 1e-12);
    assert_relative_eq!(lo.length_rate, truth.length_rate, max_relative = 1e-10);
    assert_eq!((lo.angle, lo.angle_rate), (0.0, 0.0));
    assert_relative_eq!(result.stance_time().unwrap(), time, max_relative = 1e-10);
    assert_relative_eq!(
        result.max_compression().unwrap(),
        1.0 - bottom,
        max_relative = 1e-10
    );
}

#[test]
fn hopping_in_place_is_exact() {
    let build = |zeta: f64, energy: f64, liftoff: LiftoffRule| {
        SlipParams::builder(700.0)
            .damping_ratio(zeta)
            .energy_input(energy)
            .liftoff(liftoff)
            .build()
            .unwrap()
    };
    for liftoff in LiftoffRule::ALL {
        hopping(&build(0.0, 0.0, liftoff));
        hopping(&build(0.25, 0.0, liftoff));
        hopping(&build(0.15, 1.5, liftoff));
        hopping(&build(0.0, -0.8, liftoff));
    }
}

#[test]
fn running_is_close_to_the_integrated_stance() {
    // Moderate running on the paper's body (k = 500, ζ = 0.2, 1 J added): the angle within
    // 1 mrad and the rates within 0.3 % (measured 0.51 mrad, 0.18 %, 0.013 %).
    let params = SlipParams::builder(500.0)
        .damping_ratio(0.2)
        .energy_input(1.0)
        .build()
        .unwrap();
    let td = touchdown(0.35, -1.2, -2.8);
    let lo = stance(&Damped::default(), &params, &td)
        .unwrap()
        .liftoff()
        .unwrap();
    let (truth, _, _) = integrated(&params, &td);
    assert!((lo.angle - truth.angle).abs() < 1e-3, "{lo:?} {truth:?}");
    assert_relative_eq!(lo.length_rate, truth.length_rate, max_relative = 3e-3);
    assert_relative_eq!(lo.angle_rate, truth.angle_rate, max_relative = 3e-3);
}

#[test]
fn heavy_damping_falls_and_too_little_spring_is_an_error() {
    let td = touchdown(0.0, -0.5, 0.0);
    let damped = SlipParams::builder(200.0)
        .damping_ratio(0.9)
        .build()
        .unwrap();
    let result = stance(&Damped::default(), &damped, &td).unwrap();
    assert_eq!(result.outcome(), crate::Outcome::Falls);
    let drained = SlipParams::builder(200.0)
        .energy_input(-50.0)
        .build()
        .unwrap();
    let e = stance(&Damped::default(), &drained, &td)
        .unwrap_err()
        .to_string();
    assert!(e.contains("energy_input = -50"), "{e}");
}

#[test]
fn options_are_validated_and_named() {
    assert_eq!(Damped::default().name(), "damped");
    assert_eq!(
        Damped::new(DampedOptions {
            passes: 3,
            liftoff_rate: LiftoffRate::Oscillator
        })
        .unwrap()
        .name(),
        "damped-p3-oscillator"
    );
    let e = Damped::new(DampedOptions {
        passes: 0,
        ..Default::default()
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("passes") && e.contains("\"0\""), "{e}");
    assert!(Damped::default().models_losses());
}

#[test]
fn paths_run_from_touchdown_to_liftoff() {
    let params = SlipParams::builder(400.0)
        .damping_ratio(0.15)
        .liftoff(LiftoffRule::ZeroForce)
        .build()
        .unwrap();
    let td = touchdown(0.3, -1.0, -3.0);
    let path = stance_path(&Damped::default(), &params, &td, 30)
        .unwrap()
        .unwrap();
    let lo = stance(&Damped::default(), &params, &td)
        .unwrap()
        .liftoff()
        .unwrap();
    assert_eq!(path.len(), 30);
    assert_relative_eq!(path[0].1.angle, td.angle);
    assert_relative_eq!(path[0].1.length_rate, td.length_rate, max_relative = 1e-14);
    assert_eq!(path[29].1, lo);
    // The sampled angle approaches the liftoff angle, and the leg is shorter than at rest.
    assert!((path[28].1.angle - lo.angle).abs() < 0.05);
    assert!(path[1..29].iter().all(|(_, s)| s.length < 1.0));
}
