//! Studies: the paper's accuracy study (Section IV: grid, simulation, statistics, outputs), and the
//! gaits and viability studies of the apex map.

mod chunks;
pub mod config;
pub mod example;
pub mod figures;
pub mod gaits;
pub mod grid;
pub mod output;
pub mod reproduce;
pub mod stats;
pub mod study;
pub mod viability;
