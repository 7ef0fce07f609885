//! Swing-leg retraction (Seyfarth, Geyer & Herr, "Swing-leg retraction: a simple control
//! model for stable running", J. Exp. Biol. 206, 2547–2555, 2003): during flight the leg
//! rotates backwards at a constant rate, $\theta(t) = \theta_a - \omega t$ after the apex, so
//! that a later touchdown (on lower ground, or after a higher apex) happens with a steeper
//! leg. Blind to the terrain; the touchdown angle is where the retracting toe meets the
//! ground ([`crate::terrain::stride::landing`]).

use super::{Command, Controller, Situation};
use crate::error::{finite, SlipError};
use crate::flight::check_touchdown_angle;
use crate::terrain::LegPlacement;

/// Retracts the leg at a constant rate from a fixed angle at the apex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingLegRetraction {
    angle_at_apex: f64,
    rate: f64,
}

impl SwingLegRetraction {
    /// Leg angle `angle_at_apex` (rad) at every apex, retracting at `rate` (rad/s, ≥ 0).
    pub fn new(angle_at_apex: f64, rate: f64) -> Result<Self, SlipError> {
        check_touchdown_angle(angle_at_apex)?;
        if finite("retraction_rate", rate)? < 0.0 {
            return Err(SlipError::invalid(
                "retraction_rate",
                rate,
                "must not be negative (a positive rate moves the toe backwards)",
            ));
        }
        Ok(SwingLegRetraction {
            angle_at_apex,
            rate,
        })
    }

    /// The policy whose leg is at `touchdown_angle` `fall_time` seconds after the apex
    /// (`θ_a = θ_td + ω t_f`): with the flat-ground fall time of that angle, it touches down
    /// at that angle on flat ground.
    pub fn through(touchdown_angle: f64, fall_time: f64, rate: f64) -> Result<Self, SlipError> {
        SwingLegRetraction::new(touchdown_angle + rate * fall_time, rate)
    }

    /// The leg angle at the apex (rad).
    pub fn angle_at_apex(&self) -> f64 {
        self.angle_at_apex
    }

    /// The retraction rate (rad/s).
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

impl Controller for SwingLegRetraction {
    fn name(&self) -> &str {
        "retraction"
    }

    fn decide(&mut self, _: &Situation) -> Result<Command, SlipError> {
        Ok(Command::place(LegPlacement::Retracting {
            angle_at_apex: self.angle_at_apex,
            rate: self.rate,
        }))
    }
}
