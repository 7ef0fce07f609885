//! Closed-loop running over terrain: deadbeat control on the exact map meets its target,
//! flat ground is the flat-ground simulation bit for bit, and the experiment is deterministic,
//! resumable and shardable.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::process::Command;

use slipmap::control::closed_loop::{run_trial, TrialOutcome};
use slipmap::control::{Aim, Controller, Deadbeat, DeadbeatOptions, FixedAngle, Situation, Target};
use slipmap::experiments::config::ConfigFile;
use slipmap::experiments::reproduce::RunOptions;
use slipmap::experiments::terrain::config::TerrainConfig;
use slipmap::experiments::terrain::run as run_experiment;
use slipmap::simulate::{simulate, Controls};
use slipmap::stance::{ExactStance, Geyer};
use slipmap::terrain::{terrain_stride, LegPlacement, StrideEnd, Terrain, WorldApex};
use slipmap::{ApexState, SlipParams};

fn runner() -> SlipParams {
    SlipParams::builder(20_000.0)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .build()
        .unwrap()
}

fn apex(x: f64, height: f64, speed: f64) -> WorldApex {
    WorldApex {
        t: 0.0,
        x,
        height,
        speed,
    }
}

/// The neutral angle of the 1 m, 5 m/s apex (`slipmap neutral --apex-height 1 --apex-speed 5
/// --stiffness 20000 --mass 80`), as the deadbeat search's first seed.
const NEUTRAL: f64 = 0.4111649275185511;

/// One deadbeat decision on the exact map and the exact plant's stride with it: returns the
/// aim and the plant's next apex height above the ground under it.
fn deadbeat_once(terrain: &Terrain, start: &WorldApex, target: Target) -> (Aim, Option<f64>) {
    let p = runner();
    let mut c = Deadbeat::new(
        ExactStance::default(),
        target,
        NEUTRAL,
        DeadbeatOptions::default(),
    )
    .unwrap();
    let s = Situation {
        params: &p,
        apex: *start,
        terrain,
        stride: 0,
    };
    let command = c.decide(&s).unwrap();
    let step = terrain_stride(&ExactStance::default(), &p, terrain, start, &command.leg).unwrap();
    (
        command.aim,
        step.next.map(|n| match target {
            Target::ApexHeight(_) => n.height_above(terrain),
            Target::Speed(_) => n.speed,
        }),
    )
}

#[test]
fn exact_deadbeat_meets_reachable_targets_on_flat_ground_to_1e_8() {
    let flat = Terrain::flat();
    for &(height, speed) in &[(1.0, 5.0), (1.05, 4.5), (0.98, 5.5)] {
        for target in [0.95, 1.0, 1.03, 1.08] {
            let (aim, next) =
                deadbeat_once(&flat, &apex(0.0, height, speed), Target::ApexHeight(target));
            assert!(
                matches!(aim, Aim::Reached { .. }),
                "{height} {speed} {target}: {aim:?}"
            );
            let miss = next.unwrap() - target;
            assert!(
                miss.abs() < 1e-8,
                "{height} {speed} → {target}: miss {miss:e}"
            );
        }
    }
    // The speed target too.
    let (aim, next) = deadbeat_once(&flat, &apex(0.0, 1.0, 5.0), Target::Speed(4.8));
    assert!(matches!(aim, Aim::Reached { .. }), "{aim:?}");
    assert!((next.unwrap() - 4.8).abs() < 1e-8);
}

#[test]
fn exact_deadbeat_meets_reachable_targets_on_known_steps_to_1e_8() {
    // Steps up and down under the landing (the toe starts about 0.4 m ahead) and under the
    // next apex (about 2 m ahead). A step up between would trip the toe near the neutral
    // angle and leave the targets unreachable (see the unreachable test).
    let grounds = [
        Terrain::from_steps(0.0, &[(0.3, 0.05)]).unwrap(),
        Terrain::from_steps(0.0, &[(0.8, -0.15)]).unwrap(),
        Terrain::from_steps(0.0, &[(1.6, 0.12)]).unwrap(),
        Terrain::from_steps(0.0, &[(0.7, -0.1), (1.5, 0.05)]).unwrap(),
    ];
    let mut reached = 0;
    for ground in &grounds {
        for target in [0.97, 1.0, 1.04] {
            let (aim, next) =
                deadbeat_once(ground, &apex(0.0, 1.0, 5.0), Target::ApexHeight(target));
            match aim {
                Aim::Reached { .. } => {
                    reached += 1;
                    let miss = next.unwrap() - target;
                    assert!(miss.abs() < 1e-8, "{ground:?} → {target}: miss {miss:e}");
                }
                // The oracle's model is the plant: what it reports is what happens.
                Aim::Unreachable { predicted_miss } => {
                    let miss = next.unwrap() - target;
                    assert!(
                        (miss - predicted_miss).abs() < 1e-8,
                        "{miss} {predicted_miss}"
                    );
                }
                Aim::None => panic!("deadbeat always aims"),
            }
        }
    }
    assert_eq!(reached, 12, "every target here is reachable");
}

#[test]
fn an_unreachable_target_gets_the_closest_angle_and_says_so() {
    // 2.5 m above flat ground from a 1 m apex at 5 m/s needs more than all the kinetic
    // energy (1 + v²/2g = 2.27 m at most); the best angle is reported, and no neighbouring
    // angle comes closer.
    let flat = Terrain::flat();
    let p = runner();
    let start = apex(0.0, 1.0, 5.0);
    let mut c = Deadbeat::new(
        ExactStance::default(),
        Target::ApexHeight(2.5),
        NEUTRAL,
        DeadbeatOptions::default(),
    )
    .unwrap();
    let s = Situation {
        params: &p,
        apex: start,
        terrain: &flat,
        stride: 0,
    };
    let command = c.decide(&s).unwrap();
    let Aim::Unreachable { predicted_miss } = command.aim else {
        panic!("{:?}", command.aim)
    };
    assert!(predicted_miss < 0.0);
    let LegPlacement::Fixed(best) = command.leg else {
        panic!()
    };
    let miss_at = |angle: f64| {
        let step = terrain_stride(
            &ExactStance::default(),
            &p,
            &flat,
            &start,
            &LegPlacement::Fixed(angle),
        )
        .unwrap();
        step.next.map_or(f64::INFINITY, |n| (n.height - 2.5).abs())
    };
    assert!((miss_at(best) - predicted_miss.abs()).abs() < 1e-12);
    for d in [-0.01, -1e-3, 1e-3, 0.01] {
        assert!(miss_at(best + d) >= miss_at(best) - 1e-9, "{d}");
    }
}

#[test]
fn flat_ground_runs_are_the_flat_simulation_bit_for_bit() {
    let p = runner();
    let angle = 0.4;
    let strides = 12;
    let trial = run_trial(
        &ExactStance::default(),
        &mut FixedAngle::new(angle).unwrap(),
        &p,
        &Terrain::flat(),
        &apex(0.0, 1.0, 5.0),
        strides,
        1.0,
        true,
    )
    .unwrap();
    let controls = vec![
        Controls {
            touchdown_angle: angle,
            stiffness: Some(p.stiffness()),
            energy_input: None,
        };
        strides
    ];
    let sim = simulate(
        &ExactStance::default(),
        &p,
        &ApexState::new(1.0, 5.0).unwrap(),
        &controls,
        None,
    )
    .unwrap();
    assert_eq!(trial.strides.len(), sim.strides.len());
    for (a, b) in trial.strides.iter().zip(&sim.strides) {
        assert_eq!(a.step.step, b.step, "the stride's every field");
        assert_eq!(
            (a.start.x, a.start.height, a.start.speed, a.start.t),
            (b.start.x, b.start.height, b.start.speed, b.start.t)
        );
    }
    let end = sim.final_apex.unwrap();
    let last = trial.strides.last().unwrap().step.next.unwrap();
    assert_eq!(
        (last.x, last.height, last.speed, last.t),
        (end.x, end.height, end.speed, end.t)
    );
}

#[test]
fn deadbeat_on_an_approximate_map_runs_and_reports_its_misses() {
    // Geyer's map as the model: on flat ground the runner keeps going, and its apex error is
    // the map's (not zero, well under a centimetre here).
    let p = runner();
    let mut c = Deadbeat::new(
        Geyer,
        Target::ApexHeight(1.0),
        NEUTRAL,
        DeadbeatOptions::default(),
    )
    .unwrap();
    let trial = run_trial(
        &ExactStance::default(),
        &mut c,
        &p,
        &Terrain::flat(),
        &apex(0.0, 1.0, 5.0),
        20,
        1.0,
        false,
    )
    .unwrap();
    assert_eq!(trial.outcome, TrialOutcome::Completed);
    let rms = trial.rms_error().unwrap();
    assert!(rms > 1e-6 && rms < 1e-2, "{rms}");
    assert!(trial.model_evaluations >= 20);
    // A toe that meets a riser trips, whatever the controller.
    let wall = Terrain::from_steps(0.0, &[(0.45, 0.5)]).unwrap();
    let step = terrain_stride(
        &ExactStance::default(),
        &p,
        &wall,
        &apex(0.0, 1.0, 5.0),
        &LegPlacement::Fixed(NEUTRAL),
    )
    .unwrap();
    assert_eq!(step.end, StrideEnd::Trips);
}

// ---------------------------------------------------------------------------------------------
// The experiment: deterministic, resumable, shardable.

fn slipmap(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(args)
        .output()
        .unwrap()
}

/// Two controllers × two roughness values: four points.
const EXPERIMENT: &str = "trials = 3
strides = 8
[terrain]
kind = \"random\"
roughness = [0.0, 0.2]
step_length = [0.5, 1.5]
run_up = 1.0
[example]
controller = \"deadbeat-geyer\"
roughness = 0.2
trial = 1
[[controllers]]
controller = \"fixed-angle\"
[[controllers]]
controller = \"deadbeat\"
model = { method = \"geyer\" }
";

/// A file's text without the wall-clock column (the last) of the CSV tables.
fn comparable(dir: &Path, name: &str) -> Vec<u8> {
    let bytes = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    if name == "runs.csv" || name == "summary.csv" {
        let text = String::from_utf8(bytes).unwrap();
        let header = text.lines().next().unwrap();
        assert!(header.ends_with(",controller_us_per_stride"), "{header}");
        text.lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
            .collect::<String>()
            .into_bytes()
    } else {
        bytes
    }
}

fn assert_same_run(a: &Path, b: &Path) {
    let names = |d: &Path| {
        let mut n: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
    assert_eq!(names(a), names(b));
    assert_eq!(names(a).len(), 11, "{:?}", names(a));
    for n in names(a) {
        assert_eq!(comparable(a, &n), comparable(b, &n), "{n} differs");
    }
}

fn run(config: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "terrain",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(extra);
    slipmap(&args)
}

#[test]
fn the_experiment_is_deterministic_resumable_and_shardable() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("terrain.toml");
    std::fs::write(&config, EXPERIMENT).unwrap();
    let full = dir.path().join("full");
    let out = run(&config, &full, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The same again, from the configuration it wrote.
    let again = dir.path().join("again");
    assert!(run(&full.join("terrain.toml"), &again, &[])
        .status
        .success());
    assert_same_run(&full, &again);
    // Interrupted after two of four points (a panic in the library's chunk callback stands in
    // for a kill), then resumed by the command line.
    let cut = dir.path().join("cut");
    let parsed = TerrainConfig::from_toml(EXPERIMENT).unwrap();
    let mut chunks = 0;
    let stopped = catch_unwind(AssertUnwindSafe(|| {
        run_experiment(&parsed, &cut, RunOptions::default(), &|_| {}, &mut |_| {
            chunks += 1;
            if chunks == 2 {
                panic!("stopped after 2 points");
            }
        })
    }));
    assert!(stopped.is_err(), "the run was not interrupted");
    assert!(!cut.join("runs.csv").exists());
    assert!(run(&config, &cut, &["--resume"]).status.success());
    assert_same_run(&full, &cut);
    assert!(!cut.join("terrain-chunks").exists());
    // Three shards, merged.
    let shards: Vec<_> = (0..3)
        .map(|i| dir.path().join(format!("shard-{i}")))
        .collect();
    for (i, s) in shards.iter().enumerate() {
        assert!(run(&config, s, &["--shard", &format!("{i}/3")])
            .status
            .success());
        assert!(!s.join("runs.csv").exists());
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    args.extend(["--out", merged.to_str().unwrap()]);
    assert!(slipmap(&args).status.success());
    assert_same_run(&full, &merged);
    // runs.csv has one row per trial and point.
    let runs = std::fs::read_to_string(full.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 4 * 3);
}

#[test]
fn bad_experiments_are_refused_with_the_value_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("bad.toml");
    for (text, expected) in [
        ("trials = 0\n", "invalid trials = 0"),
        ("[terrain]\nkind = \"random\"\nroughness = [-0.1]\nstep_length = [0.5, 1.5]\nrun_up = 1.0\n", "invalid roughness = -0.1"),
        ("[[controllers]]\ncontroller = \"pid\"\n", "line 2"),
        ("[example]\ncontroller = \"nobody\"\nroughness = 0.1\ntrial = 0\n", "nobody"),
    ] {
        std::fs::write(&config, text).unwrap();
        let out = run(&config, &dir.path().join("out"), &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{text}: {err}");
        assert!(err.contains(expected), "{text}: {err}");
        assert!(!dir.path().join("out").join("runs.csv").exists());
    }
}
