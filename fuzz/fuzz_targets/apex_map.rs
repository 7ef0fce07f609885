//! Arbitrary finite numbers through the apex return map: a result with finite numbers or an
//! error naming the value, never a panic or a NaN.
#![no_main]

use libfuzzer_sys::fuzz_target;
use slipmap::apex_map::apex_return_map;
use slipmap::stance::{MethodSpec, StanceMap};
use slipmap::{ApexState, SlipParams};

fn numbers(data: &[u8]) -> Option<[f64; 7]> {
    let mut v = [0.0; 7];
    for (i, chunk) in data.chunks_exact(8).take(7).enumerate() {
        v[i] = f64::from_le_bytes(chunk.try_into().ok()?);
    }
    (data.len() >= 56).then_some(v)
}

fuzz_target!(|data: &[u8]| {
    let Some([m, l0, k, g, h, v, th]) = numbers(data) else { return };
    let maps: Vec<Box<dyn StanceMap>> = MethodSpec::NAMES
        .iter()
        .map(|n| MethodSpec::from_name(n).unwrap().build().unwrap())
        .collect();
    let Ok(params) = SlipParams::builder(k).mass(m).leg_length(l0).gravity(g).build() else { return };
    let Ok(apex) = ApexState::new(h, v) else { return };
    for map in &maps {
        if let Ok(step) = apex_return_map(&**map, &params, &apex, th) {
            let s = step.stance;
            let values = s
                .liftoff
                .iter()
                .flat_map(|lo| [lo.length, lo.angle, lo.length_rate, lo.angle_rate])
                .chain(s.stance_time)
                .chain(s.max_compression)
                .chain(step.next_apex.iter().flat_map(|a| [a.x, a.height, a.speed]));
            for x in values {
                assert!(x.is_finite(), "{}: {step:?}", map.name());
            }
        }
    }
});
