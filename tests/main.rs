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
