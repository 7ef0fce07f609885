//! The approximate stance maps against straight-line transcriptions of SPEC §3 written for
//! this test (sharing no code with the library's maps; the touchdown energy is the model's
//! `stance_energy`), and against the properties that define them.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::common;

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use slipmap::stance::{
    stance, BottomRule, Geyer, GravityCorrected, MeanPoint, Schwind, SchwindOptions, StanceMap,
};
use slipmap::{Outcome, PolarState, SlipParams};

/// The relative agreement required of two implementations of Geyer's formulas and the
/// gravity correction, which have no cancellation worse than a few units.
const AGREEMENT: f64 = 1e-12;

/// The agreement for Schwind's map. Its formulas cancel: `H†²` is a difference of energies
/// (`E` less spring, gravity and centrifugal terms) that vanishes at the bottom, and so is
/// `ṙ_lo²`. One-ulp differences in evaluation order (and in the chain's mean points) are
/// amplified by up to the inverse of the relative size of such a radicand; [`check`] widens
/// the agreement to `100 ε` over the smallest met, where that is larger (on these conditions
/// about half the cases, to 1e-9 or less in 98 % of them). The quartic's root is likewise
/// ill-conditioned where its slope is small (the spring force at the bottom close to the
/// weight). With radicands of a few per cent the
/// differences reach about 1e-12 (worst seen 1.7e-12 over 10⁵ cases). A real difference in a
/// formula moves the result by far more.
const SCHWIND_AGREEMENT: f64 = 1e-11;

/// A random SLIP and touchdown state (leg compressing) over a broad range of running and
/// hopping: dimensionless stiffness k l0/(m g) 10–100, radial rate 0.05–2 √(g l0), swing
/// rate −4 to +1 √(g/l0), touchdown angle −0.3 to 0.8 rad.
fn condition() -> impl Strategy<Value = (SlipParams, PolarState)> {
    (
        0.5..5.0f64,
        0.5..1.5f64,
        5.0..15.0f64,
        10.0..100.0f64,
        -0.3..0.8f64,
        0.05..2.0f64,
        -4.0..1.0f64,
    )
        .prop_map(|(m, l0, g, kappa, angle, radial, swing)| {
            let params = common::slip_with_dimensionless_stiffness(m, l0, g, kappa);
            let touchdown = PolarState {
                length: l0,
                angle,
                length_rate: -radial * (g * l0).sqrt(),
                angle_rate: swing * (g / l0).sqrt(),
            };
            (params, touchdown)
        })
}

/// What SPEC §3 predicts: the liftoff state, stance time, bottom leg length and (for
/// Schwind) bottom angle; `None` where the formulas have no real value.
#[derive(Debug, Clone, Copy)]
struct Expected {
    theta_lo: f64,
    r_dot_lo: f64,
    theta_dot_lo: f64,
    stance_time: f64,
    r_b: f64,
    theta_b: Option<f64>,
    /// The smallest argument of the square roots met (every `H†` of the chains, and `ṙ_lo`)
    /// relative to the sum of its terms' sizes, or of the quartic's slope at the bottom
    /// (1 when nothing cancels): rounding errors are amplified by up to about its inverse.
    least_relative_radicand: f64,
}

/// SPEC §3.1, line by line, with angular rate `omega`; also returns `(a, b, ω̂0, t_td, t_lo)`.
fn spec_geyer(p: &SlipParams, td: &PolarState, omega: f64) -> Option<(Expected, [f64; 5])> {
    let (m, l0, k, g) = (p.mass(), p.leg_length(), p.stiffness(), p.gravity());
    let omega0_sq = k / m;
    let rho_dot_td = td.length_rate / l0;
    let eps = rho_dot_td.powi(2) + omega.powi(2) + 2.0 * g / l0;
    let omega_hat0 = (omega0_sq + 3.0 * omega.powi(2)).sqrt();
    let a = (omega.powi(2) - g / l0) / omega_hat0.powi(2);
    let b = (a.powi(2) + (eps - omega.powi(2) - 2.0 * g / l0) / omega_hat0.powi(2)).sqrt();
    let t_td = (PI - (-a / b).asin()) / omega_hat0;
    let t_lo = (2.0 * PI + (-a / b).asin()) / omega_hat0;
    let theta = |t: f64| {
        td.angle
            + omega * (1.0 - 2.0 * a) * (t - t_td)
            + (2.0 * b * omega / omega_hat0) * ((omega_hat0 * t).cos() - (omega_hat0 * t_td).cos())
    };
    let expected = Expected {
        theta_lo: theta(t_lo),
        r_dot_lo: l0 * b * omega_hat0 * (omega_hat0 * t_lo).cos(),
        theta_dot_lo: omega,
        stance_time: t_lo - t_td,
        r_b: l0 * (1.0 + a - b),
        theta_b: None,
        least_relative_radicand: 1.0,
    };
    [
        expected.theta_lo,
        expected.r_dot_lo,
        expected.stance_time,
        expected.r_b,
    ]
    .iter()
    .all(|v| v.is_finite())
    .then_some((expected, [a, b, omega_hat0, t_td, t_lo]))
}

/// SPEC §3.2 steps 1–4, line by line.
fn spec_gravity_corrected(p: &SlipParams, td: &PolarState) -> Option<Expected> {
    let (m, l0, g) = (p.mass(), p.leg_length(), p.gravity());
    let (first, [a, b, omega_hat0, t_td, t_lo]) = spec_geyer(p, td, td.angle_rate)?;
    let big_t = t_lo - t_td;
    let q_bar = l0 * (1.0 + a)
        - (l0 * b / (omega_hat0 * big_t)) * ((omega_hat0 * t_lo).cos() - (omega_hat0 * t_td).cos());
    let p_c = big_t * m * g * q_bar * (td.angle.sin() + first.theta_lo.sin()) / 2.0;
    let p_hat = m * l0 * l0 * td.angle_rate + p_c;
    let omega_hat = p_hat / (m * l0 * l0);
    let (second, _) = spec_geyer(p, td, omega_hat)?;
    Some(Expected {
        theta_dot_lo: omega_hat,
        ..second
    })
}

/// One half of SPEC §3.3's iteration, transcribed recursively: iterate `n` at `r`.
struct SpecHalf<'a> {
    p: &'a SlipParams,
    energy: f64,
    r_s: f64,
    theta_s: f64,
    p_s: f64,
    sign: f64,
    xi: &'a dyn Fn(f64) -> f64,
    least_relative_radicand: &'a std::cell::Cell<f64>,
}

impl SpecHalf<'_> {
    /// `H†` and its square's size relative to the sum of its terms' sizes.
    fn h_dagger(&self, r: f64, theta: f64, p_theta: f64) -> (Option<f64>, f64) {
        let (m, l0, k, g) = (
            self.p.mass(),
            self.p.leg_length(),
            self.p.stiffness(),
            self.p.gravity(),
        );
        let terms = [
            2.0 * m * self.energy,
            2.0 * m * 0.5 * k * (l0 - r).powi(2),
            2.0 * m * m * g * r * theta.cos(),
            p_theta.powi(2) / r.powi(2),
        ];
        let radicand =
            2.0 * m * (self.energy - 0.5 * k * (l0 - r).powi(2) - m * g * r * theta.cos())
                - p_theta.powi(2) / r.powi(2);
        let relative = radicand / terms.iter().map(|t| t.abs()).sum::<f64>();
        ((radicand > 0.0).then(|| radicand.sqrt()), relative)
    }

    /// `(θ_n(r), p_n(r), t_n(r))`.
    fn iterate(&self, n: usize, r: f64) -> Option<(f64, f64, f64)> {
        if n == 0 {
            return Some((self.theta_s, self.p_s, 0.0));
        }
        let (m, g) = (self.p.mass(), self.p.gravity());
        let xi = (self.xi)(r);
        let (theta_n, p_n, _) = self.iterate(n - 1, xi)?;
        let (h_n, relative) = self.h_dagger(xi, theta_n, p_n);
        let least = self.least_relative_radicand.get().min(relative);
        self.least_relative_radicand.set(least);
        let h_n = h_n?;
        let dr = r - self.r_s;
        Some((
            self.theta_s + self.sign * p_n * dr / (xi.powi(2) * h_n),
            self.p_s + self.sign * m * m * g * xi * theta_n.sin() * dr / h_n,
            self.sign * m * dr / h_n,
        ))
    }
}

/// The coefficients of SPEC §3.3's quartic, highest power first.
fn spec_quartic(p: &SlipParams, energy: f64, p_td: f64) -> [f64; 5] {
    let (m, l0, k, g) = (p.mass(), p.leg_length(), p.stiffness(), p.gravity());
    [
        k / 2.0,
        m * g - k * l0,
        k * l0.powi(2) / 2.0 - energy,
        0.0,
        p_td.powi(2) / (2.0 * m),
    ]
}

/// The slope of the quartic at its root `r` times `l0`, relative to the size of its terms
/// there: rounding moves the root by about `ε l0` over this.
fn spec_quartic_root_margin(p: &SlipParams, energy: f64, p_td: f64, r: f64) -> f64 {
    let c = spec_quartic(p, energy, p_td);
    let size: f64 = (0..5).map(|i| (c[i] * r.powi(4 - i as i32)).abs()).sum();
    let slope: f64 = (0..4)
        .map(|i| (4 - i) as f64 * c[i] * r.powi(3 - i as i32))
        .sum();
    (slope * p.leg_length() / size).abs()
}

/// The largest root in (0, l0] of SPEC §3.3's quartic, by scanning down from l0 for a sign
/// change and bisecting.
fn spec_quartic_bottom(p: &SlipParams, energy: f64, p_td: f64) -> Option<f64> {
    let (m, l0, k, g) = (p.mass(), p.leg_length(), p.stiffness(), p.gravity());
    let f = |r: f64| {
        (k / 2.0) * r.powi(4)
            + (m * g - k * l0) * r.powi(3)
            + (k * l0.powi(2) / 2.0 - energy) * r.powi(2)
            + p_td.powi(2) / (2.0 * m)
    };
    let steps = 20_000;
    let mut hi = l0;
    if f(hi) == 0.0 {
        return Some(hi);
    }
    for i in 1..steps {
        let lo = l0 * (1.0 - i as f64 / steps as f64);
        if f(lo).signum() != f(hi).signum() {
            let (mut lo, mut hi) = (lo, hi);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid).signum() == f(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        hi = lo;
    }
    None
}

/// SPEC §3.3, line by line.
fn spec_schwind(p: &SlipParams, td: &PolarState, options: SchwindOptions) -> Option<Expected> {
    let (m, l0, g) = (p.mass(), p.leg_length(), p.gravity());
    let energy = td.stance_energy(p);
    let p_td = m * l0.powi(2) * td.angle_rate;
    let r_b = match options.bottom {
        BottomRule::Quartic => spec_quartic_bottom(p, energy, p_td)?,
        BottomRule::Geyer => spec_geyer(p, td, td.angle_rate)?.0.r_b,
    };
    let root_margin = match options.bottom {
        BottomRule::Quartic => spec_quartic_root_margin(p, energy, p_td, r_b),
        BottomRule::Geyer => 1.0,
    };
    let n = options.iterations;
    type Rule = Box<dyn Fn(f64) -> f64>;
    let (xi_down, xi_up): (Rule, Rule) = match options.mean_point {
        MeanPoint::Printed => (
            Box::new(move |r| 3.0 * l0 / 4.0 + r / 4.0),
            Box::new(move |r| 3.0 * r_b / 4.0 + r / 4.0),
        ),
        MeanPoint::TurningPoint => (
            Box::new(move |r| 3.0 * r / 4.0 + l0 / 4.0),
            Box::new(move |r| 3.0 * r_b / 4.0 + r / 4.0),
        ),
    };
    let least_relative_radicand = std::cell::Cell::new(root_margin.min(1.0));
    let down = SpecHalf {
        p,
        energy,
        r_s: l0,
        theta_s: td.angle,
        p_s: p_td,
        sign: -1.0,
        xi: &*xi_down,
        least_relative_radicand: &least_relative_radicand,
    };
    let (theta_b, p_b, t_down) = down.iterate(n, r_b)?;
    let up = SpecHalf {
        r_s: r_b,
        theta_s: theta_b,
        p_s: p_b,
        sign: 1.0,
        xi: &*xi_up,
        ..down
    };
    let (theta_lo, p_lo, t_up) = up.iterate(n, l0)?;
    let r_dot_lo_sq = 2.0 * (energy - m * g * l0 * theta_lo.cos()) / m - (p_lo / (m * l0)).powi(2);
    let terms = 2.0 * (energy.abs() + m * g * l0) / m + (p_lo / (m * l0)).powi(2);
    let least_relative_radicand = least_relative_radicand.get().min(r_dot_lo_sq / terms);
    (r_dot_lo_sq >= 0.0).then(|| Expected {
        theta_lo,
        r_dot_lo: r_dot_lo_sq.sqrt(),
        theta_dot_lo: p_lo / (m * l0.powi(2)),
        stance_time: t_down + t_up,
        r_b,
        theta_b: Some(theta_b),
        least_relative_radicand,
    })
}

/// Checks a map's result against the transcription: the same outcome (SPEC §1: `falls` when
/// the predicted body is at or below the ground at the bottom or at liftoff), and the same
/// numbers to `agreement` (or to the rounding error the cancellation in a square root
/// allows, `100 ε / least_relative_radicand`, if larger), relative to a floor at each
/// quantity's natural scale.
fn check(
    map: &dyn StanceMap,
    p: &SlipParams,
    td: &PolarState,
    expected: Option<Expected>,
    agreement: f64,
) {
    let result = stance(map, p, td).unwrap();
    let Some(e) = expected else {
        assert_eq!(
            result.outcome(),
            Outcome::NoSolution,
            "{}: {p:?} {td:?}",
            map.name()
        );
        return;
    };
    let upright = |angle: f64| angle.abs() < FRAC_PI_2;
    if !(e.r_b > 0.0 && upright(e.theta_lo) && e.theta_b.is_none_or(upright)) {
        assert_eq!(
            result.outcome(),
            Outcome::Falls,
            "{}: {p:?} {td:?}",
            map.name()
        );
        return;
    }
    let lo = result
        .liftoff()
        .unwrap_or_else(|| panic!("{}: {:?} for {p:?} {td:?}", map.name(), result.outcome()));
    let (l0, g) = (p.leg_length(), p.gravity());
    let agreement = agreement.max(100.0 * f64::EPSILON / e.least_relative_radicand);
    let close = |name: &str, got: f64, want: f64, scale: f64| {
        assert!(
            (got - want).abs() <= agreement * want.abs().max(scale),
            "{}: {name} {got} vs SPEC {want} (agreement {agreement:e}) for {p:?} {td:?}",
            map.name()
        );
    };
    assert_eq!(lo.length, l0);
    close("θ_lo", lo.angle, e.theta_lo, 1.0);
    close("ṙ_lo", lo.length_rate, e.r_dot_lo, (g * l0).sqrt());
    close("θ̇_lo", lo.angle_rate, e.theta_dot_lo, (g / l0).sqrt());
    close(
        "stance time",
        result.stance_time().unwrap(),
        e.stance_time,
        (l0 / g).sqrt(),
    );
    close(
        "max compression",
        result.max_compression().unwrap(),
        (l0 - e.r_b) / l0,
        0.1,
    );
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 1000,
        max_global_rejects: 100_000,
        ..ProptestConfig::default()
    })]

    #[test]
    fn geyer_matches_spec_3_1((p, td) in condition()) {
        let expected = spec_geyer(&p, &td, td.angle_rate).map(|(e, _)| e);
        check(&Geyer, &p, &td, expected, AGREEMENT);
    }

    #[test]
    fn gravity_corrected_matches_spec_3_2((p, td) in condition()) {
        check(&GravityCorrected, &p, &td, spec_gravity_corrected(&p, &td), AGREEMENT);
    }

    #[test]
    fn schwind_matches_spec_3_3(
        (p, td) in condition(),
        iterations in prop::sample::select(vec![1usize, 2, 3, 10, 17]),
        bottom in prop::sample::select(BottomRule::ALL.to_vec()),
        mean_point in prop::sample::select(MeanPoint::ALL.to_vec()),
    ) {
        let options = SchwindOptions { iterations, bottom, mean_point };
        let expected = spec_schwind(&p, &td, options);
        // Below 1 % compression every output hinges on l0 − r_b, which rounding fixes only
        // to ε l0 / (l0 − r_b) relative: the comparison would measure the conditioning.
        let l0 = p.leg_length();
        prop_assume!(expected.is_none_or(|e| (l0 - e.r_b) / l0 >= 0.01));
        check(&Schwind::new(options).unwrap(), &p, &td, expected, SCHWIND_AGREEMENT);
    }

    /// Eq. (3) returns to the rest length at t_td and t_lo (eqs. 4, 6), and the radial
    /// motion is mirrored.
    #[test]
    fn geyer_starts_and_ends_at_rest_length((p, td) in condition()) {
        let l0 = p.leg_length();
        let tr = Geyer.trajectory(&p, &td).unwrap().unwrap();
        for t in [tr.touchdown_time(), tr.liftoff_time()] {
            prop_assert!((tr.leg_length_at(t) - l0).abs() <= 1e-13 * l0);
        }
        let scale = (p.gravity() * l0).sqrt();
        prop_assert!((tr.leg_length_rate_at(tr.touchdown_time()) - td.length_rate).abs() <= 1e-12 * scale);
        let lo = stance(&Geyer, &p, &td).unwrap();
        if let Some(lo) = lo.liftoff() {
            prop_assert!((lo.length_rate + td.length_rate).abs() <= 1e-12 * scale);
        }
    }

    /// Hopping in place: no sweep, no torque, P_c = 0, and the correction changes nothing.
    #[test]
    fn gravity_correction_is_geyer_when_hopping_in_place(
        (p, td) in condition().prop_map(|(p, td)| (p, PolarState { angle: 0.0, angle_rate: 0.0, ..td })),
    ) {
        let (correction, _) = GravityCorrected.trajectory(&p, &td).unwrap().unwrap();
        prop_assert_eq!(correction.angular_momentum_correction, 0.0);
        prop_assert_eq!(stance(&GravityCorrected, &p, &td).unwrap(), stance(&Geyer, &p, &td).unwrap());
    }

    /// The quartic bottom is a turning point of the energy relation with cos θ = 1 and the
    /// touchdown angular momentum: ½k(l0 − r)² + m g r + p²/(2 m r²) = E.
    #[test]
    fn quartic_bottom_satisfies_the_energy_relation((p, td) in condition()) {
        let (m, l0, k, g) = (p.mass(), p.leg_length(), p.stiffness(), p.gravity());
        let energy = td.stance_energy(&p);
        let p_td = td.angular_momentum(m);
        if let Some(r) = Schwind::default().bottom_length(&p, &td).unwrap() {
            prop_assert!(r > 0.0 && r <= l0);
            let terms = [0.5 * k * (l0 - r).powi(2), m * g * r, p_td.powi(2) / (2.0 * m * r * r)];
            let residual = terms.iter().sum::<f64>() - energy;
            prop_assert!(residual.abs() <= 1e-13 * terms.iter().map(|t| t.abs()).sum::<f64>(),
                "r_b = {r}, residual {residual:e}");
            // The transcription's bisection finds the same root, to its conditioning.
            let spec = spec_quartic_bottom(&p, energy, p_td).unwrap();
            let margin = spec_quartic_root_margin(&p, energy, p_td, spec);
            let tol = l0 * (1e-12f64).max(100.0 * f64::EPSILON / margin);
            prop_assert!((r - spec).abs() <= tol, "{r} vs {spec}");
        } else {
            prop_assert_eq!(spec_quartic_bottom(&p, energy, p_td), None);
        }
    }
}

/// More iterations change the Schwind liftoff less and less: the change from iterate n − 1
/// to n, d(n), alternates in size, so it is compared two at a time: the larger of
/// d(2j), d(2j + 1) does not grow with j. By n = 14 it is at rounding level.
#[test]
fn schwind_iterates_settle() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut settled = 0;
    for _ in 0..300 {
        let (p, td) = condition().new_tree(&mut runner).unwrap().current();
        let angles: Option<Vec<f64>> = (1..=14)
            .map(|iterations| {
                let map = Schwind::new(SchwindOptions {
                    iterations,
                    ..Default::default()
                })
                .unwrap();
                stance(&map, &p, &td).unwrap().liftoff().map(|lo| lo.angle)
            })
            .collect();
        let Some(angles) = angles else {
            continue; // no solution at some iterate
        };
        let d: Vec<f64> = angles.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        let pairs: Vec<f64> = d
            .chunks(2)
            .map(|c| c.iter().copied().fold(0.0, f64::max))
            .collect();
        for j in 1..pairs.len() {
            assert!(
                pairs[j] <= pairs[j - 1] + 1e-15,
                "{p:?} {td:?}: changes {d:?}"
            );
        }
        assert!(d[d.len() - 1] <= 1e-12, "{p:?} {td:?}: changes {d:?}");
        settled += 1;
    }
    // Most conditions have a solution at every iterate; the check is not vacuous.
    assert!(settled > 150, "only {settled} conditions settled");
}

/// At the true neutral angle of moderate conditions (y_a 1.1–1.3 m, ẋ_a 2–5 m/s,
/// k 500–1000 N/m), Geyer's map predicts the next apex within 0.5 % (PE_ap).
#[test]
fn geyer_is_within_half_a_percent_at_the_neutral_angle() {
    use slipmap::apex_map::apex_error;
    use slipmap::apex_map::apex_return_map;
    use slipmap::neutral::neutral_angle;
    use slipmap::stance::ExactStance;
    use slipmap::ApexState;
    let exact = ExactStance::default();
    let mut worst = 0.0f64;
    for h in [1.1, 1.2, 1.3] {
        for v in [2.0, 3.5, 5.0] {
            for k in [500.0, 750.0, 1000.0] {
                let p = SlipParams::paper(k).unwrap();
                let apex = ApexState::new(h, v).unwrap();
                let theta = neutral_angle(&exact, &p, &apex).unwrap().angle().unwrap();
                let truth = apex_return_map(&exact, &p, &apex, theta)
                    .unwrap()
                    .next_apex
                    .unwrap();
                let geyer = apex_return_map(&Geyer, &p, &apex, theta)
                    .unwrap()
                    .next_apex
                    .unwrap();
                let pe = apex_error(&truth, &geyer);
                worst = worst.max(pe);
            }
        }
    }
    println!("worst PE_ap of Geyer at the neutral angle: {worst:.4} %");
    assert!(worst < 0.5, "{worst}");
}
