//! Periodic gaits, multipliers and viability against independent references.

use slipmap::analysis::fixed_points::fixed_points_at_speed;
use slipmap::analysis::viability::{kernel, ViabilityGrid};
use slipmap::analysis::{
    fixed_points, multiplier, next_height, touchdown_angle, EnergyLevel, FailureRule,
    FixedPointOptions, StabilityGrid,
};
use slipmap::stance::{ExactStance, MethodSpec, StanceMap, StanceResult};
use slipmap::{ApexState, PolarState, SlipError, SlipParams};

fn seyfarth(k: f64) -> EnergyLevel {
    let p = SlipParams::builder(k)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .build()
        .unwrap();
    EnergyLevel::of_apex(p, &ApexState::new(1.0, 5.0).unwrap()).unwrap()
}

/// A toy stance that reflects the leg angle and scales the radial speed by `RESTITUTION`,
/// so that the reduced map has a closed form.
struct Restitution;
const RESTITUTION: f64 = 0.93;

impl StanceMap for Restitution {
    fn name(&self) -> &str {
        "restitution"
    }
    fn reference(&self) -> &str {
        "none: a test map with a closed-form return map"
    }
    fn liftoff(&self, _: &SlipParams, td: &PolarState) -> Result<StanceResult, SlipError> {
        let lo = PolarState {
            angle: -td.angle,
            length_rate: -RESTITUTION * td.length_rate,
            ..*td
        };
        Ok(StanceResult::lifted_off(lo, None, None))
    }
}

/// Forward-mode automatic differentiation: a value and its derivative.
#[derive(Clone, Copy)]
struct Dual(f64, f64);

impl Dual {
    fn sqrt(self) -> Dual {
        let r = self.0.sqrt();
        Dual(r, self.1 / (2.0 * r))
    }
    fn scale(self, c: f64) -> Dual {
        Dual(self.0 * c, self.1 * c)
    }
    fn add(self, o: Dual) -> Dual {
        Dual(self.0 + o.0, self.1 + o.1)
    }
    fn mul(self, o: Dual) -> Dual {
        Dual(self.0 * o.0, self.1 * o.0 + self.0 * o.1)
    }
}

/// The reduced map of [`Restitution`] in closed form, differentiated exactly.
fn restitution_map(level: &EnergyLevel, y: f64, theta: f64) -> Dual {
    let p = level.params();
    let (m, g, l0) = (p.mass(), p.gravity(), p.leg_length());
    let (s, c) = theta.sin_cos();
    let y = Dual(y, 1.0);
    // Apex speed from the energy, touchdown speed from the fall.
    let vx = y
        .scale(-g)
        .add(Dual(level.energy() / m, 0.0))
        .scale(2.0)
        .sqrt();
    let vy = y.add(Dual(-l0 * c, 0.0)).scale(2.0 * g).sqrt().scale(-1.0);
    let r_dot = vx.scale(-s).add(vy.scale(c));
    let tangential = vx.scale(-c).add(vy.scale(-s));
    // Liftoff at −θ: ẏ = ṙ cos θ + r θ̇ sin θ.
    let vy_lo = r_dot.scale(-RESTITUTION * c).add(tangential.scale(s));
    vy_lo.mul(vy_lo).scale(0.5 / g).add(Dual(l0 * c, 0.0))
}

#[test]
fn multipliers_match_automatic_differentiation_of_a_closed_form_map() {
    let level = seyfarth(20_000.0);
    let theta = 0.35;
    for y in [0.97, 1.1, 1.4, 1.9] {
        let exact = restitution_map(&level, y, theta);
        let next = next_height(&Restitution, &level, y, theta)
            .unwrap()
            .unwrap();
        assert!(
            (next - exact.0).abs() < 1e-13,
            "map at {y}: {next} vs {}",
            exact.0
        );
        let d = multiplier(
            &Restitution,
            &level,
            y,
            theta,
            &FixedPointOptions::default(),
        )
        .unwrap()
        .unwrap();
        assert!(
            (d.value - exact.1).abs() < 1e-9,
            "λ at {y}: {} vs {} (estimate {})",
            d.value,
            exact.1,
            d.error
        );
        // The estimate covers truncation, not the map's own rounding: small here.
        assert!(d.error < 1e-8, "{d:?}");
    }
}

#[test]
fn exact_multipliers_agree_with_a_finite_difference_at_tighter_tolerance() {
    // Independent estimate: a plain central difference of the map integrated at 1e-14, with a
    // step small against the distance to the touchdown height (truncation about 1e-8) and
    // large against the integration error (about 1e-8 after division by the step).
    let tight = ExactStance::new(1e-14).unwrap();
    let exact = ExactStance::default();
    for (k, aoa) in [(20_000.0, 67.0), (20_000.0, 68.5), (40_000.0, 74.0)] {
        let level = seyfarth(k);
        let theta = touchdown_angle(aoa);
        let gaits = fixed_points(&exact, &level, theta, &FixedPointOptions::default()).unwrap();
        let stable = gaits.iter().find(|g| g.is_stable()).expect("a stable gait");
        let y = stable.apex.height();
        let h = 2e-6;
        let p = |y| next_height(&tight, &level, y, theta).unwrap().unwrap();
        let reference = (p(y + h) - p(y - h)) / (2.0 * h);
        let lambda = stable.multiplier.unwrap();
        assert!(
            (lambda.value - reference).abs() < 1e-6,
            "k {k} α0 {aoa}: λ {} vs {reference}",
            lambda.value
        );
        assert!(lambda.error < 1e-6, "{lambda:?}");
    }
}

#[test]
fn every_maps_fixed_points_are_fixed_when_fed_back() {
    let level = seyfarth(20_000.0);
    for name in MethodSpec::NAMES {
        let map = MethodSpec::from_name(name).unwrap().build().unwrap();
        for aoa in [66.75, 67.5, 68.5, 70.0] {
            let theta = touchdown_angle(aoa);
            let gaits =
                fixed_points(map.as_ref(), &level, theta, &FixedPointOptions::default()).unwrap();
            for g in gaits {
                let y = g.apex.height();
                let next = next_height(map.as_ref(), &level, y, theta)
                    .unwrap()
                    .unwrap();
                assert!(
                    (next - y).abs() <= 1e-9,
                    "{name} α0 {aoa}: y' − y = {}",
                    next - y
                );
            }
        }
    }
}

#[test]
fn gaits_at_fixed_speed_are_the_gaits_at_their_energy() {
    let exact = ExactStance::default();
    let level = seyfarth(20_000.0);
    let theta = touchdown_angle(67.5);
    let options = FixedPointOptions::default();
    let at_energy = fixed_points(&exact, &level, theta, &options).unwrap();
    let stable = at_energy.iter().find(|g| g.is_stable()).unwrap();
    let at_speed = fixed_points_at_speed(
        &exact,
        level.params(),
        stable.apex.speed(),
        2.0,
        theta,
        &options,
    )
    .unwrap();
    let same = at_speed
        .iter()
        .find(|g| (g.apex.height() - stable.apex.height()).abs() < 1e-9)
        .expect("the same gait at its speed");
    let (a, b) = (same.multiplier.unwrap(), stable.multiplier.unwrap());
    assert!((a.value - b.value).abs() < 1e-7, "{a:?} vs {b:?}");
}

#[test]
fn fixed_points_do_not_change_when_the_scan_is_refined() {
    let exact = ExactStance::default();
    let level = seyfarth(20_000.0);
    let fine = FixedPointOptions {
        scan_points: 256,
        ..Default::default()
    };
    for aoa in [66.5, 67.0, 68.0, 68.75, 70.0] {
        let theta = touchdown_angle(aoa);
        let a = fixed_points(&exact, &level, theta, &FixedPointOptions::default()).unwrap();
        let b = fixed_points(&exact, &level, theta, &fine).unwrap();
        assert_eq!(a.len(), b.len(), "α0 {aoa}: {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x.apex.height() - y.apex.height()).abs() < 1e-10);
            assert_eq!(x.is_stable(), y.is_stable());
        }
    }
}

/// The stable angles of attack of `k` on a grid of `step` degrees from 64° to 71°.
fn stable_band(k: f64, step: f64) -> (f64, f64) {
    let n = (7.0 / step).round() as usize + 1;
    let grid = StabilityGrid {
        params: SlipParams::builder(k)
            .mass(80.0)
            .leg_length(1.0)
            .gravity(9.81)
            .build()
            .unwrap(),
        start: ApexState::new(1.0, 5.0).unwrap(),
        stiffness: vec![k],
        angle_of_attack_deg: (0..n).map(|i| 64.0 + step * i as f64).collect(),
        options: FixedPointOptions::default(),
        survival_limit: 1,
        rule: FailureRule::default(),
    };
    let cells = grid.cells(&ExactStance::default(), 0..n, &|_| {}).unwrap();
    let stable: Vec<f64> = cells
        .iter()
        .filter(|c| c.stable().is_some())
        .map(|c| c.angle_of_attack_deg)
        .collect();
    // One contiguous band: every angle between its ends is stable.
    let (lo, hi) = (stable[0], *stable.last().unwrap());
    assert_eq!(stable.len(), ((hi - lo) / step).round() as usize + 1);
    (lo, hi)
}

#[test]
fn the_stable_band_is_resolved_by_the_default_angle_step() {
    let coarse = stable_band(20_000.0, 0.25);
    let fine = stable_band(20_000.0, 0.0625);
    // Refining moves each edge by less than one coarse step, outward only.
    assert!(
        fine.0 <= coarse.0 && coarse.0 - fine.0 < 0.25,
        "{coarse:?} {fine:?}"
    );
    assert!(
        fine.1 >= coarse.1 && fine.1 - coarse.1 < 0.25,
        "{coarse:?} {fine:?}"
    );
}

fn vibly_grid(states: usize, actions: usize) -> ViabilityGrid {
    let p = SlipParams::builder(8200.0)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .build()
        .unwrap();
    let level = EnergyLevel::of_apex(p, &ApexState::new(0.85, 5.5).unwrap()).unwrap();
    let spread = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    };
    ViabilityGrid {
        level,
        states: spread(0.1, 0.995, states),
        actions: spread(-10f64.to_radians(), 70f64.to_radians(), actions),
        rule: FailureRule::default(),
    }
}

#[test]
fn the_viability_kernel_is_stable_under_grid_refinement() {
    let exact = ExactStance::default();
    let kernel_of = |g: &ViabilityGrid| {
        let rows = g.rows(&exact, 0..g.states.len(), &|_| {}).unwrap();
        kernel(&g.states, &rows)
    };
    let (coarse, fine) = (vibly_grid(90, 81), vibly_grid(179, 161));
    let (kc, kf) = (kernel_of(&coarse), kernel_of(&fine));
    let lowest = |g: &ViabilityGrid, k: &slipmap::analysis::Kernel| {
        g.states[k.viable_states.iter().position(|&v| v).unwrap()]
    };
    let step = coarse.states[1] - coarse.states[0];
    let (lc, lf) = (lowest(&coarse, &kc), lowest(&fine, &kf));
    assert!((lc - lf).abs() <= step, "lowest viable state {lc} vs {lf}");
    // Every state of the coarse grid is also on the fine one (every other state): the kernels
    // agree there, and the measures within a few coarse action steps.
    let mut worst: f64 = 0.0;
    for (i, s) in coarse.states.iter().enumerate() {
        let j = 2 * i;
        assert!((fine.states[j] - s).abs() < 1e-12);
        if (s - lc).abs() > step {
            assert_eq!(kc.viable_states[i], kf.viable_states[j], "state {s}");
        }
        worst = worst.max((kc.measure[i] - kf.measure[j]).abs());
    }
    assert!(worst < 0.05, "measure differs by {worst}");
}
