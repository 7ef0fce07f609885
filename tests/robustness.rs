//! No panics, no NaN: every map and the apex map over all finite inputs, extremes included,
//! and the batch reader over arbitrary bytes.

use std::f64::consts::FRAC_PI_2;

use proptest::prelude::*;
use slipmap::apex_map::apex_return_map;
use slipmap::io::batch::{map_csv, BatchOptions, OnMalformed};
use slipmap::neutral::neutral_angle;
use slipmap::ode::OdeError;
use slipmap::stance::{GravityAveraged, GravityAveragedOptions, MethodSpec, StanceMap};
use slipmap::{ApexState, SlipError, SlipParams};

/// Every map by name, and the gravity-averaged map with its longest schedule of passes.
fn maps() -> Vec<Box<dyn StanceMap>> {
    let longest = GravityAveraged::new(GravityAveragedOptions {
        passes: GravityAveraged::MAX_PASSES,
        momentum_passes: GravityAveraged::MAX_PASSES,
        ..Default::default()
    })
    .unwrap();
    MethodSpec::NAMES
        .iter()
        .map(|n| MethodSpec::from_name(n).unwrap().build().unwrap())
        .chain([Box::new(longest) as Box<dyn StanceMap>])
        .collect()
}

/// Log-uniform over `[lo, hi]`.
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// Any finite double, including subnormals, huge magnitudes and signed zeros.
fn any_finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn assert_finite_step(map: &dyn StanceMap, params: &SlipParams, apex: &ApexState, angle: f64) {
    match apex_return_map(map, params, apex, angle) {
        Ok(step) => {
            let s = step.stance;
            let mut values: Vec<f64> = Vec::new();
            if let Some(lo) = s.liftoff() {
                values.extend([lo.length, lo.angle, lo.length_rate, lo.angle_rate]);
            }
            values.extend(s.stance_time());
            values.extend(s.max_compression());
            if let Some(a) = step.next_apex {
                values.extend([a.x, a.height, a.speed]);
            }
            if let Some((vx, vy)) = step.liftoff_velocity {
                values.extend([vx, vy]);
            }
            assert!(
                values.iter().all(|v| v.is_finite()),
                "{}: non-finite result {step:?} for {params:?} {apex:?} {angle}",
                map.name()
            );
        }
        // With valid parameters and apex, the only rules left to break are the touchdown
        // angle's (|θ_td| < π/2) and the apex height above the touchdown height; each error
        // names that input with its value. Numerical trouble is an error of its own kind.
        Err(e @ SlipError::InvalidValue { name, value, .. }) => {
            let given = match name {
                "touchdown_angle" => angle,
                "apex_height" => apex.height(),
                _ => panic!("{}: unexpected input named in {e}", map.name()),
            };
            assert_eq!(value, given, "{}: {e}", map.name());
            assert!(
                e.to_string()
                    .starts_with(&format!("invalid {name} = {value}: ")),
                "{e}"
            );
        }
        Err(
            SlipError::Overflow { .. }
            | SlipError::Ode(
                OdeError::StepLimit { .. }
                | OdeError::StepSizeUnderflow { .. }
                | OdeError::NonFinite { .. },
            ),
        ) => {}
        Err(e) => panic!("{}: unexpected error {e:?}", map.name()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn extreme_but_physical_inputs_give_finite_results_or_outcomes(
        m in log_range(1e-3, 1e3),
        l0 in log_range(1e-2, 10.0),
        k in log_range(1e-3, 1e9),
        g in log_range(1e-2, 1e2),
        lift in log_range(1e-12, 10.0),
        speed_scale in log_range(1e-9, 1e3),
        // Up to within 1e-9 rad of the horizontal.
        angle in -(FRAC_PI_2 - 1e-9)..(FRAC_PI_2 - 1e-9),
    ) {
        let params = SlipParams::builder(k).mass(m).leg_length(l0).gravity(g).build().unwrap();
        // The apex just (or well) above the touchdown height of this angle.
        let apex = ApexState::new(l0 * angle.cos() + lift * l0, speed_scale).unwrap();
        for map in maps() {
            assert_finite_step(&*map, &params, &apex, angle);
        }
    }

    #[test]
    fn any_finite_numbers_are_an_error_or_a_finite_result(
        m in any_finite(), l0 in any_finite(), k in any_finite(), g in any_finite(),
        h in any_finite(), v in any_finite(), angle in any_finite(),
    ) {
        let (Ok(params), Ok(apex)) = (SlipParams::builder(k).mass(m).leg_length(l0).gravity(g).build(), ApexState::new(h, v)) else {
            return Ok(());
        };
        for map in maps() {
            assert_finite_step(&*map, &params, &apex, angle);
        }
    }

    #[test]
    fn the_neutral_search_never_panics(
        h in 1.0..2.0f64, v in 0.0..12.0f64, k in log_range(1.0, 1e5),
    ) {
        let params = SlipParams::paper(k).unwrap();
        let apex = ApexState::new(h, v).unwrap();
        for map in maps() {
            if let Ok(n) = neutral_angle(&*map, &params, &apex) {
                if let Some(a) = n.angle() {
                    prop_assert!(a.is_finite() && a.abs() < FRAC_PI_2);
                }
            }
        }
    }

    #[test]
    fn arbitrary_bytes_are_output_or_a_malformed_input_error(
        bytes in proptest::collection::vec(any::<u8>(), 0..400),
        header in prop_oneof![
            Just(&b"apex_height,apex_speed,touchdown_angle,stiffness\n"[..]),
            Just(&b""[..]),
        ],
    ) {
        let input: Vec<u8> = header.iter().chain(&bytes).copied().collect();
        for on_malformed in [OnMalformed::Fail, OnMalformed::Invalid] {
            let mut out = Vec::new();
            let options = BatchOptions { chunk_rows: 8, on_malformed, ..BatchOptions::default() };
            match map_csv(&*maps()[0], &input[..], &mut out, &options, |_| {}) {
                Ok(_) => {
                    // No computed value is NaN (input fields are copied through as given, so
                    // only the eight value columns between the outcome and the message count).
                    let mut rows = csv::ReaderBuilder::new()
                        .has_headers(false)
                        .flexible(true)
                        .from_reader(&out[..]);
                    for row in rows.records() {
                        let row = row.unwrap();
                        let n = row.len();
                        prop_assert!(n >= 10, "{row:?}");
                        for v in row.iter().skip(n - 9).take(8) {
                            prop_assert!(!v.contains("NaN"), "{row:?}");
                        }
                    }
                }
                Err(SlipError::MalformedInput { line, .. }) => {
                    // Leniently, only the header can stop the batch.
                    prop_assert!(on_malformed == OnMalformed::Fail || line <= 1, "line {line}");
                }
                Err(e) => prop_assert!(false, "unexpected error {e}"),
            }
        }
    }
}
