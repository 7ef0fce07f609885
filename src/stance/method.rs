//! Stance maps chosen by name, with their options: the registry behind `--method` and the
//! study's `[[methods]]` tables.

use serde::{Deserialize, Serialize};

use super::exact::{ExactStance, DEFAULT_TOLERANCE};
use super::StanceMap;
use crate::error::SlipError;

fn default_tolerance() -> f64 {
    DEFAULT_TOLERANCE
}

/// A stance map and its options, as named on the command line (`--method`) and in study
/// files (`method = "…"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "method",
    rename_all = "kebab-case",
    rename_all_fields = "kebab-case"
)]
pub enum MethodSpec {
    /// The exact stance ([`ExactStance`]).
    Exact {
        /// Integration tolerance.
        #[serde(default = "default_tolerance")]
        tolerance: f64,
    },
}

impl MethodSpec {
    /// The names accepted by [`MethodSpec::from_name`].
    pub const NAMES: [&'static str; 1] = ["exact"];

    /// The method `name` with default options.
    pub fn from_name(name: &str) -> Result<Self, SlipError> {
        match name {
            "exact" => Ok(MethodSpec::Exact {
                tolerance: DEFAULT_TOLERANCE,
            }),
            _ => Err(SlipError::InvalidOption {
                name: "method",
                value: name.to_string(),
                rule: format!("must be one of {}", Self::NAMES.join(", ")),
            }),
        }
    }

    /// Builds the map, validating the options.
    pub fn build(&self) -> Result<Box<dyn StanceMap>, SlipError> {
        Ok(match self {
            MethodSpec::Exact { tolerance } => Box::new(ExactStance::new(*tolerance)?),
        })
    }
}
