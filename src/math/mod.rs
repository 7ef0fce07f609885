//! Numerical building blocks shared by the stance maps.
//!
//! - [`quartic`]: real roots of polynomials of degree ≤ 4 in closed form (Ferrari, Cardano),
//!   used for the bottom leg length of the Schwind–Koditschek map.

pub mod quartic;

pub use quartic::{quartic_real_roots, RealRoots};
