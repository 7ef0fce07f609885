//! Energy regulation and speed control on a stance map with losses (SPEC §6.2): the touchdown
//! angle and the stance's energy input for which the model predicts the commanded next apex
//! height *and* forward speed in one stride.
//!
//! # The two-dimensional deadbeat solve
//! Flight conserves the energy per unit weight of an apex, $e = y_a + \dot x_a^2 / (2 g)$
//! (height above the ground under the apex; the ground is flat under one stride's flight), so
//! a target $(y^*, \dot x^*)$ fixes the energy $e^* = y^* + \dot x^{*2}/(2g)$ the stance must
//! leave after its damping loss, and the split of that energy between height and speed. The
//! two controls act nearly separately: the energy input $\Delta E$ (added at maximum
//! compression by the leg actuator, [`crate::SlipParams::energy_input`]) sets the energy, the
//! touchdown angle $\theta$ the split. The solve is nested accordingly, each level the
//! deadbeat controller's scalar search ([`Deadbeat`](super::Deadbeat): an outward scan for a
//! sign change from the previous solution, Brent's polish, the smallest miss when no root):
//!
//! - **inner, energy**: for a candidate $\theta$, the $\Delta E(\theta)$ with
//!   $e'(\theta, \Delta E) = e^*$ by the model. The energy reaching the apex is nearly the
//!   energy put in, so the scan starts one unit-slope Newton step from the previous solution,
//!   $\Delta E_0 - m g\,(e'(\theta, \Delta E_0) - e^*)$, in steps that double from
//!   [`ENERGY_SCAN_STEP`] $m g l_0$ (the energy is monotone in the input: one root);
//! - **outer, split**: the $\theta$ with $y_a'(\theta, \Delta E(\theta)) = y^*$ among the
//!   angles whose $\Delta E(\theta)$ meets the energy (elsewhere the miss is undefined, as
//!   where the model predicts no apex). With the energy met, the height met is the speed met.
//!
//! # Admissible commands and unreachable targets
//! $\theta \in$ [`DeadbeatOptions`]' `[min_angle, max_angle]`, and
//! $\Delta E \in$ `[min_energy_input, max_energy_input]` ([`SpeedOptions`]; by default
//! unbounded, i.e. limited by the leg alone: a removal beyond the spring energy at the bottom
//! is inadmissible, [`crate::SlipParams::energy_input`]). When no angle's energy input meets
//! the energy, the energy input stays at its nearest admissible value and a second outer
//! search finds the angle that still holds the commanded height, so the speed takes the shortfall (holding the height first keeps the
//! runner off the ground while it speeds up or slows down over several strides). When the
//! energy is met but no admissible angle splits it as commanded (a large change of speed in
//! one stance), the angle that comes closest to the height is taken. Either way the decision
//! is [`Aim::Unreachable`]; its predicted miss is always the speed's, $\dot x_a' - \dot x^*$,
//! and the next stride aims again from where this one lands.
//!
//! Ankaralı & Saranlı, "Stride-to-stride energy regulation for robust self-stability of a
//! torque-actuated dissipative spring-mass hopper", Chaos 20 (2010), replace the damping
//! loss once per stride from an approximate map's prediction; Raibert, *Legged Robots That
//! Balance* (MIT Press, 1986), controls speed through foot placement. Here one deadbeat solve
//! does both.

use std::cell::{Cell, RefCell};

use serde::{Deserialize, Serialize};

use super::deadbeat::{nearest_root, predicted_apex, require_losses, Scan};
use super::{Aim, Command, Controller, DeadbeatOptions, Situation};
use crate::error::SlipError;
use crate::flight::check_touchdown_angle;
use crate::stance::StanceMap;
use crate::terrain::{LegPlacement, WorldApex};

/// First step of the energy scan (the steps double), in units of the body's `m g l0`.
pub const ENERGY_SCAN_STEP: f64 = 0.01;
/// Energy scan steps per side at most: the last of them is `2^39` first steps from the
/// Newton start (only an unbounded side gets that far).
const ENERGY_SCAN_STEPS: usize = 40;
/// Brent's tolerance in the energy input, in units of `m g l0`.
const ENERGY_TOLERANCE: f64 = 1e-12;

/// A commanded apex: height above the ground under it and forward speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ApexTarget {
    /// Apex height above the ground under it (m).
    pub height: f64,
    /// Horizontal speed at the apex (m/s).
    pub speed: f64,
}

impl ApexTarget {
    /// Checks the target: height finite and positive, speed finite and positive.
    pub fn validate(&self) -> Result<Self, SlipError> {
        for (name, v) in [
            ("target_apex_height", self.height),
            ("target_speed", self.speed),
        ] {
            crate::error::positive(name, v)?;
        }
        Ok(*self)
    }

    /// Its energy per unit weight, `y* + ẋ*² / (2 g)` (m).
    pub fn energy_height(&self, gravity: f64) -> f64 {
        apex_energy_height(self.height, self.speed, gravity)
    }
}

/// Energy per unit weight of an apex at `height` above the ground moving at `speed` (m).
#[inline]
fn apex_energy_height(height: f64, speed: f64, gravity: f64) -> f64 {
    height + speed * speed / (2.0 * gravity)
}

/// The commanded apex per stride: segments of targets, each held for a number of strides; the
/// last one is held after the schedule ends.
///
/// ```
/// use slipmap::control::speed::SpeedSchedule;
///
/// // 3 → 5 → 2 m/s at a held apex height of 1 m, ten strides each.
/// let s = SpeedSchedule::at_height(1.0, &[(10, 3.0), (10, 5.0), (10, 2.0)])?;
/// assert_eq!((s.target(9).speed, s.target(10).speed, s.target(99).speed), (3.0, 5.0, 2.0));
/// assert_eq!((s.strides(), s.changes()), (30, vec![10, 20]));
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedSchedule {
    segments: Vec<(usize, ApexTarget)>,
}

impl SpeedSchedule {
    /// Each `(strides, target)` held for its strides, in order. Needs at least one segment,
    /// every segment at least one stride and every target valid.
    pub fn new(segments: Vec<(usize, ApexTarget)>) -> Result<Self, SlipError> {
        if segments.is_empty() {
            return Err(SlipError::InvalidOption {
                name: "schedule",
                value: "[]".into(),
                rule: "needs at least one segment".into(),
            });
        }
        for (strides, target) in &segments {
            if *strides == 0 {
                return Err(SlipError::invalid(
                    "schedule_strides",
                    0.0,
                    "every segment holds its target for at least one stride",
                ));
            }
            target.validate()?;
        }
        Ok(SpeedSchedule { segments })
    }

    /// Speeds `(strides, speed)` at one held apex height.
    pub fn at_height(height: f64, speeds: &[(usize, f64)]) -> Result<Self, SlipError> {
        Self::new(
            speeds
                .iter()
                .map(|&(strides, speed)| (strides, ApexTarget { height, speed }))
                .collect(),
        )
    }

    /// One target held for ever (energy regulation at a constant command).
    pub fn constant(target: ApexTarget) -> Result<Self, SlipError> {
        Self::new(vec![(1, target)])
    }

    /// The target of the apex that stride `stride` (from 0) reaches.
    pub fn target(&self, stride: usize) -> ApexTarget {
        let mut end = 0;
        for &(strides, target) in &self.segments {
            end += strides;
            if stride < end {
                return target;
            }
        }
        self.segments.last().expect("validated: not empty").1
    }

    /// The strides of all segments.
    pub fn strides(&self) -> usize {
        self.segments.iter().map(|s| s.0).sum()
    }

    /// The strides at which a segment after the first starts.
    pub fn changes(&self) -> Vec<usize> {
        self.segments
            .iter()
            .scan(0, |end, s| {
                *end += s.0;
                Some(*end)
            })
            .take(self.segments.len() - 1)
            .collect()
    }

    /// The segments `(strides, target)`.
    pub fn segments(&self) -> &[(usize, ApexTarget)] {
        &self.segments
    }
}

/// The speed controller's admissible commands and search settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedOptions {
    /// The touchdown angle's bounds and the outer (angle) search; its `accept` is the largest
    /// predicted miss, in metres of apex height, that counts as meeting the height and (per
    /// unit weight) the energy.
    pub search: DeadbeatOptions,
    /// Smallest admissible energy input per stance (J; `-inf`: as much as the leg's spring
    /// holds at the bottom).
    pub min_energy_input: f64,
    /// Largest admissible energy input per stance (J; `inf`: no actuator limit).
    pub max_energy_input: f64,
}

impl Default for SpeedOptions {
    fn default() -> Self {
        SpeedOptions {
            search: DeadbeatOptions::default(),
            min_energy_input: f64::NEG_INFINITY,
            max_energy_input: f64::INFINITY,
        }
    }
}

impl SpeedOptions {
    fn validate(&self) -> Result<(), SlipError> {
        self.search.validate()?;
        for (name, v) in [
            ("min_energy_input", self.min_energy_input),
            ("max_energy_input", self.max_energy_input),
        ] {
            if v.is_nan() {
                return Err(SlipError::invalid(name, v, "must be a number"));
            }
        }
        if !(self.min_energy_input <= 0.0 && self.max_energy_input >= 0.0) {
            return Err(SlipError::InvalidOption {
                name: "min_energy_input",
                value: format!(
                    "{} (max_energy_input = {})",
                    self.min_energy_input, self.max_energy_input
                ),
                rule: "the admissible energy inputs must include 0 (the passive leg)".into(),
            });
        }
        if !(self.max_energy_input > self.min_energy_input) {
            return Err(SlipError::invalid(
                "max_energy_input",
                self.max_energy_input,
                format!(
                    "must be greater than min_energy_input = {}",
                    self.min_energy_input
                ),
            ));
        }
        Ok(())
    }
}

/// One decision of [`SpeedControl`], with the model's prediction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedDecision {
    /// Touchdown angle (rad).
    pub angle: f64,
    /// Energy input of the stance (J).
    pub energy_input: f64,
    /// The model's expectation; its predicted miss is of the speed (m/s).
    pub aim: Aim,
    /// The next apex the model predicts for this command (`None`: none).
    pub predicted: Option<WorldApex>,
    /// Stance-map evaluations the decision took.
    pub model_evaluations: u32,
}

/// The inner solve at one angle: the energy input, whether it meets the energy, the apex.
type EnergySolution = Option<(f64, bool, WorldApex)>;

/// Deadbeat control of apex height and speed with `model` as the controller's stance map
/// (any [`StanceMap`] that models losses, as the plant's damping must be predicted).
///
/// ```
/// use slipmap::control::closed_loop::run_trial;
/// use slipmap::control::speed::{ApexTarget, SpeedControl, SpeedOptions, SpeedSchedule};
/// use slipmap::stance::ExactStance;
/// use slipmap::terrain::{Terrain, WorldApex};
/// use slipmap::{SlipError, SlipParams};
///
/// // A damped 80 kg runner (ζ = 0.1) held at 1 m and 4 m/s, its energy input at most 200 J.
/// let body = SlipParams::builder(20000.0).mass(80.0).damping_ratio(0.1).build()?;
/// let target = ApexTarget { height: 1.0, speed: 4.0 };
/// let options = SpeedOptions { max_energy_input: 200.0, ..SpeedOptions::default() };
/// let mut control = SpeedControl::new(
///     ExactStance::default(), SpeedSchedule::constant(target)?, 0.4, options)?;
/// let start = WorldApex { t: 0.0, x: 0.0, height: 1.0, speed: 4.0 };
/// let trial = run_trial(&ExactStance::default(), &mut control, &body, &Terrain::flat(),
///                       &start, 3, 1.0, true)?;
/// let last = trial.strides[2].step.next.unwrap();
/// assert!((last.speed - 4.0).abs() < 1e-6 && (last.height - 1.0).abs() < 1e-6);
/// assert!(trial.strides[2].command.energy_input > 0.0); // the damping loss, put back
/// # Ok::<(), SlipError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SpeedControl<M> {
    model: M,
    schedule: SpeedSchedule,
    options: SpeedOptions,
    previous_angle: f64,
    previous_energy: f64,
}

impl<M: StanceMap> SpeedControl<M> {
    /// Follows `schedule` with `model`, starting the first angle search from `initial_angle`
    /// (rad; e.g. the neutral angle of the start apex) and the first energy search from the
    /// passive leg.
    pub fn new(
        model: M,
        schedule: SpeedSchedule,
        initial_angle: f64,
        options: SpeedOptions,
    ) -> Result<Self, SlipError> {
        options.validate()?;
        check_touchdown_angle(initial_angle)?;
        require_losses(&model, "energy regulation")?;
        Ok(SpeedControl {
            model,
            schedule,
            options,
            previous_angle: initial_angle,
            previous_energy: 0.0,
        })
    }

    /// The model map.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The schedule.
    pub fn schedule(&self) -> &SpeedSchedule {
        &self.schedule
    }

    /// The command for the stride from `s.apex` that aims at `target`, searched from the
    /// previous decision.
    pub fn solve(&self, s: &Situation, target: ApexTarget) -> SpeedDecision {
        let calls = Cell::new(0u32);
        let energy_seed = Cell::new(self.previous_energy);
        // Each angle's inner solution, kept: the inner search starts from the latest solution,
        // so a second solve at an angle could differ from the one the outer search saw.
        let solved = RefCell::new(Vec::<(f64, EnergySolution)>::new());
        let at = |angle: f64| {
            if let Some(&(_, solution)) = solved.borrow().iter().find(|(a, _)| *a == angle) {
                return solution;
            }
            let solution = self.energy_for(s, angle, target, &energy_seed, &calls);
            solved.borrow_mut().push((angle, solution));
            solution
        };
        let height_miss = |energy_met_only: bool| {
            move |angle: f64| {
                at(angle)
                    .filter(|&(_, met, _)| met || !energy_met_only)
                    .map(|(_, _, next)| next.height_above(s.terrain) - target.height)
            }
        };
        let scan = self.options.search.scan();
        // The split among the angles that meet the energy; where none does, the height with
        // the energy input nearest its target.
        let (mut angle, mut height_aim) =
            nearest_root(height_miss(true), self.previous_angle, &scan);
        if matches!(height_aim, Aim::Unreachable { predicted_miss } if predicted_miss.is_nan()) {
            (angle, height_aim) = nearest_root(height_miss(false), self.previous_angle, &scan);
        }
        let solution = at(angle);
        let (energy_input, aim, predicted) = match solution {
            // No admissible command has a prediction: the passive leg.
            None => (
                0.0,
                Aim::Unreachable {
                    predicted_miss: f64::NAN,
                },
                None,
            ),
            Some((energy, energy_met, next)) => {
                let predicted_miss = next.speed - target.speed;
                let aim = if energy_met && matches!(height_aim, Aim::Reached { .. }) {
                    Aim::Reached { predicted_miss }
                } else {
                    Aim::Unreachable { predicted_miss }
                };
                (energy, aim, Some(next))
            }
        };
        SpeedDecision {
            angle,
            energy_input,
            aim,
            predicted,
            model_evaluations: calls.get(),
        }
    }

    /// The inner solve at `angle`: the energy input for the target's energy, searched from
    /// `seed` (which it then holds), its prediction and whether it meets the energy.
    fn energy_for(
        &self,
        s: &Situation,
        angle: f64,
        target: ApexTarget,
        seed: &Cell<f64>,
        calls: &Cell<u32>,
    ) -> EnergySolution {
        let g = s.params.gravity();
        let weight = s.params.mass() * g;
        let scale = weight * s.params.leg_length();
        let wanted = target.energy_height(g);
        let last = Cell::new(None);
        let predict = |energy: f64| {
            calls.set(calls.get() + 1);
            let next = s
                .params
                .with_energy_input(energy)
                .ok()
                .and_then(|p| predicted_apex(&self.model, &p, s, angle));
            last.set(Some((energy, next)));
            next
        };
        let miss = |energy: f64| {
            predict(energy)
                .map(|n| apex_energy_height(n.height_above(s.terrain), n.speed, g) - wanted)
        };
        let scan = Scan {
            min: self.options.min_energy_input,
            max: self.options.max_energy_input,
            step: ENERGY_SCAN_STEP * scale,
            tolerance: ENERGY_TOLERANCE * scale,
            accept: self.options.search.accept,
            max_steps: ENERGY_SCAN_STEPS,
            monotone: true,
        };
        // The energy that reaches the apex is nearly the energy put in: one Newton step of
        // unit slope from the seed starts the scan next to the root. A seed this angle's leg
        // cannot give (more removed than its spring holds) is replaced by the passive leg.
        let from = seed.get();
        let start = miss(from).map_or(0.0, |m| from - m * weight);
        let (energy, aim) = nearest_root(miss, start, &scan);
        if let Aim::Unreachable { predicted_miss } = aim {
            if predicted_miss.is_nan() {
                return None;
            }
        }
        let next = match last.get() {
            Some((e, next)) if e == energy => next,
            _ => predict(energy),
        }?;
        seed.set(energy);
        Some((energy, matches!(aim, Aim::Reached { .. }), next))
    }
}

impl<M: StanceMap> Controller for SpeedControl<M> {
    fn name(&self) -> &str {
        "speed-control"
    }

    fn decide(&mut self, s: &Situation) -> Result<Command, SlipError> {
        let target = self.schedule.target(s.stride);
        let d = self.solve(s, target);
        self.previous_angle = d.angle;
        self.previous_energy = d.energy_input;
        Ok(Command::place(LegPlacement::Fixed(d.angle))
            .with_energy_input(d.energy_input)
            .aiming(d.aim, d.model_evaluations))
    }
}
