//! One check per validation rule: the error names the value and the rule it breaks.

use std::process::Command;

use slipmap::apex_map::apex_return_map;
use slipmap::experiments::config::{ConfigFile, StudyConfig};
use slipmap::stance::{stance, ExactStance, MethodSpec, Schwind, SchwindOptions};
use slipmap::{ApexState, PolarState, SlipParams};

fn message<T: std::fmt::Debug>(r: Result<T, slipmap::SlipError>) -> String {
    r.expect_err("must be refused").to_string()
}

#[test]
fn library_rules() {
    let p = SlipParams::paper(500.0).unwrap();
    let cases: Vec<(String, &str)> = vec![
        (
            message(apex_return_map(
                &ExactStance::default(),
                &p,
                &ApexState::new(1e308, 1.0).unwrap(),
                0.1,
            )),
            "the touchdown state overflows",
        ),
        (message(SlipParams::builder(500.0).mass(-1.0).build()), "invalid mass = -1: must be greater than zero"),
        (message(SlipParams::builder(500.0).leg_length(0.0).build()), "invalid leg_length = 0: must be greater than zero"),
        (message(SlipParams::builder(f64::NAN).build()), "invalid stiffness = NaN: must be a finite number"),
        (message(SlipParams::builder(500.0).gravity(f64::INFINITY).build()), "invalid gravity = inf: must be a finite number"),
        (message(ApexState::new(1.2, -0.5)), "invalid apex_speed = -0.5: must be non-negative"),
        (message(ApexState::new(-1.0, 1.0)), "invalid apex_height = -1: must be above the ground"),
        (
            message(apex_return_map(&ExactStance::default(), &p, &ApexState::new(1.2, 1.0).unwrap(), 1.6)),
            "invalid touchdown_angle = 1.6: must satisfy |θ_td| < π/2",
        ),
        (
            message(apex_return_map(&ExactStance::default(), &p, &ApexState::new(0.9, 1.0).unwrap(), 0.1)),
            "invalid apex_height = 0.9: must be above the touchdown height",
        ),
        (message(ExactStance::new(1e-20)), "invalid tolerance = 0.00000000000000000001: must lie in [1e-15, 1e-2]"),
        (message(ExactStance::new(0.5)), "invalid tolerance = 0.5"),
        (
            message(Schwind::new(SchwindOptions { iterations: 0, ..Default::default() })),
            "invalid iterations = 0: must be at least 1",
        ),
        (message(MethodSpec::from_name("euler")), "invalid method = \"euler\": must be one of"),
        (
            message(stance(
                &ExactStance::default(),
                &p,
                &PolarState { length: 0.9, angle: 0.1, length_rate: -1.0, angle_rate: -1.0 },
            )),
            "invalid touchdown_leg_length = 0.9: must equal the rest leg length 1",
        ),
        (
            message(stance(
                &ExactStance::default(),
                &p,
                &PolarState { length: 1.0, angle: 0.1, length_rate: f64::NAN, angle_rate: -1.0 },
            )),
            "invalid touchdown_leg_length_rate = NaN",
        ),
        (message(StudyConfig::from_toml("[grid.apex_speed]\nmin = 1.0\nmax = 0.0\ncount = 3\n")), "line 1"),
        (
            message(StudyConfig::from_toml(
                "[grid]\napex_height = { min = 1.1, max = 1.5, count = 0 }\n\
                 apex_speed = { min = 0.0, max = 8.0, count = 17 }\n\
                 stiffness = { min = 125.0, max = 1000.0, count = 15 }\n\
                 relative_angle = { min = -0.4, max = 0.4, count = 20 }\n",
            )),
            "invalid grid.apex_height = 0: count must be at least 1",
        ),
        (
            message(StudyConfig::from_toml("[[methods]]\nname = \"a\"\nmethod = \"geyer\"\n[[methods]]\nname = \"a\"\nmethod = \"geyer\"\n")),
            "invalid methods.name = \"a\": each method needs its own name",
        ),
        (
            message(StudyConfig::from_toml("[validity]\nmax_compression = -0.1\nmin_next_apex = 1.0\n")),
            "invalid validity.max_compression = -0.1",
        ),
    ];
    for (got, expected) in cases {
        assert!(got.contains(expected), "expected {expected:?} in {got:?}");
    }
}

fn cli(args: &[&str]) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn huge_but_finite_inputs_give_finite_results() {
    // Found by the fuzzer (fuzz/fuzz_targets/apex_map.rs): the next apex height was computed
    // as ẏ²/(2g), whose ẏ² overflowed to infinity although the height itself is finite.
    let params = SlipParams::builder(2.8731398991209885e-188)
        .mass(1.24e-322)
        .leg_length(4.0609376730189925e202)
        .gravity(2.3070046928266707e132)
        .build()
        .unwrap();
    let apex = ApexState::new(2.2305253627166746e285, 9.394807308560754e-308).unwrap();
    let step = apex_return_map(
        &slipmap::stance::Geyer,
        &params,
        &apex,
        4.244402210096447e-87,
    )
    .unwrap();
    let next = step.next_apex.unwrap();
    assert!(next.height.is_finite() && next.x.is_finite(), "{next:?}");
    // Energy is conserved by Geyer's map for a vertical stance: the apex height returns.
    assert!((next.height / apex.height() - 1.0).abs() < 1e-9, "{next:?}");
}

#[test]
fn command_line_rules() {
    let sim = [
        "simulate",
        "--apex-height",
        "1.2",
        "--apex-speed",
        "3",
        "--touchdown-angle",
        "0.2",
        "--stiffness",
        "500",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        sim.iter().copied().chain(extra.iter().copied()).collect()
    };
    let cases: Vec<(Vec<&str>, i32, &str)> = vec![
        (with(&["--strides", "0"]), 1, "--strides must be at least 1"),
        (
            with(&["--strides", "2", "--mass", "-2"]),
            1,
            "invalid mass = -2",
        ),
        (
            with(&[
                "--strides",
                "2",
                "--trajectory",
                "/tmp/never.csv",
                "--sample-dt",
                "0",
            ]),
            1,
            "invalid sample_dt = 0",
        ),
        (
            with(&["--strides", "2", "--method", "geyer", "--iterations", "3"]),
            1,
            "--iterations is not an option of --method geyer",
        ),
        (
            with(&["--strides", "2", "--method", "schwind", "--iterations", "0"]),
            1,
            "invalid iterations = 0",
        ),
        (
            with(&["--strides", "2", "--method", "schwind", "--bottom", "cubic"]),
            2,
            "cubic",
        ),
        (
            with(&["--strides", "2", "--tolerance", "1"]),
            1,
            "invalid tolerance = 1",
        ),
        (
            vec![
                "--threads",
                "0",
                "neutral",
                "--apex-height",
                "1.2",
                "--apex-speed",
                "1",
                "--stiffness",
                "500",
            ],
            1,
            "--threads must be at least 1",
        ),
        (
            vec![
                "neutral",
                "--apex-height",
                "1.2",
                "--apex-speed",
                "-1",
                "--stiffness",
                "500",
            ],
            1,
            "invalid apex_speed = -1",
        ),
        (
            vec!["map", "--input", "-", "--output", "-", "--chunk-rows", "0"],
            1,
            "--chunk-rows must be at least 1",
        ),
        (
            vec![
                "map",
                "--input",
                "/nonexistent/in.csv",
                "--output",
                "/tmp/x.csv",
            ],
            1,
            "/nonexistent/in.csv",
        ),
        (
            vec!["reproduce", "--shard", "3/3", "--out", "/tmp/never"],
            2,
            "needs 0 ≤ I < N",
        ),
        (
            vec!["reproduce", "--config", "/nonexistent/study.toml"],
            1,
            "/nonexistent/study.toml",
        ),
        (
            vec!["merge", "/nonexistent/shard", "--out", "/tmp/never"],
            1,
            "no manifest.json",
        ),
    ];
    for (args, code, expected) in cases {
        let (got, err) = cli(&args);
        assert_eq!(got, Some(code), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: expected {expected:?} in {err:?}"
        );
    }
    for command in ["merge", "neutral"] {
        let o = Command::new(env!("CARGO_BIN_EXE_slipmap"))
            .args([command, "--help"])
            .output()
            .unwrap();
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("Example"),
            "{command} --help"
        );
    }
}
