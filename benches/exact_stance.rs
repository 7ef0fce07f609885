//! Cost of the exact stance alone, one at a time (the scalar integrator) against in lockstep
//! ([`stances`]): the touchdowns of the default study's true steps (its grid at the true neutral
//! angles), every tenth of them (2550 stances).
//!
//! `cargo bench -p slipmap-benches --bench exact_stance`: criterion reports stances per second (`elem/s`) on one
//! core.
//!
//! Instruction counts, which the load of a shared machine does not change: with
//! `EXACT_STANCE_COUNT=MODE:REPEATS` (`MODE` is `scalar` or `lanes`) the binary skips criterion
//! and integrates the stances `REPEATS` times, so that
//! `valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/deps/exact_stance-* --bench`
//! at `REPEATS` 10 minus at 0 (the set-up) is ten times the cost of the 2550 stances:
//! `bash benches/exact_stance_count.sh` prints it per stance for both modes.

use criterion::{black_box, Criterion, Throughput};
use slipmap::experiments::config::StudyConfig;
use slipmap::flight::apex_to_touchdown;
use slipmap::stance::{stance, stances, ExactStance};
use slipmap::{ApexState, PolarState, SlipParams};

/// Every tenth true step of the default study, as `(params, touchdown)`.
fn touchdowns() -> Vec<(SlipParams, PolarState)> {
    let mut study = StudyConfig::default().study().unwrap();
    study.methods.clear();
    let (conditions, _) = study.run(0..study.grid.len(), &|_| {}).unwrap();
    conditions
        .iter()
        .step_by(10)
        .filter_map(|c| {
            let params = SlipParams::paper(c.stiffness).ok()?;
            let apex = ApexState::new(c.apex_height, c.apex_speed).ok()?;
            let td = apex_to_touchdown(&params, &apex, c.touchdown_angle?).ok()?;
            Some((params, td.state))
        })
        .collect()
}

fn one_at_a_time(exact: &ExactStance, touchdowns: &[(SlipParams, PolarState)]) {
    for (params, td) in touchdowns {
        let _ = black_box(stance(exact, params, td));
    }
}

fn in_lockstep(exact: &ExactStance, touchdowns: &[(SlipParams, PolarState)]) {
    black_box(stances(exact, touchdowns));
}

fn main() {
    let touchdowns = touchdowns();
    let exact = ExactStance::default();
    if let Ok(count) = std::env::var("EXACT_STANCE_COUNT") {
        let (mode, repeats) = count
            .split_once(':')
            .expect("EXACT_STANCE_COUNT is MODE:REPEATS");
        let repeats: usize = repeats.parse().expect("REPEATS is a count");
        for _ in 0..repeats {
            match mode {
                "scalar" => one_at_a_time(&exact, &touchdowns),
                "lanes" => in_lockstep(&exact, &touchdowns),
                _ => panic!("MODE is scalar or lanes, not {mode}"),
            }
        }
        println!("{} stances, {repeats} times, {mode}", touchdowns.len());
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("exact_stance");
    group.throughput(Throughput::Elements(touchdowns.len() as u64));
    group.bench_function("scalar", |b| b.iter(|| one_at_a_time(&exact, &touchdowns)));
    group.bench_function("lanes", |b| b.iter(|| in_lockstep(&exact, &touchdowns)));
    group.finish();
    c.final_summary();
}
