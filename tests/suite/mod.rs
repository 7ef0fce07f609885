//! One suite that every stance map must pass, whatever its accuracy: symmetric touchdowns
//! give near-symmetric liftoffs, every finite input gives a finite prediction or an explicit
//! outcome, and the energy error at liftoff stays visible and bounded on moderate steps.
//!
//! Use it from a test file with `mod suite;` and [`stance_suite!`], one module per map.
//! The symmetric touchdowns come from an independent fixed-step RK4 integration of the
//! exact stance dynamics (SPEC §1), backwards from a bottom with the leg vertical.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use slipmap::apex_map::apex_return_map;
use slipmap::experiments::stats::Moments;
use slipmap::flight::apex_to_touchdown;
use slipmap::stance::{stance, StanceMap};
use slipmap::{ApexState, Outcome, PolarState, SlipError, SlipParams};

/// `mod NAME { #[test] fn …() }` running every check of the suite, for each
/// `NAME => (map expression, asymmetry tolerance, energy bound)`; the tolerance is the map's
/// declared accuracy on neutral steps (see [`neutral_running_is_near_symmetric`]), the bound
/// its declared energy error on moderate steps (see
/// [`liftoff_energy_error_is_visible_and_bounded`]).
#[macro_export]
macro_rules! stance_suite {
    ($($name:ident => ($map:expr, $asymmetry:expr, $energy:expr)),* $(,)?) => {$(
        mod $name {
            use super::*;

            #[test]
            fn hopping_in_place_is_symmetric() {
                suite::hopping_in_place_is_symmetric(&$map);
            }

            #[test]
            fn neutral_running_is_near_symmetric() {
                suite::neutral_running_is_near_symmetric(&$map, $asymmetry);
            }

            #[test]
            fn every_touchdown_gives_a_finite_prediction_or_an_outcome() {
                suite::every_touchdown_gives_a_finite_prediction_or_an_outcome(&$map);
            }

            #[test]
            fn every_apex_gives_a_finite_step_or_an_input_error() {
                suite::every_apex_gives_a_finite_step_or_an_input_error(&$map);
            }

            #[test]
            fn liftoff_energy_error_is_visible_and_bounded() {
                suite::liftoff_energy_error_is_visible_and_bounded(&$map, $energy);
            }
        }
    )*};
}

/// The paper's SLIP (SPEC §4: m = l0 = 1, g = 9.81) with stiffness `k`.
fn paper(k: f64) -> SlipParams {
    SlipParams::paper(k).unwrap()
}

/// Cartesian stance dynamics about the toe (SPEC §1), `[x, y, ẋ, ẏ]`.
fn stance_rhs(params: &SlipParams, s: [f64; 4]) -> [f64; 4] {
    let (m, k, l0, g) = (
        params.mass(),
        params.stiffness(),
        params.leg_length(),
        params.gravity(),
    );
    let r = s[0].hypot(s[1]);
    let spring = k * (l0 - r) / (m * r);
    [s[2], s[3], spring * s[0], spring * s[1] - g]
}

fn rk4_step(params: &SlipParams, s: [f64; 4], h: f64) -> [f64; 4] {
    let add =
        |a: [f64; 4], b: [f64; 4], c: f64| -> [f64; 4] { std::array::from_fn(|i| a[i] + c * b[i]) };
    let k1 = stance_rhs(params, s);
    let k2 = stance_rhs(params, add(s, k1, h / 2.0));
    let k3 = stance_rhs(params, add(s, k2, h / 2.0));
    let k4 = stance_rhs(params, add(s, k3, h));
    std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The true liftoff angle from `touchdown` and the true maximum compression: fixed-step RK4
/// on the exact stance dynamics until the leg is back at rest length (the last step bisected
/// onto `r = l0`). 2000 steps per unit of `sqrt(m/k)` keep the global error near 1e-13, far
/// below what the suite checks. `None` when the body reaches the ground first.
fn true_stance(params: &SlipParams, touchdown: &PolarState) -> Option<(f64, f64)> {
    let l0 = params.leg_length();
    let h = (params.mass() / params.stiffness()).sqrt() / 2000.0;
    let c = touchdown.to_cartesian();
    let mut s = [c.x, c.y, c.vx, c.vy];
    let length = |s: [f64; 4]| s[0].hypot(s[1]);
    let mut r_min = l0;
    for _ in 0..10_000_000 {
        let next = rk4_step(params, s, h);
        if next[1] <= 0.0 {
            return None;
        }
        let compressed = r_min < l0;
        r_min = r_min.min(length(next));
        if compressed && length(next) >= l0 {
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if length(rk4_step(params, s, mid)) >= l0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let end = rk4_step(params, s, hi);
            return Some(((-end[0]).atan2(end[1]), (l0 - r_min) / l0));
        }
        s = next;
    }
    None
}

/// The neutral touchdown angle of SPEC §4 for `apex`: the root of `θ_lo(θ) + θ` nearest the
/// vertical with the toe ahead, bracketed by scanning out from the vertical and bisected to
/// 1e-13 rad, with the true stance of [`true_stance`]. `None` without a root.
pub fn neutral_angle(params: &SlipParams, apex: &ApexState) -> Option<f64> {
    let asymmetry = |theta: f64| {
        let td = apex_to_touchdown(params, apex, theta).ok()?.state;
        Some(true_stance(params, &td)?.0 + theta)
    };
    let (mut lo, mut hi) = (1e-3, 1e-3);
    let f_lo = asymmetry(lo)?;
    loop {
        hi += 0.02;
        if hi >= 1.5 {
            return None;
        }
        let f_hi = asymmetry(hi)?;
        if f_hi.signum() != f_lo.signum() {
            break;
        }
        lo = hi;
    }
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if asymmetry(mid)?.signum() == f_lo.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Running conditions of the paper's grid (SPEC §4: `y_a` 1.1–1.5 m, `ẋ_a` 1–5 m/s, `k`
/// 125–1000 N/m) with their neutral angle, `(params, apex, θ_n)`: those the paper counts as
/// valid (true maximum compression ≤ 25 %; the next apex, equal to this one, is above `l0`).
/// Computed once per test binary.
pub fn neutral_conditions() -> &'static [(SlipParams, ApexState, f64)] {
    static CONDITIONS: std::sync::OnceLock<Vec<(SlipParams, ApexState, f64)>> =
        std::sync::OnceLock::new();
    CONDITIONS.get_or_init(|| {
        let mut out = vec![];
        for k in [125.0, 250.0, 500.0, 1000.0] {
            for height in [1.1, 1.5] {
                for speed in [1.0, 3.0, 5.0] {
                    let params = paper(k);
                    let apex = ApexState::new(height, speed).unwrap();
                    let Some(theta_n) = neutral_angle(&params, &apex) else {
                        continue;
                    };
                    let td = apex_to_touchdown(&params, &apex, theta_n).unwrap().state;
                    if true_stance(&params, &td).is_some_and(|(_, c)| c <= 0.25) {
                        out.push((params, apex, theta_n));
                    }
                }
            }
        }
        out
    })
}

/// `(E_lo − E_td)/E_td` on moderate steps: the [`neutral_conditions`] with touchdown angles
/// within ±0.1 rad of neutral. `None` entries: no liftoff.
pub fn liftoff_energy_errors(map: &dyn StanceMap) -> Vec<Option<f64>> {
    let mut out = vec![];
    for (params, apex, theta_n) in neutral_conditions() {
        for offset in [-0.1, -0.05, 0.0, 0.05, 0.1] {
            let step = match apex_return_map(map, params, apex, theta_n + offset) {
                Ok(step) => step,
                // A steeper leg touches down higher than this apex: not a step.
                Err(SlipError::InvalidValue {
                    name: "apex_height",
                    ..
                }) => continue,
                Err(e) => panic!("{}: {e}", map.name()),
            };
            let td = step.touchdown.state;
            let e_td = td.stance_energy(params);
            out.push(
                step.stance
                    .liftoff()
                    .map(|lo| (lo.stance_energy(params) - e_td) / e_td),
            );
        }
    }
    out
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    })
}

/// Hopping in place (`θ_td = 0`, `θ̇_td = 0`) over a range of SLIPs: the stance is exactly
/// symmetric for the true dynamics (no sweep, no torque, the radial motion is conservative)
/// and for every map here by construction, so the liftoff mirrors the touchdown to 1e-9, a
/// margin above an integrator run at a tolerance of 1e-12.
pub fn hopping_in_place_is_symmetric(map: &dyn StanceMap) {
    let conditions = (
        0.1..10.0f64,
        0.2..2.0f64,
        1.0..20.0f64,
        20.0..200.0f64,
        0.05..1.5f64,
    );
    runner(256)
        .run(&conditions, |(m, l0, g, kappa, radial)| {
            let params = crate::common::slip_with_dimensionless_stiffness(m, l0, g, kappa);
            let r_dot = -radial * (g * l0).sqrt();
            let td = PolarState {
                length: l0,
                angle: 0.0,
                length_rate: r_dot,
                angle_rate: 0.0,
            };
            let result = stance(map, &params, &td).unwrap();
            prop_assert_eq!(
                result.outcome(),
                Outcome::Ok,
                "{}: {:?}",
                map.name(),
                params
            );
            let lo = result.liftoff().unwrap();
            prop_assert!(
                lo.angle.abs() <= 1e-9,
                "{}: θ_lo = {}",
                map.name(),
                lo.angle
            );
            prop_assert!(lo.angle_rate.abs() * (l0 / g).sqrt() <= 1e-9);
            prop_assert!(
                (lo.length_rate + r_dot).abs() <= 1e-9 * r_dot.abs(),
                "{}: ṙ_lo = {} for ṙ_td = {}",
                map.name(),
                lo.length_rate,
                r_dot
            );
            Ok(())
        })
        .unwrap();
}

/// At the neutral touchdown angle of each of the [`neutral_conditions`] the true stance is
/// symmetric, `θ_lo = −θ_td`, `ṙ_lo = −ṙ_td`, `θ̇_lo = θ̇_td`. The map must lift off (at
/// least three in four conditions: an approximation may have no solution) and miss the
/// mirror image by at most `asymmetry` times the sweep `2θ_td` in angle, times `|ṙ_td|` in
/// radial rate and times `|θ̇_td|` in angular rate. The errors are printed.
pub fn neutral_running_is_near_symmetric(map: &dyn StanceMap, asymmetry: f64) {
    let conditions = neutral_conditions();
    let (mut lifted, mut worst) = (0, [0.0f64; 3]);
    for (params, apex, theta_n) in conditions {
        let td = apex_to_touchdown(params, apex, *theta_n).unwrap().state;
        let result = stance(map, params, &td).unwrap();
        let Some(lo) = result.liftoff() else {
            assert_eq!(
                result.outcome(),
                Outcome::NoSolution,
                "{}: {apex:?}",
                map.name()
            );
            continue;
        };
        lifted += 1;
        let errors = [
            (lo.angle + td.angle).abs() / (2.0 * td.angle),
            (lo.length_rate + td.length_rate).abs() / td.length_rate.abs(),
            (lo.angle_rate - td.angle_rate).abs() / td.angle_rate.abs(),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
        assert!(
            errors.iter().all(|&e| e <= asymmetry),
            "{}: {apex:?}, k = {}, θ_n = {theta_n}: relative asymmetry {errors:?} > {asymmetry}",
            map.name(),
            params.stiffness()
        );
    }
    println!(
        "{}: neutral steps lifted off {lifted}/{}; worst asymmetry (θ, ṙ, θ̇) = {:.3e} {:.3e} {:.3e}",
        map.name(),
        conditions.len(),
        worst[0],
        worst[1],
        worst[2]
    );
    assert!(
        4 * lifted >= 3 * conditions.len(),
        "{}: {lifted} liftoffs",
        map.name()
    );
}

/// A SLIP anywhere in a broad range, extremes included: mass 1e-3–1e3 kg, leg 1e-2–10 m,
/// stiffness 1e-3–1e9 N/m, gravity 0.1–100 m/s².
fn any_params() -> impl Strategy<Value = SlipParams> {
    (-3.0..3.0f64, -2.0..1.0f64, -3.0..9.0f64, -1.0..2.0f64).prop_map(|(m, l0, k, g)| {
        SlipParams::builder(10f64.powf(k))
            .mass(10f64.powf(m))
            .leg_length(10f64.powf(l0))
            .gravity(10f64.powf(g))
            .build()
            .unwrap()
    })
}

/// A finite value of either sign spanning `10^lo`–`10^hi` in magnitude, or zero.
fn signed_magnitude(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (lo..hi, any::<bool>()).prop_map(|(e, negative)| {
            let v = 10f64.powf(e);
            if negative {
                -v
            } else {
                v
            }
        })
    ]
}

/// A leg angle in (−π/2, π/2), often within 1e-12–1e-3 of the horizontal.
fn any_angle() -> impl Strategy<Value = f64> {
    let edge = std::f64::consts::FRAC_PI_2;
    prop_oneof![
        (-edge..edge).prop_filter("open interval", move |a| a.abs() < edge),
        (-12.0..-3.0f64, any::<bool>()).prop_map(move |(e, negative)| {
            let a = edge - 10f64.powf(e);
            if negative {
                -a
            } else {
                a
            }
        })
    ]
}

/// Over a broad random set of touchdown states (rates up to 1e3 in magnitude, angles up to
/// the horizontal, extreme SLIPs): the map itself (called directly, not through the
/// sanitising [`stance`]) returns either a finite liftoff at `r = l0` with `ṙ_lo ≥ 0`, a
/// finite non-negative stance time and a compression in [0, 1), or an outcome without
/// liftoff; and [`stance`] agrees and reports `no_stance` exactly when `ṙ_td ≥ 0`.
pub fn every_touchdown_gives_a_finite_prediction_or_an_outcome(map: &dyn StanceMap) {
    let inputs = (
        any_params(),
        any_angle(),
        signed_magnitude(-6.0, 3.0),
        signed_magnitude(-6.0, 3.0),
    );
    runner(1000)
        .run(&inputs, |(params, angle, r_dot, theta_dot)| {
            let td = PolarState {
                length: params.leg_length(),
                angle,
                length_rate: r_dot,
                angle_rate: theta_dot,
            };
            let result = stance(map, &params, &td).unwrap();
            if r_dot >= 0.0 {
                prop_assert_eq!(result.outcome(), Outcome::NoStance);
                return Ok(());
            }
            let direct = map.liftoff(&params, &td).unwrap();
            prop_assert_eq!(
                direct,
                result,
                "{}: the map's own result is not finite",
                map.name()
            );
            match direct.liftoff() {
                Some(lo) => {
                    prop_assert!(matches!(
                        direct.outcome(),
                        Outcome::Ok | Outcome::Reverses | Outcome::DescendingLiftoff
                    ));
                    prop_assert!(lo.is_finite() && lo.length == params.leg_length(), "{lo:?}");
                    prop_assert!(
                        lo.length_rate >= 0.0,
                        "{}: ṙ_lo = {}",
                        map.name(),
                        lo.length_rate
                    );
                    if let Some(t) = direct.stance_time() {
                        prop_assert!(t.is_finite() && t >= 0.0, "stance time {t}");
                    }
                    if let Some(c) = direct.max_compression() {
                        prop_assert!(c.is_finite() && (0.0..1.0).contains(&c), "compression {c}");
                    }
                }
                None => prop_assert!(matches!(
                    direct.outcome(),
                    Outcome::Falls | Outcome::NoSolution
                )),
            }
            Ok(())
        })
        .unwrap();
}

/// The apex return map through the map, over extreme SLIPs, apex heights 1e-3–1e3 `l0`,
/// speeds up to 1e3 m/s and touchdown angles up to the horizontal: a step with finite
/// numbers everywhere, or the input error for an apex below the touchdown height.
pub fn every_apex_gives_a_finite_step_or_an_input_error(map: &dyn StanceMap) {
    let speed =
        prop_oneof![Just(0.0), -6.0..3.0f64]
            .prop_map(|e| if e == 0.0 { 0.0 } else { 10f64.powf(e) });
    let inputs = (any_params(), -3.0..3.0f64, speed, any_angle());
    runner(1000)
        .run(&inputs, |(params, height, speed, angle)| {
            let apex = ApexState::new(10f64.powf(height) * params.leg_length(), speed).unwrap();
            let step = match apex_return_map(map, &params, &apex, angle) {
                Ok(step) => step,
                Err(SlipError::InvalidValue {
                    name: "apex_height",
                    ..
                }) => {
                    prop_assert!(apex.height() <= params.leg_length() * angle.cos());
                    return Ok(());
                }
                Err(e) => return Err(TestCaseError::fail(format!("{}: {e}", map.name()))),
            };
            prop_assert!(step.touchdown.state.is_finite() && step.touchdown.fall_time.is_finite());
            prop_assert!(step.stance.liftoff().is_none_or(|lo| lo.is_finite()));
            prop_assert!(step.stance.stance_time().is_none_or(f64::is_finite));
            prop_assert!(step.stance.max_compression().is_none_or(f64::is_finite));
            prop_assert!(step
                .liftoff_velocity
                .is_none_or(|(vx, vy)| vx.is_finite() && vy.is_finite()));
            prop_assert!(step
                .next_apex
                .is_none_or(|a| a.x.is_finite() && a.height.is_finite() && a.speed.is_finite()));
            prop_assert_eq!(step.next_apex.is_some(), step.outcome.reaches_apex());
            // Reverses exactly when the next apex runs backwards.
            prop_assert_eq!(
                step.outcome == Outcome::Reverses,
                step.next_apex.is_some_and(|a| a.speed < 0.0)
            );
            Ok(())
        })
        .unwrap();
}

/// A map's declared bound on `|ΔE/E|` at liftoff: its mean and its worst case over the
/// moderate steps of [`liftoff_energy_errors`].
#[derive(Debug, Clone, Copy)]
pub struct EnergyBound {
    /// Bound on the mean.
    pub mean: f64,
    /// Bound on the worst case.
    pub worst: f64,
}

/// The relative energy error at liftoff, `(E_lo − E_td)/E_td`, on the moderate steps of
/// [`liftoff_energy_errors`] (valid paper conditions, `|θ_rel| ≤ 0.1` rad), printed and
/// held to the map's own `bound` (set per map from measurement, see `tests/stance_suite.rs`).
///
/// The true stance conserves energy, so the error is the map's own. Geyer's map returns
/// `ṙ_lo = −ṙ_td` with a constant `θ̇`, so its error is the potential mismatch
/// `m g l0 (cos θ_lo − cos θ_td)`, zero on a neutral step and first order in the asymmetry:
/// with `θ_td ≤ 0.45` and `|θ_rel| ≤ 0.1` it is at most about `m g l0 · 0.45 · 0.2`
/// against `E ≥ m g · 1.1 m`, i.e. some 8 %; the gravity correction changes `θ̇` but not the
/// order. Schwind's `ṙ_lo`, and the gravity-averaged map's by default, are solved from the
/// energy (error at rounding level), and the exact map's error is its integrator's.
pub fn liftoff_energy_error_is_visible_and_bounded(map: &dyn StanceMap, bound: EnergyBound) {
    let errors = liftoff_energy_errors(map);
    let lifted: Vec<f64> = errors.iter().flatten().map(|e| e.abs()).collect();
    let moments = Moments::of(&lifted);
    let (mean, worst) = (
        moments.mean.unwrap_or(f64::NAN),
        moments.max.unwrap_or(f64::NAN),
    );
    println!(
        "{}: liftoff energy error on {} moderate steps ({} lifted off): mean |ΔE/E| = {mean:.3e}, \
         worst = {worst:.3e}",
        map.name(),
        errors.len(),
        lifted.len()
    );
    assert!(
        2 * lifted.len() >= errors.len(),
        "{}: too few liftoffs",
        map.name()
    );
    assert!(
        mean <= bound.mean && worst <= bound.worst,
        "{}: mean {mean:e}, worst {worst:e} above the bound {bound:?}",
        map.name()
    );
}
