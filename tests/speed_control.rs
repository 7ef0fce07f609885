//! Speed control with energy regulation against the exact damped plant: commanded speed
//! changes settle within three strides, a constant command is held against the damping loss,
//! unreachable targets are reported (not errors), and the run's files are deterministic.

use slipmap::control::closed_loop::{run_trial, Trial, TrialOutcome};
use slipmap::control::speed::{ApexTarget, SpeedControl, SpeedOptions, SpeedSchedule};
use slipmap::control::{Aim, FixedAngle};
use slipmap::experiments::config::ConfigFile;
use slipmap::experiments::speed_control::{responses, run, Experiment, SpeedControlConfig};
use slipmap::stance::ExactStance;
use slipmap::terrain::{Terrain, WorldApex};
use slipmap::SlipParams;

/// Seyfarth's runner with the shipped run's damped leg (ζ = 0.1).
fn runner() -> SlipParams {
    SlipParams::builder(20_000.0)
        .mass(80.0)
        .leg_length(1.0)
        .gravity(9.81)
        .damping_ratio(0.1)
        .build()
        .unwrap()
}

fn start(height: f64, speed: f64) -> WorldApex {
    WorldApex {
        t: 0.0,
        x: 0.0,
        height,
        speed,
    }
}

/// The lossless body's neutral angle at 1 m and 3 m/s (`slipmap neutral --apex-height 1
/// --apex-speed 3 --stiffness 20000 --mass 80`), the first search's seed.
fn seed() -> f64 {
    let e = Experiment::new(&SpeedControlConfig::default()).unwrap();
    e.initial_angle()
}

fn control(schedule: SpeedSchedule, options: SpeedOptions) -> SpeedControl<ExactStance> {
    SpeedControl::new(ExactStance::default(), schedule, seed(), options).unwrap()
}

fn fly(controller: &mut SpeedControl<ExactStance>, from: WorldApex, strides: usize) -> Trial {
    run_trial(
        &ExactStance::default(),
        controller,
        &runner(),
        &Terrain::flat(),
        &from,
        strides,
        from.height,
        true,
    )
    .unwrap()
}

/// Per unit weight: `y + ẋ² / (2 g)` (m).
fn energy_height(a: &WorldApex) -> f64 {
    a.height + a.speed * a.speed / (2.0 * 9.81)
}

#[test]
fn commanded_speed_changes_settle_within_three_strides() {
    let config = SpeedControlConfig::default();
    let experiment = Experiment::new(&config).unwrap();
    let trial = experiment.trial().unwrap();
    assert_eq!(trial.outcome, TrialOutcome::Completed);
    let r = experiment.responses(&trial);
    assert_eq!(r.len(), 3);
    for (segment, response) in r.iter().enumerate() {
        eprintln!(
            "{} -> {} m/s: {:?} strides to within 1 %, overshoot {:?} %, height error {:.3e} m, \
             {} unreachable",
            response.from_speed,
            response.target.speed,
            response.strides_to_within,
            response.overshoot_percent,
            response.max_height_error,
            response.unreachable
        );
        let n = response
            .strides_to_within
            .expect("reached within its segment");
        assert!(n <= 3, "segment {segment}: {n} strides");
        // Once settled, the speed stays within the 1 % band: the shipped controller's
        // model is the damped map, whose prediction error (a few tenths of a percent here)
        // is what remains (with the exact map as the model the hold is at rounding level, as
        // energy_regulation_holds_the_apex_against_the_damping_loss shows).
        assert!(response.settled_speed_error < 0.01, "{response:?}");
    }
    // The first segment holds the start's speed; the changes are 3 → 5 and 5 → 2 m/s.
    assert_eq!(r[0].strides_to_within, Some(1));
    assert_eq!(
        (r[1].from_speed, r[1].target.speed, r[2].target.speed),
        (3.0, 5.0, 2.0)
    );
}

#[test]
fn energy_regulation_holds_the_apex_against_the_damping_loss() {
    let target = ApexTarget {
        height: 1.0,
        speed: 4.0,
    };
    let from = start(1.0, 4.0);
    let mut c = control(
        SpeedSchedule::constant(target).unwrap(),
        SpeedOptions::default(),
    );
    let trial = fly(&mut c, from, 10);
    assert_eq!(trial.outcome, TrialOutcome::Completed);
    for s in &trial.strides {
        let next = s.step.next.unwrap();
        assert!(matches!(s.command.aim, Aim::Reached { .. }), "{s:?}");
        assert!((next.height - 1.0).abs() < 1e-8, "{next:?}");
        assert!((next.speed - 4.0).abs() < 1e-8, "{next:?}");
        // The same apex every stride: the same command, the energy the damping takes.
        let first = &trial.strides[0].command;
        assert!((s.command.energy_input - first.energy_input).abs() < 1e-6 * first.energy_input);
    }
    let input = trial.strides[0].command.energy_input;
    // The passive leg placed alike loses energy every stride: the loss the input replaces.
    // The actuated stance loses more than the passive one: its stiffer decompression
    // (k_d > k) extends the leg faster, and the damper dissipates c ṙ².
    let angle = trial.strides[0].touchdown_angle().unwrap();
    let passive = run_trial(
        &ExactStance::default(),
        &mut FixedAngle::new(angle).unwrap(),
        &runner(),
        &Terrain::flat(),
        &from,
        1,
        1.0,
        true,
    )
    .unwrap();
    let next = passive.strides[0].step.next.unwrap();
    let lost = 80.0 * 9.81 * (energy_height(&from) - energy_height(&next));
    eprintln!("energy input {input} J, passive loss {lost} J");
    assert!(lost > 0.0 && input > lost, "{input} against {lost}");
}

#[test]
fn unreachable_targets_are_reported_and_approached() {
    // At most 150 J per stance (the damping takes some 60–115 J of it between 3 and 5 m/s)
    // cannot add the 640 J from 3 to 5 m/s at once: for five strides each stride is reported
    // unreachable, takes the most it may and speeds up, at the commanded height where an
    // admissible angle can hold it (θ ≥ 0 bounds the split of a hard acceleration: within
    // 2 cm here); the sixth stride reaches the target with less.
    let schedule = SpeedSchedule::at_height(1.0, &[(6, 5.0)]).unwrap();
    let options = SpeedOptions {
        max_energy_input: 150.0,
        ..SpeedOptions::default()
    };
    let mut c = control(schedule, options);
    let trial = fly(&mut c, start(1.0, 3.0), 6);
    assert_eq!(trial.outcome, TrialOutcome::Completed);
    assert_eq!(trial.unreachable, 5);
    let mut speed = 3.0;
    for s in &trial.strides[..5] {
        let Aim::Unreachable { predicted_miss } = s.command.aim else {
            panic!("{s:?}")
        };
        let next = s.step.next.unwrap();
        assert!((s.command.energy_input - 150.0).abs() < 1e-6, "{s:?}");
        assert!((next.height - 1.0).abs() < 0.02, "{next:?}");
        assert!(next.speed > speed && next.speed < 5.0, "{next:?}");
        // The predicted miss is the speed's, as the plant (the model) then shows.
        assert!((next.speed - 5.0 - predicted_miss).abs() < 1e-8);
        speed = next.speed;
    }
    let last = &trial.strides[5];
    assert!(matches!(last.command.aim, Aim::Reached { .. }));
    assert!(last.command.energy_input < 150.0);
    assert!((last.step.next.unwrap().speed - 5.0).abs() < 1e-8);
    // A target no angle can meet in height is reported too, with the model's best.
    let schedule = SpeedSchedule::at_height(3.0, &[(1, 3.0)]).unwrap();
    let options = SpeedOptions {
        max_energy_input: 10.0,
        ..SpeedOptions::default()
    };
    let mut c = control(schedule, options);
    let trial = fly(&mut c, start(1.0, 3.0), 1);
    assert!(matches!(
        trial.strides[0].command.aim,
        Aim::Unreachable { .. }
    ));
}

#[test]
fn a_closed_loop_body_must_leave_the_energy_input_to_the_controller() {
    let body = runner().with_energy_input(5.0).unwrap();
    let mut c = control(
        SpeedSchedule::constant(ApexTarget {
            height: 1.0,
            speed: 3.0,
        })
        .unwrap(),
        SpeedOptions::default(),
    );
    let e = run_trial(
        &ExactStance::default(),
        &mut c,
        &body,
        &Terrain::flat(),
        &start(1.0, 3.0),
        1,
        1.0,
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("invalid energy_input = 5"), "{e}");
}

#[test]
fn the_run_writes_the_same_files_twice_and_the_responses_from_strides_csv() {
    let config = SpeedControlConfig::default();
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let first = run(&config, a.path()).unwrap();
    run(&config, b.path()).unwrap();
    for name in [
        "strides.csv",
        "report.md",
        "speed-control.toml",
        "speed_control.png",
        "speed_control.svg",
    ] {
        let (x, y) = (
            std::fs::read(a.path().join(name)).unwrap(),
            std::fs::read(b.path().join(name)).unwrap(),
        );
        assert!(!x.is_empty() && x == y, "{name}");
    }
    let report = std::fs::read_to_string(a.path().join("report.md")).unwrap();
    assert!(report.contains("| 8–15 | 3 → 5 | 1 |"), "{report}");
    // The echoed configuration reruns the same run.
    let echoed = std::fs::read_to_string(a.path().join("speed-control.toml")).unwrap();
    assert_eq!(SpeedControlConfig::from_toml(&echoed).unwrap(), config);
    // strides.csv has one row per stride, the speed reached in `next_apex_speed`.
    let csv = std::fs::read_to_string(a.path().join("strides.csv")).unwrap();
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "next_apex_speed").unwrap();
    let speeds: Vec<f64> = rows
        .map(|r| r.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert_eq!(speeds.len(), 24);
    for (s, v) in first.trial.strides.iter().zip(&speeds) {
        assert_eq!(s.step.next.unwrap().speed, *v);
    }
    let again = responses(
        &first.trial,
        &config.schedule().unwrap(),
        config.start.apex_speed,
        config.within,
    );
    assert_eq!(again, first.responses);
}
