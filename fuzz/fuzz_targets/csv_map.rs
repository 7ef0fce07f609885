//! Arbitrary bytes as a `slipmap map` input: the reader must answer with output or a
//! `MalformedInput`/`Io` error, never a panic, and every written number must be finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use slipmap::io::batch::{map_csv, OnMalformed};
use slipmap::stance::ExactStance;
use slipmap::SlipError;

fuzz_target!(|data: &[u8]| {
    for on_malformed in [OnMalformed::Fail, OnMalformed::Invalid] {
        let mut out = Vec::new();
        match map_csv(&ExactStance::default(), data, &mut out, 64, on_malformed, |_| {}) {
            Ok(_) => {
                let text = String::from_utf8(out).expect("output is UTF-8");
                assert!(!text.contains("NaN") && !text.contains("inf,"), "{text}");
            }
            Err(SlipError::MalformedInput { .. } | SlipError::Io { .. }) => {}
            Err(e) => panic!("unexpected error kind: {e}"),
        }
    }
});
