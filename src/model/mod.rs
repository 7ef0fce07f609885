//! The SLIP model: parameters, states and the outcome of a step, in the conventions of
//! SPEC §1.
//!
//! ```text
//!   y
//!   ^     hip (point mass m)
//!   |      o
//!   |      :\
//!   |      : \  leg: length r, rest length l0
//!   |      :θ \
//!   |      :   \
//!   +------:----*------> x   (running direction)
//!   ground      toe          θ > 0: toe ahead of the hip
//! ```
//!
//! The body relative to the toe is `(−r sin θ, r cos θ)`; `p_θ = m r² θ̇` is the angular
//! momentum about the toe, negative while running forward. A symmetric stance has
//! `θ_lo = −θ_td`.

mod outcome;
mod params;
mod state;

pub use outcome::Outcome;
pub(crate) use params::{is_rest_length, is_zero};
pub use params::{LiftoffRule, Losses, SlipParams, SlipParamsBuilder};
pub use state::{ApexState, CartesianState, PolarState};
