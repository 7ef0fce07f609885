//! The paper's accuracy study (Section IV): grid, simulation, statistics and outputs; and
//! the closed-loop terrain experiment ([`terrain`]).

pub mod config;
pub mod example;
#[cfg(feature = "figures")]
pub mod figures;
pub mod grid;
pub mod output;
pub mod reproduce;
pub mod stats;
pub mod study;
pub mod terrain;
