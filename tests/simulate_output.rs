//! What `simulate` writes besides the apexes (the trajectory's leg columns, the stride plot),
//! and the paper comparison that `reproduce` prints only for the paper's study.

use std::process::{Command, Output};

fn slipmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const STRIDES: [&str; 10] = [
    "--apex-height",
    "1.2",
    "--apex-speed",
    "4",
    "--touchdown-angle",
    "0.3",
    "--stiffness",
    "800",
    "--strides",
    "2",
];

#[test]
fn the_trajectory_has_the_leg_in_stance_and_empty_leg_cells_in_flight() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("path.csv");
    let out = dir.path().join("apexes.csv");
    let mut args = STRIDES.to_vec();
    args.extend(["--output", out.to_str().unwrap()]);
    args.extend(["--trajectory", path.to_str().unwrap()]);
    ok(&slipmap(&[&["simulate"], args.as_slice()].concat()));
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "stride",
            "phase",
            "t",
            "x",
            "y",
            "vx",
            "vy",
            "toe_x",
            "leg_length",
            "leg_angle"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let num = |r: &csv::StringRecord, i: usize| r[i].parse::<f64>().unwrap();
    for r in &rows {
        assert!(
            r.iter().all(|c| !c.contains("NaN") && !c.contains("inf")),
            "{r:?}"
        );
        if &r[1] == "flight" {
            assert!(
                r[7].is_empty() && r[8].is_empty() && r[9].is_empty(),
                "{r:?}"
            );
        } else {
            let length = num(r, 8);
            assert!(length > 0.7 && length <= 1.0 + 1e-9, "{r:?}");
        }
    }
    // Each stance starts at touchdown (r = l0 = 1, θ = θ_td = 0.3) and ends at liftoff (r = l0).
    for stride in ["0", "1"] {
        let stance: Vec<_> = rows
            .iter()
            .filter(|r| &r[0] == stride && &r[1] == "stance")
            .collect();
        assert!(stance.len() > 10, "stride {stride}");
        let (first, last) = (stance[0], stance[stance.len() - 1]);
        assert!((num(first, 8) - 1.0).abs() < 1e-9, "{first:?}");
        assert!((num(first, 9) - 0.3).abs() < 1e-9, "{first:?}");
        assert!((num(last, 8) - 1.0).abs() < 1e-9, "{last:?}");
        assert!(num(last, 9) < 0.0, "liftoff with the toe behind: {last:?}");
    }
}

#[test]
fn plot_writes_a_png_or_an_svg_by_extension() {
    let dir = tempfile::tempdir().unwrap();
    for (name, method) in [("strides.png", "exact"), ("strides.svg", "geyer")] {
        let plot = dir.path().join(name);
        let mut args = vec!["simulate", "--method", method];
        args.extend(STRIDES);
        args.extend(["--output", "-", "--plot", plot.to_str().unwrap()]);
        ok(&slipmap(&args));
        let bytes = std::fs::read(&plot).unwrap();
        if name.ends_with(".png") {
            assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        } else {
            let svg = String::from_utf8(bytes).unwrap();
            assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
            for text in [
                method,
                "2 strides from y_a = 1.2 m",
                "θ_td = 0.3 rad",
                "k = 800 N/m",
            ] {
                assert!(svg.contains(text), "the SVG lacks {text:?}");
            }
        }
    }
    // A plot into a missing directory is an error that leaves nothing behind.
    let missing = dir.path().join("no/such/dir/strides.png");
    let mut args = vec!["simulate"];
    args.extend(STRIDES);
    args.extend(["--output", "-", "--plot", missing.to_str().unwrap()]);
    let o = slipmap(&args);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("strides.png"));
}

#[test]
fn the_paper_count_is_printed_only_for_the_paper_study() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("study.toml");
    std::fs::write(
        &config,
        "[grid]
apex_height = { min = 1.1, max = 1.5, count = 2 }
apex_speed = { min = 2.0, max = 6.0, count = 2 }
stiffness = { min = 300.0, max = 900.0, count = 2 }
relative_angle = { min = -0.2, max = 0.2, count = 2 }
",
    )
    .unwrap();
    let out = dir.path().join("out");
    let stdout = ok(&slipmap(&[
        "reproduce",
        "--quiet",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let first = stdout.lines().next().unwrap();
    assert!(first.ends_with("of 16 conditions valid"), "{first}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(!report.contains("paper found") && !stdout.contains("paper:"));
}
