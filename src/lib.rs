#![doc = include_str!("../docs/crate.md")]
#![warn(missing_docs)]

pub mod analysis;
pub mod apex_map;
pub mod control;
pub mod error;
pub mod experiments;
pub mod flight;
pub mod io;
pub mod math;
pub mod model;
mod names;
pub mod neutral;
pub mod ode;
pub mod simulate;
pub mod stance;
pub mod terrain;

pub use error::SlipError;
pub use model::{ApexState, CartesianState, LiftoffRule, Outcome, PolarState, SlipParams};

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
