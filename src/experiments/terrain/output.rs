//! Terrain experiment files: `runs.csv` (written and read back exactly), `summary.csv`,
//! `strides.csv` and `report.md`.

use std::fmt::Write as _;
use std::io::{Read, Write};

use serde::{Deserialize, Serialize};

use super::Experiment;
use crate::control::closed_loop::{Trial, TrialOutcome};
use crate::control::ControllerSpec;
use crate::error::SlipError;
use crate::io::{csv_text, optional_cell};
use crate::terrain::{Landing, Terrain};

/// One row of `runs.csv`: one trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// Controller key.
    pub controller: String,
    /// Controller kind (`fixed-angle`, `retraction`, `deadbeat`).
    pub kind: String,
    /// The controller's model map (`-` without one).
    pub model: String,
    /// Roughness (fraction of `l0`).
    pub roughness: f64,
    /// Trial index.
    pub trial: usize,
    /// Strides that reached their next apex.
    pub strides_survived: usize,
    /// `completed` or how the trial ended.
    pub outcome: String,
    /// RMS apex-height error over the reached apexes (m; empty before any).
    pub rms_apex_error: Option<f64>,
    /// RMS apex-height error over the reached apexes whose target was not reported
    /// unreachable (m; empty without any).
    pub rms_apex_error_reachable: Option<f64>,
    /// Apexes reached whose target was not reported unreachable.
    pub reachable_apexes: usize,
    /// Strides whose target the controller reported unreachable.
    pub unreachable_strides: usize,
    /// Model evaluations per decision.
    pub model_evaluations_per_stride: f64,
    /// Wall-clock time per decision (µs): the one column that changes between runs.
    pub controller_us_per_stride: f64,
}

impl RunRow {
    /// The row of `trial`.
    pub fn new(
        key: &str,
        spec: &ControllerSpec,
        roughness: f64,
        index: usize,
        trial: &Trial,
    ) -> Self {
        let decisions = trial.decisions().max(1) as f64;
        RunRow {
            controller: key.to_string(),
            kind: spec.kind().to_string(),
            model: spec.model_name().to_string(),
            roughness,
            trial: index,
            strides_survived: trial.survived,
            outcome: trial.outcome.as_str().to_string(),
            rms_apex_error: trial.rms_error(),
            rms_apex_error_reachable: trial.reachable_rms_error(),
            reachable_apexes: trial.reachable_apexes,
            unreachable_strides: trial.unreachable,
            model_evaluations_per_stride: trial.model_evaluations as f64 / decisions,
            controller_us_per_stride: 1e6 * trial.decision_seconds / decisions,
        }
    }

    /// Sum of squared apex-height errors of the trial (m²), back from its RMS.
    fn squared_error_sum(&self) -> f64 {
        self.rms_apex_error
            .map_or(0.0, |e| e * e * self.strides_survived as f64)
    }

    /// The same over the apexes whose target was not reported unreachable.
    fn reachable_squared_error_sum(&self) -> f64 {
        self.rms_apex_error_reachable
            .map_or(0.0, |e| e * e * self.reachable_apexes as f64)
    }
}

fn csv_error(e: impl std::fmt::Display) -> SlipError {
    SlipError::file("runs.csv", e)
}

/// Writes `rows` with a header.
pub fn write_runs<W: Write>(out: W, rows: &[RunRow]) -> Result<(), SlipError> {
    let mut w = csv::Writer::from_writer(out);
    for row in rows {
        w.serialize(row).map_err(csv_error)?;
    }
    if rows.is_empty() {
        w.write_record(RUN_COLUMNS).map_err(csv_error)?;
    }
    w.flush().map_err(csv_error)
}

/// The columns of `runs.csv`.
pub const RUN_COLUMNS: [&str; 13] = [
    "controller",
    "kind",
    "model",
    "roughness",
    "trial",
    "strides_survived",
    "outcome",
    "rms_apex_error",
    "rms_apex_error_reachable",
    "reachable_apexes",
    "unreachable_strides",
    "model_evaluations_per_stride",
    "controller_us_per_stride",
];

/// Reads rows written by [`write_runs`].
pub fn read_runs<R: Read>(input: R) -> Result<Vec<RunRow>, SlipError> {
    let mut r = csv::Reader::from_reader(input);
    let rows: Vec<RunRow> = r
        .deserialize()
        .collect::<Result<_, _>>()
        .map_err(csv_error)?;
    if let Some(bad) = rows
        .iter()
        .find(|row| TrialOutcome::from_name(&row.outcome).is_none())
    {
        return Err(csv_error(format!("unknown outcome {:?}", bad.outcome)));
    }
    Ok(rows)
}

/// The statistics of one controller at one roughness.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSummary {
    /// Controller key.
    pub controller: String,
    /// Roughness (fraction of `l0`).
    pub roughness: f64,
    /// Trials.
    pub trials: usize,
    /// Fraction of trials that completed every stride.
    pub success_rate: f64,
    /// RMS apex-height error over every apex reached in every trial (m).
    pub rms_apex_error: Option<f64>,
    /// The same over the apexes whose target was not reported unreachable: the model's own
    /// error (m).
    pub rms_apex_error_reachable: Option<f64>,
    /// Mean strides survived.
    pub mean_strides_survived: f64,
    /// Fraction of decisions whose target was reported unreachable.
    pub unreachable_fraction: f64,
    /// Mean model evaluations per decision.
    pub model_evaluations_per_stride: f64,
    /// Mean wall-clock time per decision (µs).
    pub controller_us_per_stride: f64,
}

/// One summary per controller (in `keys` order) and roughness.
pub fn summarize(keys: &[String], roughness: &[f64], rows: &[RunRow]) -> Vec<PointSummary> {
    let mut out = Vec::with_capacity(keys.len() * roughness.len());
    for key in keys {
        for &r in roughness {
            let point: Vec<&RunRow> = rows
                .iter()
                .filter(|row| row.controller == *key && row.roughness == r)
                .collect();
            let n = point.len().max(1) as f64;
            let apexes: usize = point.iter().map(|row| row.strides_survived).sum();
            let decisions: f64 = point
                .iter()
                .map(|row| (row.strides_survived + usize::from(row.outcome != "completed")) as f64)
                .sum();
            let weighted = |f: fn(&RunRow) -> f64| {
                point
                    .iter()
                    .map(|row| {
                        f(row)
                            * (row.strides_survived + usize::from(row.outcome != "completed"))
                                as f64
                    })
                    .sum::<f64>()
                    / decisions.max(1.0)
            };
            out.push(PointSummary {
                controller: key.clone(),
                roughness: r,
                trials: point.len(),
                success_rate: point
                    .iter()
                    .filter(|row| row.outcome == "completed")
                    .count() as f64
                    / n,
                rms_apex_error: (apexes > 0).then(|| {
                    (point.iter().map(|row| row.squared_error_sum()).sum::<f64>() / apexes as f64)
                        .sqrt()
                }),
                rms_apex_error_reachable: {
                    let n: usize = point.iter().map(|row| row.reachable_apexes).sum();
                    (n > 0).then(|| {
                        (point
                            .iter()
                            .map(|row| row.reachable_squared_error_sum())
                            .sum::<f64>()
                            / n as f64)
                            .sqrt()
                    })
                },
                mean_strides_survived: apexes as f64 / n,
                unreachable_fraction: point
                    .iter()
                    .map(|row| row.unreachable_strides as f64)
                    .sum::<f64>()
                    / decisions.max(1.0),
                model_evaluations_per_stride: weighted(|row| row.model_evaluations_per_stride),
                controller_us_per_stride: weighted(|row| row.controller_us_per_stride),
            });
        }
    }
    out
}

/// `summary.csv`: one row per point.
pub fn summary_csv(summary: &[PointSummary]) -> Result<String, SlipError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for s in summary {
        w.serialize(s).map_err(csv_error)?;
    }
    String::from_utf8(w.into_inner().map_err(csv_error)?).map_err(csv_error)
}

/// `strides.csv`: the example trial, one row per stride (no wall-clock column: the same bytes
/// every run).
pub fn strides_csv(
    experiment: &Experiment,
    trial: &Trial,
    terrain: &Terrain,
) -> Result<String, SlipError> {
    let header = [
        "stride",
        "t",
        "x",
        "apex_height",
        "ground_under_apex",
        "apex_speed",
        "touchdown_angle",
        "landing_level",
        "toe_x",
        "aim",
        "predicted_miss",
        "model_evaluations",
        "end",
        "next_apex_height",
        "apex_height_error",
    ];
    let rows = trial.strides.iter().enumerate().map(|(i, s)| {
        let level = match s.step.landing {
            Landing::On { level, .. } => Some(level),
            _ => None,
        };
        let toe_x = s.step.step.map(|st| s.start.x + st.touchdown.toe_x);
        let next = s.step.next.map(|n| n.height_above(terrain));
        [
            i.to_string(),
            s.start.t.to_string(),
            s.start.x.to_string(),
            s.start.height_above(terrain).to_string(),
            terrain.height_at(s.start.x).to_string(),
            s.start.speed.to_string(),
            optional_cell(s.touchdown_angle()),
            optional_cell(level),
            optional_cell(toe_x),
            s.command.aim.name().to_string(),
            optional_cell(s.command.aim.predicted_miss()),
            s.command.model_evaluations.to_string(),
            s.step.end.to_string(),
            optional_cell(next),
            optional_cell(next.map(|h| h - experiment.target_height())),
        ]
    });
    csv_text("strides.csv", &header, rows)
}

/// The summary at the roughness nearest `r`.
fn at<'a>(summary: &'a [PointSummary], key: &str, r: f64) -> Option<&'a PointSummary> {
    summary
        .iter()
        .filter(|s| s.controller == key)
        .min_by(|a, b| (a.roughness - r).abs().total_cmp(&(b.roughness - r).abs()))
}

/// `report.md`: what was run, the table per controller and roughness, and the figures.
pub fn report_markdown(
    experiment: &Experiment,
    summary: &[PointSummary],
    figures: &[(&str, &str)],
    command: &str,
) -> String {
    let c = experiment.config();
    let b = &c.body;
    let mut s = String::new();
    let _ = writeln!(s, "# Running over rough terrain\n");
    let _ = writeln!(
        s,
        "Rerun with `{command}`. The plant is the exact stance; each deadbeat controller uses \
         the named map as its model.\n"
    );
    let _ = writeln!(
        s,
        "Body m = {} kg, l0 = {} m, k = {} N/m, g = {} m/s²; start apex {} m at {} m/s; \
         nominal (neutral) touchdown angle {:.6} rad. Target: {:?}. {} trials of {} strides per \
         point, seed {}.\n",
        b.mass,
        b.leg_length,
        experiment.params().stiffness(),
        b.gravity,
        c.start.apex_height,
        c.start.apex_speed,
        experiment.nominal().angle,
        c.target,
        c.trials,
        c.strides,
        c.seed
    );
    let roughness = experiment.roughness();
    let header: String = roughness
        .iter()
        .map(|r| format!(" {:.0} % |", 100.0 * r))
        .collect();
    let rule: String = roughness.iter().map(|_| "---:|").collect();
    for (title, cell) in [
        (
            "Success rate (trials that completed every stride)",
            (|p: &PointSummary| format!("{:.0} %", 100.0 * p.success_rate))
                as fn(&PointSummary) -> String,
        ),
        ("RMS apex-height error (mm, over every apex reached)", |p| {
            p.rms_apex_error
                .map_or("–".into(), |e| format!("{:.3}", 1e3 * e))
        }),
        (
            "RMS apex-height error where the target was reachable (mm: the model's own error)",
            |p| {
                p.rms_apex_error_reachable
                    .map_or("–".into(), |e| format!("{:.3}", 1e3 * e))
            },
        ),
        ("Mean strides survived", |p| {
            format!("{:.1}", p.mean_strides_survived)
        }),
        ("Targets reported unreachable (fraction of strides)", |p| {
            format!("{:.3}", p.unreachable_fraction)
        }),
    ] {
        let _ = writeln!(
            s,
            "## {title}\n\n| controller \\ roughness |{header}\n|---|{rule}"
        );
        for key in &experiment.keys {
            let cells: String = roughness
                .iter()
                .map(|&r| format!(" {} |", at(summary, key, r).map_or("–".into(), cell)))
                .collect();
            let _ = writeln!(s, "| {key} |{cells}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "## Controller cost\n\n| controller | model evaluations per stride |\n|---|---:|"
    );
    for key in &experiment.keys {
        let points: Vec<&PointSummary> = summary.iter().filter(|p| p.controller == *key).collect();
        let n = points.len().max(1) as f64;
        let evals = points
            .iter()
            .map(|p| p.model_evaluations_per_stride)
            .sum::<f64>()
            / n;
        let _ = writeln!(s, "| {key} | {evals:.1} |");
    }
    let _ = writeln!(
        s,
        "\nThe wall-clock time per decision of this run is in `summary.csv` and `runs.csv` (it \
         varies between runs and machines: the one column that does); `cargo bench -p slipmap-benches --bench \
         control` measures it on one core.\n"
    );
    let _ = writeln!(s, "## Figures\n");
    for (stem, caption) in figures {
        let _ = writeln!(s, "![{stem}]({stem}.png)\n\n{caption}\n");
    }
    s
}
