//! `slipmap speed-control` as library calls: the speed controller ([`SpeedControl`]) follows a
//! schedule of commanded apex speeds (and heights) on flat ground against the exact damped
//! plant (SPEC §6.2), and the response to each change is measured.
//!
//! The configuration (TOML, every section optional; the built-in run is
//! `docs/speed-control.toml`):
//!
//! ```toml
//! within = 0.01             # a speed counts as reached within this fraction of its target
//!
//! [body]                    # Seyfarth's human-like runner with a damped leg
//! mass = 80.0
//! leg_length = 1.0
//! stiffness = 20000.0
//! gravity = 9.81
//! damping_ratio = 0.1       # ζ = c / (2 sqrt(k m))
//! liftoff = "rest-length"   # or "zero-force"
//!
//! [start]                   # the first apex
//! apex_height = 1.0
//! apex_speed = 3.0
//!
//! [[schedule]]              # each commanded apex held for `strides` strides
//! strides = 8
//! speed = 3.0
//! # apex_height = 1.0       # default: the start's apex height
//!
//! [controller]
//! model = { method = "damped" }   # any map that models losses
//! [controller.options]           # slipmap::control::SpeedOptions
//! min_energy_input = -inf        # J
//! max_energy_input = inf
//! ```
//!
//! Every output is a function of the configuration alone: `strides.csv`, `report.md`, the
//! figure `speed_control` (PNG and SVG, with the `figures` feature) and `speed-control.toml`
//! (which `slipmap speed-control --config speed-control.toml` reruns).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::body::{damped_body, Body, BodyKeys};
use super::chunks::write_outputs;
use super::config::ConfigFile;
use super::terrain::config::Start;
use crate::control::closed_loop::{run_trial, Trial, TrialOutcome};
use crate::control::spec::Nominal;
use crate::control::speed::{ApexTarget, SpeedControl, SpeedOptions, SpeedSchedule};
use crate::control::Aim;
use crate::error::{positive, SlipError};
use crate::io::{csv_text, io_error, optional_cell};
use crate::model::SlipParams;
use crate::stance::{ExactStance, MethodSpec};
use crate::terrain::{Terrain, WorldApex};

/// One segment of the schedule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Strides the target is held.
    pub strides: usize,
    /// Commanded apex speed (m/s).
    pub speed: f64,
    /// Commanded apex height (m); default: the start's apex height.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub apex_height: Option<f64>,
}

/// The controller's model and options.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerConfig {
    /// The stance map the controller predicts with.
    pub model: MethodSpec,
    /// Admissible commands and search settings.
    pub options: SpeedOptions,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            model: MethodSpec::from_name("damped").expect("a registered name"),
            options: SpeedOptions::default(),
        }
    }
}

/// The largest number of strides a run accepts (a typo guard).
const MAX_STRIDES: usize = 100_000;

/// A whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedControlConfig {
    /// A speed counts as reached within this fraction of its target.
    pub within: f64,
    /// The runner: its body and its leg's damping and liftoff rule (no energy input: the
    /// controller commands it).
    #[serde(deserialize_with = "damped_body")]
    pub body: Body,
    /// The first apex.
    pub start: Start,
    /// The commanded apexes.
    pub schedule: Vec<Segment>,
    /// The controller.
    pub controller: ControllerConfig,
}

impl Default for SpeedControlConfig {
    /// `docs/speed-control.toml`: Seyfarth's runner with `ζ = 0.1`, from 3 m/s to 5 m/s and
    /// down to 2 m/s at a held apex height of 1 m, eight strides each.
    fn default() -> Self {
        SpeedControlConfig {
            within: 0.01,
            body: Body {
                stiffness: Some(20_000.0),
                damping_ratio: Some(0.1),
                ..Body::RUNNER
            },
            start: Start {
                apex_height: 1.0,
                apex_speed: 3.0,
            },
            schedule: [3.0, 5.0, 2.0]
                .map(|speed| Segment {
                    strides: 8,
                    speed,
                    apex_height: None,
                })
                .to_vec(),
            controller: ControllerConfig::default(),
        }
    }
}

impl ConfigFile for SpeedControlConfig {
    fn check(&self) -> Result<(), SlipError> {
        let w = positive("within", self.within)?;
        if w >= 1.0 {
            return Err(SlipError::invalid(
                "within",
                w,
                "must be below 1 (a fraction)",
            ));
        }
        self.body.check_keys(BodyKeys::Damped)?;
        self.body.params()?;
        self.start.apex()?;
        let schedule = self.schedule()?;
        if schedule.strides() > MAX_STRIDES {
            return Err(SlipError::invalid(
                "schedule_strides",
                schedule.strides() as f64,
                format!("the schedule's strides add up to more than {MAX_STRIDES}"),
            ));
        }
        // The controller checks its model and options as it is built.
        SpeedControl::new(
            self.controller.model.build()?,
            schedule,
            0.0,
            self.controller.options,
        )?;
        Ok(())
    }
}

impl SpeedControlConfig {
    /// The schedule, validated.
    pub fn schedule(&self) -> Result<SpeedSchedule, SlipError> {
        SpeedSchedule::new(
            self.schedule
                .iter()
                .map(|s| {
                    let target = ApexTarget {
                        height: s.apex_height.unwrap_or(self.start.apex_height),
                        speed: s.speed,
                    };
                    (s.strides, target)
                })
                .collect(),
        )
    }
}

/// The response of the run to one segment of the schedule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Response {
    /// The segment's first stride.
    pub stride: usize,
    /// The segment's strides.
    pub strides: usize,
    /// The commanded speed before (the start's speed for the first segment) (m/s).
    pub from_speed: f64,
    /// The segment's target.
    pub target: ApexTarget,
    /// Strides into the segment until the apex speed is within the tolerance of the target
    /// and stays there to the segment's end (`None`: not by its end).
    pub strides_to_within: Option<usize>,
    /// The largest excursion of the apex speed beyond the target, in % of the commanded change
    /// (0 when it never passes the target; `None` without a change).
    pub overshoot_percent: Option<f64>,
    /// The largest `|y_a − y*|` over the segment's apexes (m).
    pub max_height_error: f64,
    /// The largest `|ẋ_a − ẋ*|` over the segment's last half (m/s): the regulation error once
    /// settled.
    pub settled_speed_error: f64,
    /// Strides of the segment whose target the controller reported unreachable.
    pub unreachable: usize,
}

/// Each segment's response in `trial` (a trial that ended early gives the segments it
/// reached, the last one cut short).
pub fn responses(
    trial: &Trial,
    schedule: &SpeedSchedule,
    start_speed: f64,
    within: f64,
) -> Vec<Response> {
    let terrain = Terrain::flat();
    let mut out = Vec::new();
    let (mut first, mut from_speed) = (0, start_speed);
    for &(strides, target) in schedule.segments() {
        let strides_here = trial.strides.iter().skip(first).take(strides);
        let apexes: Vec<(WorldApex, bool)> = strides_here
            .map_while(|s| {
                let unreachable = matches!(s.command.aim, Aim::Unreachable { .. });
                s.step.next.map(|n| (n, unreachable))
            })
            .collect();
        if apexes.is_empty() {
            break;
        }
        let ok = |a: &WorldApex| (a.speed - target.speed).abs() <= within * target.speed;
        let strides_to_within = (apexes.len() == strides)
            .then(|| {
                apexes
                    .iter()
                    .rposition(|(a, _)| !ok(a))
                    .map_or(1, |i| i + 2)
            })
            .filter(|&n| n <= strides);
        let change = target.speed - from_speed;
        let overshoot_percent = (change != 0.0).then(|| {
            let beyond = apexes
                .iter()
                .map(|(a, _)| change.signum() * (a.speed - target.speed))
                .fold(0.0, f64::max);
            100.0 * beyond / change.abs()
        });
        let fold_max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max);
        out.push(Response {
            stride: first,
            strides,
            from_speed,
            target,
            strides_to_within,
            overshoot_percent,
            max_height_error: fold_max(
                &mut apexes
                    .iter()
                    .map(|(a, _)| (a.height_above(&terrain) - target.height).abs()),
            ),
            settled_speed_error: fold_max(
                &mut apexes[apexes.len() / 2..]
                    .iter()
                    .map(|(a, _)| (a.speed - target.speed).abs()),
            ),
            unreachable: apexes.iter().filter(|(_, u)| *u).count(),
        });
        first += strides;
        from_speed = target.speed;
    }
    out
}

/// A validated run, ready to go.
pub struct Experiment {
    config: SpeedControlConfig,
    params: SlipParams,
    schedule: SpeedSchedule,
    nominal: Nominal,
}

impl Experiment {
    /// Validates `config` and finds the start's (lossless) neutral angle.
    pub fn new(config: &SpeedControlConfig) -> Result<Self, SlipError> {
        config.check()?;
        // The lossless body's neutral angle starts the controller's search.
        let lossless = Body {
            damping: None,
            damping_ratio: None,
            ..config.body
        }
        .params()?;
        Ok(Experiment {
            params: config.body.params()?,
            schedule: config.schedule()?,
            nominal: Nominal::of(&lossless, &config.start.apex()?)?,
            config: config.clone(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SpeedControlConfig {
        &self.config
    }

    /// The body's parameters.
    pub fn params(&self) -> &SlipParams {
        &self.params
    }

    /// The leg's damping ratio `ζ`, as given (or from the given damping coefficient).
    pub fn damping_ratio(&self) -> f64 {
        self.config
            .body
            .damping_ratio
            .unwrap_or_else(|| self.params.damping_ratio())
    }

    /// The schedule.
    pub fn schedule(&self) -> &SpeedSchedule {
        &self.schedule
    }

    /// The lossless body's neutral touchdown angle at the start apex (rad): the first
    /// angle search starts there.
    pub fn initial_angle(&self) -> f64 {
        self.nominal.angle
    }

    /// Runs the schedule against the exact plant, every stride recorded.
    pub fn trial(&self) -> Result<Trial, SlipError> {
        let c = &self.config.controller;
        let mut controller = SpeedControl::new(
            c.model.build()?,
            self.schedule.clone(),
            self.initial_angle(),
            c.options,
        )?;
        let start = WorldApex {
            t: 0.0,
            x: 0.0,
            height: self.config.start.apex_height,
            speed: self.config.start.apex_speed,
        };
        run_trial(
            &ExactStance::default(),
            &mut controller,
            &self.params,
            &Terrain::flat(),
            &start,
            self.schedule.strides(),
            self.config.start.apex_height,
            true,
        )
    }

    /// Each segment's response in `trial`.
    pub fn responses(&self, trial: &Trial) -> Vec<Response> {
        responses(
            trial,
            &self.schedule,
            self.config.start.apex_speed,
            self.config.within,
        )
    }
}

/// What a finished run produced.
pub struct SpeedControlRun {
    /// The closed-loop trial, stride by stride.
    pub trial: Trial,
    /// Each segment's response.
    pub responses: Vec<Response>,
    /// Every file written.
    pub files: Vec<PathBuf>,
}

/// Runs `config` into `out_dir`: `strides.csv`, the figure, `report.md` and
/// `speed-control.toml`.
pub fn run(config: &SpeedControlConfig, out_dir: &Path) -> Result<SpeedControlRun, SlipError> {
    let experiment = Experiment::new(config)?;
    let trial = experiment.trial()?;
    let responses = experiment.responses(&trial);
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    #[cfg(feature = "figures")]
    let figures = vec![
        crate::experiments::figures::speed_control::render_speed_control(
            &experiment,
            &trial,
            out_dir,
        )?,
    ];
    #[cfg(not(feature = "figures"))]
    let figures: Vec<(&str, &str)> = Vec::new();
    let command = config.rerun_command(
        "slipmap speed-control   # or: slipmap speed-control --config docs/speed-control.toml",
        "slipmap speed-control --config speed-control.toml",
    );
    let files = write_outputs(
        out_dir,
        figures.iter().map(|(stem, _)| stem),
        &[
            ("strides.csv", strides_csv(&experiment, &trial)?),
            ("speed-control.toml", config.to_toml()),
            (
                "report.md",
                report_markdown(&experiment, &trial, &responses, &figures, command),
            ),
        ],
    )?;
    Ok(SpeedControlRun {
        trial,
        responses,
        files,
    })
}

/// `strides.csv`: one row per stride, with the commanded and reached apex.
pub fn strides_csv(experiment: &Experiment, trial: &Trial) -> Result<String, SlipError> {
    let header = [
        "stride",
        "t",
        "x",
        "apex_height",
        "apex_speed",
        "target_apex_height",
        "target_speed",
        "touchdown_angle",
        "energy_input",
        "aim",
        "predicted_speed_miss",
        "model_evaluations",
        "end",
        "next_apex_height",
        "next_apex_speed",
        "speed_error",
        "height_error",
    ];
    let rows = trial.strides.iter().enumerate().map(|(i, s)| {
        let target = experiment.schedule.target(i);
        let next = s.step.next;
        [
            i.to_string(),
            s.start.t.to_string(),
            s.start.x.to_string(),
            s.start.height.to_string(),
            s.start.speed.to_string(),
            target.height.to_string(),
            target.speed.to_string(),
            optional_cell(s.touchdown_angle()),
            s.command.energy_input.to_string(),
            s.command.aim.name().to_string(),
            optional_cell(s.command.aim.predicted_miss()),
            s.command.model_evaluations.to_string(),
            s.step.end.to_string(),
            optional_cell(next.map(|n| n.height)),
            optional_cell(next.map(|n| n.speed)),
            optional_cell(next.map(|n| n.speed - target.speed)),
            optional_cell(next.map(|n| n.height - target.height)),
        ]
    });
    csv_text("strides.csv", &header, rows)
}

/// `report.md`: the run, each change's response and the figure.
pub fn report_markdown(
    experiment: &Experiment,
    trial: &Trial,
    responses: &[Response],
    figures: &[(&str, &str)],
    command: &str,
) -> String {
    let c = experiment.config();
    let b = &c.body;
    let p = experiment.params();
    let o = &c.controller.options;
    let mut s = String::new();
    let _ = writeln!(s, "# Speed control with energy regulation\n");
    let _ = writeln!(
        s,
        "Rerun with `{command}`. The plant is the exact damped stance; the controller \
         chooses the touchdown angle and the stance's energy input per stride with the {} \
         map as its model (a two-dimensional deadbeat solve: the energy input for the energy, \
         the angle for the split between height and speed).\n",
        c.controller.model.name()
    );
    let _ = writeln!(
        s,
        "Body m = {} kg, l0 = {} m, k = {} N/m, g = {} m/s², damping ratio ζ = {} (c = {:.3} \
         N·s/m), liftoff at {}. Start apex {} m at {} m/s; the first angle search starts at \
         the lossless neutral angle {:.6} rad. Admissible: θ in [{}, {}] rad, ΔE in [{}, {}] J. \
         A speed counts as reached within {} % of its target.\n",
        b.mass,
        b.leg_length,
        p.stiffness(),
        b.gravity,
        experiment.damping_ratio(),
        p.damping(),
        b.liftoff,
        c.start.apex_height,
        c.start.apex_speed,
        experiment.initial_angle(),
        o.search.min_angle,
        o.search.max_angle,
        o.min_energy_input,
        o.max_energy_input,
        100.0 * c.within,
    );
    let outcome = match trial.outcome {
        TrialOutcome::Completed => "completed".to_string(),
        TrialOutcome::Ended(e) => format!("ended ({e}) after {} strides", trial.survived),
    };
    let _ = writeln!(
        s,
        "The run {outcome}: {} of {} strides; {} reported unreachable; {:.0} model \
         evaluations per stride.\n",
        trial.survived,
        experiment.schedule().strides(),
        trial.unreachable,
        trial.model_evaluations as f64 / trial.decisions().max(1) as f64
    );
    let _ = writeln!(
        s,
        "## Response to each commanded apex\n\n| strides | commanded speed (m/s) | apex height \
         (m) | strides to within {} % | overshoot (% of the change) | largest height error \
         (mm) | settled speed error (m/s) | unreachable strides |\n|---|---|---:|---:|---:|---:|---:|---:|",
        100.0 * c.within
    );
    for r in responses {
        let _ = writeln!(
            s,
            "| {}–{} | {} → {} | {} | {} | {} | {:.3} | {:.2e} | {} |",
            r.stride,
            r.stride + r.strides - 1,
            r.from_speed,
            r.target.speed,
            r.target.height,
            r.strides_to_within
                .map_or_else(|| "not reached".into(), |n| n.to_string()),
            r.overshoot_percent
                .map_or_else(|| "–".into(), |o| format!("{o:.2}")),
            1e3 * r.max_height_error,
            r.settled_speed_error,
            r.unreachable
        );
    }
    let _ = writeln!(
        s,
        "\n`strides.csv` has every stride: the apex it starts from, the target, the command \
         (touchdown angle, energy input), the controller's aim and predicted speed miss, and \
         the apex reached.\n"
    );
    if !figures.is_empty() {
        let _ = writeln!(s, "## Figures\n");
        for (stem, caption) in figures {
            let _ = writeln!(s, "![{stem}]({stem}.png)\n\n{caption}\n");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_run_is_the_shipped_file() {
        let shipped = include_str!("../../docs/speed-control.toml");
        assert_eq!(
            SpeedControlConfig::from_toml(shipped).unwrap(),
            SpeedControlConfig::default()
        );
        let back = SpeedControlConfig::from_toml(&SpeedControlConfig::default().to_toml());
        assert_eq!(back.unwrap(), SpeedControlConfig::default());
    }

    #[test]
    fn bad_values_are_named() {
        for (text, wanted) in [
            ("within = 0\n", "invalid within = 0"),
            ("within = 1.5\n", "invalid within = 1.5"),
            (
                "[body]\nmass = 80.0\nleg_length = 1.0\nstiffness = 2e4\ngravity = 9.81\n\
                 damping_ratio = -0.1\n",
                "line 6: invalid body.damping_ratio = -0.1",
            ),
            ("schedule = []\n", "invalid schedule"),
            (
                "[[schedule]]\nstrides = 0\nspeed = 3.0\n",
                "invalid schedule_strides = 0",
            ),
            (
                "[[schedule]]\nstrides = 4\nspeed = -3.0\n",
                "invalid target_speed = -3",
            ),
            (
                "[[schedule]]\nstrides = 4\nspeed = 3.0\napex_height = 0.0\n",
                "invalid target_apex_height = 0",
            ),
            (
                "[controller.options]\nmin_energy_input = 10.0\n",
                "invalid min_energy_input",
            ),
            (
                "[controller.options.search]\nmin_angle = 0.5\nmax_angle = 0.2\n",
                "invalid max_angle = 0.2",
            ),
            (
                "[[schedule]]\nstrides = 4\nspeed = 3.0\ngait = 1\n",
                "line 4",
            ),
            // The controller commands the energy input.
            (
                "[body]\nmass = 80.0\nleg_length = 1.0\nstiffness = 2e4\ngravity = 9.81\n\
                 energy_input = 1.0\n",
                "line 1: invalid body.energy_input = 1: the controller commands",
            ),
        ] {
            let e = SpeedControlConfig::from_toml(text).unwrap_err().to_string();
            assert!(e.contains(wanted), "{text:?}: {e}");
        }
        // A model that does not model the leg's losses cannot control its energy.
        let e = SpeedControlConfig::from_toml("[controller]\nmodel = { method = \"geyer\" }\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("geyer") && e.contains("losses"), "{e}");
    }
}
