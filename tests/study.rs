//! The accuracy study: statistics recomputed independently from `conditions.csv`, and results
//! that do not depend on the number of threads.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const STUDY: &str = "[grid]
apex_height = { min = 1.1, max = 1.5, count = 3 }
apex_speed = { min = 0.0, max = 8.0, count = 9 }
stiffness = { min = 125.0, max = 1000.0, count = 4 }
relative_angle = { min = -0.4, max = 0.4, count = 9 }
";

fn reproduce(dir: &Path, threads: &str) {
    let config = dir.join("study.toml");
    std::fs::write(&config, STUDY).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_slipmap"))
        .args(["--threads", threads, "reproduce", "--quiet", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn conditions_are_bit_identical_for_one_and_two_threads() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    reproduce(a.path(), "1");
    reproduce(b.path(), "2");
    let read = |d: &Path| std::fs::read(d.join("out/conditions.csv")).unwrap();
    assert_eq!(read(a.path()), read(b.path()));
}

/// Mean, population std and max, written out here rather than taken from the library.
fn stats(v: &[f64]) -> (f64, f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n).sqrt();
    (mean, std, v.iter().cloned().fold(f64::MIN, f64::max))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn summary_json_agrees_with_conditions_csv() {
    let dir = tempfile::tempdir().unwrap();
    reproduce(dir.path(), "2");
    let out = dir.path().join("out");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let mut reader = csv::Reader::from_path(out.join("conditions.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(summary["total"], rows.len());
    let valid: Vec<&csv::StringRecord> =
        rows.iter().filter(|r| &r[col("valid")] == "true").collect();
    assert_eq!(summary["valid"], valid.len());
    let mut reasons = BTreeMap::new();
    for r in rows.iter().filter(|r| &r[col("valid")] == "false") {
        *reasons
            .entry(r[col("invalid_reason")].to_string())
            .or_insert(0usize) += 1;
    }
    assert_eq!(
        serde_json::to_value(&reasons).unwrap(),
        summary["invalid_reasons"]
    );
    let methods: Vec<String> = summary["method_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap().to_string())
        .collect();
    let defaults: Vec<String> = slipmap::experiments::config::default_methods()
        .into_iter()
        .map(|m| m.name)
        .collect();
    assert_eq!(methods, defaults, "the default study's methods");
    for m in &methods {
        let errors = |what: &str, subset: &[&csv::StringRecord]| -> Vec<f64> {
            subset
                .iter()
                .filter_map(|r| r[col(&format!("{m}_{what}"))].parse::<f64>().ok())
                .collect()
        };
        let ap = errors("pe_ap", &valid);
        let s = &summary["methods"][m];
        assert_eq!(s["failures"], valid.len() - ap.len(), "{m}");
        let (mean, std, max) = stats(&ap);
        assert!(
            close(s["pe_ap"]["mean"].as_f64().unwrap(), mean),
            "{m} mean"
        );
        assert!(close(s["pe_ap"]["std"].as_f64().unwrap(), std), "{m} std");
        assert_eq!(s["pe_ap"]["max"].as_f64().unwrap(), max, "{m} max");
        let (mean, ..) = stats(&errors("pe_lov", &valid));
        assert!(
            close(s["pe_lov"]["mean"].as_f64().unwrap(), mean),
            "{m} lov mean"
        );
        // The per-angle bins partition the valid conditions.
        for bin in summary["by_relative_angle"].as_array().unwrap() {
            let angle = bin["relative_angle"].as_f64().unwrap();
            let subset: Vec<&csv::StringRecord> = valid
                .iter()
                .copied()
                .filter(|r| r[col("relative_angle")].parse::<f64>().unwrap() == angle)
                .collect();
            assert_eq!(bin["count"], subset.len());
            let ap = errors("pe_ap", &subset);
            match bin[m]["pe_ap_mean"].as_f64() {
                Some(v) => assert!(close(v, stats(&ap).0), "{m} at {angle}"),
                None => assert!(ap.is_empty()),
            }
        }
    }
    // Every output file is there.
    for f in ["conditions.csv", "summary.json", "report.md", "study.toml"] {
        assert!(out.join(f).exists(), "{f}");
    }
}
