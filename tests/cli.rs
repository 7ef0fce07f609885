//! The command line: formats, exit codes, and what is left on disk when input is bad.

use std::path::Path;
use std::process::{Command, Output, Stdio};

fn slipmap(args: &[&str], stdin: Option<&[u8]>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(bytes) = stdin {
        use std::io::Write;
        // A command may refuse its arguments and exit before it reads its input.
        if let Err(e) = child.stdin.take().unwrap().write_all(bytes) {
            assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
        }
    }
    drop(child.stdin.take());
    child.wait_with_output().unwrap()
}

/// `slipmap map` from stdin to stdout, with `args` after the input and output.
fn map_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut all = vec!["map", "--input", "-", "--output", "-"];
    all.extend(args);
    slipmap(&all, Some(input))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn map_copies_columns_through_keeps_order_and_applies_defaults() {
    let input = "label,stiffness,touchdown_angle,apex_speed,apex_height,mass\n\
                 a,500,0.25,3,1.2,\n\
                 b,500,0,0,1.2,1\n\
                 \"c, quoted\",500,0.25,3,1.2,2\n\
                 d,-5,0.25,3,1.2,1\n\
                 e,500,0.1,0,1.2,\n";
    let out = slipmap(
        &["map", "--input", "-", "--output", "-", "--quiet"],
        Some(input.as_bytes()),
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let mut r = csv::Reader::from_reader(&out.stdout[..]);
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header[..7],
        [
            "label",
            "stiffness",
            "touchdown_angle",
            "apex_speed",
            "apex_height",
            "mass",
            "outcome"
        ]
    );
    assert_eq!(header.last().unwrap(), "message");
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    let labels: Vec<&str> = rows.iter().map(|r| &r[0]).collect();
    assert_eq!(labels, ["a", "b", "c, quoted", "d", "e"]);
    // An empty mass cell takes the default 1 kg: rows a and b agree with the library.
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(&rows[0][col("outcome")], "ok");
    let exact = slipmap::stance::ExactStance::default();
    let p = slipmap::SlipParams::paper(500.0).unwrap();
    let step = slipmap::apex_map::apex_return_map(
        &exact,
        &p,
        &slipmap::ApexState::new(1.2, 3.0).unwrap(),
        0.25,
    )
    .unwrap();
    let next = step.next_apex.unwrap();
    assert_eq!(
        rows[0][col("next_apex_height")].parse::<f64>().unwrap(),
        next.height
    );
    assert_eq!(rows[0][col("next_apex_x")].parse::<f64>().unwrap(), next.x);
    // Mass 2 kg with the same stiffness is a different (softer) condition.
    assert_ne!(
        &rows[2][col("next_apex_height")],
        &rows[0][col("next_apex_height")]
    );
    // Hopping in place: next apex at x = 0.
    assert_eq!(rows[1][col("next_apex_x")].parse::<f64>().unwrap(), 0.0);
    // A physically invalid row is data, with a message naming the value.
    assert_eq!(&rows[3][col("outcome")], "invalid_input");
    assert!(
        rows[3][col("message")].contains("stiffness = -5"),
        "{:?}",
        &rows[3]
    );
    assert_eq!(&rows[3][col("next_apex_x")], "");
    // Hopping in place with the toe ahead bounces backwards: the next apex is data, with
    // its negative speed, under its own outcome.
    assert_eq!(&rows[4][col("outcome")], "reverses");
    assert!(rows[4][col("next_apex_speed")].parse::<f64>().unwrap() < 0.0);
    assert!(rows[4][col("next_apex_x")].parse::<f64>().unwrap() < 0.0);
}

#[test]
fn map_output_does_not_depend_on_threads_or_chunking() {
    let mut input = String::from("apex_height,apex_speed,touchdown_angle,stiffness\n");
    for i in 0..700 {
        let f = i as f64;
        input += &format!(
            "{},{},{},{}\n",
            1.1 + (f * 0.37) % 0.4,
            (f * 1.3) % 8.0,
            -0.1 + (f * 0.077) % 0.7,
            125.0 + (f * 37.0) % 875.0
        );
    }
    let run = |threads: &str, chunk: &str| {
        let o = slipmap(
            &[
                "--threads",
                threads,
                "map",
                "--input",
                "-",
                "--output",
                "-",
                "--chunk-rows",
                chunk,
            ],
            Some(input.as_bytes()),
        );
        assert!(o.status.success(), "{}", stderr(&o));
        o.stdout
    };
    let reference = run("1", "100000");
    assert_eq!(run("2", "100000"), reference);
    assert_eq!(run("2", "7"), reference);
    assert_eq!(reference.iter().filter(|&&b| b == b'\n').count(), 701);
}

/// An output that is a link keeps the link and gets its file replaced; one that is a named pipe
/// (like a device such as `/dev/null`) is written into and stays what it was; `--resume` into
/// a pipe is refused.
#[test]
fn map_writes_through_links_and_into_pipes_without_replacing_them() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(
        &input,
        "apex_height,apex_speed,touchdown_angle,stiffness\n1.2,3,0.25,500\n",
    )
    .unwrap();
    let input = input.to_str().unwrap();
    let expected = map_stdin(&["--quiet"], &std::fs::read(input).unwrap()).stdout;
    let results = dir.path().join("results.csv");
    std::fs::write(&results, "old").unwrap();
    let link = dir.path().join("latest.csv");
    std::os::unix::fs::symlink("results.csv", &link).unwrap();
    let out = slipmap(
        &["map", "--input", input, "--output", link.to_str().unwrap()],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read(&results).unwrap(), expected);

    let pipe = dir.path().join("pipe");
    assert!(Command::new("mkfifo")
        .arg(&pipe)
        .status()
        .unwrap()
        .success());
    let reader = {
        let pipe = pipe.clone();
        std::thread::spawn(move || std::fs::read(pipe).unwrap())
    };
    let out = slipmap(
        &["map", "--input", input, "--output", pipe.to_str().unwrap()],
        None,
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let kind = std::fs::symlink_metadata(&pipe).unwrap().file_type();
    assert!(kind.is_fifo(), "the pipe is still a pipe");
    assert_eq!(reader.join().unwrap(), expected);
    let out = slipmap(
        &[
            "map",
            "--input",
            input,
            "--output",
            pipe.to_str().unwrap(),
            "--resume",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("--resume needs regular files"),
        "{}",
        stderr(&out)
    );
    assert_eq!(
        files_in(dir.path()),
        ["in.csv", "latest.csv", "pipe", "results.csv"]
    );
}

/// Each malformed input exits with status 1, names line and column, and leaves no output.
#[test]
fn malformed_files_fail_cleanly() {
    let cases: &[(&str, &[u8], &str)] = &[
        (
            "missing column",
            b"apex_height,apex_speed,touchdown_angle\n1.2,3,0.2\n",
            "line 1, column stiffness: required column is missing",
        ),
        (
            "bad number",
            b"apex_height,apex_speed,touchdown_angle,stiffness\n1.2,3,0.2,500\n1.2,fast,0.2,500\n",
            "line 3, column apex_speed: \"fast\" is not a number",
        ),
        (
            "empty file",
            b"",
            "line 1, column -: the file is empty or has no header row",
        ),
        (
            "ragged row",
            b"apex_height,apex_speed,touchdown_angle,stiffness\n1.2,3,0.2,500\n1.2,3,0.2\n",
            "line 3, column #4: row has 3 fields but the header has 4",
        ),
        (
            "non-UTF-8",
            b"apex_height,apex_speed,touchdown_angle,stiffness,note\n1.2,3,0.2,500,\xff\xfe\n",
            "line 2, column note: not valid UTF-8",
        ),
        (
            "empty required cell",
            b"apex_height,apex_speed,touchdown_angle,stiffness\n1.2,,0.2,500\n",
            "line 2, column apex_speed: empty cell in a required column",
        ),
        (
            "duplicate column",
            b"apex_height,apex_speed,touchdown_angle,stiffness,stiffness\n1.2,3,0.2,500,1\n",
            "line 1, column stiffness: column appears more than once",
        ),
    ];
    for (name, bytes, expected) in cases {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        std::fs::write(&input, bytes).unwrap();
        let output = dir.path().join("out.csv");
        let o = slipmap(
            &[
                "map",
                "--input",
                input.to_str().unwrap(),
                "--output",
                output.to_str().unwrap(),
            ],
            None,
        );
        assert_eq!(o.status.code(), Some(1), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{name}: {}", stderr(&o));
        assert_eq!(files_in(dir.path()), ["in.csv"], "{name} left files behind");
    }
}

#[test]
fn usage_errors_exit_with_status_2_and_help_shows_examples() {
    let o = slipmap(&["map", "--input", "x.csv"], None);
    assert_eq!(o.status.code(), Some(2));
    let o = slipmap(
        &["map", "--input", "-", "--output", "-", "--tolerance", "0"],
        Some(b""),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("tolerance = 0"), "{}", stderr(&o));
    for command in ["map", "simulate", "reproduce"] {
        let o = slipmap(&[command, "--help"], None);
        assert!(o.status.success());
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("Example"),
            "{command} --help has no example:\n{text}"
        );
    }
}

#[test]
fn simulate_writes_the_apex_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let apexes = dir.path().join("apexes.csv");
    let path = dir.path().join("path.csv");
    let o = slipmap(
        &[
            "simulate",
            "--apex-height",
            "1.2",
            "--apex-speed",
            "3",
            "--touchdown-angle",
            "0.25,0.22,0.24",
            "--stiffness",
            "500",
            "--output",
            apexes.to_str().unwrap(),
            "--trajectory",
            path.to_str().unwrap(),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&apexes).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(
        rows.len(),
        5,
        "header, three strides and the final apex:\n{text}"
    );
    assert!(
        rows[1].starts_with("0,0,0,1.2,3,0.25,500,ok"),
        "{}",
        rows[1]
    );
    assert!(rows[3].contains(",0.24,500,ok"), "{}", rows[3]);
    let traj = std::fs::read_to_string(&path).unwrap();
    assert!(traj.lines().count() > 100);
    assert!(traj.contains(",stance,") && traj.contains(",flight,"));
    // A per-stride list shorter than --strides is a clear error.
    let o = slipmap(
        &[
            "simulate",
            "--apex-height",
            "1.2",
            "--apex-speed",
            "3",
            "--touchdown-angle",
            "0.25,0.2",
            "--stiffness",
            "500",
            "--strides",
            "5",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("lists 2 values but 5 strides"),
        "{}",
        stderr(&o)
    );
}

/// `slipmap simulate` from an apex 1.2 m high with a 500 N/m leg, and `args`.
fn simulate_from_1_2(args: &[&str]) -> Output {
    let mut all = vec!["simulate", "--apex-height", "1.2", "--stiffness", "500"];
    all.extend(args);
    slipmap(&all, None)
}

/// The apex rows of a simulation, as `(stride, height, outcome)`.
fn apex_rows(stdout: &[u8]) -> Vec<(String, f64, String)> {
    let mut r = csv::Reader::from_reader(stdout);
    r.records()
        .map(|r| {
            let r = r.unwrap();
            (r[0].to_string(), r[3].parse().unwrap(), r[7].to_string())
        })
        .collect()
}

#[test]
fn simulate_reports_a_fall_as_the_outcome_and_exits_with_status_3() {
    // Fixed controls that lose height stride after stride: stride 7 starts below the touchdown
    // height cos 0.2 and falls.
    let o = simulate_from_1_2(&[
        "--apex-speed",
        "3",
        "--touchdown-angle",
        "0.2",
        "--strides",
        "10",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let rows = apex_rows(&o.stdout);
    assert_eq!(
        rows.len(),
        8,
        "strides 0-7, no apex after the fall: {rows:?}"
    );
    assert!(rows[..7].iter().all(|r| r.2 == "ok"), "{rows:?}");
    assert_eq!(rows[7].2, "falls");
    assert!(rows[7].1 <= 0.2f64.cos());
    let e = stderr(&o);
    assert!(e.contains("7 of 10 strides ok; stride 7 falls"), "{e}");
    assert!(!e.contains("invalid") && !e.contains("error"), "{e}");
}

#[test]
fn simulate_stops_at_a_backward_bounce_with_its_apex() {
    let o = simulate_from_1_2(&[
        "--apex-speed",
        "0",
        "--touchdown-angle",
        "0.1",
        "--strides",
        "4",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(
        rows.len(),
        3,
        "header, the stride, the apex it reached:\n{text}"
    );
    assert!(rows[1].ends_with(",0.1,500,reverses"), "{text}");
    let speed: f64 = rows[2].split(',').nth(4).unwrap().parse().unwrap();
    assert!(speed < 0.0, "{text}");
    assert!(stderr(&o).contains("0 of 4 strides ok; stride 0 reverses"));
}

#[test]
fn neutral_without_a_solution_says_why_on_stderr_and_exits_with_status_3() {
    let args = |height: &str, speed: &str, k: &str| {
        slipmap(
            &[
                "neutral",
                "--apex-height",
                height,
                "--apex-speed",
                speed,
                "--stiffness",
                k,
            ],
            None,
        )
    };
    // A very soft leg at high speed falls at every touchdown angle.
    let o = args("1.1", "8", "5");
    assert_eq!(o.status.code(), Some(3));
    assert!(
        o.stdout.is_empty(),
        "{:?}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(
        stderr(&o).starts_with("no neutral angle: "),
        "{}",
        stderr(&o)
    );
    // An apex at the leg length touches down only off the vertical; no angle was given, so
    // none is complained about.
    let o = args("1.0", "3", "500");
    assert!(o.status.success(), "{}", stderr(&o));
    let angle: f64 = String::from_utf8_lossy(&o.stdout).trim().parse().unwrap();
    assert!(angle > 0.0 && angle < 1.0, "{angle}");
    let o = args("0.01", "3", "500");
    assert_eq!(o.status.code(), Some(3));
    assert!(
        stderr(&o).contains("too low to touch down"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn map_on_malformed_invalid_writes_bad_rows_as_invalid_input_and_goes_on() {
    let input: &[u8] = b"apex_height,apex_speed,touchdown_angle,stiffness,note\n\
        1.2,3,0.25,500,a\n\
        1.2,fast,0.25,500,b\n\
        1.2,3,0.25\n\
        1.2,,0.25,500,d\n\
        1.2,3,0.25,500,\xff\n\
        1.2,3,0.25,500,f,extra\n\
        1.2,3,0.25,500,g\n";
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("in.csv");
    std::fs::write(&path, input).unwrap();
    let out = dir.path().join("out.csv");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "map",
            "--quiet",
            "--input",
            path.to_str().unwrap(),
            "--output",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        slipmap(&args, None)
    };
    // The default stays strict.
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("row has 3 fields"), "{}", stderr(&o));
    assert!(!out.exists());
    let o = run(&["--on-malformed", "invalid"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut r = csv::Reader::from_path(&out).unwrap();
    let header = r.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    let expected = [
        ("ok", ""),
        (
            "invalid_input",
            "line 3, column apex_speed: \"fast\" is not a number",
        ),
        (
            "invalid_input",
            "line 4, column #4: row has 3 fields but the header has 5",
        ),
        (
            "invalid_input",
            "line 5, column apex_speed: empty cell in a required column",
        ),
        ("invalid_input", "line 6, column note: not valid UTF-8"),
        (
            "invalid_input",
            "line 7, column #6: row has 6 fields but the header has 5",
        ),
        ("ok", ""),
    ];
    assert_eq!(rows.len(), expected.len());
    for (row, (outcome, message)) in rows.iter().zip(expected) {
        assert_eq!(row.len(), header.len(), "{row:?}");
        assert_eq!(&row[col("outcome")], outcome, "{row:?}");
        assert_eq!(&row[col("message")], message, "{row:?}");
    }
    // Good rows are computed as in strict mode; the bad ones keep their readable cells.
    assert_eq!(rows[0][col("next_apex_x")], rows[6][col("next_apex_x")]);
    assert_eq!(&rows[1][col("note")], "b");
    assert_eq!(&rows[2][col("note")], "");
    // A bad header still stops the run: there is no row to mark.
    std::fs::write(&path, "apex_height,apex_speed,touchdown_angle\n1.2,3,0.2\n").unwrap();
    let o = run(&["--on-malformed", "invalid"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("required column is missing"));
    let o = run(&["--on-malformed", "skip"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("must be one of fail, invalid"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn option_sets_a_methods_options_on_map_simulate_and_neutral() {
    use slipmap::stance::{GravityAveraged, GravityAveragedOptions};
    let two_passes = GravityAveraged::new(GravityAveragedOptions {
        passes: 2,
        ..Default::default()
    })
    .unwrap();
    let params = slipmap::SlipParams::paper(500.0).unwrap();
    let apex = slipmap::ApexState::new(1.2, 4.0).unwrap();
    let expected = slipmap::neutral::neutral_angle(&two_passes, &params, &apex)
        .unwrap()
        .angle()
        .unwrap();
    let neutral = |extra: &[&str]| {
        let mut args = vec![
            "neutral",
            "--apex-height",
            "1.2",
            "--apex-speed",
            "4",
            "--stiffness",
            "500",
            "--method",
            "gravity-averaged",
        ];
        args.extend(extra);
        slipmap(&args, None)
    };
    let o = neutral(&["--option", "passes=2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let got: f64 = String::from_utf8_lossy(&o.stdout).trim().parse().unwrap();
    assert_eq!(got, expected);
    let default: f64 = String::from_utf8_lossy(&neutral(&[]).stdout)
        .trim()
        .parse()
        .unwrap();
    assert_ne!(got, default, "the option changes the map");
    // Keys and values are checked against the method's own options.
    for (option, message) in [
        ("pases=2", "gravity-averaged has the options angle-momentum"),
        ("passes=9", "invalid passes"),
        ("torque=gauss", "unknown variant `gauss`"),
        ("passes", "expected KEY=VALUE"),
    ] {
        let o = neutral(&["--option", option]);
        assert_eq!(o.status.code(), Some(1), "{option}");
        assert!(stderr(&o).contains(message), "{option}: {}", stderr(&o));
    }
    // The same option on map and simulate reaches the same map.
    let step = slipmap::apex_map::apex_return_map(&two_passes, &params, &apex, 0.3).unwrap();
    let o = map_stdin(
        &[
            "--quiet",
            "--method",
            "gravity-averaged",
            "--option",
            "passes=2",
        ],
        b"apex_height,apex_speed,touchdown_angle,stiffness\n1.2,4,0.3,500\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let height = step.next_apex.unwrap().height.to_string();
    assert!(text.contains(&format!(",{height},")), "{text}");
    let o = simulate_from_1_2(&[
        "--apex-speed",
        "4",
        "--touchdown-angle",
        "0.3",
        "--strides",
        "1",
        "--method",
        "gravity-averaged",
        "--option",
        "passes=2",
    ]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.lines().nth(2).unwrap().contains(&height), "{text}");
    let o = slipmap(
        &[
            "map", "--input", "-", "--output", "-", "--method", "geyer", "--option", "x=1",
        ],
        Some(b""),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("geyer has no options"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn the_study_file_in_reproduce_help_is_a_valid_study_file() {
    let o = slipmap(&["reproduce", "--help"], None);
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    let block: String = help
        .lines()
        .skip_while(|l| !l.starts_with("Study file"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .map(|l| format!("{}\n", &l[2..]))
        .collect();
    use slipmap::experiments::config::{ConfigFile, StudyConfig};
    let config = StudyConfig::from_toml(&block).unwrap();
    let default = StudyConfig::default();
    assert_eq!(config.grid, default.grid);
    assert_eq!(config.parameters, default.parameters);
    assert_eq!(config.validity, default.validity);
    assert_eq!(config.example, default.example);
    assert_eq!(config.methods[0].name, "schwind-3");
}

#[test]
fn map_simulate_and_neutral_take_the_legs_losses_as_flags_and_columns() {
    use slipmap::{ApexState, LiftoffRule, SlipParams};
    let exact = slipmap::stance::ExactStance::default();
    let apex = ApexState::new(1.2, 3.0).unwrap();
    let damped = |zeta: f64, input: f64, liftoff: LiftoffRule| {
        let p = SlipParams::builder(500.0)
            .damping_ratio(zeta)
            .energy_input(input)
            .liftoff(liftoff)
            .build()
            .unwrap();
        let step = slipmap::apex_map::apex_return_map(&exact, &p, &apex, 0.25).unwrap();
        step.next_apex.unwrap().height
    };
    // Flags give the defaults; a row's cells replace them (its damping replaces the
    // flags' damping ratio).
    let input = "apex_height,apex_speed,touchdown_angle,stiffness,damping,energy_input,liftoff\n\
                 1.2,3,0.25,500,,,\n\
                 1.2,3,0.25,500,,0.2,zero-force\n\
                 1.2,3,0.25,500,0,0,\n\
                 1.2,3,0.25,500,-1,,\n";
    let o = map_stdin(
        &["--quiet", "--damping-ratio", "0.1", "--energy-input", "0.5"],
        input.as_bytes(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let mut r = csv::Reader::from_reader(&o.stdout[..]);
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
    let height = |i: usize| rows[i][col("next_apex_height")].parse::<f64>().unwrap();
    assert_eq!(height(0), damped(0.1, 0.5, LiftoffRule::RestLength));
    assert_eq!(height(1), damped(0.1, 0.2, LiftoffRule::ZeroForce));
    assert_eq!(height(2), damped(0.0, 0.0, LiftoffRule::RestLength));
    assert_eq!(&rows[3][col("outcome")], "invalid_input");
    assert!(rows[3][col("message")].contains("invalid damping = -1: must not be negative"));
    // A liftoff rule that does not exist is malformed input, named by line and column.
    let o = slipmap(
        &["map", "--input", "-", "--output", "-"],
        Some(b"apex_height,apex_speed,touchdown_angle,stiffness,liftoff\n1.2,3,0.25,500,early\n"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("line 2, column liftoff") && stderr(&o).contains("zero-force"),
        "{}",
        stderr(&o)
    );
    // A method that does not model losses is refused before any row.
    let o = map_stdin(&["--method", "geyer", "--damping", "2"], input.as_bytes());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("method geyer does not model leg damping"),
        "{}",
        stderr(&o)
    );
    // Per-stride energy inputs in simulate, like the stiffness.
    let o = simulate_from_1_2(&[
        "--apex-speed",
        "3",
        "--touchdown-angle",
        "0.25",
        "--damping-ratio",
        "0.1",
        "--energy-input",
        "0.5,0.7",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let first_next: f64 = text
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(first_next, damped(0.1, 0.5, LiftoffRule::RestLength));
    assert_eq!(
        text.lines().count(),
        4,
        "two strides and the final apex: {text}"
    );
    // Bad values name the flag's value and the rule.
    for (args, message) in [
        (
            &["--damping", "-3"][..],
            "invalid damping = -3: must not be negative",
        ),
        (
            &["--damping-ratio", "nan"][..],
            "invalid damping_ratio = NaN",
        ),
        (&["--energy-input", "inf"][..], "invalid energy_input = inf"),
        (&["--liftoff", "early"][..], "zero-force"),
        (
            &["--damping", "1", "--damping-ratio", "0.1"][..],
            "cannot be used with",
        ),
    ] {
        let mut all = vec![
            "--apex-speed",
            "3",
            "--touchdown-angle",
            "0.25",
            "--strides",
            "1",
        ];
        all.extend(args);
        let o = simulate_from_1_2(&all);
        assert!(!o.status.success(), "{args:?}");
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
    // An energy input that removes more than the spring stores is an error naming it.
    let o = simulate_from_1_2(&[
        "--apex-speed",
        "3",
        "--touchdown-angle",
        "0.25",
        "--strides",
        "1",
        "--energy-input",
        "-100",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("more than the spring stores"),
        "{}",
        stderr(&o)
    );
    // neutral: the angle of a symmetric damped stance.
    let o = slipmap(
        &[
            "neutral",
            "--apex-height",
            "1.2",
            "--apex-speed",
            "3",
            "--stiffness",
            "500",
            "--damping-ratio",
            "0.1",
            "--energy-input",
            "0.5",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let got: f64 = String::from_utf8_lossy(&o.stdout).trim().parse().unwrap();
    let p = SlipParams::builder(500.0)
        .damping_ratio(0.1)
        .energy_input(0.5)
        .build()
        .unwrap();
    let expected = slipmap::neutral::neutral_angle(&exact, &p, &apex)
        .unwrap()
        .angle()
        .unwrap();
    assert_eq!(got, expected);
}
