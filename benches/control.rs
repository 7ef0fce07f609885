//! Cost of one deadbeat decision per stride, for every map as the controller's model: the
//! runner of the terrain experiment (m = 80 kg, l0 = 1 m, k = 20 kN/m, 5 m/s, apex 1 m) at
//! the apexes of one recorded trial, on flat ground and on 10 % random terrain.
//!
//! `cargo bench -p slipmap-benches --bench control -- --warm-up-time 1 --measurement-time 3`; criterion reports
//! decisions per second (`elem/s`) on one core: the time per stride is its inverse.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use slipmap::control::closed_loop::run_trial;
use slipmap::control::{Deadbeat, DeadbeatOptions, Situation, Target};
use slipmap::experiments::terrain::config::TerrainConfig;
use slipmap::experiments::terrain::Experiment;
use slipmap::stance::{ExactStance, MethodSpec, StanceMap};
use slipmap::terrain::{LegPlacement, Terrain, WorldApex};

/// The apexes of the exact deadbeat's trial 0 over `terrain`, each with the angle the
/// decision before it took (the seed of the search).
fn situations(e: &Experiment, terrain: &Terrain) -> Vec<(WorldApex, f64)> {
    let params = e.config().body.params().unwrap();
    let mut oracle = Deadbeat::new(
        ExactStance::default(),
        Target::ApexHeight(1.0),
        e.nominal().angle,
        DeadbeatOptions::default(),
    )
    .unwrap();
    let start = WorldApex {
        t: 0.0,
        x: 0.0,
        height: 1.0,
        speed: 5.0,
    };
    let trial = run_trial(
        &ExactStance::default(),
        &mut oracle,
        &params,
        terrain,
        &start,
        30,
        1.0,
        true,
    )
    .unwrap();
    let mut seed = e.nominal().angle;
    trial
        .strides
        .iter()
        .map(|s| {
            let out = (s.start, seed);
            if let LegPlacement::Fixed(a) = s.command.leg {
                seed = a;
            }
            out
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let config = TerrainConfig::default();
    let e = Experiment::new(&config).unwrap();
    let params = config.body.params().unwrap();
    let rough = e.terrain(2, 0).unwrap(); // roughness index 2: 10 %
    for (label, terrain) in [("flat", Terrain::flat()), ("rough-10%", rough)] {
        let list = situations(&e, &terrain);
        let mut group = c.benchmark_group(format!("deadbeat decision, {label}"));
        group.throughput(Throughput::Elements(list.len() as u64));
        for name in MethodSpec::NAMES {
            let map: Box<dyn StanceMap> = MethodSpec::from_name(name).unwrap().build().unwrap();
            let db = Deadbeat::new(
                map,
                Target::ApexHeight(1.0),
                e.nominal().angle,
                DeadbeatOptions::default(),
            )
            .unwrap();
            group.bench_function(name, |b| {
                b.iter(|| {
                    for (apex, seed) in &list {
                        let s = Situation {
                            params: &params,
                            apex: *apex,
                            terrain: &terrain,
                            stride: 0,
                        };
                        black_box(db.solve(&s, *seed));
                    }
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
