//! `slipmap gaits` and `slipmap viability`: outputs, resume after a kill, shards and merge,
//! refusals.

use std::path::Path;
use std::process::{Command, Output};

fn slipmap(args: &[&str], abort_after: Option<usize>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slipmap"));
    c.args(args);
    if let Some(n) = abort_after {
        c.env("SLIPMAP_TEST_ABORT_AFTER_CHUNKS", n.to_string());
    }
    c.output().unwrap()
}

const GAITS: &str = "[grid]\nstiffness = { min = 20000.0, max = 30000.0, count = 3 }\n\
                     angle_of_attack_deg = { min = 66.0, max = 70.0, count = 5 }\n\
                     [[methods]]\nname = \"exact\"\nmethod = \"exact\"\n\
                     [[methods]]\nname = \"geyer\"\nmethod = \"geyer\"\n";

const VIABILITY: &str = "[grid]\nstate = { min = 0.3, max = 0.9, count = 45 }\n\
                         touchdown_angle_deg = { min = 10.0, max = 40.0, count = 7 }\n\
                         [[methods]]\nname = \"exact\"\nmethod = \"exact\"\n\
                         [[methods]]\nname = \"geyer\"\nmethod = \"geyer\"\n";

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(name).display()))
}

/// A full run, a killed-and-resumed run and two merged shards give the same `files`.
fn runs_agree(command: &str, config: &str, files: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("study.toml");
    std::fs::write(&cfg, config).unwrap();
    let cfg = cfg.to_str().unwrap();
    let dir = |name: &str| tmp.path().join(name);
    let s = |p: std::path::PathBuf| p.to_str().unwrap().to_string();
    let full = slipmap(
        &[
            command,
            "--config",
            cfg,
            "--out",
            &s(dir("full")),
            "--quiet",
        ],
        None,
    );
    assert!(
        full.status.success(),
        "{}",
        String::from_utf8_lossy(&full.stderr)
    );
    let killed = slipmap(
        &[
            command,
            "--config",
            cfg,
            "--out",
            &s(dir("resumed")),
            "--quiet",
        ],
        Some(1),
    );
    assert_eq!(killed.status.code(), Some(3));
    assert!(!dir("resumed").join(files[0]).exists());
    let resumed = slipmap(
        &[
            command,
            "--config",
            cfg,
            "--out",
            &s(dir("resumed")),
            "--resume",
            "--quiet",
        ],
        None,
    );
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    for i in 0..2 {
        let shard = format!("{i}/2");
        let o = slipmap(
            &[
                command,
                "--config",
                cfg,
                "--out",
                &s(dir(&format!("s{i}"))),
                "--shard",
                &shard,
                "--quiet",
            ],
            None,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = slipmap(
        &[
            command,
            "--merge",
            &s(dir("s0")),
            &s(dir("s1")),
            "--out",
            &s(dir("merged")),
        ],
        None,
    );
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    for f in files {
        let reference = read(&dir("full"), f);
        assert_eq!(read(&dir("resumed"), f), reference, "{f} after resume");
        assert_eq!(read(&dir("merged"), f), reference, "{f} after merge");
    }
    assert!(!dir("full").join("chunks").exists());
    // One shard alone is not a study.
    let partial = slipmap(
        &[
            command,
            "--merge",
            &s(dir("s0")),
            "--out",
            &s(dir("partial")),
        ],
        None,
    );
    assert_eq!(partial.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&partial.stderr).contains("missing"));
}

#[test]
fn gaits_resume_and_shards_give_the_same_files() {
    runs_agree(
        "gaits",
        GAITS,
        &[
            "gaits.csv",
            "report.md",
            "gaits.toml",
            "stable_region.png",
            "multiplier.svg",
        ],
    );
}

#[test]
fn viability_resume_and_shards_give_the_same_files() {
    runs_agree(
        "viability",
        VIABILITY,
        &[
            "viability.json",
            "report.md",
            "viability_exact.png",
            "viability_geyer.svg",
        ],
    );
}

#[test]
fn gaits_csv_has_the_documented_columns_and_a_row_per_gait() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("g.toml");
    std::fs::write(&cfg, GAITS).unwrap();
    let out = tmp.path().join("out");
    let o = slipmap(
        &[
            "gaits",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        None,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8(read(&out, "gaits.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with(
        "method,stiffness,angle_of_attack_deg,touchdown_angle,apex_height,apex_speed,multiplier,stable,survived_strides"
    ));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // Every cell of both methods appears, with or without gaits.
    for method in ["exact", "geyer"] {
        let cells: std::collections::BTreeSet<(&str, &str)> = rows
            .iter()
            .filter(|r| r[0] == method)
            .map(|r| (r[1], r[2]))
            .collect();
        assert_eq!(cells.len(), 15, "{method}");
    }
    // At k = 20 kN/m and α0 = 67° the exact map has a stable gait (Seyfarth et al.'s band).
    assert!(rows
        .iter()
        .any(|r| r[0] == "exact" && r[1] == "20000" && r[2] == "67" && r[7] == "true"));
}

#[test]
fn bad_configurations_are_refused_by_name_without_output() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("bad.toml");
    let out = tmp.path().join("out");
    for (command, text, needle) in [
        ("gaits", "survival_limit = 0\n", "survival_limit = 0"),
        ("gaits", "survival_limit = -1\n", "line 1"),
        (
            "gaits",
            "[energy]\napex_height = -1.0\napex_speed = 5.0\n",
            "apex_height = -1",
        ),
        ("viability", "stiffness = 0.0\n", "stiffness = 0"),
    ] {
        std::fs::write(&cfg, text).unwrap();
        let o = slipmap(
            &[
                command,
                "--config",
                cfg.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            None,
        );
        assert_eq!(o.status.code(), Some(1), "{command} {text}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle) && e.contains("bad.toml"), "{e}");
        assert!(!out.exists());
    }
}
