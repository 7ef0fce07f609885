#![doc = include_str!("../docs/crate.md")]
#![warn(missing_docs)]

pub mod apex_map;
pub mod error;
pub mod flight;
pub mod math;
pub mod model;
pub mod ode;
pub mod stance;

pub use error::SlipError;
pub use model::{ApexState, CartesianState, Outcome, PolarState, SlipParams};
