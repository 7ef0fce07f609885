//! Interrupted and sharded work gives the same files as an uninterrupted run.
//!
//! An interruption is a run stopped from inside (a panic in its per-chunk callback, which
//! leaves on disk exactly what a kill at that moment would), continued by the command line.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use slipmap::experiments::config::{ConfigFile, StudyConfig};
use slipmap::experiments::reproduce::{reproduce as run_study, RunOptions};
use slipmap::io::batch::{BatchOptions, OnMalformed};
use slipmap::io::resumable::map_file;
use slipmap::stance::MethodSpec;

fn slipmap(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(args)
        .output()
        .unwrap()
}

/// Asserts the command failed with exit code 1 and `message` in its error output.
fn assert_fails_with(output: &Output, message: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(message),
        "expected {message:?} in: {stderr}"
    );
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

/// A small damped study: 2 × 8 × 2 points at each of 3 damping ratios, 96 neutral angles in
/// two chunks, with a map that models the damping and one evaluated at `ζ = 0` only.
const DAMPED_STUDY: &str = "[grid]
apex_height = { min = 1.1, max = 1.5, count = 2 }
apex_speed = { min = 1.0, max = 6.0, count = 8 }
stiffness = { min = 300.0, max = 900.0, count = 2 }
relative_angle = { min = -0.2, max = 0.2, count = 3 }
damping_ratio = { min = 0.0, max = 0.3, count = 3 }

[[methods]]
method = \"damped\"

[[methods]]
method = \"geyer\"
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
fn reproduce(config: &Path, out: &Path, extra: &[&str]) -> Output {
    let (config, out) = (config.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["reproduce", "--config", config, "--out", out, "--quiet"];
    args.extend(extra);
    slipmap(&args)
}

/// Runs the study `toml` into `out` and stops it after `chunks` chunks are on disk.
fn interrupted_study(toml: &str, out: &Path, chunks: usize) {
    let config = StudyConfig::from_toml(toml).unwrap();
    let mut done = 0;
    let stopped = catch_unwind(AssertUnwindSafe(|| {
        run_study(&config, out, RunOptions::default(), &|_| {}, &mut |_| {
            done += 1;
            if done == chunks {
                panic!("stopped after {chunks} chunks");
            }
        })
    }));
    assert!(stopped.is_err(), "the run was not interrupted");
}

/// The chunks' conditions files in `dir`.
fn chunk_files(dir: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    found.sort();
    found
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
fn study() -> (tempfile::TempDir, PathBuf, PathBuf) {
    study_of(STUDY)
}

/// [`study`] for the study file `toml`.
fn study_of(toml: &str) -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("study.toml");
    std::fs::write(&config, toml).unwrap();
    let full = dir.path().join("full");
    assert!(reproduce(&config, &full, &[]).status.success());
    (dir, config, full)
}

#[test]
fn an_interrupted_study_resumes_to_the_same_files() {
    let (dir, config, full) = study();
    let cut = dir.path().join("cut");
    interrupted_study(STUDY, &cut, 2);
    assert!(!cut.join("conditions.csv").exists());
    assert_eq!(chunk_files(&cut.join("chunks")).len(), 2);
    assert!(reproduce(&config, &cut, &["--resume"]).status.success());
    assert_same_study(&full, &cut);
    assert!(
        !cut.join("chunks").exists(),
        "chunks are removed once assembled"
    );
    // Resuming the chunks of another configuration is refused.
    interrupted_study(&STUDY.replace("1e-5", "1e-6"), &cut, 1);
    assert_fails_with(
        &reproduce(&config, &cut, &["--resume"]),
        "had another configuration or shard",
    );
}

#[test]
fn a_damaged_chunk_is_redone_on_resume() {
    let (dir, config, full) = study();
    let cut = dir.path().join("cut");
    interrupted_study(STUDY, &cut, 3);
    // As a crash of the machine might leave it: the second chunk cut short.
    let chunks = chunk_files(&cut.join("chunks"));
    let bytes = read(&chunks[1]);
    std::fs::write(&chunks[1], &bytes[..bytes.len() / 2]).unwrap();
    assert!(reproduce(&config, &cut, &["--resume"]).status.success());
    assert_same_study(&full, &cut);
}

#[test]
fn three_shards_merge_to_the_same_files() {
    let (dir, config, full) = study();
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| dir.path().join(format!("shard-{i}")))
        .collect();
    for (i, s) in shards.iter().enumerate() {
        let shard = format!("{i}/3");
        assert!(reproduce(&config, s, &["--shard", &shard]).status.success());
        assert!(
            !s.join("conditions.csv").exists(),
            "a shard writes only its chunks"
        );
    }
    let merged = dir.path().join("merged");
    let merge = |shards: &[&PathBuf]| {
        let mut args = vec!["merge"];
        args.extend(shards.iter().map(|s| s.to_str().unwrap()));
        args.extend(["--out", merged.to_str().unwrap()]);
        slipmap(&args)
    };
    // Two of three shards are not the whole grid.
    assert_fails_with(
        &merge(&[&shards[0], &shards[2]]),
        "missing: no shard directory holds this chunk",
    );
    assert!(merge(&shards.iter().collect::<Vec<_>>()).status.success());
    assert_same_study(&full, &merged);
}

#[test]
fn a_damped_study_resumes_and_merges_to_the_same_files() {
    let (dir, config, full) = study_of(DAMPED_STUDY);
    let csv = String::from_utf8(read(&full.join("conditions.csv"))).unwrap();
    assert!(csv.starts_with("index,apex_height,apex_speed,stiffness,relative_angle,damping_ratio,"));
    assert!(full.join("pe_ap_vs_damping.png").exists());
    let cut = dir.path().join("cut");
    interrupted_study(DAMPED_STUDY, &cut, 1);
    assert_eq!(chunk_files(&cut.join("chunks")).len(), 1);
    assert!(reproduce(&config, &cut, &["--resume"]).status.success());
    assert_same_study(&full, &cut);
    let shards: Vec<PathBuf> = (0..2)
        .map(|i| dir.path().join(format!("shard-{i}")))
        .collect();
    for (i, s) in shards.iter().enumerate() {
        let shard = format!("{i}/2");
        assert!(reproduce(&config, s, &["--shard", &shard]).status.success());
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    args.extend(["--out", merged.to_str().unwrap()]);
    assert!(slipmap(&args).status.success());
    assert_same_study(&full, &merged);
}

#[test]
fn a_directory_that_is_not_ours_is_never_removed() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("study.toml");
    std::fs::write(&config, STUDY).unwrap();
    let out = dir.path().join("out");
    let precious = out.join("chunks").join("precious.txt");
    std::fs::create_dir_all(precious.parent().unwrap()).unwrap();
    std::fs::write(&precious, "mine").unwrap();
    assert_fails_with(
        &reproduce(&config, &out, &[]),
        "is not a chunk directory of this kind of run (it has no manifest.json)",
    );
    // A manifest.json of something else is not ours either.
    std::fs::write(out.join("chunks").join("manifest.json"), "{\"tool\": 1}").unwrap();
    assert_fails_with(
        &reproduce(&config, &out, &[]),
        "its manifest.json is not one of ours",
    );
    assert_eq!(read(&precious), b"mine");

    let input = dir.path().join("in.csv");
    std::fs::write(&input, map_input(10)).unwrap();
    let output = dir.path().join("out.csv");
    let chunks = dir.path().join("out.csv.chunks");
    std::fs::create_dir(&chunks).unwrap();
    std::fs::write(chunks.join("precious.txt"), "mine").unwrap();
    let (input, output) = (input.to_str().unwrap(), output.to_str().unwrap());
    assert_fails_with(
        &slipmap(&["map", "--input", input, "--output", output, "--quiet"]),
        "is not a chunk directory of this kind of run",
    );
    assert_eq!(read(&chunks.join("precious.txt")), b"mine");
}

/// `rows` varied rows of `map` input.
fn map_input(rows: usize) -> String {
    let mut text = String::from("apex_height,apex_speed,touchdown_angle,stiffness,id\n");
    for i in 0..rows {
        let f = i as f64;
        text += &format!(
            "{},{},{},{},{i}\n",
            1.1 + (f * 0.37) % 0.4,
            (f * 1.3) % 8.0,
            (f * 0.077) % 0.6,
            125.0 + (f * 37.0) % 875.0
        );
    }
    text
}

#[test]
fn an_interrupted_map_resumes_to_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, map_input(1000)).unwrap();
    let run = |out: &Path, extra: &[&str]| {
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
        slipmap(&args)
    };
    let full = dir.path().join("full.csv");
    assert!(run(&full, &[]).status.success());
    let cut = dir.path().join("cut.csv");
    // The command line's default method, stopped after 4 chunks of 100 rows.
    let spec = MethodSpec::from_name("exact").unwrap();
    let map = spec.build().unwrap();
    let stopped = catch_unwind(AssertUnwindSafe(|| {
        let options = BatchOptions {
            chunk_rows: 100,
            on_malformed: OnMalformed::Fail,
            ..BatchOptions::default()
        };
        map_file(&*map, &spec, &input, &cut, options, false, &mut |rows| {
            if rows == 400 {
                panic!("stopped after 4 chunks");
            }
        })
    }));
    assert!(stopped.is_err(), "the run was not interrupted");
    assert!(!cut.exists(), "no output file until the run is complete");
    assert!(run(&cut, &["--resume"]).status.success());
    assert_eq!(read(&full), read(&cut));
    assert!(!dir.path().join("cut.csv.chunks").exists());
}
