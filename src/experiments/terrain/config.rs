//! Terrain experiment configuration: the built-in default or a TOML file.
//!
//! ```toml
//! seed = 1
//! trials = 100            # per controller and roughness
//! strides = 100           # per trial
//!
//! [body]
//! mass = 80.0
//! leg_length = 1.0
//! stiffness = 20000.0
//! gravity = 9.81
//!
//! [start]                 # the first apex, above flat ground at x = 0
//! apex_height = 1.0
//! apex_speed = 5.0
//!
//! [target]                # of the deadbeat controllers: apex_height (above the ground
//! apex_height = 1.0       # under the next apex) or speed; errors are always of the height
//!
//! [terrain]               # kind = "random", "steps" or "profile"
//! kind = "random"
//! roughness = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]   # fractions of l0
//! step_length = [0.5, 1.5]                             # m
//! run_up = 1.0                                         # m of flat ground first
//! # kind = "steps": first_level = 0.0, steps = [[2.0, 0.1], [3.5, 0.0]]   # [x, level]
//! # kind = "profile": file = "ground.csv"   (columns x, height)
//!
//! [example]               # the trial of strides.csv and terrain_example
//! controller = "deadbeat-gravity-averaged"
//! roughness = 0.2
//! trial = 0
//!
//! [[controllers]]
//! controller = "fixed-angle"          # see slipmap::control::ControllerSpec
//! [[controllers]]
//! controller = "deadbeat"
//! model = { method = "geyer" }
//! ```
//! Every section is optional and defaults to the built-in experiment.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::control::{ControllerSpec, Target};
use crate::error::{finite, positive, SlipError};
use crate::experiments::body::{lossless_body_with_stiffness, Body, BodyKeys};
use crate::experiments::config::ConfigFile;
use crate::model::ApexState;
use crate::stance::MethodSpec;
use crate::terrain::{RandomTerrain, Terrain};

/// The first apex, above the (flat) ground at `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Height above the ground (m).
    pub apex_height: f64,
    /// Speed (m/s).
    pub apex_speed: f64,
}

impl Start {
    /// The apex, validated.
    pub fn apex(&self) -> Result<ApexState, SlipError> {
        ApexState::new(self.apex_height, self.apex_speed)
    }
}

/// The ground of the experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TerrainSpec {
    /// Seeded random steps (SPEC §6.4), one experiment point per roughness.
    Random {
        /// Roughness values, fractions of `l0`.
        roughness: Vec<f64>,
        /// Shortest and longest step (m).
        step_length: [f64; 2],
        /// Flat ground after the start (m).
        run_up: f64,
    },
    /// Given steps `[x, level from x on]` after `first_level`.
    Steps {
        /// Level before the first step (m).
        first_level: f64,
        /// The steps.
        steps: Vec<[f64; 2]>,
    },
    /// A CSV profile (columns `x`, `height`); relative paths are from the working directory.
    Profile {
        /// The file.
        file: PathBuf,
    },
}

/// The trial of `strides.csv` and the example figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExampleTrial {
    /// Controller key.
    pub controller: String,
    /// Roughness (the nearest experiment point is used).
    pub roughness: f64,
    /// Trial index.
    pub trial: usize,
}

/// A whole experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TerrainConfig {
    /// Seed of the random terrain.
    pub seed: u64,
    /// Trials per controller and roughness.
    pub trials: usize,
    /// Strides per trial.
    pub strides: usize,
    /// The body (with its leg stiffness; a lossless leg).
    #[serde(deserialize_with = "lossless_body_with_stiffness")]
    pub body: Body,
    /// The first apex.
    pub start: Start,
    /// The deadbeat controllers' target.
    pub target: Target,
    /// The ground.
    pub terrain: TerrainSpec,
    /// The trial recorded stride by stride.
    pub example: ExampleTrial,
    /// The controllers compared, in order.
    pub controllers: Vec<ControllerSpec>,
}

impl Default for TerrainConfig {
    fn default() -> Self {
        TerrainConfig {
            seed: 1,
            trials: 100,
            strides: 100,
            body: Body {
                stiffness: Some(20_000.0),
                ..Body::RUNNER
            },
            start: Start {
                apex_height: 1.0,
                apex_speed: 5.0,
            },
            target: Target::ApexHeight(1.0),
            terrain: TerrainSpec::Random {
                roughness: (0..=6).map(|i| f64::from(i) * 0.05).collect(),
                step_length: [0.5, 1.5],
                run_up: 1.0,
            },
            example: ExampleTrial {
                controller: "deadbeat-gravity-averaged".into(),
                roughness: 0.2,
                trial: 0,
            },
            controllers: default_controllers(),
        }
    }
}

/// The built-in comparison: the fixed neutral angle, swing-leg retraction, and deadbeat
/// control on each map.
pub fn default_controllers() -> Vec<ControllerSpec> {
    let mut out = vec![
        ControllerSpec::FixedAngle {
            name: None,
            angle: None,
        },
        ControllerSpec::Retraction {
            name: None,
            angle: None,
            rate: 1.0,
        },
    ];
    for method in [
        "geyer",
        "gravity-corrected",
        "schwind",
        "gravity-averaged",
        "exact",
    ] {
        out.push(ControllerSpec::Deadbeat {
            name: None,
            model: MethodSpec::from_name(method).expect("a registered name"),
            options: Default::default(),
        });
    }
    out
}

/// The largest number of trials × strides × points accepted (a typo guard).
const MAX_STRIDES_TOTAL: f64 = 1e10;

impl ConfigFile for TerrainConfig {
    fn check(&self) -> Result<(), SlipError> {
        self.body.check_keys(BodyKeys::LosslessWithStiffness)?;
        self.body.params()?;
        self.start.apex()?;
        for (name, n) in [("trials", self.trials), ("strides", self.strides)] {
            if n == 0 {
                return Err(SlipError::invalid(name, 0.0, "must be at least 1"));
            }
        }
        if self.controllers.is_empty() {
            return Err(SlipError::InvalidOption {
                name: "controllers",
                value: String::new(),
                rule: "needs at least one controller".into(),
            });
        }
        let keys = self.keys();
        for (i, k) in keys.iter().enumerate() {
            if keys[..i].contains(k) {
                return Err(SlipError::InvalidOption {
                    name: "controllers",
                    value: k.clone(),
                    rule: "two controllers have this key; give one a `name`".into(),
                });
            }
        }
        if !keys.contains(&self.example.controller) {
            return Err(SlipError::InvalidOption {
                name: "example.controller",
                value: self.example.controller.clone(),
                rule: format!("must be one of {}", keys.join(", ")),
            });
        }
        if self.example.trial >= self.trials {
            return Err(SlipError::invalid(
                "example.trial",
                self.example.trial as f64,
                format!("must be below trials = {}", self.trials),
            ));
        }
        finite("example.roughness", self.example.roughness)?;
        match self.target {
            Target::ApexHeight(h) => positive("target.apex_height", h).map(|_| ())?,
            Target::Speed(v) => positive("target.speed", v).map(|_| ())?,
        }
        let points = self.roughness_points()?.len() * self.controllers.len();
        if (points * self.trials) as f64 * self.strides as f64 > MAX_STRIDES_TOTAL {
            return Err(SlipError::invalid(
                "trials",
                self.trials as f64,
                "trials × strides × points exceeds 1e10 strides",
            ));
        }
        if let TerrainSpec::Random { .. } = self.terrain {
            self.random_terrain(0.0)?.validate()?;
        } else {
            self.fixed_terrain()?;
        }
        Ok(())
    }
}

impl TerrainConfig {
    /// The controllers' keys, in order.
    pub fn keys(&self) -> Vec<String> {
        self.controllers.iter().map(ControllerSpec::key).collect()
    }

    /// The roughness of each experiment point (fractions of `l0`): the configured list for
    /// random terrain, the largest step change of a given terrain otherwise.
    pub fn roughness_points(&self) -> Result<Vec<f64>, SlipError> {
        match &self.terrain {
            TerrainSpec::Random { roughness, .. } => {
                if roughness.is_empty() {
                    return Err(SlipError::InvalidOption {
                        name: "terrain.roughness",
                        value: "[]".into(),
                        rule: "needs at least one value".into(),
                    });
                }
                Ok(roughness.clone())
            }
            _ => Ok(vec![
                self.fixed_terrain()?.largest_change() / self.body.leg_length,
            ]),
        }
    }

    /// The random generator's settings at `roughness`; the generated ground covers 20 leg
    /// lengths per stride after the run-up, ten times the built-in runner's stride (its last
    /// level goes on beyond).
    pub fn random_terrain(&self, roughness: f64) -> Result<RandomTerrain, SlipError> {
        let TerrainSpec::Random {
            step_length,
            run_up,
            ..
        } = self.terrain
        else {
            return Err(SlipError::InvalidOption {
                name: "terrain.kind",
                value: "not random".into(),
                rule: "random terrain settings need kind = \"random\"".into(),
            });
        };
        Ok(RandomTerrain {
            roughness,
            step_length,
            run_up,
            length: run_up + self.strides as f64 * 20.0 * self.body.leg_length,
        })
    }

    /// The ground of a `steps` or `profile` experiment.
    pub fn fixed_terrain(&self) -> Result<Terrain, SlipError> {
        match &self.terrain {
            TerrainSpec::Steps { first_level, steps } => {
                let steps: Vec<(f64, f64)> = steps.iter().map(|s| (s[0], s[1])).collect();
                Terrain::from_steps(*first_level, &steps)
            }
            TerrainSpec::Profile { file } => {
                let f = std::fs::File::open(file).map_err(|e| crate::io::io_error(file, e))?;
                Terrain::from_csv(std::io::BufReader::new(f))
                    .map_err(|e| SlipError::file(file.display(), e))
            }
            TerrainSpec::Random { .. } => Err(SlipError::InvalidOption {
                name: "terrain.kind",
                value: "random".into(),
                rule: "random terrain is generated per trial".into(),
            }),
        }
    }
}
