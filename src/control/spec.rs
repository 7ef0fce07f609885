//! Controllers chosen by name, with their options: the `[[controllers]]` tables of a terrain
//! experiment.

use serde::{Deserialize, Serialize};

use super::{Controller, Deadbeat, DeadbeatOptions, FixedAngle, SwingLegRetraction, Target};
use crate::error::SlipError;
use crate::flight::apex_to_touchdown;
use crate::model::{ApexState, SlipParams};
use crate::neutral::{neutral_angle, Neutral};
use crate::stance::{ExactStance, MethodSpec};

fn default_rate() -> f64 {
    1.0
}

/// A controller and its options:
///
/// | `controller` | controller | options |
/// |---|---|---|
/// | `fixed-angle` | [`FixedAngle`] | `angle` (rad; default: the neutral angle of the start apex) |
/// | `retraction` | [`SwingLegRetraction`] | `rate` (rad/s, 1), `angle` (rad: the angle reached at the flat-ground touchdown from the start apex; default the neutral angle) |
/// | `deadbeat` | [`Deadbeat`] | `model` (a stance map table, e.g. `{ method = "geyer" }`), `options` ([`DeadbeatOptions`]) |
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "controller",
    rename_all = "kebab-case",
    rename_all_fields = "kebab-case",
    deny_unknown_fields
)]
pub enum ControllerSpec {
    /// [`FixedAngle`].
    FixedAngle {
        /// The key in output files; default: the kind (with the model for deadbeat).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Touchdown angle (rad); `None`: the neutral angle.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle: Option<f64>,
    },
    /// [`SwingLegRetraction`].
    Retraction {
        /// The key in output files; default: the kind (with the model for deadbeat).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// The angle at the flat-ground touchdown from the start apex (rad); `None`: neutral.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        angle: Option<f64>,
        /// Retraction rate (rad/s).
        #[serde(default = "default_rate")]
        rate: f64,
    },
    /// [`Deadbeat`].
    Deadbeat {
        /// The key in output files; default: the kind (with the model for deadbeat).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// The controller's stance map.
        model: MethodSpec,
        /// Search settings.
        #[serde(default)]
        options: DeadbeatOptions,
    },
}

/// The start of a run that the controllers' defaults refer to: the true neutral touchdown
/// angle of the start apex (SPEC §4) and the flat-ground fall time to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Nominal {
    /// Neutral touchdown angle (rad).
    pub angle: f64,
    /// Fall time from the start apex to touchdown at that angle on flat ground (s).
    pub fall_time: f64,
}

impl Nominal {
    /// The nominal gait of `params` from the apex `start` (height above the ground).
    pub fn of(params: &SlipParams, start: &ApexState) -> Result<Self, SlipError> {
        match neutral_angle(&ExactStance::default(), params, start)? {
            Neutral::Angle(angle) => Ok(Nominal {
                angle,
                fall_time: apex_to_touchdown(params, start, angle)?.fall_time,
            }),
            Neutral::None(why) => Err(SlipError::InvalidOption {
                name: "start",
                value: format!("apex {} m at {} m/s", start.height(), start.speed()),
                rule: format!(
                    "needs a neutral touchdown angle for the controllers' defaults: {why}"
                ),
            }),
        }
    }
}

impl ControllerSpec {
    /// The name of the controller's kind, as in files.
    pub fn kind(&self) -> &'static str {
        match self {
            ControllerSpec::FixedAngle { .. } => "fixed-angle",
            ControllerSpec::Retraction { .. } => "retraction",
            ControllerSpec::Deadbeat { .. } => "deadbeat",
        }
    }

    /// The key in output files: the `name` given, or the kind (`deadbeat-<model>` for
    /// deadbeat).
    pub fn key(&self) -> String {
        let given = match self {
            ControllerSpec::FixedAngle { name, .. }
            | ControllerSpec::Retraction { name, .. }
            | ControllerSpec::Deadbeat { name, .. } => name,
        };
        match (given, self) {
            (Some(n), _) => n.clone(),
            (None, ControllerSpec::Deadbeat { model, .. }) => {
                format!("deadbeat-{}", model.name())
            }
            (None, _) => self.kind().to_string(),
        }
    }

    /// The model map's name (`-` for controllers without one).
    pub fn model_name(&self) -> &'static str {
        match self {
            ControllerSpec::Deadbeat { model, .. } => model.name(),
            _ => "-",
        }
    }

    /// A fresh controller aiming at `target`, with defaults from `nominal`.
    pub fn build(
        &self,
        nominal: &Nominal,
        target: Target,
    ) -> Result<Box<dyn Controller>, SlipError> {
        Ok(match self {
            ControllerSpec::FixedAngle { angle, .. } => {
                Box::new(FixedAngle::new(angle.unwrap_or(nominal.angle))?)
            }
            ControllerSpec::Retraction { angle, rate, .. } => {
                Box::new(SwingLegRetraction::through(
                    angle.unwrap_or(nominal.angle),
                    nominal.fall_time,
                    *rate,
                )?)
            }
            ControllerSpec::Deadbeat { model, options, .. } => Box::new(Deadbeat::new(
                model.build()?,
                target,
                nominal.angle,
                *options,
            )?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_read_from_tables_and_refuse_unknown_keys() {
        let spec: ControllerSpec =
            toml::from_str("controller = \"deadbeat\"\nmodel = { method = \"geyer\" }\n").unwrap();
        assert_eq!(spec.kind(), "deadbeat");
        assert_eq!(spec.model_name(), "geyer");
        assert_eq!(spec.key(), "deadbeat-geyer");
        let spec: ControllerSpec = toml::from_str("controller = \"retraction\"\n").unwrap();
        assert_eq!(
            spec,
            ControllerSpec::Retraction {
                name: None,
                angle: None,
                rate: 1.0
            }
        );
        assert_eq!(spec.key(), "retraction");
        assert!(
            toml::from_str::<ControllerSpec>("controller = \"fixed-angle\"\nrate = 1\n").is_err()
        );
        assert!(toml::from_str::<ControllerSpec>("controller = \"pid\"\n").is_err());
    }
}
