//! Stance maps chosen by name, with their options: the registry behind `--method` and the
//! study's `[[methods]]` tables.

use serde::{Deserialize, Serialize};

use super::exact::{ExactStance, DEFAULT_TOLERANCE};
use super::gravity_averaged::{GravityAveraged, GravityAveragedOptions};
use super::{Damped, DampedOptions, Geyer, GravityCorrected, Schwind, SchwindOptions, StanceMap};
use crate::error::SlipError;

fn default_tolerance() -> f64 {
    DEFAULT_TOLERANCE
}

/// A stance map and its options, as named on the command line (`--method`) and in study
/// files (`method = "…"`, options beside it):
///
/// | `method` | map | options |
/// |---|---|---|
/// | `exact` | [`ExactStance`] | `tolerance` (1e-12) |
/// | `geyer` | [`Geyer`] | – |
/// | `gravity-corrected` | [`GravityCorrected`] | – |
/// | `schwind` | [`Schwind`] | `iterations` (10), `bottom` (`quartic` or `geyer`), `mean-point` (`printed` or `turning-point`) |
/// | `gravity-averaged` | [`GravityAveraged`] | `passes` (1), `momentum-passes` (1), `torque`, `trajectory-momentum`, `angle-momentum`, `angle-rate`, `radial-gravity`, `radial-linearisation`, `liftoff-rate` (see [`GravityAveragedOptions`]) |
/// | `damped` | [`Damped`] | `passes` (2) |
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
    /// Geyer, Seyfarth & Blickhan 2005 ([`Geyer`]).
    Geyer,
    /// The paper's gravity correction ([`GravityCorrected`]).
    GravityCorrected,
    /// Schwind & Koditschek 2000 ([`Schwind`]).
    Schwind(SchwindOptions),
    /// The gravity-averaged map ([`GravityAveraged`]).
    GravityAveraged(GravityAveragedOptions),
    /// The damped map ([`Damped`]).
    Damped(DampedOptions),
}

impl MethodSpec {
    /// The names accepted by [`MethodSpec::from_name`].
    pub const NAMES: [&'static str; 6] = [
        "exact",
        "geyer",
        "gravity-corrected",
        "schwind",
        "gravity-averaged",
        "damped",
    ];

    /// The method `name` with default options.
    pub fn from_name(name: &str) -> Result<Self, SlipError> {
        match name {
            "exact" => Ok(MethodSpec::Exact {
                tolerance: DEFAULT_TOLERANCE,
            }),
            "geyer" => Ok(MethodSpec::Geyer),
            "gravity-corrected" => Ok(MethodSpec::GravityCorrected),
            "schwind" => Ok(MethodSpec::Schwind(SchwindOptions::default())),
            "gravity-averaged" => Ok(MethodSpec::GravityAveraged(
                GravityAveragedOptions::default(),
            )),
            "damped" => Ok(MethodSpec::Damped(DampedOptions::default())),
            _ => Err(SlipError::InvalidOption {
                name: "method",
                value: name.to_string(),
                rule: format!("must be one of {}", Self::NAMES.join(", ")),
            }),
        }
    }

    /// The method's name, one of [`MethodSpec::NAMES`].
    pub fn name(&self) -> &'static str {
        match self {
            MethodSpec::Exact { .. } => "exact",
            MethodSpec::Geyer => "geyer",
            MethodSpec::GravityCorrected => "gravity-corrected",
            MethodSpec::Schwind(_) => "schwind",
            MethodSpec::GravityAveraged(_) => "gravity-averaged",
            MethodSpec::Damped(_) => "damped",
        }
    }

    /// Builds the map, validating the options.
    pub fn build(&self) -> Result<Box<dyn StanceMap>, SlipError> {
        Ok(match self {
            MethodSpec::Exact { tolerance } => Box::new(ExactStance::new(*tolerance)?),
            MethodSpec::Geyer => Box::new(Geyer::new()),
            MethodSpec::GravityCorrected => Box::new(GravityCorrected::new()),
            MethodSpec::Schwind(options) => Box::new(Schwind::new(*options)?),
            MethodSpec::GravityAveraged(options) => Box::new(GravityAveraged::new(*options)?),
            MethodSpec::Damped(options) => Box::new(Damped::new(*options)?),
        })
    }
}

/// Checks a count option (passes, iterations) against its range `least..=most`.
pub(super) fn check_count(
    name: &'static str,
    value: usize,
    least: usize,
    most: usize,
) -> Result<(), SlipError> {
    if (least..=most).contains(&value) {
        return Ok(());
    }
    Err(SlipError::InvalidOption {
        name,
        value: value.to_string(),
        rule: format!("must be {least} to {most}"),
    })
}

/// The name of a map with options: `base`, then `-` and the tag of each option that is not
/// at its default (`None` for one that is), in order, so that each variant has its own name
/// in output files.
pub(super) fn variant_name(base: &str, tags: impl IntoIterator<Item = Option<String>>) -> String {
    let mut name = base.to_string();
    for tag in tags.into_iter().flatten() {
        name.push('-');
        name += &tag;
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_builds_and_unknown_names_are_refused() {
        for name in MethodSpec::NAMES {
            let spec = MethodSpec::from_name(name).unwrap();
            assert_eq!(spec.name(), name);
            assert_eq!(spec.build().unwrap().name(), name);
        }
        let e = MethodSpec::from_name("rk4").unwrap_err().to_string();
        assert!(
            e.contains("\"rk4\"") && e.contains("gravity-corrected"),
            "{e}"
        );
    }

    /// The message of the error building `spec` gives.
    fn build_error(spec: MethodSpec) -> String {
        spec.build().err().expect("an invalid option").to_string()
    }

    #[test]
    fn specs_read_from_study_tables() {
        let spec: MethodSpec = serde_json::from_str(
            r#"{"method": "schwind", "mean-point": "turning-point", "iterations": 3}"#,
        )
        .unwrap();
        let MethodSpec::Schwind(o) = spec else {
            panic!("{spec:?}")
        };
        assert_eq!((o.iterations, o.mean_point.as_str()), (3, "turning-point"));
        let spec: MethodSpec = serde_json::from_str(
            r#"{"method": "gravity-averaged", "passes": 1, "radial-linearisation": "secant"}"#,
        )
        .unwrap();
        let MethodSpec::GravityAveraged(o) = spec else {
            panic!("{spec:?}")
        };
        assert_eq!((o.passes, o.radial_linearisation.as_str()), (1, "secant"));
        assert_eq!(o.torque, GravityAveragedOptions::default().torque);
        assert!(serde_json::from_str::<MethodSpec>(
            r#"{"method": "gravity-averaged", "torque": "gauss"}"#
        )
        .is_err());
        let e = build_error(MethodSpec::GravityAveraged(GravityAveragedOptions {
            passes: 9,
            ..Default::default()
        }));
        assert!(e.contains("passes"), "{e}");
        let spec: MethodSpec = serde_json::from_str(r#"{"method": "gravity-corrected"}"#).unwrap();
        assert_eq!(spec, MethodSpec::GravityCorrected);
        assert!(
            serde_json::from_str::<MethodSpec>(r#"{"method": "schwind", "iteration": 3}"#).is_err()
        );
        let e = build_error(MethodSpec::Schwind(SchwindOptions {
            iterations: 0,
            ..Default::default()
        }));
        assert!(e.contains("iterations = 0"), "{e}");
    }
}
