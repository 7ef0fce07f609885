//! The fixed-angle policy: the same touchdown angle every stride, blind to the terrain.

use super::{Command, Controller, Situation};
use crate::error::SlipError;
use crate::flight::check_touchdown_angle;
use crate::terrain::LegPlacement;

/// Touches down at the same angle every stride.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedAngle {
    angle: f64,
}

impl FixedAngle {
    /// The policy with touchdown angle `angle` (rad, in `(−π/2, π/2)`).
    pub fn new(angle: f64) -> Result<Self, SlipError> {
        Ok(FixedAngle {
            angle: check_touchdown_angle(angle)?,
        })
    }

    /// Its touchdown angle (rad).
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

impl Controller for FixedAngle {
    fn name(&self) -> &str {
        "fixed-angle"
    }

    fn decide(&mut self, _: &Situation) -> Result<Command, SlipError> {
        Ok(Command::place(LegPlacement::Fixed(self.angle)))
    }
}
