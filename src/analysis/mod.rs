//! What researchers use apex maps for: periodic gaits and their stability, Seyfarth's
//! survival criterion, and viability, for any [`StanceMap`].
//!
//! The SLIP conserves energy, so at a fixed total energy
//! $E = m g y_a + \tfrac12 m \dot x_a^2$ the apex is fixed by its height alone and the
//! apex return map reduces to a map of one variable, $P_E : y_a \mapsto y_a'$ (Seyfarth,
//! Geyer, Günther & Blickhan, *A movement criterion for running*, J. Biomech. 35, 2002;
//! Ghigliazza, Altendorfer, Holmes & Koditschek, SIAM J. Appl. Dyn. Syst. 2, 2003).
//!
//! - [`mod@fixed_points`]: the periodic gaits $P_E(y^*) = y^*$ of a touchdown angle and their
//!   multipliers $\lambda = P_E'(y^*)$; a gait is self-stable when $|\lambda| < 1$.
//! - [`stability`]: stable regions over a grid of stiffness and angle of attack, and the
//!   number of strides survived from an apex.
//! - [`viability`]: the state–action grid of Heim & Spröwitz (IEEE T-RO 35, 2019), its
//!   viability kernel and measure.
//!
//! An approximate map need not conserve energy. Its reduced map is still the next apex
//! *height* (what the apex map predicts and Seyfarth plotted); the next apex speed it
//! predicts is not fed back. For the exact map the two agree to the integration tolerance.

pub mod fixed_points;
pub mod stability;
pub mod viability;

use serde::{Deserialize, Serialize};

use crate::apex_map::{apex_return_map, NextApex, Step};
use crate::error::{positive, SlipError};
use crate::model::{ApexState, Outcome, SlipParams};
use crate::stance::StanceMap;

pub use fixed_points::{fixed_points, multiplier, Derivative, FixedPoint, FixedPointOptions};
pub use stability::{survived_strides, GaitCell, StabilityGrid};
pub use viability::{kernel, Kernel, Transition, ViabilityGrid};

/// Which steps end a run: the failure set.
///
/// A step always fails when it does not reach a next apex: the body falls, lifts off
/// descending, never starts a stance, or the map has no solution. Whether running backwards
/// (a next apex with `ẋ ≤ 0`) is a failure is a choice; vibly and Seyfarth et al. count it as
/// one, and so does the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureRule {
    /// A next apex with `ẋ ≤ 0` is a failure (default `true`).
    pub backwards_is_failure: bool,
}

impl Default for FailureRule {
    fn default() -> Self {
        FailureRule {
            backwards_is_failure: true,
        }
    }
}

/// Why a step counts as a failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The step did not reach a next apex; the outcome says why.
    Outcome(Outcome),
    /// The next apex runs backwards (`ẋ ≤ 0`) and the rule counts that as a failure.
    Backwards,
    /// The apex is at or below the touchdown height `l0 cos θ_td`: the toe is in the ground.
    ToeInGround,
}

/// What one step leads to under a [`FailureRule`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fate {
    /// The runner reaches this next apex and goes on.
    Continues(NextApex),
    /// The step is a failure.
    Fails(Failure),
}

impl FailureRule {
    /// The fate of `step`: the one place that decides what counts as a failure.
    pub fn classify(&self, step: &Step) -> Fate {
        match (step.outcome, step.next_apex) {
            // `Reverses` is a next apex with ẋ < 0; vibly also fails ẋ = 0 (an `Ok` step).
            (Outcome::Ok | Outcome::Reverses, Some(next))
                if next.speed > 0.0 || !self.backwards_is_failure =>
            {
                Fate::Continues(next)
            }
            (Outcome::Ok | Outcome::Reverses, Some(_)) => Fate::Fails(Failure::Backwards),
            (outcome, _) => Fate::Fails(Failure::Outcome(outcome)),
        }
    }
}

/// One step of `map` from `apex` at `touchdown_angle`, classified by `rule`; an apex too low
/// for the angle is the failure [`Failure::ToeInGround`], not an error.
pub fn step_fate<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    touchdown_angle: f64,
    rule: FailureRule,
) -> Result<Fate, SlipError> {
    crate::flight::check_touchdown_angle(touchdown_angle)?;
    if !(apex.height() > params.leg_length() * touchdown_angle.cos()) {
        return Ok(Fate::Fails(Failure::ToeInGround));
    }
    Ok(rule.classify(&apex_return_map(map, params, apex, touchdown_angle)?))
}

/// A level of total energy `E` for a body: the apexes with $m g y_a + \tfrac12 m \dot x_a^2 = E$
/// (energy measured from the ground).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyLevel {
    params: SlipParams,
    energy: f64,
}

impl EnergyLevel {
    /// The energy level `energy` (J) of the body `params`.
    pub fn new(params: SlipParams, energy: f64) -> Result<Self, SlipError> {
        Ok(EnergyLevel {
            params,
            energy: positive("energy", energy)?,
        })
    }

    /// The energy level of an apex: `E = m g y_a + m ẋ_a² / 2`.
    pub fn of_apex(params: SlipParams, apex: &ApexState) -> Result<Self, SlipError> {
        let m = params.mass();
        Self::new(
            params,
            m * params.gravity() * apex.height() + 0.5 * m * apex.speed() * apex.speed(),
        )
    }

    /// The total energy `E` (J).
    pub fn energy(&self) -> f64 {
        self.energy
    }

    /// The body.
    pub fn params(&self) -> &SlipParams {
        &self.params
    }

    /// The highest apex, `E / (m g)`, reached with no forward speed.
    pub fn max_height(&self) -> f64 {
        self.energy / (self.params.mass() * self.params.gravity())
    }

    /// The apex of height `height` on this level: `ẋ_a = sqrt(2 (E/m − g y_a))`. Errors when
    /// the height is not in `(0, E/(m g)]`.
    pub fn apex(&self, height: f64) -> Result<ApexState, SlipError> {
        let m = self.params.mass();
        // Measured from the top, so that the top itself has no speed at all.
        let kinetic = m * self.params.gravity() * (self.max_height() - height);
        if !(kinetic >= 0.0) {
            return Err(SlipError::invalid(
                "apex_height",
                height,
                format!(
                    "must not exceed E/(m g) = {} at the energy E = {} J",
                    self.max_height(),
                    self.energy
                ),
            ));
        }
        ApexState::new(height, (2.0 * kinetic / m).sqrt())
    }

    /// The normalised height `s = m g y_a / E` of a height (Heim & Spröwitz 2019).
    pub fn normalised(&self, height: f64) -> f64 {
        height / self.max_height()
    }

    /// The normalised height of an apex of any energy, `m g y / (m g y + m ẋ²/2)`: the
    /// fraction of its own energy that is potential (vibly's `xp2s`).
    pub fn normalised_apex(params: &SlipParams, height: f64, speed: f64) -> f64 {
        let potential = params.mass() * params.gravity() * height;
        potential / (potential + 0.5 * params.mass() * speed * speed)
    }
}

/// The reduced map at fixed energy: the next apex height from the apex of height `height` on
/// `level`, or `None` when the step fails or runs backwards (a gait runs forwards).
pub fn next_height<M: StanceMap + ?Sized>(
    map: &M,
    level: &EnergyLevel,
    height: f64,
    touchdown_angle: f64,
) -> Result<Option<f64>, SlipError> {
    let apex = level.apex(height)?;
    Ok(
        match step_fate(
            map,
            level.params(),
            &apex,
            touchdown_angle,
            FailureRule::default(),
        )? {
            Fate::Continues(next) => Some(next.height),
            Fate::Fails(_) => None,
        },
    )
}

/// The angle of attack `α0` (degrees from the horizontal, Seyfarth et al.) of a touchdown
/// angle `θ_td` (rad from the vertical): `α0 = 90° − θ_td`.
pub fn angle_of_attack_deg(touchdown_angle: f64) -> f64 {
    90.0 - touchdown_angle.to_degrees()
}

/// The touchdown angle `θ_td = 90° − α0` (rad) of an angle of attack in degrees.
pub fn touchdown_angle(angle_of_attack_deg: f64) -> f64 {
    (90.0 - angle_of_attack_deg).to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stance::ExactStance;

    /// Seyfarth et al.'s runner (80 kg, l0 = 1 m, g = 9.81 m/s²) with leg stiffness `k`, at
    /// the energy of an apex at 1 m and 5 m/s.
    pub(super) fn seyfarth(k: f64) -> EnergyLevel {
        let p = SlipParams::builder(k)
            .mass(80.0)
            .leg_length(1.0)
            .gravity(9.81)
            .build()
            .unwrap();
        EnergyLevel::of_apex(p, &ApexState::new(1.0, 5.0).unwrap()).unwrap()
    }

    #[test]
    fn the_seyfarth_energy_and_its_apexes() {
        let level = seyfarth(20_000.0);
        assert!((level.energy() - 1784.8).abs() < 1e-9);
        let apex = level.apex(1.0).unwrap();
        assert!((apex.speed() - 5.0).abs() < 1e-12);
        assert_eq!(level.apex(level.max_height()).unwrap().speed(), 0.0);
        let e = level.apex(3.0).unwrap_err().to_string();
        assert!(
            e.contains("apex_height = 3") && e.contains("E/(m g)"),
            "{e}"
        );
        assert!(EnergyLevel::new(*level.params(), -1.0).is_err());
        let s = EnergyLevel::normalised_apex(level.params(), 1.0, 5.0);
        assert!((s - level.normalised(1.0)).abs() < 1e-15);
    }

    #[test]
    fn failures_are_classified_in_one_place() {
        let level = seyfarth(20_000.0);
        let exact = ExactStance::default();
        let p = level.params();
        // The toe in the ground at apex.
        let low = ApexState::new(0.5, 1.0).unwrap();
        let fate = step_fate(&exact, p, &low, 0.3, FailureRule::default()).unwrap();
        assert_eq!(fate, Fate::Fails(Failure::ToeInGround));
        // A slow apex and a steep leg ahead of the hip: the body bounces backwards.
        let slow = ApexState::new(1.0, 0.3).unwrap();
        let strict = step_fate(&exact, p, &slow, 0.5, FailureRule::default()).unwrap();
        assert_eq!(strict, Fate::Fails(Failure::Backwards));
        let lenient = FailureRule {
            backwards_is_failure: false,
        };
        let Fate::Continues(next) = step_fate(&exact, p, &slow, 0.5, lenient).unwrap() else {
            panic!("a backwards step continues when backwards is allowed")
        };
        assert!(next.speed < 0.0);
        // A flat leg: the body falls.
        let flat = step_fate(&exact, p, &ApexState::new(1.0, 5.0).unwrap(), 1.45, lenient);
        assert!(matches!(flat.unwrap(), Fate::Fails(Failure::Outcome(o)) if o != Outcome::Ok));
    }

    #[test]
    fn angles_of_attack_are_measured_from_the_horizontal() {
        assert!((angle_of_attack_deg(touchdown_angle(68.0)) - 68.0).abs() < 1e-12);
        assert!((touchdown_angle(90.0)).abs() < 1e-15);
    }
}
