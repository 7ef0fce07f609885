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
//! # damping = 0.0         # the leg's losses (SPEC §7): c (N·s/m) or damping_ratio ζ,
//! # energy_input = 0.0    # ΔE (J) per stance,
//! # liftoff = "rest-length"  # or "zero-force"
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
use crate::model::LiftoffRule;
use crate::model::{is_rest_length, is_zero};
use crate::stance::exact::DEFAULT_TOLERANCE;
use crate::stance::{ExactStance, GravityAveragedOptions, MeanPoint, MethodSpec, SchwindOptions};

/// Deserializes an `f64` that `rule` accepts, so that a study file's bad value is reported
/// at its own line (the TOML reader adds the value's position to the error).
pub(crate) fn checked<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
    rule: impl FnOnce(f64) -> Result<f64, SlipError>,
) -> Result<f64, D::Error> {
    rule(f64::deserialize(deserializer)?).map_err(serde::de::Error::custom)
}

/// A `deserialize_with` function for [`checked`] with a fixed rule.
macro_rules! checked_field {
    ($vis:vis $fn_name:ident, $rule:expr) => {
        $vis fn $fn_name<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
            $crate::experiments::config::checked(deserializer, $rule)
        }
    };
}

/// A `deserialize_with` function for an optional key checked by `rule` when given.
macro_rules! checked_option {
    ($vis:vis $fn_name:ident, $rule:expr) => {
        $vis fn $fn_name<'de, D: serde::Deserializer<'de>>(
            deserializer: D,
        ) -> Result<Option<f64>, D::Error> {
            $crate::experiments::config::checked(deserializer, $rule).map(Some)
        }
    };
}
pub(super) use checked_option;

/// The `deserialize_with` functions of the body's and the leg's keys in the section
/// `$section` (`[parameters]` of a study, `[body]` of the other experiments), so that a bad
/// value is named with its section and reported at its own line.
macro_rules! body_keys {
    ($module:ident, $section:literal) => {
        pub(super) mod $module {
            use $crate::error::{finite, non_negative, positive};
            checked_field!(pub(crate) mass, |v| positive(concat!($section, ".mass"), v));
            checked_field!(pub(crate) leg_length, |v| positive(concat!($section, ".leg_length"), v));
            checked_field!(pub(crate) gravity, |v| positive(concat!($section, ".gravity"), v));
            checked_option!(pub(crate) damping, |v| non_negative(concat!($section, ".damping"), v));
            checked_option!(pub(crate) damping_ratio, |v| non_negative(
                concat!($section, ".damping_ratio"),
                v
            ));
            checked_field!(pub(crate) energy_input, |v| finite(concat!($section, ".energy_input"), v));
        }
    };
}

/// `losses()` of a section that spells the leg's losses as the four keys of
/// [`Losses`](crate::model::Losses) beside its others: serde's `flatten` would lose
/// `deny_unknown_fields`.
macro_rules! losses_of_flat_keys {
    ($section:ty) => {
        impl $section {
            /// The leg's losses and actuation these keys give.
            pub fn losses(&self) -> $crate::model::Losses {
                $crate::model::Losses {
                    damping: self.damping,
                    damping_ratio: self.damping_ratio,
                    energy_input: self.energy_input,
                    liftoff: self.liftoff,
                }
            }
        }
    };
}
pub(super) use losses_of_flat_keys;

body_keys!(parameters_keys, "parameters");
body_keys!(body_keys, "body");

checked_field!(truth_tolerance, |v| ExactStance::new(v).map(|_| v));
checked_field!(pub(super) max_compression, |v| positive("validity.max_compression", v));
checked_field!(pub(super) min_next_apex, |v| crate::error::finite("validity.min_next_apex", v));

/// Physical parameters shared by every condition, and the truth's tolerance. Every key is
/// optional and defaults to the paper's value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StudyParameters {
    /// `m` (kg).
    #[serde(deserialize_with = "parameters_keys::mass")]
    pub mass: f64,
    /// `l0` (m).
    #[serde(deserialize_with = "parameters_keys::leg_length")]
    pub leg_length: f64,
    /// `g` (m/s²).
    #[serde(deserialize_with = "parameters_keys::gravity")]
    pub gravity: f64,
    /// Integration tolerance of the exact stance.
    #[serde(deserialize_with = "truth_tolerance")]
    pub truth_tolerance: f64,
    /// Leg damping `c` (N·s/m), if given (SPEC §7).
    #[serde(
        deserialize_with = "parameters_keys::damping",
        skip_serializing_if = "Option::is_none"
    )]
    pub damping: Option<f64>,
    /// Leg damping as the damping ratio `ζ = c / (2 sqrt(k m))`, if given instead of
    /// `damping`: the same `ζ` at every stiffness of the grid.
    #[serde(
        deserialize_with = "parameters_keys::damping_ratio",
        skip_serializing_if = "Option::is_none"
    )]
    pub damping_ratio: Option<f64>,
    /// Energy input per stance `ΔE` (J).
    #[serde(
        deserialize_with = "parameters_keys::energy_input",
        skip_serializing_if = "is_zero"
    )]
    pub energy_input: f64,
    /// The liftoff rule.
    #[serde(skip_serializing_if = "is_rest_length")]
    pub liftoff: LiftoffRule,
}

losses_of_flat_keys!(StudyParameters);

impl Default for StudyParameters {
    fn default() -> Self {
        StudyParameters {
            mass: crate::SlipParams::PAPER_MASS,
            leg_length: crate::SlipParams::PAPER_LEG_LENGTH,
            gravity: crate::SlipParams::PAPER_GRAVITY,
            truth_tolerance: DEFAULT_TOLERANCE,
            damping: None,
            damping_ratio: None,
            energy_input: 0.0,
            liftoff: LiftoffRule::RestLength,
        }
    }
}

/// A `[[methods]]` table as read from a study file: `name` defaults to the method's name.
#[derive(Deserialize)]
struct MethodFile {
    name: Option<String>,
    #[serde(flatten)]
    spec: MethodSpec,
}

/// A study file: every section optional; the positions of the methods are kept so that a
/// method whose options break a rule is reported at its own line.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    #[serde(default)]
    grid: Grid,
    #[serde(default)]
    parameters: StudyParameters,
    #[serde(default)]
    validity: Validity,
    #[serde(default)]
    example: ExampleCondition,
    methods: Option<Vec<toml::Spanned<MethodFile>>>,
}

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.get(..offset)
        .map_or(1, |t| t.matches('\n').count() + 1)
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

/// A configuration read from and written to a TOML file: the study, gaits, viability,
/// terrain and speed-control runs each implement [`ConfigFile::check`], and share the reading
/// and writing.
pub trait ConfigFile: Serialize + serde::de::DeserializeOwned {
    /// Checks every value.
    fn check(&self) -> Result<(), SlipError>;

    /// Parses and checks a TOML file; an unknown key or a value that breaks a rule is an
    /// error naming its line or the value.
    fn from_toml(text: &str) -> Result<Self, SlipError> {
        let config: Self = parse_toml(text)?;
        config.check()?;
        Ok(config)
    }

    /// The configuration as TOML ([`ConfigFile::from_toml`] reads it back).
    fn to_toml(&self) -> String {
        toml::to_string(self).expect("a configuration of plain values serializes")
    }

    /// What the report names as the command that reruns this run from its own files:
    /// `built_in` for the built-in configuration, `own` for any other (it is written beside
    /// the report), whatever argv produced the run.
    fn rerun_command<'a>(&self, built_in: &'a str, own: &'a str) -> &'a str
    where
        Self: PartialEq + Default,
    {
        if *self == Self::default() {
            built_in
        } else {
            own
        }
    }
}

/// Parses a TOML file into `T`, naming the line of the first error.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, SlipError> {
    toml::from_str(text).map_err(|e| SlipError::Config {
        line: e.span().map_or(1, |span| line_of(text, span.start)),
        message: e.message().to_string(),
    })
}

/// Checks that every method has its own, file-safe name and builds.
pub(crate) fn check_methods(methods: &[MethodConfig]) -> Result<(), SlipError> {
    let mut seen = std::collections::BTreeSet::new();
    for m in methods {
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

impl ConfigFile for StudyConfig {
    /// Parses a TOML study file (the format is in `docs/study-file.md`). Every section and
    /// every key is optional and defaults to the paper's study; an unknown key or a value
    /// that breaks a rule is an error naming its line.
    fn from_toml(text: &str) -> Result<Self, SlipError> {
        let file: StudyFile = parse_toml(text)?;
        let methods = match file.methods {
            None => default_methods(),
            Some(methods) => methods
                .into_iter()
                .map(|m| {
                    let line = line_of(text, m.span().start);
                    let m = m.into_inner();
                    let map = m.spec.build().map_err(|e| SlipError::Config {
                        line,
                        message: e.to_string(),
                    })?;
                    Ok(MethodConfig {
                        name: m.name.unwrap_or_else(|| map.name().to_string()),
                        spec: m.spec,
                    })
                })
                .collect::<Result<_, SlipError>>()?,
        };
        let config = StudyConfig {
            grid: file.grid,
            parameters: file.parameters,
            validity: file.validity,
            example: file.example,
            methods,
        };
        config.check()?;
        Ok(config)
    }

    /// Checks every value.
    fn check(&self) -> Result<(), SlipError> {
        self.grid.check()?;
        let p = &self.parameters;
        let losses = p.losses();
        let builder = crate::SlipParams::builder(1.0)
            .mass(p.mass)
            .leg_length(p.leg_length)
            .gravity(p.gravity);
        losses.apply(builder)?.build()?;
        ExactStance::new(p.truth_tolerance)?;
        positive("validity.max_compression", self.validity.max_compression)?;
        crate::error::finite("validity.min_next_apex", self.validity.min_next_apex)?;
        check_methods(&self.methods)?;
        // Refused before the run rather than at its first condition.
        if !losses.is_lossless() {
            for m in &self.methods {
                if !m.spec.build()?.models_losses() {
                    return Err(SlipError::InvalidOption {
                        name: "methods",
                        value: m.name.clone(),
                        rule: format!(
                            "method {} does not model the leg damping or energy input of \
                             [parameters]; compare only methods that do (e.g. exact)",
                            m.spec.name()
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

impl StudyConfig {
    /// The study this configuration describes.
    pub fn study(&self) -> Result<Study, SlipError> {
        self.check()?;
        let p = &self.parameters;
        Ok(Study {
            grid: self.grid,
            mass: p.mass,
            leg_length: p.leg_length,
            gravity: p.gravity,
            losses: p.losses(),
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
    use super::super::grid::Axis;
    use super::*;

    /// The error of a study file that must be refused.
    fn refusal(text: &str) -> String {
        StudyConfig::from_toml(text).unwrap_err().to_string()
    }

    /// Asserts that each `(text, line, message)` is refused at `line` with `message`.
    fn assert_reported_at(cases: &[(&str, usize, &str)]) {
        for &(text, line, message) in cases {
            let e = refusal(text);
            assert!(
                e.starts_with(&format!("study configuration, line {line}: "))
                    && e.contains(message),
                "{text:?}: {e}"
            );
        }
    }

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
    fn every_key_is_optional_and_defaults_to_the_paper() {
        let c = StudyConfig::from_toml(
            "[parameters]\nmass = 2.0\n[validity]\nmin_next_apex = 0.9\n\
             [grid]\napex_speed = { min = 1.0, max = 2.0, count = 2 }\n\
             [example]\napex_speed = 3.0\n[[methods]]\nmethod = \"geyer\"\n",
        )
        .unwrap();
        let d = StudyConfig::default();
        assert_eq!(
            c.parameters,
            StudyParameters {
                mass: 2.0,
                ..d.parameters
            }
        );
        assert_eq!(c.validity.min_next_apex, 0.9);
        assert_eq!(c.validity.max_compression, d.validity.max_compression);
        assert_eq!(c.grid.apex_speed, Axis::new(1.0, 2.0, 2));
        assert_eq!(c.grid.stiffness, Grid::PAPER.stiffness);
        assert_eq!(c.example.apex_speed, 3.0);
        assert_eq!(c.example.stiffness, d.example.stiffness);
        // A method's name defaults to the method's own.
        assert_eq!(c.methods[0].name, "geyer");
    }

    #[test]
    fn bad_keys_and_values_are_reported_at_their_own_line() {
        let cases = [
            ("[parameters]\nmass = 2.0\nleg_lenght = 1.0\n", 3, "unknown field `leg_lenght`"),
            ("[parameters]\n\nmass = -1.0\n", 3, "invalid parameters.mass = -1"),
            ("[parameters]\nmass = \"heavy\"\n", 2, "expected f64"),
            ("[parameters]\n\n\ntruth_tolerance = 0.5\n", 4, "tolerance = 0.5"),
            ("[validity]\n\nmax_compression = 0\n", 3, "validity.max_compression = 0"),
            (
                "[grid]\napex_speed = { min = 0.0, max = 8.0, count = 3 }\n\
                 apex_height = { min = 1.5, max = 1.1, count = 3 }\n",
                3,
                "invalid grid.apex_height = 1.1: max must not be below min = 1.5",
            ),
            ("[grid]\n\napex_height = { min = 1.5, count = 3 }\n", 3, "missing field `max`"),
            ("[example]\n\nstiffnes = 3\n", 3, "unknown field `stiffnes`"),
            ("[[methods]]\nmethod = \"geyer\"\n\n[[methods]]\nmethod = \"schwnd\"\n", 4, "schwnd"),
            (
                "[[methods]]\nmethod = \"geyer\"\n[[methods]]\nmethod = \"schwind\"\niteration = 3\n",
                3,
                "unknown field `iteration`",
            ),
            (
                "[[methods]]\nmethod = \"geyer\"\n[[methods]]\nmethod = \"schwind\"\niterations = 0\n",
                3,
                "iterations = 0",
            ),
        ];
        assert_reported_at(&cases);
    }

    #[test]
    fn the_legs_losses_are_parameters() {
        let c = StudyConfig::from_toml(
            "[parameters]\ndamping_ratio = 0.1\nenergy_input = 0.5\nliftoff = \"zero-force\"\n\
             [[methods]]\nmethod = \"exact\"\n",
        )
        .unwrap();
        let losses = c.parameters.losses();
        assert_eq!(
            (losses.damping_ratio, losses.energy_input, losses.liftoff),
            (Some(0.1), 0.5, LiftoffRule::ZeroForce)
        );
        assert_eq!(StudyConfig::from_toml(&c.to_toml()).unwrap(), c);
        let study = c.study().unwrap();
        // The same ratio at every stiffness: c = 2 ζ sqrt(k m).
        let p = study.params(400.0, 0.0).unwrap();
        assert_eq!((p.damping(), p.energy_input()), (4.0, 0.5));
        // The lossless defaults are not written.
        assert!(!StudyConfig::default().to_toml().contains("damping"));
        let cases = [
            (
                "[parameters]\n\ndamping = -1.0\n",
                3,
                "invalid parameters.damping = -1",
            ),
            (
                "[parameters]\ndamping_ratio = -0.5\n",
                2,
                "parameters.damping_ratio = -0.5",
            ),
            (
                "[parameters]\nenergy_input = nan\n",
                2,
                "parameters.energy_input = NaN",
            ),
            (
                "[parameters]\nliftoff = \"early\"\n",
                2,
                "unknown variant `early`",
            ),
        ];
        assert_reported_at(&cases);
        let e = refusal("[parameters]\ndamping = 1.0\ndamping_ratio = 0.1\n");
        assert!(e.contains("not both"), "{e}");
        // The paper's maps do not model losses: refused before the run, by name.
        let e = refusal("[parameters]\nenergy_input = 0.5\n");
        assert!(
            e.contains("\"geyer\"") && e.contains("does not model"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_problem() {
        let e = refusal("[grid]\nfoo = 1\n");
        assert!(e.contains("foo") && e.contains("line 2"), "{e}");
        let e = refusal("[[methods]]\nname = \"a\"\nmethod = \"nope\"\n");
        assert!(e.contains("nope"), "{e}");
        let e = refusal("[parameters]\nmass = -1.0\nleg_length = 1.0\ngravity = 9.81\ntruth_tolerance = 1e-12\n");
        assert!(e.contains("mass = -1"), "{e}");
    }
}
