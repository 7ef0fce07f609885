//! slipmap's integration tests, one test binary for all (one link instead of one per file, which
//! dominated the build of `cargo test`). Each file beside this one is a module: the library's
//! methods against their references, the command line, the studies and the explorer's API.
//! Run one file's tests with `cargo test --release --test integration cli::`.

mod common;
mod http_client;
#[macro_use] // `stance_suite!`, one module per map in stance_suite.rs
mod suite;

mod approx_maps;
mod cli;
mod damped_map;
mod damping;
mod exact;
mod gaits;
mod golden;
mod gravity_averaged;
mod neutral;
mod resume;
mod robustness;
mod serve;
mod simulate_output;
mod speed_control;
mod stance_suite;
mod studies_cli;
mod study;
mod terrain;
mod validation;

/// A file added to `tests/` but not declared above would never be compiled (the package turns
/// off Cargo's discovery of test files): each must be a module of this binary.
#[test]
fn every_test_file_is_a_module_of_this_binary() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let declared = include_str!("main.rs");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let module = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let is_module =
            path.extension().is_some_and(|e| e == "rs") || path.join("mod.rs").is_file();
        if !is_module || module == "main" {
            continue;
        }
        assert!(
            declared
                .lines()
                .any(|l| l.trim() == format!("mod {module};")),
            "tests/{module} is not declared as `mod {module};` in tests/main.rs"
        );
    }
}
