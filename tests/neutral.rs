//! The neutral touchdown angle of the exact map: a symmetric stance, so apexes repeat.

use slipmap::apex_map::apex_return_map;
use slipmap::neutral::{
    neutral_angle, neutral_angle_seeded, neutral_angles, Neutral, NeutralSearch,
};
use slipmap::simulate::{simulate, Controls};
use slipmap::stance::{ExactStance, GravityAveraged, StanceMap, StanceResult};
use slipmap::{ApexState, Outcome, PolarState, SlipError, SlipParams};

const CONDITIONS: [(f64, f64, f64); 6] = [
    (1.1, 1.0, 125.0),
    (1.2, 3.0, 500.0),
    (1.3, 5.0, 1000.0),
    (1.5, 8.0, 750.0),
    (1.1, 8.0, 1000.0),
    (1.4, 0.5, 300.0),
];

#[test]
fn the_neutral_stance_is_symmetric_and_the_apex_repeats() {
    let exact = ExactStance::default();
    for (h, v, k) in CONDITIONS {
        let params = SlipParams::paper(k).unwrap();
        let apex = ApexState::new(h, v).unwrap();
        let Neutral::Angle(theta) = neutral_angle(&exact, &params, &apex).unwrap() else {
            panic!("no neutral angle for {h} {v} {k}");
        };
        assert!(theta > 0.0 && theta < std::f64::consts::FRAC_PI_2);
        let step = apex_return_map(&exact, &params, &apex, theta).unwrap();
        assert_eq!(step.outcome, Outcome::Ok);
        let lo = step.stance.liftoff().unwrap();
        assert!(
            (lo.angle + theta).abs() < 1e-10,
            "{h} {v} {k}: θ_lo {} θ_n {theta}",
            lo.angle
        );
        // Symmetric stance + energy conservation: the next apex equals this one.
        let next = step.next_apex.unwrap();
        assert!((next.height - h).abs() < 1e-9, "{} vs {h}", next.height);
        assert!((next.speed - v).abs() < 1e-9, "{} vs {v}", next.speed);
        // θ_lo + θ changes sign across the root: it is located to better than 1e-9 rad.
        let defect = |a: f64| {
            apex_return_map(&exact, &params, &apex, a)
                .unwrap()
                .stance
                .liftoff()
                .unwrap()
                .angle
                + a
        };
        assert!(defect(theta - 1e-9) < 0.0 && defect(theta + 1e-9) > 0.0);
    }
}

#[test]
fn the_neutral_angle_is_accurate_to_1e_10_rad() {
    // Against the search on a 1000× tighter truth.
    let exact = ExactStance::default();
    let tight = ExactStance::new(1e-15).unwrap();
    for (h, v, k) in CONDITIONS {
        let params = SlipParams::paper(k).unwrap();
        let apex = ApexState::new(h, v).unwrap();
        let a = neutral_angle(&exact, &params, &apex)
            .unwrap()
            .angle()
            .unwrap();
        let b = neutral_angle(&tight, &params, &apex)
            .unwrap()
            .angle()
            .unwrap();
        assert!((a - b).abs() < 1e-10, "{h} {v} {k}: {a} vs {b}");
    }
}

#[test]
fn hopping_in_place_is_neutral_at_the_vertical() {
    let params = SlipParams::paper(500.0).unwrap();
    let apex = ApexState::new(1.2, 0.0).unwrap();
    let n = neutral_angle(&ExactStance::default(), &params, &apex).unwrap();
    assert_eq!(n, Neutral::Angle(0.0));
}

#[test]
fn apex_heights_repeat_stride_after_stride_at_the_neutral_angle() {
    let exact = ExactStance::default();
    let params = SlipParams::paper(600.0).unwrap();
    let apex = ApexState::new(1.25, 4.0).unwrap();
    let theta = neutral_angle(&exact, &params, &apex)
        .unwrap()
        .angle()
        .unwrap();
    let controls = [Controls {
        touchdown_angle: theta,
        stiffness: None,
        energy_input: None,
    }; 8];
    let sim = simulate(&exact, &params, &apex, &controls, None).unwrap();
    assert_eq!(sim.strides.len(), 8);
    let last = sim.final_apex.unwrap();
    // The neutral orbit is a fixed point of the apex map (unstable or marginally stable), so
    // small errors can grow from stride to stride; eight strides stay within 1e-7.
    for s in &sim.strides {
        assert!((s.start.height - 1.25).abs() < 1e-7, "{:?}", s.start);
    }
    assert!((last.height - 1.25).abs() < 1e-7);
}

#[test]
fn no_neutral_angle_is_reported_with_a_reason() {
    // A very soft leg at high speed: the body falls for every touchdown angle.
    let params = SlipParams::paper(5.0).unwrap();
    let apex = ApexState::new(1.1, 8.0).unwrap();
    match neutral_angle(&ExactStance::default(), &params, &apex).unwrap() {
        Neutral::None(reason) => assert!(!reason.is_empty()),
        Neutral::Angle(a) => panic!("unexpected neutral angle {a}"),
    }
}

/// The exact map, counting its stances.
struct Counted {
    exact: ExactStance,
    stances: std::sync::atomic::AtomicUsize,
}

impl StanceMap for Counted {
    fn name(&self) -> &str {
        "counted-exact"
    }

    fn reference(&self) -> &str {
        "the exact map"
    }

    fn liftoff(&self, params: &SlipParams, td: &PolarState) -> Result<StanceResult, SlipError> {
        self.stances
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.exact.liftoff(params, td)
    }
}

#[test]
fn the_seeded_search_finds_the_scans_neutral_angles_on_the_paper_grid() {
    let grid = slipmap::experiments::grid::Grid::PAPER;
    let counted = Counted {
        exact: ExactStance::default(),
        stances: Default::default(),
    };
    let seed = GravityAveraged::default();
    let (mut scanned, mut seeded, mut worst, mut found) = (0, 0, 0.0f64, 0);
    for h in 0..grid.apex_height.count {
        for v in 0..grid.apex_speed.count {
            for k in 0..grid.stiffness.count {
                let params = SlipParams::paper(grid.stiffness.value(k)).unwrap();
                let apex =
                    ApexState::new(grid.apex_height.value(h), grid.apex_speed.value(v)).unwrap();
                let before = counted.stances.load(std::sync::atomic::Ordering::Relaxed);
                let a = neutral_angle(&counted, &params, &apex).unwrap();
                let middle = counted.stances.load(std::sync::atomic::Ordering::Relaxed);
                let b = neutral_angle_seeded(&counted, &seed, &params, &apex).unwrap();
                let after = counted.stances.load(std::sync::atomic::Ordering::Relaxed);
                scanned += middle - before;
                seeded += after - middle;
                match (a.angle(), b.angle()) {
                    (Some(a), Some(b)) => {
                        worst = worst.max((a - b).abs());
                        found += 1;
                    }
                    (None, None) => {}
                    (a, b) => panic!("{h} {v} {k}: scan {a:?}, seeded {b:?}"),
                }
            }
        }
    }
    assert!(found > 1000, "{found} neutral angles");
    assert!(worst < 1e-12, "largest difference {worst:e} rad");
    // Not a timing: the seed's purpose is fewer exact stances.
    assert!(
        seeded * 2 < scanned,
        "{seeded} exact stances seeded against {scanned} scanning"
    );
    eprintln!("{found} angles, worst {worst:e} rad, {seeded} vs {scanned} exact stances");
}

/// The bits of a search's answer: its angle's, or its reason.
fn bits(n: &Neutral) -> Result<u64, String> {
    match n {
        Neutral::Angle(a) => Ok(a.to_bits()),
        Neutral::None(why) => Err(why.clone()),
    }
}

#[test]
fn searches_advanced_together_give_the_same_bits_as_one_at_a_time() {
    let grid = slipmap::experiments::grid::Grid::PAPER;
    let exact = ExactStance::default();
    let seed = GravityAveraged::default();
    // Seeded searches over the paper grid, scans of the conditions above, and apexes too low
    // or too slow for some of the scan: every phase of the search, lanes finishing apart.
    let mut points = Vec::new();
    for h in 0..grid.apex_height.count {
        for v in 0..grid.apex_speed.count {
            for k in (0..grid.stiffness.count).step_by(3) {
                let params = SlipParams::paper(grid.stiffness.value(k)).unwrap();
                let apex =
                    ApexState::new(grid.apex_height.value(h), grid.apex_speed.value(v)).unwrap();
                points.push((true, params, apex));
            }
        }
    }
    for (h, v, k) in CONDITIONS {
        points.push((
            false,
            SlipParams::paper(k).unwrap(),
            ApexState::new(h, v).unwrap(),
        ));
    }
    for (h, v) in [(0.5, 1.0), (1.0, 0.0), (1.05, 12.0)] {
        points.push((
            false,
            SlipParams::paper(500.0).unwrap(),
            ApexState::new(h, v).unwrap(),
        ));
    }
    let searches = points
        .iter()
        .map(|(seeded, params, apex)| {
            if *seeded {
                NeutralSearch::seeded(&seed, params, apex)
            } else {
                NeutralSearch::scan(params, apex)
            }
        })
        .collect();
    let together = neutral_angles(&exact, searches);
    assert_eq!(together.len(), points.len());
    let mut angles = 0;
    for ((seeded, params, apex), together) in points.iter().zip(together) {
        let alone = if *seeded {
            neutral_angle_seeded(&exact, &seed, params, apex)
        } else {
            neutral_angle(&exact, params, apex)
        };
        let (alone, together) = (alone.unwrap(), together.unwrap());
        assert_eq!(bits(&alone), bits(&together), "{params:?} {apex:?}");
        angles += usize::from(alone.angle().is_some());
    }
    assert!(angles > 300, "{angles} neutral angles");
}
