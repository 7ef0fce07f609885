//! The gaits study (`slipmap gaits`): periodic gaits, their multipliers and Seyfarth's
//! survival count over a grid of leg stiffness and angle of attack at fixed energy, for the
//! exact map and each approximate map, and how well each approximation predicts the exact
//! stability.
//!
//! The default reproduces the setup of Seyfarth, Geyer, Günther & Blickhan, *A movement
//! criterion for running*, J. Biomech. 35 (2002): m = 80 kg, l0 = 1 m, g = 9.81 m/s², the
//! energy of an apex at 1 m and 5 m/s (1784.8 J), k = 5–50 kN/m, and angles of attack
//! 50°–80° in steps of 0.25°.
//!
//! ```toml
//! [body]
//! mass = 80.0
//! leg_length = 1.0
//! gravity = 9.81
//!
//! [energy]                 # the apex that fixes the energy and starts the survival count
//! apex_height = 1.0
//! apex_speed = 5.0
//!
//! [grid]
//! stiffness = { min = 5000.0, max = 50000.0, count = 10 }
//! angle_of_attack_deg = { min = 50.0, max = 80.0, count = 121 }
//!
//! [search]                 # see slipmap::analysis::FixedPointOptions
//! scan_points = 64
//! height_tolerance = 1e-13
//! derivative_step = 4e-3
//!
//! survival_limit = 24
//! backwards_is_failure = true
//!
//! [[methods]]              # the first is the reference of the accuracy table
//! name = "exact"
//! method = "exact"
//! ```
//! Every section is optional and defaults to the values above; the default methods are the
//! exact map and every approximate map of the accuracy study.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::body::{lossless_body, Body, BodyKeys};
use super::chunks::{build_maps, check_compared_methods, merge_chunks, run_chunks, write_outputs};
use super::config::{default_methods, ConfigFile, MethodConfig};
use super::grid::Axis;
use super::reproduce::RunOptions;
use crate::analysis::{FailureRule, FixedPointOptions, StabilityGrid};
use crate::error::SlipError;
use crate::io::io_error;
use crate::model::ApexState;
use crate::stance::exact::DEFAULT_TOLERANCE;
use crate::stance::MethodSpec;

/// An apex given by height and speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApexConfig {
    /// `y_a` (m).
    pub apex_height: f64,
    /// `ẋ_a` (m/s).
    pub apex_speed: f64,
}

impl ApexConfig {
    /// The apex.
    pub fn apex(&self) -> Result<ApexState, SlipError> {
        ApexState::new(self.apex_height, self.apex_speed)
    }
}

/// The grid of the gaits study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitsGrid {
    /// Leg stiffness `k` (N/m).
    pub stiffness: Axis,
    /// Angle of attack `α0 = 90° − θ_td` (degrees from the horizontal).
    pub angle_of_attack_deg: Axis,
}

/// A gaits study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitsConfig {
    /// The body (its leg stiffness is the grid's, its leg lossless).
    #[serde(deserialize_with = "lossless_body")]
    pub body: Body,
    /// The apex that fixes the energy and starts the survival count.
    pub energy: ApexConfig,
    /// The grid.
    pub grid: GaitsGrid,
    /// The fixed-point search.
    pub search: FixedPointOptions,
    /// Strides counted at most by the survival count.
    pub survival_limit: usize,
    /// Running backwards ends the survival count.
    pub backwards_is_failure: bool,
    /// The maps, the reference first.
    pub methods: Vec<MethodConfig>,
}

/// The exact map first (the reference), then the accuracy study's approximate maps.
pub fn methods_with_exact() -> Vec<MethodConfig> {
    let mut methods = vec![MethodConfig {
        name: "exact".into(),
        spec: MethodSpec::Exact {
            tolerance: DEFAULT_TOLERANCE,
        },
    }];
    methods.extend(default_methods());
    methods
}

impl Default for GaitsConfig {
    fn default() -> Self {
        GaitsConfig {
            body: Body::RUNNER,
            energy: ApexConfig {
                apex_height: 1.0,
                apex_speed: 5.0,
            },
            grid: GaitsGrid {
                stiffness: Axis::new(5000.0, 50_000.0, 10),
                angle_of_attack_deg: Axis::new(50.0, 80.0, 121),
            },
            search: FixedPointOptions::default(),
            survival_limit: 24,
            backwards_is_failure: FailureRule::default().backwards_is_failure,
            methods: methods_with_exact(),
        }
    }
}

impl ConfigFile for GaitsConfig {
    fn check(&self) -> Result<(), SlipError> {
        self.grid.stiffness.check("grid.stiffness")?;
        self.grid
            .angle_of_attack_deg
            .check("grid.angle_of_attack_deg")?;
        for aoa in self.grid.angle_of_attack_deg.values() {
            crate::flight::check_touchdown_angle(crate::analysis::touchdown_angle(aoa))?;
        }
        self.body.check_keys(BodyKeys::Lossless)?;
        for k in self.grid.stiffness.values() {
            self.body.params_with(k)?;
        }
        self.energy.apex()?;
        self.search.check()?;
        if self.survival_limit == 0 {
            return Err(SlipError::invalid(
                "survival_limit",
                0.0,
                "must be at least 1 stride",
            ));
        }
        check_compared_methods(&self.methods)
    }
}

impl GaitsConfig {
    /// The stability grid of this configuration.
    pub fn grid(&self) -> Result<StabilityGrid, SlipError> {
        self.check()?;
        Ok(StabilityGrid {
            params: self.body.params_with(self.grid.stiffness.min)?,
            start: self.energy.apex()?,
            stiffness: self.grid.stiffness.values(),
            angle_of_attack_deg: self.grid.angle_of_attack_deg.values(),
            options: self.search,
            survival_limit: self.survival_limit,
            rule: FailureRule {
                backwards_is_failure: self.backwards_is_failure,
            },
        })
    }

    /// The total energy `E` (J).
    pub fn energy(&self) -> Result<f64, SlipError> {
        let level = crate::analysis::EnergyLevel::of_apex(
            self.body.params_with(self.grid.stiffness.min)?,
            &self.energy.apex()?,
        )?;
        Ok(level.energy())
    }

    /// Units of progress of a whole run: one per (method, cell).
    pub fn work(&self) -> u64 {
        (self.methods.len() * self.grid.stiffness.count * self.grid.angle_of_attack_deg.count)
            as u64
    }
}

/// One periodic gait of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaitPoint {
    /// Apex height of the gait (m).
    pub apex_height: f64,
    /// Apex speed of the gait (m/s).
    pub apex_speed: f64,
    /// `y' − y` fed back through the map (m).
    pub residual: f64,
    /// The multiplier `λ`, when it could be computed.
    pub multiplier: Option<f64>,
    /// Its estimated error.
    pub multiplier_error: Option<f64>,
    /// `|λ| < 1`.
    pub stable: bool,
}

/// One (method, stiffness, angle of attack) of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitRecord {
    /// The method's name.
    pub method: String,
    /// `k` (N/m).
    pub stiffness: f64,
    /// `α0` (degrees).
    pub angle_of_attack_deg: f64,
    /// `θ_td` (rad).
    pub touchdown_angle: f64,
    /// Every gait, in increasing height.
    pub gaits: Vec<GaitPoint>,
    /// Strides survived from the energy's apex.
    pub survived_strides: usize,
}

impl GaitRecord {
    /// The self-stable gait (the lowest, if several).
    pub fn stable(&self) -> Option<&GaitPoint> {
        self.gaits.iter().find(|g| g.stable)
    }
}

/// How well one method predicts the reference's stability over the grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilityAccuracy {
    /// The method.
    pub method: String,
    /// Cells compared.
    pub cells: usize,
    /// Cells the reference finds stable.
    pub reference_stable: usize,
    /// Cells the method finds stable.
    pub method_stable: usize,
    /// Stable in one and not in the other.
    pub classified_differently: usize,
    /// Cells stable in both.
    pub both_stable: usize,
    /// Mean and maximum `|y*_method − y*_reference|` of the stable gaits (m), over both.
    pub height_error: Option<(f64, f64)>,
    /// Mean and maximum `|λ_method − λ_reference|`, over both.
    pub multiplier_error: Option<(f64, f64)>,
}

fn mean_max(values: &[f64]) -> Option<(f64, f64)> {
    (!values.is_empty()).then(|| {
        (
            values.iter().sum::<f64>() / values.len() as f64,
            values.iter().cloned().fold(0.0, f64::max),
        )
    })
}

/// The accuracy of each method against the first one of `methods`, over `records` (each
/// method's cells in the same order).
pub fn stability_accuracy(methods: &[String], records: &[GaitRecord]) -> Vec<StabilityAccuracy> {
    let of =
        |name: &str| -> Vec<&GaitRecord> { records.iter().filter(|r| r.method == name).collect() };
    let Some(reference) = methods.first() else {
        return Vec::new();
    };
    let truth = of(reference);
    methods[1..]
        .iter()
        .map(|name| {
            let cells = of(name);
            let (mut heights, mut lambdas, mut different) = (Vec::new(), Vec::new(), 0);
            for (t, c) in truth.iter().zip(&cells) {
                match (t.stable(), c.stable()) {
                    (Some(a), Some(b)) => {
                        heights.push((a.apex_height - b.apex_height).abs());
                        if let (Some(la), Some(lb)) = (a.multiplier, b.multiplier) {
                            lambdas.push((la - lb).abs());
                        }
                    }
                    (None, None) => {}
                    _ => different += 1,
                }
            }
            StabilityAccuracy {
                method: name.clone(),
                cells: cells.len(),
                reference_stable: truth.iter().filter(|r| r.stable().is_some()).count(),
                method_stable: cells.iter().filter(|r| r.stable().is_some()).count(),
                classified_differently: different,
                both_stable: heights.len(),
                height_error: mean_max(&heights),
                multiplier_error: mean_max(&lambdas),
            }
        })
        .collect()
}

/// The stable band of one stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StableBand {
    /// `k` (N/m).
    pub stiffness: f64,
    /// The smallest and largest stable `α0` (degrees), if any.
    pub range: Option<(f64, f64)>,
    /// Every cell between them is stable.
    pub contiguous: bool,
}

/// The stable band of each stiffness of `method`.
pub fn stable_bands(records: &[GaitRecord], method: &str) -> Vec<StableBand> {
    let mut bands: Vec<(f64, Vec<(f64, bool)>)> = Vec::new();
    for r in records.iter().filter(|r| r.method == method) {
        if bands.last().is_none_or(|(k, _)| *k != r.stiffness) {
            bands.push((r.stiffness, Vec::new()));
        }
        let cells = &mut bands.last_mut().expect("pushed").1;
        cells.push((r.angle_of_attack_deg, r.stable().is_some()));
    }
    bands
        .into_iter()
        .map(|(stiffness, cells)| {
            let stable: Vec<usize> = (0..cells.len()).filter(|&i| cells[i].1).collect();
            let ends = stable.first().zip(stable.last());
            StableBand {
                stiffness,
                range: ends.map(|(&a, &b)| (cells[a].0, cells[b].0)),
                contiguous: ends.is_some_and(|(&a, &b)| stable.len() == b - a + 1),
            }
        })
        .collect()
}

/// What a finished run produced.
pub struct GaitsRun {
    /// Every record (`None` for a shard).
    pub records: Option<Vec<GaitRecord>>,
    /// The reference method's name.
    pub reference: String,
    /// Each other method against the reference (empty for a shard).
    pub accuracy: Vec<StabilityAccuracy>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Runs the study of `config` into `out_dir`: `gaits.csv`, `report.md`, `gaits.toml` and the
/// figures, or for a shard only its chunks (one chunk per stiffness). `progress` receives one
/// unit per (method, cell).
pub fn run_gaits(
    config: &GaitsConfig,
    out_dir: &Path,
    options: RunOptions,
    progress: &(dyn Fn(u64) + Sync),
    on_chunk: &mut dyn FnMut(usize),
) -> Result<GaitsRun, SlipError> {
    let grid = config.grid()?;
    let maps = build_maps(&config.methods)?;
    let angles = grid.angle_of_attack_deg.len();
    let per_chunk = (config.methods.len() * angles) as u64;
    let records = run_chunks(
        "gaits",
        config,
        grid.stiffness.len(),
        out_dir,
        options,
        |chunk| {
            let mut out = Vec::new();
            for (m, map) in config.methods.iter().zip(&maps) {
                let cells =
                    grid.cells(map.as_ref(), chunk * angles..(chunk + 1) * angles, progress)?;
                out.extend(cells.into_iter().map(|c| record(&m.name, c)));
            }
            Ok(out)
        },
        |_| progress(per_chunk),
        on_chunk,
    )?;
    match records {
        None => Ok(GaitsRun {
            records: None,
            reference: config.methods[0].name.clone(),
            accuracy: Vec::new(),
            files: vec![out_dir.join(super::reproduce::CHUNK_DIR)],
        }),
        Some(records) => write_gaits(config, order(config, records), out_dir),
    }
}

/// Combines the shards of `slipmap gaits --shard` into the final files in `out_dir`.
pub fn merge_gaits(dirs: &[PathBuf], out_dir: &Path) -> Result<GaitsRun, SlipError> {
    let (config, records): (GaitsConfig, Vec<GaitRecord>) = merge_chunks("gaits", dirs)?;
    write_gaits(&config, order(&config, records), out_dir)
}

fn record(method: &str, c: crate::analysis::GaitCell) -> GaitRecord {
    GaitRecord {
        method: method.to_string(),
        stiffness: c.stiffness,
        angle_of_attack_deg: c.angle_of_attack_deg,
        touchdown_angle: c.touchdown_angle,
        gaits: c
            .fixed_points
            .iter()
            .map(|g| GaitPoint {
                apex_height: g.apex.height(),
                apex_speed: g.apex.speed(),
                residual: g.residual,
                multiplier: g.multiplier.map(|m| m.value),
                multiplier_error: g.multiplier.map(|m| m.error),
                stable: g.is_stable(),
            })
            .collect(),
        survived_strides: c.survived_strides,
    }
}

/// Method-major order (chunks are stiffness-major): stable sort by the method's position.
fn order(config: &GaitsConfig, mut records: Vec<GaitRecord>) -> Vec<GaitRecord> {
    let position = |name: &str| config.methods.iter().position(|m| m.name == name);
    records.sort_by_key(|r| position(&r.method));
    records
}

/// The columns of `gaits.csv`.
pub const GAITS_COLUMNS: [&str; 11] = [
    "method",
    "stiffness",
    "angle_of_attack_deg",
    "touchdown_angle",
    "apex_height",
    "apex_speed",
    "multiplier",
    "stable",
    "survived_strides",
    "multiplier_error",
    "residual",
];

/// `gaits.csv`: one row per (method, stiffness, angle of attack, gait), and one with empty
/// gait columns for a cell without a gait.
pub fn gaits_csv(records: &[GaitRecord]) -> String {
    let num = crate::io::optional_cell;
    let mut s = GAITS_COLUMNS.join(",");
    s.push('\n');
    for r in records {
        let head = format!(
            "{},{},{},{}",
            r.method, r.stiffness, r.angle_of_attack_deg, r.touchdown_angle
        );
        if r.gaits.is_empty() {
            let _ = writeln!(s, "{head},,,,false,{},,", r.survived_strides);
        }
        for g in &r.gaits {
            let _ = writeln!(
                s,
                "{head},{},{},{},{},{},{},{}",
                g.apex_height,
                g.apex_speed,
                num(g.multiplier),
                g.stable,
                r.survived_strides,
                num(g.multiplier_error),
                g.residual
            );
        }
    }
    s
}

fn write_gaits(
    config: &GaitsConfig,
    records: Vec<GaitRecord>,
    out_dir: &Path,
) -> Result<GaitsRun, SlipError> {
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    let names: Vec<String> = config.methods.iter().map(|m| m.name.clone()).collect();
    let accuracy = stability_accuracy(&names, &records);
    // Without the `figures` feature the study writes its tables and report only.
    #[cfg(feature = "figures")]
    let figures = super::figures::gaits::render_gaits(config, &records, out_dir)?;
    #[cfg(not(feature = "figures"))]
    let figures: Vec<(&str, &str)> = Vec::new();
    let files = write_outputs(
        out_dir,
        figures.iter().map(|(stem, _)| stem),
        &[
            ("gaits.csv", gaits_csv(&records)),
            ("gaits.toml", config.to_toml()),
            (
                "report.md",
                gaits_report(config, &records, &accuracy, &figures)?,
            ),
        ],
    )?;
    Ok(GaitsRun {
        records: Some(records),
        reference: names[0].clone(),
        accuracy,
        files,
    })
}

/// `a (b)` for the mean and maximum of an error, or `–`.
pub(crate) fn mean_max_cell(v: Option<(f64, f64)>, digits: usize) -> String {
    v.map_or("–".into(), |(mean, max)| {
        format!("{mean:.digits$e} / {max:.digits$e}")
    })
}

fn gaits_report(
    config: &GaitsConfig,
    records: &[GaitRecord],
    accuracy: &[StabilityAccuracy],
    figures: &[(&str, &str)],
) -> Result<String, SlipError> {
    let mut s = String::new();
    let reference = &config.methods[0].name;
    let _ = writeln!(
        s,
        "# Periodic gaits and self-stability\n\nslipmap {} · m = {} kg, l0 = {} m, g = {} m/s², \
         energy E = {:.4} J (an apex at {} m and {} m/s), k {}–{} N/m ({} values), α0 {}°–{}° \
         ({} values). A gait is self-stable when its multiplier |λ| < 1; survival counts the \
         strides (at most {}) from the energy's apex.\n",
        env!("CARGO_PKG_VERSION"),
        config.body.mass,
        config.body.leg_length,
        config.body.gravity,
        config.energy()?,
        config.energy.apex_height,
        config.energy.apex_speed,
        config.grid.stiffness.min,
        config.grid.stiffness.max,
        config.grid.stiffness.count,
        config.grid.angle_of_attack_deg.min,
        config.grid.angle_of_attack_deg.max,
        config.grid.angle_of_attack_deg.count,
        config.survival_limit,
    );
    let _ = writeln!(
        s,
        "## Accuracy of stability prediction (against `{reference}`)\n\n| method | stable cells \
         | classified differently | stable in both | fixed-point height error (m), mean / max \
         | λ error, mean / max |\n|---|---:|---:|---:|---:|---:|"
    );
    for a in accuracy {
        let _ = writeln!(
            s,
            "| {} | {} (reference {}) | {} of {} | {} | {} | {} |",
            a.method,
            a.method_stable,
            a.reference_stable,
            a.classified_differently,
            a.cells,
            a.both_stable,
            mean_max_cell(a.height_error, 2),
            mean_max_cell(a.multiplier_error, 2)
        );
    }
    let _ = writeln!(
        s,
        "\n## Stable bands of `{reference}` (α0 in degrees)\n\n| k (N/m) | stable α0 | contiguous |\n|---:|---|---|"
    );
    for band in stable_bands(records, reference) {
        let k = band.stiffness;
        let _ = match band.range {
            Some((a, b)) => writeln!(
                s,
                "| {k} | {a}–{b} | {} |",
                if band.contiguous { "yes" } else { "no" }
            ),
            None => writeln!(s, "| {k} | none | |"),
        };
    }
    let worst = records
        .iter()
        .filter(|r| r.method == *reference)
        .flat_map(|r| &r.gaits)
        .map(|g| g.residual.abs())
        .fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "\nLargest |y' − y| of a `{reference}` gait fed back through the map: {worst:.1e} m.\n"
    );
    let _ = writeln!(s, "## Figures\n");
    for (stem, caption) in figures {
        let _ = writeln!(s, "![{caption}]({stem}.png)\n\n*{caption}*\n");
    }
    let _ = writeln!(
        s,
        "Rerun: `slipmap gaits{}`.",
        config.rerun_command("", " --config gaits.toml")
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_seyfarths_setup_and_round_trips() {
        let c = GaitsConfig::default();
        assert!((c.energy().unwrap() - 1784.8).abs() < 1e-9);
        assert_eq!(GaitsConfig::from_toml("").unwrap(), c);
        assert_eq!(GaitsConfig::from_toml(&c.to_toml()).unwrap(), c);
        let e = GaitsConfig::from_toml("[grid]\nstiffness = { min = 1.0, max = 0.5, count = 2 }\nangle_of_attack_deg = { min = 60.0, max = 70.0, count = 2 }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("grid.stiffness"), "{e}");
        let e = GaitsConfig::from_toml("survival_limt = 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("survival_limt") && e.contains("line 1"), "{e}");
        // The grid sets the stiffness, and the energy is fixed: a lossless leg.
        for (extra, leg_length, wanted) in [
            (
                "stiffness = 1e4\n",
                1.0,
                "line 2: invalid body.stiffness = 10000",
            ),
            (
                "damping_ratio = 0.1\n",
                1.0,
                "line 2: invalid body.damping_ratio = 0.1",
            ),
            (
                "energy_input = 1.0\n",
                1.0,
                "line 2: invalid body.energy_input = 1",
            ),
            ("", -1.0, "line 4: invalid body.leg_length = -1"),
        ] {
            let text = format!(
                "survival_limit = 3\n[body]\n{extra}mass = 80.0\nleg_length = {leg_length:?}\n\
                 gravity = 9.81\n"
            );
            let e = GaitsConfig::from_toml(&text).unwrap_err().to_string();
            assert!(e.contains(wanted), "{text:?}: {e}");
        }
    }
}
