//! Closed-loop runs: a controller against the exact plant over a terrain (SPEC §6.3).

use std::time::Instant;

use super::{Aim, Command, Controller, Situation};
use crate::error::SlipError;
use crate::model::SlipParams;
use crate::stance::StanceMap;
use crate::terrain::{terrain_stride, Landing, StrideEnd, Terrain, TerrainStep, WorldApex};

/// One stride of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrideRecord {
    /// The apex the stride started from.
    pub start: WorldApex,
    /// The controller's command.
    pub command: Command,
    /// The plant's stride.
    pub step: TerrainStep,
    /// Wall-clock time of the decision (s).
    pub decision_seconds: f64,
}

impl StrideRecord {
    /// The touchdown angle the plant landed with, when it touched down.
    pub fn touchdown_angle(&self) -> Option<f64> {
        match self.step.landing {
            Landing::On { angle, .. } => Some(angle),
            _ => None,
        }
    }
}

/// How a trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TrialOutcome {
    /// Every stride reached its next apex.
    Completed,
    /// The first stride that did not, and why.
    Ended(StrideEnd),
}

impl TrialOutcome {
    /// `completed` or the stride's end, as in files.
    pub fn as_str(self) -> &'static str {
        match self {
            TrialOutcome::Completed => "completed",
            TrialOutcome::Ended(e) => e.as_str(),
        }
    }

    /// The name back to the outcome.
    pub fn from_name(name: &str) -> Option<Self> {
        if name == "completed" {
            Some(TrialOutcome::Completed)
        } else {
            name.parse().ok().map(TrialOutcome::Ended)
        }
    }
}

/// The result of [`run_trial`].
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Strides that reached their next apex.
    pub survived: usize,
    /// How the trial ended.
    pub outcome: TrialOutcome,
    /// Sum over the reached apexes of `(y_a' − y*)²` (m²).
    pub squared_error_sum: f64,
    /// Strides whose command reported the target unreachable.
    pub unreachable: usize,
    /// Sum of `(y_a' − y*)²` over the reached apexes whose command did not report the target
    /// unreachable (m²): the model's own error, without the misses the terrain forces.
    pub reachable_squared_error_sum: f64,
    /// Those apexes.
    pub reachable_apexes: usize,
    /// Wall-clock time of all decisions (s).
    pub decision_seconds: f64,
    /// Model evaluations of all decisions.
    pub model_evaluations: u64,
    /// Every stride, when recorded.
    pub strides: Vec<StrideRecord>,
}

impl Trial {
    /// RMS of the apex-height error over the reached apexes (m); `None` before any.
    pub fn rms_error(&self) -> Option<f64> {
        (self.survived > 0).then(|| (self.squared_error_sum / self.survived as f64).sqrt())
    }

    /// RMS of the apex-height error over the reached apexes whose target was not reported
    /// unreachable (m); `None` before any.
    pub fn reachable_rms_error(&self) -> Option<f64> {
        (self.reachable_apexes > 0)
            .then(|| (self.reachable_squared_error_sum / self.reachable_apexes as f64).sqrt())
    }

    /// Strides decided (those reached plus the one that ended the trial, if any).
    pub fn decisions(&self) -> usize {
        self.survived + usize::from(self.outcome != TrialOutcome::Completed)
    }
}

/// Runs `strides` strides of `controller` against `plant` from `start` over `terrain`; the
/// apex-height error is measured against `target_height` (above the ground under each next
/// apex) whatever the controller aims at. With `record`, every stride is kept in
/// [`Trial::strides`].
///
/// The plant's stance in each stride has the command's energy input
/// ([`Command::energy_input`]; passive unless the controller actuates the leg), so `params`
/// must have none of its own: an `energy_input` other than 0 is an error, as is a command
/// whose energy input the plant's leg cannot give (a removal beyond its spring energy at the
/// bottom).
#[allow(clippy::too_many_arguments)]
pub fn run_trial<P: StanceMap + ?Sized>(
    plant: &P,
    controller: &mut dyn Controller,
    params: &SlipParams,
    terrain: &Terrain,
    start: &WorldApex,
    strides: usize,
    target_height: f64,
    record: bool,
) -> Result<Trial, SlipError> {
    let mut trial = Trial {
        survived: 0,
        outcome: TrialOutcome::Completed,
        squared_error_sum: 0.0,
        unreachable: 0,
        reachable_squared_error_sum: 0.0,
        reachable_apexes: 0,
        decision_seconds: 0.0,
        model_evaluations: 0,
        strides: Vec::new(),
    };
    if params.energy_input() != 0.0 {
        return Err(SlipError::invalid(
            "energy_input",
            params.energy_input(),
            "must be 0 in the body of a closed-loop run: the controller commands each \
             stride's energy input",
        ));
    }
    let mut apex = *start;
    for index in 0..strides {
        let situation = Situation {
            params,
            apex,
            terrain,
            stride: index,
        };
        let clock = Instant::now();
        let command = controller.decide(&situation)?;
        let decision_seconds = clock.elapsed().as_secs_f64();
        trial.decision_seconds += decision_seconds;
        trial.model_evaluations += u64::from(command.model_evaluations);
        let unreachable = matches!(command.aim, Aim::Unreachable { .. });
        trial.unreachable += usize::from(unreachable);
        let stride_params = params.with_energy_input(command.energy_input)?;
        let step = terrain_stride(plant, &stride_params, terrain, &apex, &command.leg)?;
        if record {
            trial.strides.push(StrideRecord {
                start: apex,
                command,
                step,
                decision_seconds,
            });
        }
        match step.next {
            Some(next) if step.end == StrideEnd::Apex => {
                let error = next.height_above(terrain) - target_height;
                trial.squared_error_sum += error * error;
                trial.survived += 1;
                if !unreachable {
                    trial.reachable_squared_error_sum += error * error;
                    trial.reachable_apexes += 1;
                }
                apex = next;
            }
            _ => {
                trial.outcome = TrialOutcome::Ended(step.end);
                break;
            }
        }
    }
    Ok(trial)
}
