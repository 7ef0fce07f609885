//! Throughput of the apex return map through every stance map, on the same 1000 conditions
//! of the paper's grid (SPEC §4): m = l0 = 1, g = 9.81, y_a 1.1–1.5 m, ẋ_a 0–8 m/s,
//! k 125–1000 N/m, θ_td 0.1–0.6 rad.
//!
//! `cargo bench -p slipmap-benches --bench maps`; criterion reports apex return maps per second (`elem/s`), on
//! one core. The `exact (lockstep)` row maps the same conditions through
//! [`apex_return_maps`], whose exact stances are integrated four at a time in lockstep, against
//! the `exact` row's one at a time. Targets: exact (tolerance 1e-12) ≥ 50 000/s; geyer and gravity-corrected
//! ≥ 5 million/s; schwind (10 iterations) ≥ 500 000/s; gravity-averaged within 2× the time of
//! gravity-corrected.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use slipmap::apex_map::{apex_return_map, apex_return_maps};
use slipmap::stance::{
    Geyer, GravityAveraged, GravityAveragedOptions, GravityCorrected, MethodSpec, StanceMap,
};
use slipmap::{ApexState, SlipParams};

/// 5 heights × 10 speeds × 5 stiffnesses × 4 touchdown angles, endpoints included.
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

fn run<M: StanceMap + ?Sized>(map: &M, conditions: &[(SlipParams, ApexState, f64)]) {
    for (p, a, th) in conditions {
        black_box(apex_return_map(map, p, a, *th).unwrap());
    }
}

fn bench(c: &mut Criterion) {
    let conditions = conditions();
    let mut group = c.benchmark_group("apex_return_map");
    group.throughput(Throughput::Elements(conditions.len() as u64));
    // Every map by name, as the CLI and the study call them (a `dyn StanceMap`).
    for name in MethodSpec::NAMES {
        let map = MethodSpec::from_name(name).unwrap().build().unwrap();
        group.bench_function(name, |b| b.iter(|| run(&*map, &conditions)));
    }
    let exact = MethodSpec::from_name("exact").unwrap().build().unwrap();
    group.bench_function("exact (lockstep)", |b| {
        b.iter(|| black_box(apex_return_maps(&*exact, &conditions)))
    });
    // The closed-form maps through their concrete types, as a library caller who names the
    // map gets them (the compiler inlines the stance into the apex map).
    group.bench_function("geyer (static)", |b| b.iter(|| run(&Geyer, &conditions)));
    group.bench_function("gravity-corrected (static)", |b| {
        b.iter(|| run(&GravityCorrected, &conditions))
    });
    let averaged = GravityAveraged::default();
    group.bench_function("gravity-averaged (static)", |b| {
        b.iter(|| run(&averaged, &conditions))
    });
    // Its schedule before momentum passes (two full passes), for docs/improved-map.md.
    let two_full = GravityAveraged::new(GravityAveragedOptions {
        passes: 2,
        momentum_passes: 0,
        ..Default::default()
    })
    .unwrap();
    group.bench_function("gravity-averaged-p2-m0 (static)", |b| {
        b.iter(|| run(&two_full, &conditions))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
