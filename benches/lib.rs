//! The criterion benchmarks of slipmap, `maps.rs`, `control.rs` and `exact_stance.rs` beside
//! this file; the package has no library code of its own (Cargo asks every package for a
//! library or binary target).
