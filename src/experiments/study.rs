//! The accuracy study of the paper's Section IV (SPEC §4): every grid condition simulated
//! exactly and with each approximate map, and the percentage errors `PE_ap`, `PE_lov`.

use crate::names::named_enum;
use std::ops::Range;
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::grid::Grid;
use crate::apex_map::{
    apex_error, apex_return_maps, percentage_error, return_map_from_touchdown, NextApex, Step,
};
use crate::error::SlipError;
use crate::flight::Touchdown;
use crate::model::{ApexState, Losses, Outcome, SlipParams};
use crate::neutral::{neutral_angles, NeutralSearch};
use crate::stance::{Damped, GravityAveraged, StanceMap};

/// Conditions whose true steps are computed together (a few lockstep batches; small enough
/// to spread over the cores).
const TRUTH_BLOCK: usize = 64;

/// Conditions whose neutral-angle searches advance together (enough pending searches to fill
/// the lockstep lanes as some finish early; small enough to spread over the cores).
const NEUTRAL_BLOCK: usize = 64;

/// A stance map under a name of the study's choosing (the method's key in every output).
pub struct NamedMap {
    /// Key used in column names and the summary (`geyer`, `schwind-turning-point`, …).
    pub key: String,
    /// The map.
    pub map: Box<dyn StanceMap>,
}

/// Which conditions count (paper Sec. IV-A). Every key of a study file's `[validity]` is
/// optional and defaults to the paper's value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Validity {
    /// Largest true relative compression `(l0 − r_min)/l0` (paper: 25 %).
    #[serde(deserialize_with = "super::config::max_compression")]
    pub max_compression: f64,
    /// Smallest true next apex height, in leg lengths (paper: `l0`).
    #[serde(deserialize_with = "super::config::min_next_apex")]
    pub min_next_apex: f64,
}

impl Default for Validity {
    fn default() -> Self {
        Validity {
            max_compression: 0.25,
            min_next_apex: 1.0,
        }
    }
}

/// Everything that defines a study run.
pub struct Study {
    /// The grid.
    pub grid: Grid,
    /// Body mass `m` (kg).
    pub mass: f64,
    /// Rest leg length `l0` (m).
    pub leg_length: f64,
    /// Gravity `g` (m/s²).
    pub gravity: f64,
    /// The leg's losses and actuation (SPEC §7), the same at every grid point.
    pub losses: Losses,
    /// Validity limits.
    pub validity: Validity,
    /// Ground truth (the exact stance).
    pub truth: Box<dyn StanceMap>,
    /// The approximations compared.
    pub methods: Vec<NamedMap>,
}

named_enum! {
    /// Why a condition is left out of the statistics.
    #[derive(PartialOrd, Ord)]
    pub enum InvalidReason as "invalid_reason" {
        /// The grid point breaks a rule of the model: an apex height `≤ 0`, an apex speed
        /// `< 0` or a stiffness `≤ 0` (every axis value is finite, and the body's parameters
        /// are checked before the run).
        InvalidInput => "invalid_input",
        /// No true neutral angle exists for `(y_a, ẋ_a, k)`.
        NoNeutralAngle => "no_neutral_angle",
        /// `θ_n + θ_rel` is not a valid touchdown angle (`|θ_td| ≥ π/2` or below the apex).
        TouchdownOutOfRange => "touchdown_out_of_range",
        /// The true step falls.
        Falls => "falls",
        /// The true step lifts off moving down.
        DescendingLiftoff => "descending_liftoff",
        /// The true step has no stance (`ṙ_td ≥ 0`).
        NoStance => "no_stance",
        /// The true next apex is below the limit.
        LowNextApex => "low_next_apex",
        /// The true compression exceeds the limit.
        OverCompressed => "over_compressed",
        /// The truth map has no solution (only possible with an approximate map as truth).
        NoSolution => "no_solution",
    }
}

/// The true step of a condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Outcome of the exact step.
    pub outcome: Outcome,
    /// The true next apex, when `Ok`.
    pub next_apex: Option<NextApex>,
    /// The true liftoff velocity `(ẋ_lo, ẏ_lo)`, when it lifts off.
    pub liftoff_velocity: Option<(f64, f64)>,
    /// The true maximum relative compression, when it lifts off.
    pub max_compression: Option<f64>,
}

impl Truth {
    /// The parts of the exact `step` that the study keeps.
    pub fn of(step: &Step) -> Self {
        Truth {
            outcome: step.outcome,
            next_apex: step.next_apex,
            liftoff_velocity: step.liftoff_velocity,
            max_compression: step.stance.max_compression(),
        }
    }

    /// `(PE_ap, PE_lov)` (%) of an approximate `step` from the same touchdown against this
    /// truth (SPEC §4); both `None` unless the truth and the step reach a next apex.
    pub fn errors(&self, step: &Step) -> (Option<f64>, Option<f64>) {
        match (self.next_apex, step.next_apex) {
            (Some(t), Some(a)) => (
                Some(apex_error(&t, &a)),
                self.liftoff_velocity
                    .zip(step.liftoff_velocity)
                    .map(|(t, a)| percentage_error(t, a)),
            ),
            _ => (None, None),
        }
    }
}

/// Where the methods' steps on a condition start: its parameters and the truth's touchdown,
/// which the flight from the apex gives every map alike.
#[derive(Debug, Clone, Copy)]
struct Start {
    params: SlipParams,
    touchdown: Touchdown,
}

/// One method on one condition (see [`Condition::methods`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodResult {
    /// The map's outcome.
    pub outcome: Outcome,
    /// `PE_ap` (%), when both the truth and the map reach a next apex.
    pub pe_ap: Option<f64>,
    /// `PE_lov` (%), likewise.
    pub pe_lov: Option<f64>,
}

/// One grid condition with its truth and every method's errors.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Position in the grid's order.
    pub index: usize,
    /// `y_a` (m).
    pub apex_height: f64,
    /// `ẋ_a` (m/s).
    pub apex_speed: f64,
    /// `k` (N/m).
    pub stiffness: f64,
    /// `θ_rel` (rad).
    pub relative_angle: f64,
    /// Leg damping ratio `ζ` (`0` in a lossless study).
    pub damping_ratio: f64,
    /// True neutral angle `θ_n` (rad), when it exists.
    pub neutral_angle: Option<f64>,
    /// `θ_td = θ_n + θ_rel` (rad), when the neutral angle exists.
    pub touchdown_angle: Option<f64>,
    /// The true step, when the touchdown is valid.
    pub truth: Option<Truth>,
    /// `None` for a valid condition, else why not.
    pub invalid: Option<InvalidReason>,
    /// Per method (in the study's order), when the touchdown is valid and the method models
    /// the condition: a method that does not model leg losses
    /// ([`StanceMap::models_losses`]) is evaluated on the lossless conditions (`ζ = 0`) only.
    pub methods: Vec<Option<MethodResult>>,
}

impl Condition {
    /// Whether the condition enters the statistics.
    pub fn is_valid(&self) -> bool {
        self.invalid.is_none()
    }
}

/// Wall-clock seconds spent in each phase.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timing {
    /// Neutral-angle searches.
    pub neutral: f64,
    /// True steps.
    pub truth: f64,
    /// Each method, in the study's order.
    pub methods: Vec<f64>,
}

impl Study {
    /// The parameters of a grid point with stiffness `k` and damping ratio `ζ`: the study's
    /// losses, with the grid's damping ratio when the grid varies it.
    pub(super) fn params(
        &self,
        stiffness: f64,
        damping_ratio: f64,
    ) -> Result<SlipParams, SlipError> {
        let builder = SlipParams::builder(stiffness)
            .mass(self.mass)
            .leg_length(self.leg_length)
            .gravity(self.gravity);
        let builder = self.losses.apply(builder)?;
        if self.grid.is_damped() {
            builder.damping_ratio(damping_ratio).build()
        } else {
            builder.build()
        }
    }

    /// The grid values of point `index`: `(y_a, ẋ_a, k, θ_rel, ζ)`.
    fn values(&self, index: usize) -> (f64, f64, f64, f64, f64) {
        let g = self.grid.index(index);
        (
            self.grid.apex_height.value(g.height),
            self.grid.apex_speed.value(g.speed),
            self.grid.stiffness.value(g.stiffness),
            self.grid.relative_angle.value(g.angle),
            self.grid.damping_ratio.value(g.damping),
        )
    }

    /// The apex and parameters of point `index`, or `None` when its values break a rule of
    /// the model ([`InvalidReason::InvalidInput`]).
    fn point(&self, index: usize) -> Option<(ApexState, SlipParams)> {
        let (height, speed, k, _, zeta) = self.values(index);
        Some((
            ApexState::new(height, speed).ok()?,
            self.params(k, zeta).ok()?,
        ))
    }

    /// Total units of work for `range` (for progress display): one per neutral search and one
    /// per condition and map.
    pub fn work(&self, range: &Range<usize>) -> u64 {
        let triples = self.triples(range);
        (triples.len() + range.len() * (1 + self.methods.len())) as u64
    }

    fn triples(&self, range: &Range<usize>) -> Range<usize> {
        if range.is_empty() {
            return 0..0;
        }
        self.grid.neutral_index(range.start)..self.grid.neutral_index(range.end - 1) + 1
    }

    /// Runs the conditions in `range` (of the grid's order), in parallel; the result does not
    /// depend on the number of threads. `progress` receives units of [`Study::work`] as they
    /// finish.
    pub fn run(
        &self,
        range: Range<usize>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Condition>, Timing), SlipError> {
        self.grid.check()?;
        if self.grid.is_damped()
            && (self.losses.damping.is_some() || self.losses.damping_ratio.is_some())
        {
            return Err(SlipError::invalid(
                "grid.damping_ratio",
                self.grid.damping_ratio.max,
                "give the leg damping in the grid or in the parameters, not both",
            ));
        }
        if range.end > self.grid.len() {
            return Err(SlipError::invalid(
                "range.end",
                range.end as f64,
                format!("must not exceed the grid size {}", self.grid.len()),
            ));
        }
        let mut timing = Timing::default();
        let clock = Instant::now();
        let triples = self.triples(&range);
        let first_triple = triples.start;
        // The closed-form gravity-averaged map's neutral angle is within about 1e-3 rad of the
        // truth's: a seed that saves most of the truth's evaluations. It models no losses; the
        // damped map seeds the damped conditions.
        let (seed, damped_seed) = (GravityAveraged::default(), Damped::default());
        // In blocks, whose searches advance together: their exact steps in lockstep.
        let neutral: Vec<Vec<Option<f64>>> = in_blocks(triples.clone(), NEUTRAL_BLOCK)
            .into_par_iter()
            .map(|block| {
                let len = block.len() as u64;
                let points: Vec<_> = block
                    .map(|t| self.point(t * self.grid.relative_angle.count))
                    .collect();
                let searches = points
                    .iter()
                    .flatten()
                    .map(|(apex, params)| {
                        let seed: &dyn StanceMap = if params.is_lossless() {
                            &seed
                        } else {
                            &damped_seed
                        };
                        NeutralSearch::seeded(seed, params, apex)
                    })
                    .collect();
                let mut answers = neutral_angles(&*self.truth, searches).into_iter();
                let angles = points
                    .iter()
                    .map(|point| match point {
                        Some(_) => Ok(answers.next().expect("one answer per search")?.angle()),
                        None => Ok(None),
                    })
                    .collect();
                progress(len);
                angles
            })
            .collect::<Result<_, SlipError>>()?;
        let neutral: Vec<Option<f64>> = neutral.into_iter().flatten().collect();
        timing.neutral = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        // In blocks, whose true steps are integrated together (in lockstep for the exact map).
        let blocks: Vec<Vec<(Condition, Option<Start>)>> = in_blocks(range.clone(), TRUTH_BLOCK)
            .into_par_iter()
            .map(|block| {
                let len = block.len() as u64;
                let conditions = self.truths_of(block, &|i| {
                    neutral[self.grid.neutral_index(i) - first_triple]
                });
                progress(len);
                conditions
            })
            .collect::<Result<_, SlipError>>()?;
        let (mut conditions, starts): (Vec<Condition>, Vec<Option<Start>>) =
            blocks.into_iter().flatten().unzip();
        timing.truth = clock.elapsed().as_secs_f64();

        for method in &self.methods {
            let clock = Instant::now();
            let results: Vec<Option<MethodResult>> = conditions
                .par_iter()
                .zip(&starts)
                .with_min_len(64)
                .map(|(c, start)| {
                    let r = Self::method_on(&*method.map, c, start.as_ref());
                    progress(1);
                    r
                })
                .collect::<Result<_, SlipError>>()?;
            for (c, r) in conditions.iter_mut().zip(results) {
                c.methods.push(r);
            }
            timing.methods.push(clock.elapsed().as_secs_f64());
        }
        Ok((conditions, timing))
    }

    /// The conditions of `block` with their true steps, and where the methods' steps start
    /// on those with a true step; `neutral` gives each one's true neutral angle.
    fn truths_of(
        &self,
        block: Range<usize>,
        neutral: &dyn Fn(usize) -> Option<f64>,
    ) -> Result<Vec<(Condition, Option<Start>)>, SlipError> {
        let mut conditions = Vec::with_capacity(block.len());
        let mut inputs = Vec::with_capacity(block.len());
        for index in block {
            let (c, input) = self.condition(index, neutral(index));
            conditions.push((c, None));
            inputs.extend(input);
        }
        let mut steps = apex_return_maps(&*self.truth, &inputs)
            .into_iter()
            .zip(&inputs);
        for (c, start) in &mut conditions {
            if c.invalid.is_none() {
                let (step, &(params, ..)) = steps.next().expect("one step per condition to run");
                *start = step.as_ref().ok().map(|step| Start {
                    params,
                    touchdown: step.touchdown,
                });
                self.judge(c, step)?;
            }
        }
        Ok(conditions)
    }

    /// Condition `index` before its true step, and what that step needs unless the
    /// condition is already invalid.
    fn condition(
        &self,
        index: usize,
        neutral: Option<f64>,
    ) -> (Condition, Option<(SlipParams, ApexState, f64)>) {
        let (apex_height, apex_speed, stiffness, relative_angle, damping_ratio) =
            self.values(index);
        let mut c = Condition {
            index,
            apex_height,
            apex_speed,
            stiffness,
            relative_angle,
            damping_ratio,
            neutral_angle: neutral,
            touchdown_angle: neutral.map(|n| n + relative_angle),
            truth: None,
            invalid: None,
            methods: Vec::with_capacity(self.methods.len()),
        };
        let Some((apex, params)) = self.point(index) else {
            c.invalid = Some(InvalidReason::InvalidInput);
            return (c, None);
        };
        let Some(angle) = c.touchdown_angle else {
            c.invalid = Some(InvalidReason::NoNeutralAngle);
            return (c, None);
        };
        (c, Some((params, apex, angle)))
    }

    /// Records the true `step` of `c` and whether it is valid.
    fn judge(&self, c: &mut Condition, step: Result<Step, SlipError>) -> Result<(), SlipError> {
        let step = match step {
            Ok(step) => step,
            Err(SlipError::InvalidValue { .. }) => {
                c.invalid = Some(InvalidReason::TouchdownOutOfRange);
                return Ok(());
            }
            Err(e) => return Err(e),
        };
        c.truth = Some(Truth::of(&step));
        c.invalid = match (step.outcome, step.next_apex) {
            // A backward bounce is a valid condition: the study compares predictions of one
            // stance, and its next apex is as well defined as a forward one (SPEC §4).
            (Outcome::Ok | Outcome::Reverses, Some(next)) => {
                if next.height < self.validity.min_next_apex * self.leg_length {
                    Some(InvalidReason::LowNextApex)
                } else if step
                    .stance
                    .max_compression()
                    .is_some_and(|c| c > self.validity.max_compression)
                {
                    Some(InvalidReason::OverCompressed)
                } else {
                    None
                }
            }
            (Outcome::DescendingLiftoff | Outcome::Ok | Outcome::Reverses, _) => {
                Some(InvalidReason::DescendingLiftoff)
            }
            (Outcome::NoStance, _) => Some(InvalidReason::NoStance),
            (Outcome::Falls, _) => Some(InvalidReason::Falls),
            (Outcome::NoSolution, _) => Some(InvalidReason::NoSolution),
        };
        Ok(())
    }

    /// The step of `map` on `c` from `start`, the truth's; `None` without a true step.
    fn method_on(
        map: &dyn StanceMap,
        c: &Condition,
        start: Option<&Start>,
    ) -> Result<Option<MethodResult>, SlipError> {
        let (Some(truth), Some(Start { params, touchdown })) = (c.truth, start) else {
            return Ok(None);
        };
        if !(params.is_lossless() || map.models_losses()) {
            return Ok(None);
        }
        let step = return_map_from_touchdown(map, params, *touchdown)?;
        let (pe_ap, pe_lov) = truth.errors(&step);
        Ok(Some(MethodResult {
            outcome: step.outcome,
            pe_ap,
            pe_lov,
        }))
    }
}

/// `range` cut into consecutive blocks of `size` (the last one shorter).
fn in_blocks(range: Range<usize>, size: usize) -> Vec<Range<usize>> {
    let end = range.end;
    range
        .step_by(size)
        .map(|start| start..(start + size).min(end))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::config::{ConfigFile, StudyConfig};
    use super::*;

    #[test]
    fn grid_points_that_break_a_rule_are_invalid_with_their_reason() {
        // Apex heights from l0 itself, a negative speed and a negative stiffness: the run
        // completes, and only the points that break a rule are invalid_input.
        let config = StudyConfig::from_toml(
            "[grid]\napex_height = { min = 1.0, max = 1.2, count = 2 }\n\
             apex_speed = { min = -1.0, max = 3.0, count = 2 }\n\
             stiffness = { min = -100.0, max = 500.0, count = 2 }\n\
             relative_angle = { min = -0.1, max = 0.1, count = 2 }\n\
             [[methods]]\nmethod = \"geyer\"\n",
        )
        .unwrap();
        let study = config.study().unwrap();
        let (conditions, _) = study.run(0..study.grid.len(), &|_| {}).unwrap();
        assert_eq!(conditions.len(), 16);
        for c in &conditions {
            let breaks_a_rule = c.apex_speed < 0.0 || c.stiffness <= 0.0;
            assert_eq!(
                c.invalid == Some(InvalidReason::InvalidInput),
                breaks_a_rule,
                "{c:?}"
            );
            if breaks_a_rule {
                assert!(c.neutral_angle.is_none() && c.truth.is_none(), "{c:?}");
            }
        }
        // An apex at exactly l0 has a neutral angle (the toe touches down off the vertical).
        let at_l0 = conditions
            .iter()
            .find(|c| c.apex_height == 1.0 && c.apex_speed == 3.0 && c.stiffness == 500.0)
            .unwrap();
        assert!(at_l0.neutral_angle.is_some_and(|a| a > 0.0), "{at_l0:?}");
    }
}
