//! Golden liftoff states of the exact stance map.
//!
//! The reference values come from an independent integration: `scripts/golden_liftoff.py`
//! integrates the stance in polar coordinates with mpmath's Taylor-series solver at 40
//! significant digits and locates liftoff (`r = l0`) with mpmath's root finder (run:
//! `python3 scripts/golden_liftoff.py`, mpmath 1.3.0 from PyPI; it prints these rows). The
//! exact map integrates in Cartesian coordinates with our DOP853 and locates liftoff on its
//! dense output, so agreement tests the integrator, the event location and the equations at
//! once; any change to the exact map's numbers beyond the bounds below is seen here.

use slipmap::stance::{stance, ExactStance};
use slipmap::{PolarState, SlipParams};

/// `[m, l0, k, g, θ_td, ṙ_td, θ̇_td]` (touchdown at `r = l0`) and the golden
/// `[stance time, θ_lo, ṙ_lo, θ̇_lo]`, 20 significant digits.
#[allow(clippy::excessive_precision)] // mpmath's digits, as printed
const GOLDEN: [([f64; 7], [f64; 4]); 4] = [
    (
        [1.0, 1.0, 500.0, 9.81, 0.25, -1.5, -3.0],
        [
            0.139721386974766446,
            -0.1975420944802131622,
            1.4906060815033562156,
            -2.9664332807236873318,
        ],
    ),
    (
        [1.0, 1.0, 2000.0, 9.81, 0.1, -2.0, -4.0],
        [
            0.066360484376365343506,
            -0.17998073918351325165,
            2.0042358162931909838,
            -4.0251633024937013378,
        ],
    ),
    (
        [1.0, 1.0, 100.0, 9.81, 0.3, -1.0, -2.5],
        [
            0.3333811951937630005,
            -0.69192719370288103457,
            1.3598056432980406559,
            -3.0061404244934600644,
        ],
    ),
    (
        [2.0, 0.9, 800.0, 9.81, 0.2, -1.2, -3.5],
        [
            0.14554970953753900685,
            -0.34953056652493318462,
            1.2333427247440721979,
            -3.6101874803997301557,
        ],
    ),
];

/// The largest relative deviation of the exact map at `tolerance` from the golden states.
fn worst_deviation(tolerance: f64) -> f64 {
    let map = ExactStance::new(tolerance).unwrap();
    let mut worst: f64 = 0.0;
    for ([m, l0, k, g, angle, length_rate, angle_rate], golden) in GOLDEN {
        let params = SlipParams::builder(k)
            .mass(m)
            .leg_length(l0)
            .gravity(g)
            .build()
            .unwrap();
        let touchdown = PolarState {
            length: l0,
            angle,
            length_rate,
            angle_rate,
        };
        let result = stance(&map, &params, &touchdown).unwrap();
        let lo = result.liftoff().expect("every golden case lifts off");
        assert!((lo.length - l0).abs() <= 1e-12 * l0, "{lo:?}");
        let ours = [
            result.stance_time().unwrap(),
            lo.angle,
            lo.length_rate,
            lo.angle_rate,
        ];
        for (a, b) in ours.iter().zip(golden) {
            worst = worst.max((a - b).abs() / b.abs());
        }
    }
    println!("tolerance {tolerance:e}: worst relative deviation {worst:e}");
    worst
}

/// Bounds from measurement with a margin of 1.5: the worst relative deviations are 6.8e-12
/// at the default tolerance 1e-12 and 5.9e-14 at 1e-14 (the error follows the tolerance).
#[test]
fn exact_liftoff_states_match_the_golden_ones() {
    let default = worst_deviation(1e-12);
    assert!(default < 1e-11, "{default:e}");
    let tight = worst_deviation(1e-14);
    assert!(tight < 1e-13, "{tight:e}");
}
