//! Study configuration: the built-in default (the paper's study as reconstructed in SPEC §4)
//! or a TOML file.
//!
//! ```toml
//! [grid]
//! apex_height    = { min = 1.1,   max = 1.5,  count = 5 }
//! apex_speed     = { min = 0.0,   max = 8.0,  count = 17 }
//! stiffness      = { min = 125.0, max = 1000.0, count = 15 }
//! relative_angle = { min = -0.4,  max = 0.4,  count = 20 }
//!
//! [parameters]            # m, l0, g and the truth's integration tolerance
//! mass = 1.0
//! leg_length = 1.0
//! gravity = 9.81
//! truth_tolerance = 1e-12
//!
//! [validity]              # paper Sec. IV-A
//! max_compression = 0.25  # of l0
//! min_next_apex = 1.0     # in l0
//!
//! [example]               # the stride drawn in stride_example
//! apex_height = 1.2
//! apex_speed = 4.0
//! stiffness = 500.0
//! relative_angle = 0.2
//!
//! [[methods]]
//! name = "geyer"          # the key in every output
//! method = "geyer"        # see slipmap::stance::MethodSpec
//! ```
//! Every section is optional and defaults to the paper's study.

use serde::{Deserialize, Serialize};

use super::example::ExampleCondition;
use super::grid::Grid;
use super::study::{NamedMap, Study, Validity};
use crate::error::{positive, SlipError};
use crate::stance::exact::DEFAULT_TOLERANCE;
use crate::stance::{ExactStance, GravityAveragedOptions, MeanPoint, MethodSpec, SchwindOptions};

/// Physical parameters shared by every condition, and the truth's tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyParameters {
    /// `m` (kg).
    pub mass: f64,
    /// `l0` (m).
    pub leg_length: f64,
    /// `g` (m/s²).
    pub gravity: f64,
    /// Integration tolerance of the exact stance.
    pub truth_tolerance: f64,
}

impl Default for StudyParameters {
    fn default() -> Self {
        StudyParameters {
            mass: crate::SlipParams::PAPER_MASS,
            leg_length: crate::SlipParams::PAPER_LEG_LENGTH,
            gravity: crate::SlipParams::PAPER_GRAVITY,
            truth_tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// A method of the study under its key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodConfig {
    /// The key used in column names, the summary and the figures.
    pub name: String,
    /// The map and its options.
    #[serde(flatten)]
    pub spec: MethodSpec,
}

/// A whole study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StudyConfig {
    /// The grid.
    pub grid: Grid,
    /// Parameters.
    pub parameters: StudyParameters,
    /// Validity limits.
    pub validity: Validity,
    /// The stride drawn in `stride_example`.
    pub example: ExampleCondition,
    /// The maps compared, in order.
    pub methods: Vec<MethodConfig>,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            grid: Grid::PAPER,
            parameters: StudyParameters::default(),
            validity: Validity::default(),
            example: ExampleCondition::default(),
            methods: default_methods(),
        }
    }
}

/// The methods of the default study: the paper's three, Schwind's map with both mean-value
/// point rules (SPEC §3.3), and the gravity-averaged map (`docs/improved-map.md`).
pub fn default_methods() -> Vec<MethodConfig> {
    let schwind = |mean_point| {
        MethodSpec::Schwind(SchwindOptions {
            mean_point,
            ..SchwindOptions::default()
        })
    };
    [
        ("geyer", MethodSpec::Geyer),
        ("gravity-corrected", MethodSpec::GravityCorrected),
        ("schwind", schwind(MeanPoint::Printed)),
        ("schwind-turning-point", schwind(MeanPoint::TurningPoint)),
        (
            "gravity-averaged",
            MethodSpec::GravityAveraged(GravityAveragedOptions::default()),
        ),
    ]
    .into_iter()
    .map(|(name, spec)| MethodConfig {
        name: name.to_string(),
        spec,
    })
    .collect()
}

impl StudyConfig {
    /// Parses a TOML study file.
    pub fn from_toml(text: &str) -> Result<Self, SlipError> {
        let config: StudyConfig = toml::from_str(text).map_err(|e| SlipError::Config {
            line: e.span().map_or(1, |span| {
                text.get(..span.start)
                    .map_or(1, |t| t.matches('\n').count() + 1)
            }),
            message: e.message().to_string(),
        })?;
        config.check()?;
        Ok(config)
    }

    /// The configuration as a TOML study file ([`StudyConfig::from_toml`] reads it back).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a study configuration serializes")
    }

    /// Checks every value.
    pub fn check(&self) -> Result<(), SlipError> {
        self.grid.check()?;
        let p = &self.parameters;
        crate::SlipParams::builder(1.0)
            .mass(p.mass)
            .leg_length(p.leg_length)
            .gravity(p.gravity)
            .build()?;
        ExactStance::new(p.truth_tolerance)?;
        positive("validity.max_compression", self.validity.max_compression)?;
        crate::error::finite("validity.min_next_apex", self.validity.min_next_apex)?;
        let mut seen = std::collections::BTreeSet::new();
        for m in &self.methods {
            if m.name.is_empty() || m.name.contains([',', '"', '\n']) {
                return Err(SlipError::InvalidOption {
                    name: "methods.name",
                    value: m.name.clone(),
                    rule: "must be non-empty, without commas, quotes or newlines".into(),
                });
            }
            if !seen.insert(&m.name) {
                return Err(SlipError::InvalidOption {
                    name: "methods.name",
                    value: m.name.clone(),
                    rule: "each method needs its own name".into(),
                });
            }
            m.spec.build()?;
        }
        Ok(())
    }

    /// The study this configuration describes.
    pub fn study(&self) -> Result<Study, SlipError> {
        self.check()?;
        let p = &self.parameters;
        Ok(Study {
            grid: self.grid,
            mass: p.mass,
            leg_length: p.leg_length,
            gravity: p.gravity,
            validity: self.validity,
            truth: Box::new(ExactStance::new(p.truth_tolerance)?),
            methods: self
                .methods
                .iter()
                .map(|m| {
                    Ok(NamedMap {
                        key: m.name.clone(),
                        map: m.spec.build()?,
                    })
                })
                .collect::<Result<_, SlipError>>()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_file_is_the_default_study() {
        assert_eq!(StudyConfig::from_toml("").unwrap(), StudyConfig::default());
    }

    #[test]
    fn a_file_overrides_what_it_names() {
        let c = StudyConfig::from_toml(
            "[grid]\napex_height = { min = 1.2, max = 1.2, count = 1 }\n\
             apex_speed = { min = 1.0, max = 2.0, count = 2 }\n\
             stiffness = { min = 500.0, max = 500.0, count = 1 }\n\
             relative_angle = { min = 0.0, max = 0.1, count = 3 }\n\
             [validity]\nmax_compression = 0.3\nmin_next_apex = 1.0\n\
             [[methods]]\nname = \"truth-again\"\nmethod = \"exact\"\ntolerance = 1e-9\n",
        )
        .unwrap();
        assert_eq!(c.grid.len(), 6);
        assert_eq!(c.validity.max_compression, 0.3);
        assert_eq!(c.methods[0].spec, MethodSpec::Exact { tolerance: 1e-9 });
    }

    #[test]
    fn a_configuration_round_trips_through_toml() {
        let mut c = StudyConfig::default();
        c.methods.push(MethodConfig {
            name: "tight".into(),
            spec: MethodSpec::Exact { tolerance: 1e-13 },
        });
        assert_eq!(StudyConfig::from_toml(&c.to_toml()).unwrap(), c);
    }

    #[test]
    fn errors_name_the_problem() {
        let e = StudyConfig::from_toml("[grid]\nfoo = 1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("foo") && e.contains("line 2"), "{e}");
        let e = StudyConfig::from_toml("[[methods]]\nname = \"a\"\nmethod = \"nope\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("nope"), "{e}");
        let e = StudyConfig::from_toml("[parameters]\nmass = -1.0\nleg_length = 1.0\ngravity = 9.81\ntruth_tolerance = 1e-12\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("mass = -1"), "{e}");
    }
}
