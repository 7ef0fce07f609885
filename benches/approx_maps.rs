//! Throughput of the apex return map through each approximate stance map, on 1000
//! conditions of the paper's grid (SPEC §4, Table II): m = l0 = 1, g = 9.81, y_a 1.1–1.5 m,
//! ẋ_a 0–8 m/s, k 125–1000 N/m, θ_td 0.1–0.6 rad.
//!
//! `cargo bench --bench approx_maps`; criterion reports elements (apex return maps) per second.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use slipmap::apex_map::apex_return_map;
use slipmap::stance::{Geyer, GravityCorrected, Schwind, StanceMap};
use slipmap::{ApexState, SlipParams};

/// 5 heights × 10 speeds × 5 stiffnesses × 4 touchdown angles = 1000 conditions, endpoints
/// included.
fn conditions() -> Vec<(SlipParams, ApexState, f64)> {
    let spread = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    };
    let mut out = Vec::with_capacity(1000);
    for &height in &spread(1.1, 1.5, 5) {
        for &speed in &spread(0.0, 8.0, 10) {
            for &k in &spread(125.0, 1000.0, 5) {
                for &angle in &spread(0.1, 0.6, 4) {
                    out.push((
                        SlipParams::paper(k).unwrap(),
                        ApexState::new(height, speed).unwrap(),
                        angle,
                    ));
                }
            }
        }
    }
    out
}

fn bench_map<M: StanceMap>(c: &mut Criterion, map: &M) {
    let conditions = conditions();
    let mut group = c.benchmark_group("apex_return_map");
    group.throughput(Throughput::Elements(conditions.len() as u64));
    group.bench_function(map.name(), |b| {
        b.iter(|| {
            for (params, apex, angle) in &conditions {
                black_box(apex_return_map(map, params, apex, *angle).unwrap());
            }
        })
    });
    group.finish();
}

fn approx_maps(c: &mut Criterion) {
    bench_map(c, &Geyer);
    bench_map(c, &GravityCorrected);
    bench_map(c, &Schwind::default());
}

criterion_group!(benches, approx_maps);
criterion_main!(benches);
