//! Studies: the paper's accuracy study (Section IV: grid, simulation, statistics, outputs), the
//! gaits and viability studies of the apex map, and the closed-loop runs: the terrain
//! experiment ([`terrain`]) and speed control with energy regulation ([`speed_control`]).

pub mod body;
mod chunks;
pub mod config;
pub mod example;
#[cfg(feature = "figures")]
pub mod figures;
pub mod gaits;
pub mod grid;
pub mod output;
pub mod reproduce;
pub mod speed_control;
pub mod stats;
pub mod study;
pub mod terrain;
pub mod viability;
