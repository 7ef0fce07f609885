//! Interrupted and sharded work gives the same files as an uninterrupted run.

use std::path::Path;
use std::process::Command;

fn slipmap(args: &[&str], abort_after: Option<usize>) -> std::process::ExitStatus {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slipmap"));
    c.args(args);
    if let Some(k) = abort_after {
        c.env("SLIPMAP_TEST_ABORT_AFTER_CHUNKS", k.to_string());
    }
    c.output().unwrap().status
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `summary.json` without its wall-clock timings, the one part that may differ.
fn summary_without_timing(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&read(path)).unwrap();
    v.as_object_mut().unwrap().remove("timing_s");
    v
}

/// A small study: 4 × 16 × 4 = 256 neutral triples, i.e. four chunks of 64, with 3 relative
/// angles each (768 conditions).
const STUDY: &str = "[grid]
apex_height = { min = 1.1, max = 1.5, count = 4 }
apex_speed = { min = 0.0, max = 8.0, count = 16 }
stiffness = { min = 125.0, max = 1000.0, count = 4 }
relative_angle = { min = -0.3, max = 0.3, count = 3 }

[[methods]]
name = \"loose\"
method = \"exact\"
tolerance = 1e-5
";

/// Every file of a finished study but `summary.json` (compared without its timings): the
/// tables, the report and all figures.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "summary.json")
        .collect();
    names.sort();
    assert!(names.len() >= 15, "{names:?}");
    names
}

/// `slipmap reproduce --config CONFIG --out OUT --quiet EXTRA…`.
fn reproduce(
    config: &Path,
    out: &Path,
    extra: &[&str],
    abort_after: Option<usize>,
) -> std::process::ExitStatus {
    let (config, out) = (config.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["reproduce", "--config", config, "--out", out, "--quiet"];
    args.extend(extra);
    slipmap(&args, abort_after)
}

/// The two finished studies are the same, file by file.
fn assert_same_study(a: &Path, b: &Path) {
    assert_eq!(files(a), files(b));
    for f in files(a) {
        assert_eq!(read(&a.join(&f)), read(&b.join(&f)), "{f} differs");
    }
    assert_eq!(
        summary_without_timing(&a.join("summary.json")),
        summary_without_timing(&b.join("summary.json"))
    );
}

/// A temporary directory holding the study file, and the uninterrupted run of it.
fn study() -> (tempfile::TempDir, std::path::PathBuf, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("study.toml");
    std::fs::write(&config, STUDY).unwrap();
    let full = dir.path().join("full");
    assert!(reproduce(&config, &full, &[], None).success());
    (dir, config, full)
}

#[test]
fn an_interrupted_study_resumes_to_the_same_files() {
    let (dir, config, full) = study();
    let cut = dir.path().join("cut");
    // Killed (exit without cleanup) after 2 of 4 chunks: no final files, chunks kept.
    assert_eq!(reproduce(&config, &cut, &[], Some(2)).code(), Some(3));
    assert!(!cut.join("conditions.csv").exists());
    let kept = std::fs::read_dir(cut.join("chunks"))
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().ends_with(".csv")
        })
        .count();
    assert_eq!(kept, 2);
    assert!(reproduce(&config, &cut, &["--resume"], None).success());
    assert_same_study(&full, &cut);
    assert!(
        !cut.join("chunks").exists(),
        "chunks are removed once assembled"
    );
    // Resuming with another configuration is refused.
    std::fs::write(&config, STUDY.replace("1e-5", "1e-6")).unwrap();
    assert_eq!(reproduce(&config, &cut, &[], Some(1)).code(), Some(3));
    std::fs::write(&config, STUDY).unwrap();
    assert_eq!(
        reproduce(&config, &cut, &["--resume"], None).code(),
        Some(1)
    );
}

#[test]
fn three_shards_merge_to_the_same_files() {
    let (dir, config, full) = study();
    let shards: Vec<std::path::PathBuf> = (0..3)
        .map(|i| dir.path().join(format!("shard-{i}")))
        .collect();
    for (i, s) in shards.iter().enumerate() {
        let shard = format!("{i}/3");
        assert!(reproduce(&config, s, &["--shard", &shard], None).success());
        assert!(
            !s.join("conditions.csv").exists(),
            "a shard writes only its chunks"
        );
    }
    let merged = dir.path().join("merged");
    let merge = |shards: &[&std::path::PathBuf]| {
        let mut args = vec!["merge"];
        args.extend(shards.iter().map(|s| s.to_str().unwrap()));
        args.extend(["--out", merged.to_str().unwrap()]);
        slipmap(&args, None)
    };
    // Two of three shards are not the whole grid.
    assert_eq!(merge(&[&shards[0], &shards[2]]).code(), Some(1));
    assert!(merge(&shards.iter().collect::<Vec<_>>()).success());
    assert_same_study(&full, &merged);
}

#[test]
fn an_interrupted_map_resumes_to_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let mut text = String::from("apex_height,apex_speed,touchdown_angle,stiffness,id\n");
    for i in 0..1000 {
        let f = i as f64;
        text += &format!(
            "{},{},{},{},{i}\n",
            1.1 + (f * 0.37) % 0.4,
            (f * 1.3) % 8.0,
            (f * 0.077) % 0.6,
            125.0 + (f * 37.0) % 875.0
        );
    }
    std::fs::write(&input, text).unwrap();
    let run = |out: &Path, extra: &[&str], abort: Option<usize>| {
        let mut args = vec![
            "map",
            "--input",
            input.to_str().unwrap(),
            "--output",
            out.to_str().unwrap(),
            "--chunk-rows",
            "100",
            "--quiet",
        ];
        args.extend(extra);
        slipmap(&args, abort)
    };
    let full = dir.path().join("full.csv");
    assert!(run(&full, &[], None).success());
    let cut = dir.path().join("cut.csv");
    assert_eq!(run(&cut, &[], Some(4)).code(), Some(3));
    assert!(!cut.exists(), "no output file until the run is complete");
    assert!(run(&cut, &["--resume"], None).success());
    assert_eq!(read(&full), read(&cut));
    assert!(!dir.path().join("cut.csv.chunks").exists());
}
