//! The `[body]` section of the gaits, viability, terrain and speed-control configurations: one
//! set of keys, of which each experiment takes what it models.
//!
//! ```toml
//! [body]
//! mass = 80.0
//! leg_length = 1.0
//! stiffness = 20000.0       # terrain and speed control (the gaits and viability grids set it)
//! gravity = 9.81
//! # damping = 0.0           # the leg's losses (SPEC §7), speed control only: c (N·s/m)
//! # damping_ratio = 0.1     # or ζ = c / (2 sqrt(k m)),
//! # liftoff = "rest-length" # and when the stance ends ("zero-force")
//! ```

use serde::{Deserialize, Serialize};

use super::config::body_keys;
use super::config::{checked_option, losses_of_flat_keys};
use crate::error::{positive, SlipError};
use crate::model::{is_rest_length, is_zero};
use crate::model::{LiftoffRule, SlipParams};

checked_option!(stiffness, |v| positive("body.stiffness", v));
losses_of_flat_keys!(Body);

/// The runner's body and its leg: every value is checked as it is read, and reported with
/// its line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// `m` (kg).
    #[serde(deserialize_with = "body_keys::mass")]
    pub mass: f64,
    /// `l0` (m).
    #[serde(deserialize_with = "body_keys::leg_length")]
    pub leg_length: f64,
    /// `k` (N/m), where the experiment does not set it itself.
    #[serde(
        default,
        deserialize_with = "stiffness",
        skip_serializing_if = "Option::is_none"
    )]
    pub stiffness: Option<f64>,
    /// `g` (m/s²).
    #[serde(deserialize_with = "body_keys::gravity")]
    pub gravity: f64,
    /// Leg damping `c` (N·s/m), if given.
    #[serde(
        default,
        deserialize_with = "body_keys::damping",
        skip_serializing_if = "Option::is_none"
    )]
    pub damping: Option<f64>,
    /// Leg damping as the ratio `ζ = c / (2 sqrt(k m))`, if given instead of `damping`.
    #[serde(
        default,
        deserialize_with = "body_keys::damping_ratio",
        skip_serializing_if = "Option::is_none"
    )]
    pub damping_ratio: Option<f64>,
    /// Energy input per stance `ΔE` (J).
    #[serde(
        default,
        deserialize_with = "body_keys::energy_input",
        skip_serializing_if = "is_zero"
    )]
    pub energy_input: f64,
    /// When the stance ends.
    #[serde(default, skip_serializing_if = "is_rest_length")]
    pub liftoff: LiftoffRule,
}

/// What an experiment takes from `[body]` besides `m`, `l0` and `g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BodyKeys {
    /// The leg stiffness is set by the experiment's grid; the leg is lossless (the studies
    /// at fixed energy).
    Lossless,
    /// The leg stiffness is the body's; the leg is lossless.
    LosslessWithStiffness,
    /// The leg stiffness and its damping and liftoff rule are the body's; the energy input
    /// is the controller's command.
    Damped,
}

impl Body {
    /// Seyfarth et al.'s runner (and vibly's): 80 kg, 1 m leg, g = 9.81 m/s², a lossless
    /// leg of no stiffness of its own.
    pub const RUNNER: Body = Body {
        mass: 80.0,
        leg_length: 1.0,
        stiffness: None,
        gravity: 9.81,
        damping: None,
        damping_ratio: None,
        energy_input: 0.0,
        liftoff: LiftoffRule::RestLength,
    };

    /// The parameters with leg stiffness `stiffness`, validated.
    pub fn params_with(&self, stiffness: f64) -> Result<SlipParams, SlipError> {
        self.losses()
            .apply(
                SlipParams::builder(stiffness)
                    .mass(self.mass)
                    .leg_length(self.leg_length)
                    .gravity(self.gravity),
            )?
            .build()
    }

    /// The parameters with the body's own leg stiffness, validated.
    pub fn params(&self) -> Result<SlipParams, SlipError> {
        let stiffness = self.stiffness.ok_or(SlipError::InvalidOption {
            name: "body.stiffness",
            value: String::new(),
            rule: "must be given in [body]".into(),
        })?;
        self.params_with(stiffness)
    }

    /// Refuses a key the experiment sets itself or does not model.
    pub(crate) fn check_keys(&self, keys: BodyKeys) -> Result<(), SlipError> {
        let refused = |name, value, rule: &str| Err(SlipError::invalid(name, value, rule));
        if let (BodyKeys::Lossless, Some(k)) = (keys, self.stiffness) {
            return refused("body.stiffness", k, "is set by the experiment's grid");
        }
        let lossless = "the experiment runs a lossless leg";
        if keys != BodyKeys::Damped {
            if let Some(c) = self.damping {
                return refused("body.damping", c, lossless);
            }
            if let Some(zeta) = self.damping_ratio {
                return refused("body.damping_ratio", zeta, lossless);
            }
        }
        if self.energy_input != 0.0 {
            let rule = match keys {
                BodyKeys::Damped => "the controller commands the energy input",
                _ => lossless,
            };
            return refused("body.energy_input", self.energy_input, rule);
        }
        Ok(())
    }
}

/// A `deserialize_with` function of `[body]` for an experiment that takes `$keys`, so that a
/// refused key is reported at the section's line.
macro_rules! body_with {
    ($fn_name:ident, $keys:expr) => {
        pub(crate) fn $fn_name<'de, D: serde::Deserializer<'de>>(
            deserializer: D,
        ) -> Result<Body, D::Error> {
            let body = Body::deserialize(deserializer)?;
            if $keys != BodyKeys::Lossless && body.stiffness.is_none() {
                return Err(serde::de::Error::missing_field("stiffness"));
            }
            body.check_keys($keys).map_err(serde::de::Error::custom)?;
            Ok(body)
        }
    };
}
body_with!(lossless_body, BodyKeys::Lossless);
body_with!(
    lossless_body_with_stiffness,
    BodyKeys::LosslessWithStiffness
);
body_with!(damped_body, BodyKeys::Damped);

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(keys: BodyKeys, text: &str) -> Result<Body, SlipError> {
        let body: Body = super::super::config::parse_toml(text)?;
        body.check_keys(keys)?;
        body.params_with(body.stiffness.unwrap_or(2e4))?;
        Ok(body)
    }

    #[test]
    fn each_experiment_takes_its_keys() {
        let head = "mass = 80.0\nleg_length = 1.0\ngravity = 9.81\n";
        let body = parse(BodyKeys::Lossless, head).unwrap();
        assert_eq!(body, Body::RUNNER);
        assert_eq!(body.params_with(2e4).unwrap().stiffness(), 2e4);
        let with_k = format!("{head}stiffness = 2e4\n");
        assert_eq!(
            parse(BodyKeys::LosslessWithStiffness, &with_k)
                .unwrap()
                .params()
                .unwrap(),
            SlipParams::builder(2e4)
                .mass(80.0)
                .gravity(9.81)
                .build()
                .unwrap()
        );
        let damped = format!("{with_k}damping_ratio = 0.1\nliftoff = \"zero-force\"\n");
        let p = parse(BodyKeys::Damped, &damped).unwrap().params().unwrap();
        assert_eq!(p.liftoff(), LiftoffRule::ZeroForce);
        assert!((p.damping_ratio() - 0.1).abs() < 1e-15);
        for (keys, text, wanted) in [
            (
                BodyKeys::Lossless,
                with_k.as_str(),
                "invalid body.stiffness = 20000",
            ),
            (
                BodyKeys::LosslessWithStiffness,
                damped.as_str(),
                "invalid body.damping_ratio = 0.1",
            ),
            (
                BodyKeys::Damped,
                &format!("{with_k}energy_input = 1.0\n"),
                "the controller commands the energy input",
            ),
            (
                BodyKeys::Damped,
                &format!("{with_k}damping = 1.0\ndamping_ratio = 0.1\n"),
                "not both",
            ),
        ] {
            let e = parse(keys, text).unwrap_err().to_string();
            assert!(e.contains(wanted), "{text:?}: {e}");
        }
    }
}
