//! Numerical building blocks with no physics in them.
//!
//! - [`brent`]: bracketed root finding (events, neutral angles).
//! - [`quartic`]: real roots of polynomials of degree ≤ 4 in closed form (Ferrari, Cardano),
//!   used for the bottom leg length of the Schwind–Koditschek map.

pub mod brent;
mod error;
mod float_bits;
pub mod quartic;
mod trig;

pub use error::MathError;
pub use quartic::{quartic_real_roots, RealRoots};
pub(crate) use trig::sin_cos;
