//! The viability study (`slipmap viability`): the state–action grid of Heim & Spröwitz
//! (IEEE T-RO 35, 2019) for the exact map and each approximate map, its viability kernel
//! and measure ([`crate::analysis::viability`]), and how well each approximation predicts
//! the exact kernel.
//!
//! The default is vibly's SLIP demo (`demos/computeQ_slip.py`): m = 80 kg, k = 8200 N/m,
//! l0 = 1 m, g = 9.81 m/s², the energy of an apex at 0.85 m and 5.5 m/s, 180 states
//! `s = 0.1, 0.105, …, 0.995` and 161 touchdown angles from −10° to 70°, with vibly's failure
//! set (running backwards fails).
//!
//! ```toml
//! stiffness = 8200.0
//! backwards_is_failure = true
//!
//! [body]
//! mass = 80.0
//! leg_length = 1.0
//! gravity = 9.81
//!
//! [energy]
//! apex_height = 0.85
//! apex_speed = 5.5
//!
//! [grid]
//! state = { min = 0.1, max = 0.995, count = 180 }
//! touchdown_angle_deg = { min = -10.0, max = 70.0, count = 161 }
//!
//! [[methods]]              # the first is the reference of the accuracy table
//! name = "exact"
//! method = "exact"
//! ```
//!
//! `viability.json` holds the grids and, per method, the failure matrix, the next states and
//! their bins (`null` for a failure, where vibly's `Q_map` holds 0), the viable pairs (vibly's
//! `Q_V`), the viable states (`S_V`) and the measure (`S_M`), each indexed `[state][action]`
//! or `[state]`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::body::{lossless_body, Body, BodyKeys};
use super::chunks::{build_maps, check_compared_methods, merge_chunks, run_chunks, write_outputs};
use super::config::{ConfigFile, MethodConfig};
use super::gaits::{methods_with_exact, ApexConfig};
use super::grid::Axis;
use super::reproduce::RunOptions;
use crate::analysis::viability::{kernel, Kernel, Transition, ViabilityGrid};
use crate::analysis::{EnergyLevel, FailureRule};
use crate::error::SlipError;
use crate::io::io_error;

/// States per chunk.
pub const CHUNK_STATES: usize = 20;

/// The grid of the viability study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViabilityAxes {
    /// Normalised apex height `s = m g y / E`.
    pub state: Axis,
    /// Touchdown angle `θ_td` (degrees from the vertical, positive with the toe ahead).
    pub touchdown_angle_deg: Axis,
}

/// A viability study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ViabilityConfig {
    /// Leg stiffness `k` (N/m).
    pub stiffness: f64,
    /// Running backwards is a failure.
    pub backwards_is_failure: bool,
    /// The body (its leg stiffness is `stiffness`, its leg lossless).
    #[serde(deserialize_with = "lossless_body")]
    pub body: Body,
    /// The apex that fixes the energy.
    pub energy: ApexConfig,
    /// The grid.
    pub grid: ViabilityAxes,
    /// The maps, the reference first.
    pub methods: Vec<MethodConfig>,
}

impl Default for ViabilityConfig {
    fn default() -> Self {
        ViabilityConfig {
            stiffness: 8200.0,
            backwards_is_failure: FailureRule::default().backwards_is_failure,
            body: Body::RUNNER,
            energy: ApexConfig {
                apex_height: 0.85,
                apex_speed: 5.5,
            },
            grid: ViabilityAxes {
                state: Axis::new(0.1, 0.995, 180),
                touchdown_angle_deg: Axis::new(-10.0, 70.0, 161),
            },
            methods: methods_with_exact(),
        }
    }
}

impl ConfigFile for ViabilityConfig {
    fn check(&self) -> Result<(), SlipError> {
        self.grid().map(drop)
    }
}

impl ViabilityConfig {
    /// The checked grid.
    pub fn grid(&self) -> Result<ViabilityGrid, SlipError> {
        self.grid.state.check("grid.state")?;
        self.grid
            .touchdown_angle_deg
            .check("grid.touchdown_angle_deg")?;
        check_compared_methods(&self.methods)?;
        self.body.check_keys(BodyKeys::Lossless)?;
        let params = self.body.params_with(self.stiffness)?;
        let grid = ViabilityGrid {
            level: EnergyLevel::of_apex(params, &self.energy.apex()?)?,
            states: self.grid.state.values(),
            actions: self
                .grid
                .touchdown_angle_deg
                .values()
                .into_iter()
                .map(f64::to_radians)
                .collect(),
            rule: FailureRule {
                backwards_is_failure: self.backwards_is_failure,
            },
        };
        grid.check()?;
        Ok(grid)
    }

    fn chunks(&self) -> usize {
        self.grid.state.count.div_ceil(CHUNK_STATES)
    }

    /// Units of progress of a whole run: one per (method, state).
    pub fn work(&self) -> u64 {
        (self.methods.len() * self.grid.state.count) as u64
    }
}

/// The transitions of one state of one method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Row {
    method: String,
    state: usize,
    transitions: Vec<Transition>,
}

/// One method's grid and kernel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodViability {
    /// The method's name.
    pub name: String,
    /// Per (state, action): the step fails.
    pub failed: Vec<Vec<bool>>,
    /// Per (state, action): the next state `s'` (`null` for a failure).
    pub next_state: Vec<Vec<Option<f64>>>,
    /// The kernel.
    #[serde(flatten)]
    pub kernel: Kernel,
}

/// How well one method predicts the reference's viability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViabilityAccuracy {
    /// The method.
    pub method: String,
    /// (state, action) pairs whose failure flag differs.
    pub failure_differs: usize,
    /// Pairs viable in one and not in the other.
    pub viable_pairs_differ: usize,
    /// States in the kernel of one and not of the other.
    pub viable_states_differ: usize,
    /// Largest difference of the measure of a state.
    pub max_measure_difference: f64,
}

/// The file `viability.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViabilityResult {
    /// The configuration.
    pub config: ViabilityConfig,
    /// Total energy (J).
    pub energy: f64,
    /// The states `s`.
    pub states: Vec<f64>,
    /// The actions (degrees).
    pub touchdown_angle_deg: Vec<f64>,
    /// Per method, in the configuration's order.
    pub methods: Vec<MethodViability>,
    /// Each method against the first.
    pub accuracy: Vec<ViabilityAccuracy>,
}

/// The accuracy of each of `methods` against the first.
pub fn viability_accuracy(methods: &[MethodViability]) -> Vec<ViabilityAccuracy> {
    let Some(reference) = methods.first() else {
        return Vec::new();
    };
    let count = |a: &[Vec<bool>], b: &[Vec<bool>]| -> usize {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .filter(|(x, y)| x != y)
            .count()
    };
    methods[1..]
        .iter()
        .map(|m| ViabilityAccuracy {
            method: m.name.clone(),
            failure_differs: count(&reference.failed, &m.failed),
            viable_pairs_differ: count(&reference.kernel.viable, &m.kernel.viable),
            viable_states_differ: reference
                .kernel
                .viable_states
                .iter()
                .zip(&m.kernel.viable_states)
                .filter(|(a, b)| a != b)
                .count(),
            max_measure_difference: reference
                .kernel
                .measure
                .iter()
                .zip(&m.kernel.measure)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max),
        })
        .collect()
}

/// What a finished run produced.
pub struct ViabilityRun {
    /// The result (`None` for a shard).
    pub result: Option<ViabilityResult>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Runs the study of `config` into `out_dir`: `viability.json`, `report.md`,
/// `viability.toml` and the figures, or for a shard only its chunks. `progress` receives one
/// unit per (method, state).
pub fn run_viability(
    config: &ViabilityConfig,
    out_dir: &Path,
    options: RunOptions,
    progress: &(dyn Fn(u64) + Sync),
    on_chunk: &mut dyn FnMut(usize),
) -> Result<ViabilityRun, SlipError> {
    let grid = config.grid()?;
    let maps = build_maps(&config.methods)?;
    let n = grid.states.len();
    let range = |chunk: usize| chunk * CHUNK_STATES..((chunk + 1) * CHUNK_STATES).min(n);
    let rows = run_chunks(
        "viability",
        config,
        config.chunks(),
        out_dir,
        options,
        |chunk| {
            let mut out = Vec::new();
            for (m, map) in config.methods.iter().zip(&maps) {
                let rows = grid.rows(map.as_ref(), range(chunk), progress)?;
                out.extend(range(chunk).zip(rows).map(|(state, transitions)| Row {
                    method: m.name.clone(),
                    state,
                    transitions,
                }));
            }
            Ok(out)
        },
        |chunk| progress((config.methods.len() * range(chunk).len()) as u64),
        on_chunk,
    )?;
    match rows {
        None => Ok(ViabilityRun {
            result: None,
            files: vec![out_dir.join(super::reproduce::CHUNK_DIR)],
        }),
        Some(rows) => write_viability(config, &grid, rows, out_dir),
    }
}

/// Combines the shards of `slipmap viability --shard` into the final files in `out_dir`.
pub fn merge_viability(dirs: &[PathBuf], out_dir: &Path) -> Result<ViabilityRun, SlipError> {
    let (config, rows): (ViabilityConfig, Vec<Row>) = merge_chunks("viability", dirs)?;
    let grid = config.grid()?;
    write_viability(&config, &grid, rows, out_dir)
}

fn write_viability(
    config: &ViabilityConfig,
    grid: &ViabilityGrid,
    rows: Vec<Row>,
    out_dir: &Path,
) -> Result<ViabilityRun, SlipError> {
    let methods: Vec<MethodViability> = config
        .methods
        .iter()
        .map(|m| {
            let mut mine: Vec<&Row> = rows.iter().filter(|r| r.method == m.name).collect();
            mine.sort_by_key(|r| r.state);
            let transitions: Vec<Vec<Transition>> =
                mine.iter().map(|r| r.transitions.clone()).collect();
            MethodViability {
                name: m.name.clone(),
                failed: transitions
                    .iter()
                    .map(|row| row.iter().map(|t| t.next_state.is_none()).collect())
                    .collect(),
                next_state: transitions
                    .iter()
                    .map(|row| row.iter().map(|t| t.next_state).collect())
                    .collect(),
                kernel: kernel(&grid.states, &transitions),
            }
        })
        .collect();
    let result = ViabilityResult {
        config: config.clone(),
        energy: grid.level.energy(),
        states: grid.states.clone(),
        touchdown_angle_deg: config.grid.touchdown_angle_deg.values(),
        accuracy: viability_accuracy(&methods),
        methods,
    };
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    #[cfg(feature = "figures")]
    let figures = super::figures::gaits::render_viability(&result, out_dir)?;
    #[cfg(not(feature = "figures"))]
    let figures: Vec<(String, String)> = Vec::new();
    let json = serde_json::to_string(&result).map_err(|e| io_error(out_dir, e))?;
    let files = write_outputs(
        out_dir,
        figures.iter().map(|(stem, _)| stem),
        &[
            ("viability.json", json),
            ("viability.toml", config.to_toml()),
            ("report.md", viability_report(&result, &figures)),
        ],
    )?;
    Ok(ViabilityRun {
        result: Some(result),
        files,
    })
}

/// The smallest and largest viable state, and the number of viable states.
pub fn kernel_extent(states: &[f64], viable: &[bool]) -> Option<(f64, f64, usize)> {
    let inside: Vec<f64> = states
        .iter()
        .zip(viable)
        .filter(|(_, &v)| v)
        .map(|(&s, _)| s)
        .collect();
    Some((*inside.first()?, *inside.last()?, inside.len()))
}

fn viability_report(r: &ViabilityResult, figures: &[(String, String)]) -> String {
    let c = &r.config;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Viability\n\nslipmap {} · m = {} kg, l0 = {} m, k = {} N/m, g = {} m/s², energy \
         E = {:.4} J (an apex at {} m and {} m/s); {} states s = m g y / E in [{}, {}], {} \
         touchdown angles in [{}°, {}°]; running backwards {} a failure.\n",
        env!("CARGO_PKG_VERSION"),
        c.body.mass,
        c.body.leg_length,
        c.stiffness,
        c.body.gravity,
        r.energy,
        c.energy.apex_height,
        c.energy.apex_speed,
        c.grid.state.count,
        c.grid.state.min,
        c.grid.state.max,
        c.grid.touchdown_angle_deg.count,
        c.grid.touchdown_angle_deg.min,
        c.grid.touchdown_angle_deg.max,
        if c.backwards_is_failure {
            "is"
        } else {
            "is not"
        },
    );
    let _ = writeln!(
        s,
        "## Kernels\n\n| method | failing pairs | viable pairs | viable states | kernel s range | mean measure |\n|---|---:|---:|---:|---|---:|"
    );
    for m in &r.methods {
        let count = |v: &[Vec<bool>]| v.iter().flatten().filter(|&&b| b).count();
        let extent = kernel_extent(&r.states, &m.kernel.viable_states)
            .map_or("empty".into(), |(a, b, _)| format!("{a:.3}–{b:.3}"));
        let mean = m.kernel.measure.iter().sum::<f64>() / m.kernel.measure.len().max(1) as f64;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.4} |",
            m.name,
            count(&m.failed),
            count(&m.kernel.viable),
            m.kernel.viable_states.iter().filter(|&&v| v).count(),
            extent,
            mean
        );
    }
    if let Some(reference) = r.methods.first() {
        let _ = writeln!(
            s,
            "\n## Accuracy of viability prediction (against `{}`)\n\n| method | failure flag differs \
             | viable pairs differ | viable states differ | max measure difference |\n|---|---:|---:|---:|---:|",
            reference.name
        );
        for a in &r.accuracy {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.4} |",
                a.method,
                a.failure_differs,
                a.viable_pairs_differ,
                a.viable_states_differ,
                a.max_measure_difference
            );
        }
    }
    let _ = writeln!(s, "\n## Figures\n");
    for (stem, caption) in figures {
        let _ = writeln!(s, "![{caption}]({stem}.png)\n\n*{caption}*\n");
    }
    let _ = writeln!(
        s,
        "Rerun: `slipmap viability{}`.",
        c.rerun_command("", " --config viability.toml")
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_viblys_demo_and_round_trips() {
        let c = ViabilityConfig::default();
        let grid = c.grid().unwrap();
        // vibly: 0.5 · 80 · 5.5² + 80 · 9.81 · 0.85.
        assert!((grid.level.energy() - 1877.08).abs() < 1e-9);
        assert_eq!(grid.states.len(), 180);
        assert!((grid.states[1] - 0.105).abs() < 1e-15);
        assert_eq!(grid.actions.len(), 161);
        assert_eq!(ViabilityConfig::from_toml("").unwrap(), c);
        assert_eq!(ViabilityConfig::from_toml(&c.to_toml()).unwrap(), c);
        let e = ViabilityConfig::from_toml("[grid]\nstate = { min = 0.1, max = 1.5, count = 3 }\ntouchdown_angle_deg = { min = 0.0, max = 10.0, count = 2 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("state = 1.5"), "{e}");
    }
}
