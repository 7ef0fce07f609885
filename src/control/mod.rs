//! Controllers: the next touchdown from the apex, behind one small trait (SPEC §6.2).
//!
//! A [`Controller`] sees the apex the runner has reached, the body and the terrain, and
//! returns a [`Command`]: how to place the leg for the coming touchdown. The built-in ones are
//! a fixed angle ([`FixedAngle`]), swing-leg retraction ([`SwingLegRetraction`]), deadbeat
//! control on any stance map ([`Deadbeat`]) and deadbeat control of apex height and speed
//! through the touchdown angle and the stance's energy input ([`SpeedControl`]);
//! [`closed_loop::run_trial`] runs any of them against the exact plant over a terrain. Your own
//! controller is one `impl`:
//!
//! ```
//! use slipmap::control::{closed_loop::run_trial, Command, Controller, Situation};
//! use slipmap::terrain::{LegPlacement, Terrain, WorldApex};
//! use slipmap::stance::ExactStance;
//! use slipmap::{SlipError, SlipParams};
//!
//! /// Puts the leg further forward the faster the runner goes (a Raibert-like rule).
//! struct SpeedRule;
//!
//! impl Controller for SpeedRule {
//!     fn name(&self) -> &str { "speed-rule" }
//!     fn decide(&mut self, s: &Situation) -> Result<Command, SlipError> {
//!         Ok(Command::place(LegPlacement::Fixed(0.411 + 0.05 * (s.apex.speed - 5.0))))
//!     }
//! }
//!
//! let params = SlipParams::builder(20000.0).mass(80.0).leg_length(1.0).gravity(9.81).build()?;
//! let start = WorldApex { t: 0.0, x: 0.0, height: 1.0, speed: 5.0 };
//! let trial = run_trial(&ExactStance::default(), &mut SpeedRule, &params, &Terrain::flat(),
//!                       &start, 5, 1.0, false)?;
//! assert_eq!(trial.survived, 5);
//! # Ok::<(), SlipError>(())
//! ```

pub mod closed_loop;
pub mod deadbeat;
pub mod fixed;
pub mod retraction;
pub mod spec;
pub mod speed;

pub use deadbeat::{Deadbeat, DeadbeatOptions, Target};
pub use fixed::FixedAngle;
pub use retraction::SwingLegRetraction;
pub use spec::ControllerSpec;
pub use speed::{ApexTarget, SpeedControl, SpeedOptions, SpeedSchedule};

use crate::error::SlipError;
use crate::model::SlipParams;
use crate::terrain::{LegPlacement, Terrain, WorldApex};

/// What a controller knows when it decides: the apex just reached, the body, the terrain
/// (a controller may ignore it: a blind one) and the stride's index.
#[derive(Debug, Clone, Copy)]
pub struct Situation<'a> {
    /// The body's parameters (the plant's stiffness).
    pub params: &'a SlipParams,
    /// The apex reached, in world coordinates.
    pub apex: WorldApex,
    /// The ground ahead.
    pub terrain: &'a Terrain,
    /// Strides taken so far.
    pub stride: usize,
}

/// Whether a controller that aims at a target expects to reach it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Aim {
    /// The controller has no target (a fixed policy).
    None,
    /// Its model predicts the target is met; `predicted_miss` is the model's residual.
    Reached {
        /// Predicted next value minus the target.
        predicted_miss: f64,
    },
    /// No admissible command meets the target; this one comes closest by the model.
    Unreachable {
        /// Predicted next value minus the target.
        predicted_miss: f64,
    },
}

impl Aim {
    /// The aim's name in files: `none`, `reached` or `unreachable`.
    pub fn name(self) -> &'static str {
        match self {
            Aim::None => "none",
            Aim::Reached { .. } => "reached",
            Aim::Unreachable { .. } => "unreachable",
        }
    }

    /// The model's predicted miss, when the controller aims at a target.
    pub fn predicted_miss(self) -> Option<f64> {
        match self {
            Aim::None => None,
            Aim::Reached { predicted_miss } | Aim::Unreachable { predicted_miss } => {
                Some(predicted_miss)
            }
        }
    }
}

/// A controller's decision for one stride.
///
/// Built with [`Command::place`] (a passive leg) and [`Command::with_energy_input`];
/// `#[non_exhaustive]` so that further commands for the stance (a stiffness change) can be
/// added as fields whose default leaves the passive leg unchanged, without breaking existing
/// controllers.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub struct Command {
    /// How the leg is placed for the coming touchdown.
    pub leg: LegPlacement,
    /// Energy the leg actuator adds in the coming stance (J; negative removes it; 0, the
    /// passive leg, by default): the stride's [`SlipParams::energy_input`].
    pub energy_input: f64,
    /// What the controller expects of its target.
    pub aim: Aim,
    /// Stance-map evaluations the decision took (a machine-independent cost).
    pub model_evaluations: u32,
}

impl Command {
    /// Place the leg as `leg`, passive (no energy input), with no target and no model
    /// evaluations.
    pub fn place(leg: LegPlacement) -> Self {
        Command {
            leg,
            energy_input: 0.0,
            aim: Aim::None,
            model_evaluations: 0,
        }
    }

    /// The same command with the actuator adding `energy_input` (J) in the stance.
    pub fn with_energy_input(self, energy_input: f64) -> Self {
        Command {
            energy_input,
            ..self
        }
    }

    /// The same command reporting `aim` after `model_evaluations` evaluations.
    pub fn aiming(self, aim: Aim, model_evaluations: u32) -> Self {
        Command {
            aim,
            model_evaluations,
            ..self
        }
    }
}

/// Decides the next touchdown from the apex state and what is known of the terrain.
///
/// `decide` is called once per stride, at the apex; `&mut self` lets a controller keep
/// state between strides (the deadbeat controller starts each search from its previous
/// angle). A fresh controller is built for every trial.
pub trait Controller: Send {
    /// Short name, as used in output files.
    fn name(&self) -> &str;

    /// The command for the stride starting at `situation.apex`.
    fn decide(&mut self, situation: &Situation) -> Result<Command, SlipError>;
}
