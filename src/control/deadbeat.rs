//! Deadbeat control on a stance map (SPEC §6.2): the touchdown angle for which the map's
//! prediction of the next apex meets the target in one stride.
//!
//! For a candidate angle $\theta$ the model's stride over the known terrain
//! ([`terrain_stride`]: the level the toe lands on, the stance there through the model map, the
//! level under the predicted next apex) predicts the next apex; the miss is
//! $e(\theta) = y_a'(\theta) - y^*$ (height above the ground under the next apex) or
//! $e(\theta) = \dot x_a'(\theta) - \dot x^*$. The controller solves $e(\theta) = 0$ for the
//! root nearest its previous angle: it steps outward from it, alternately forward and back by
//! [`DeadbeatOptions::scan_step`], until $e$ changes sign between neighbours, then polishes
//! with Brent's method. The terrain makes $e$ jump where the toe or the next apex crosses a
//! step edge; a sign change across a jump is not a root (its residual is large) and the scan
//! goes on. When no admissible angle meets the target, the angle with the smallest predicted
//! miss (refined by golden-section search) is taken and reported as [`Aim::Unreachable`].
//!
//! With the exact map as the model this is the oracle: the plant is the exact map too, so the
//! next apex meets the target to the root tolerance. Arslan & Saranlı, "Reactive planning and
//! control of planar spring–mass running on rough terrain", IEEE T-RO 28 (2012), build such a
//! controller on the approximate map of the paper.

use std::cell::Cell;

use serde::{Deserialize, Serialize};

use super::{Aim, Command, Controller, Situation};
use crate::error::{finite, SlipError};
use crate::flight::check_touchdown_angle;
use crate::math::brent::brent;
use crate::model::SlipParams;
use crate::stance::StanceMap;
use crate::terrain::{terrain_stride, LegPlacement, StrideEnd, WorldApex};

/// What the deadbeat controller commands for the next apex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Target {
    /// Height above the ground under the next apex (m).
    ApexHeight(f64),
    /// Horizontal speed at the next apex (m/s).
    Speed(f64),
}

impl Target {
    /// The commanded value.
    pub fn value(&self) -> f64 {
        match *self {
            Target::ApexHeight(v) | Target::Speed(v) => v,
        }
    }
}

/// The search's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DeadbeatOptions {
    /// Smallest admissible touchdown angle (rad).
    pub min_angle: f64,
    /// Largest admissible touchdown angle (rad).
    pub max_angle: f64,
    /// Step of the outward scan (rad).
    pub scan_step: f64,
    /// Root tolerance in angle (rad).
    pub angle_tolerance: f64,
    /// Largest predicted miss (m or m/s) that counts as meeting the target.
    pub accept: f64,
}

impl Default for DeadbeatOptions {
    fn default() -> Self {
        DeadbeatOptions {
            min_angle: 0.0,
            max_angle: 1.0,
            scan_step: 0.025,
            angle_tolerance: 1e-12,
            accept: 1e-9,
        }
    }
}

impl DeadbeatOptions {
    pub(crate) fn validate(&self) -> Result<(), SlipError> {
        check_touchdown_angle(self.min_angle)?;
        check_touchdown_angle(self.max_angle)?;
        if !(self.max_angle > self.min_angle) {
            return Err(SlipError::invalid(
                "max_angle",
                self.max_angle,
                format!("must be greater than min_angle = {}", self.min_angle),
            ));
        }
        for (name, v) in [
            ("scan_step", self.scan_step),
            ("angle_tolerance", self.angle_tolerance),
            ("accept", self.accept),
        ] {
            crate::error::positive(name, v)?;
        }
        Ok(())
    }
}

/// Golden-section iterations of the unreachable case: the bracket of two scan steps shrinks
/// by 0.618 each, to about 1e-7 rad.
const GOLDEN_ITERATIONS: usize = 25;
/// Brent evaluations allowed per bracket: a root is polished in about ten; a bracket across a
/// jump of the terrain converges only like bisection and is given up after these (its
/// residual then shows it is not a root).
const BRENT_ITERATIONS: usize = 30;

/// Deadbeat control with `model` as the controller's stance map.
#[derive(Debug, Clone)]
pub struct Deadbeat<M> {
    model: M,
    target: Target,
    options: DeadbeatOptions,
    previous: f64,
}

impl<M: StanceMap> Deadbeat<M> {
    /// Aims at `target` with `model`, starting the first search from `initial_angle` (rad;
    /// e.g. the neutral angle of the start apex).
    pub fn new(
        model: M,
        target: Target,
        initial_angle: f64,
        options: DeadbeatOptions,
    ) -> Result<Self, SlipError> {
        options.validate()?;
        let name = match target {
            Target::ApexHeight(_) => "target_apex_height",
            Target::Speed(_) => "target_speed",
        };
        finite(name, target.value())?;
        check_touchdown_angle(initial_angle)?;
        Ok(Deadbeat {
            model,
            target,
            options,
            previous: initial_angle,
        })
    }

    /// The model map.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The model's predicted miss at touchdown angle `angle`; `None` when the model predicts
    /// no next apex (or cannot evaluate this angle).
    fn miss(&self, s: &Situation, angle: f64) -> Option<f64> {
        let next = predicted_apex(&self.model, s.params, s, angle)?;
        let value = match self.target {
            Target::ApexHeight(_) => next.height_above(s.terrain),
            Target::Speed(_) => next.speed,
        };
        Some(value - self.target.value())
    }

    /// The angle for the stride from `s.apex`, searched from `seed`, with its aim and the
    /// number of model evaluations.
    pub fn solve(&self, s: &Situation, seed: f64) -> (f64, Aim, u32) {
        let calls = Cell::new(0u32);
        let (angle, aim) = nearest_root(
            |angle| {
                calls.set(calls.get() + 1);
                self.miss(s, angle)
            },
            seed,
            &self.options.scan(),
        );
        (angle, aim, calls.get())
    }
}

/// The next apex that `model` predicts for the stride from `s.apex` over `s.terrain` with
/// the leg held at `angle`, on the body `params`; `None` when it predicts none (or cannot
/// evaluate this command).
pub(crate) fn predicted_apex<M: StanceMap + ?Sized>(
    model: &M,
    params: &SlipParams,
    s: &Situation,
    angle: f64,
) -> Option<WorldApex> {
    let step = terrain_stride(
        model,
        params,
        s.terrain,
        &s.apex,
        &LegPlacement::Fixed(angle),
    )
    .ok()?;
    step.next.filter(|_| step.end == StrideEnd::Apex)
}

/// Refuses a model that does not model leg damping and energy input where `what` needs them
/// (its predictions would all be refused, and the controller would steer blind).
pub(crate) fn require_losses<M: StanceMap + ?Sized>(
    model: &M,
    what: &str,
) -> Result<(), SlipError> {
    if model.models_losses() {
        return Ok(());
    }
    Err(SlipError::InvalidOption {
        name: "model",
        value: model.name().to_string(),
        rule: format!(
            "a controller's model for {what} must model the leg's losses and energy input \
             (e.g. exact)"
        ),
    })
}

/// A one-dimensional search of [`nearest_root`]: the admissible interval, the step of the
/// outward scan, Brent's tolerance and the residual that counts as a root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scan {
    /// Smallest admissible value.
    pub min: f64,
    /// Largest admissible value.
    pub max: f64,
    /// Step of the outward scan.
    pub step: f64,
    /// Root tolerance in the variable.
    pub tolerance: f64,
    /// Largest residual that counts as meeting the target.
    pub accept: f64,
    /// Scan steps per side at most (bounds the scan of an unbounded variable).
    pub max_steps: usize,
    /// Whether the miss is monotone in the variable and fails for good beyond its first
    /// failure (an energy input: more input, more energy; a removal beyond what the spring
    /// holds fails, and so does any larger one). The scan's steps then double (`step`,
    /// `2 step`, `4 step`, …, the last onto the bound), and a side ends where its miss grows
    /// (it moves away from the root) or where a prediction is followed by a failure (after
    /// bisecting for the edge to within a step); a side that starts without predictions goes
    /// on until it finds one.
    pub monotone: bool,
}

impl DeadbeatOptions {
    /// The angle search these options describe.
    pub(crate) fn scan(&self) -> Scan {
        Scan {
            min: self.min_angle,
            max: self.max_angle,
            step: self.scan_step,
            tolerance: self.angle_tolerance,
            accept: self.accept,
            max_steps: usize::MAX,
            monotone: false,
        }
    }
}

/// The root of the miss `f` nearest `seed` within `scan`'s interval, as the module describes:
/// the outward scan for a sign change, Brent's polish, and the smallest miss (golden-section
/// search about the best scanned value) reported as [`Aim::Unreachable`] when no root meets
/// `scan.accept`. `f` is `None` where the model has no prediction.
pub(crate) fn nearest_root(f: impl Fn(f64) -> Option<f64>, seed: f64, scan: &Scan) -> (f64, Aim) {
    let o = scan;
    let best = Cell::new((f64::NAN, f64::INFINITY));
    let f = |x: f64| {
        let m = f(x);
        if let Some(m) = m {
            if m.abs() < best.get().1.abs() {
                best.set((x, m));
            }
        }
        m
    };
    let start = seed.clamp(o.min, o.max);
    let f0 = f(start);
    if f0 == Some(0.0) {
        return (
            start,
            Aim::Reached {
                predicted_miss: 0.0,
            },
        );
    }
    let mut sides = [(start, f0, true), (start, f0, true)];
    for k in 1..=o.max_steps {
        let mut inside = false;
        for (side, dir) in sides.iter_mut().zip([1.0, -1.0]) {
            let x = if o.monotone {
                // Doubling steps, the last one onto the bound: one root, so none is jumped.
                (start + dir * (2f64.powi(k as i32) - 1.0) * o.step).clamp(o.min, o.max)
            } else {
                start + dir * k as f64 * o.step
            };
            if !side.2 || !(o.min..=o.max).contains(&x) || x == side.0 {
                continue;
            }
            inside = true;
            let value = f(x);
            if let (Some(a), Some(b)) = (side.1, value) {
                if a.signum() != b.signum() || b == 0.0 {
                    let root = brent(
                        |x| f(x).unwrap_or(f64::NAN),
                        (side.0, a),
                        (x, b),
                        o.tolerance,
                        BRENT_ITERATIONS,
                    );
                    if let Ok(root) = root {
                        if let Some(m) = f(root).filter(|m| m.abs() <= o.accept) {
                            return (root, Aim::Reached { predicted_miss: m });
                        }
                    }
                }
            }
            let done = o.monotone
                && match (side.1, value) {
                    (Some(a), Some(b)) => b.abs() > a.abs(),
                    (Some(_), None) => {
                        // The edge of the predictions, to within a step (the best miss
                        // may lie there).
                        let (mut good, mut bad) = (side.0, x);
                        while (bad - good).abs() > o.step {
                            let mid = 0.5 * (good + bad);
                            if f(mid).is_some() {
                                good = mid;
                            } else {
                                bad = mid;
                            }
                        }
                        true
                    }
                    (None, _) => false,
                };
            *side = (x, value, !done);
        }
        if !inside {
            break;
        }
    }
    let (x, _) = best.get();
    if x.is_nan() {
        // No value gives a prediction: keep the seed.
        return (
            start,
            Aim::Unreachable {
                predicted_miss: f64::NAN,
            },
        );
    }
    // The smallest |miss| near the best scanned value.
    let cost = |x: f64| f(x).map_or(f64::INFINITY, f64::abs);
    let (mut a, mut b) = ((x - o.step).max(o.min), (x + o.step).min(o.max));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..GOLDEN_ITERATIONS {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = cost(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = cost(d);
        }
    }
    let (x, m) = best.get();
    let aim = if m.abs() <= o.accept {
        Aim::Reached { predicted_miss: m }
    } else {
        Aim::Unreachable { predicted_miss: m }
    };
    (x, aim)
}

impl<M: StanceMap> Controller for Deadbeat<M> {
    fn name(&self) -> &str {
        "deadbeat"
    }

    fn decide(&mut self, s: &Situation) -> Result<Command, SlipError> {
        if !s.params.is_lossless() {
            require_losses(&self.model, "a plant with leg damping")?;
        }
        let (angle, aim, calls) = self.solve(s, self.previous);
        self.previous = angle;
        Ok(Command::place(LegPlacement::Fixed(angle)).aiming(aim, calls))
    }
}
