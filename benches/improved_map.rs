//! Throughput of the approximate apex return maps on the same 1000 conditions (issue 6: the
//! gravity-averaged map within 2× of the gravity-corrected map's cost).
//! Run: `cargo bench --bench improved_map`; compare the `elem/s` of the three functions.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use slipmap::apex_map::apex_return_map;
use slipmap::stance::{Geyer, GravityAveraged, GravityCorrected, StanceMap};
use slipmap::{ApexState, SlipParams};

/// 1000 conditions spread over the paper's ranges (y_a 1.1–1.5 m, ẋ_a 0–8 m/s,
/// k 125–1000 N/m) with touchdown angles 0.05–0.55 rad (as `benches/exact.rs`).
fn conditions() -> Vec<(SlipParams, ApexState, f64)> {
    (0..1000)
        .map(|i| {
            let f = |n: usize, m: usize| ((i * n) % m) as f64 / (m - 1) as f64;
            let params = SlipParams::paper(125.0 + 875.0 * f(7, 15)).unwrap();
            let apex = ApexState::new(1.1 + 0.4 * f(3, 5), 8.0 * f(11, 17)).unwrap();
            (params, apex, 0.05 + 0.5 * f(13, 20))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let conditions = conditions();
    let maps: [(&str, Box<dyn StanceMap>); 3] = [
        ("geyer", Box::new(Geyer)),
        ("gravity-corrected", Box::new(GravityCorrected)),
        ("gravity-averaged", Box::new(GravityAveraged::default())),
    ];
    let mut group = c.benchmark_group("approximate_apex_map");
    group.throughput(Throughput::Elements(conditions.len() as u64));
    for (name, map) in &maps {
        group.bench_function(*name, |b| {
            b.iter(|| {
                for (p, a, th) in &conditions {
                    black_box(apex_return_map(&**map, p, a, *th).unwrap());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
