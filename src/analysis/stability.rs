//! Self-stability over a grid of leg stiffness and angle of attack at fixed energy, and
//! Seyfarth's survival criterion.
//!
//! Seyfarth, Geyer, Günther & Blickhan (J. Biomech. 35, 2002) found that at fixed system
//! energy, self-stable running exists only in a narrow band of angle of attack
//! `α0 = 90° − θ_td` that moves with leg stiffness. Each [`GaitCell`] holds every periodic gait
//! of one `(k, α0)` with its multiplier, and how many strides (up to a limit) the runner
//! survives from a given apex without control.

use rayon::prelude::*;
use serde::Serialize;

use super::fixed_points::{fixed_points, FixedPoint, FixedPointOptions};
use super::{step_fate, touchdown_angle, EnergyLevel, FailureRule, Fate};
use crate::error::SlipError;
use crate::model::{ApexState, SlipParams};
use crate::stance::StanceMap;

/// Strides from `apex` at a fixed `touchdown_angle` before the first failure under `rule`,
/// counting at most `limit` (a runner that survives `limit` strides is taken to run on).
/// After a backwards step that `rule` allows, the runner goes on mirrored (flat ground is
/// symmetric).
pub fn survived_strides<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    apex: &ApexState,
    touchdown_angle: f64,
    limit: usize,
    rule: FailureRule,
) -> Result<usize, SlipError> {
    let mut current = *apex;
    for stride in 0..limit {
        match step_fate(map, params, &current, touchdown_angle, rule)? {
            Fate::Continues(next) => current = ApexState::new(next.height, next.speed.abs())?,
            Fate::Fails(_) => return Ok(stride),
        }
    }
    Ok(limit)
}

/// The grid of a stability study at fixed energy.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityGrid {
    /// The body (its stiffness is replaced by each of `stiffness`).
    pub params: SlipParams,
    /// The apex that fixes the energy and starts the survival count.
    pub start: ApexState,
    /// Leg stiffnesses `k` (N/m).
    pub stiffness: Vec<f64>,
    /// Angles of attack `α0` (degrees from the horizontal).
    pub angle_of_attack_deg: Vec<f64>,
    /// The fixed-point search.
    pub options: FixedPointOptions,
    /// Strides counted at most by the survival criterion.
    pub survival_limit: usize,
    /// What counts as a failure in the survival count.
    pub rule: FailureRule,
}

/// One `(k, α0)` of a [`StabilityGrid`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitCell {
    /// Leg stiffness `k` (N/m).
    pub stiffness: f64,
    /// Angle of attack `α0` (degrees from the horizontal).
    pub angle_of_attack_deg: f64,
    /// Touchdown angle `θ_td` (rad from the vertical).
    pub touchdown_angle: f64,
    /// Every periodic gait, in increasing apex height.
    pub fixed_points: Vec<FixedPoint>,
    /// Strides survived from the start apex.
    pub survived_strides: usize,
}

impl GaitCell {
    /// The self-stable gait of the cell, if any (the lowest when there are several).
    pub fn stable(&self) -> Option<&FixedPoint> {
        self.fixed_points.iter().find(|g| g.is_stable())
    }
}

impl StabilityGrid {
    /// Number of cells: stiffness-major, angle fastest.
    pub fn len(&self) -> usize {
        self.stiffness.len() * self.angle_of_attack_deg.len()
    }

    /// True when the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `index` (`stiffness` index `index / angles`, angle index `index % angles`).
    pub fn cell<M: StanceMap + ?Sized>(
        &self,
        map: &M,
        index: usize,
    ) -> Result<GaitCell, SlipError> {
        let angles = self.angle_of_attack_deg.len();
        let (k, aoa) = (
            self.stiffness[index / angles],
            self.angle_of_attack_deg[index % angles],
        );
        let params = self.params.with_stiffness(k)?;
        let level = EnergyLevel::of_apex(params, &self.start)?;
        let theta = touchdown_angle(aoa);
        Ok(GaitCell {
            stiffness: k,
            angle_of_attack_deg: aoa,
            touchdown_angle: theta,
            fixed_points: fixed_points(map, &level, theta, &self.options)?,
            survived_strides: survived_strides(
                map,
                &params,
                &self.start,
                theta,
                self.survival_limit,
                self.rule,
            )?,
        })
    }

    /// The cells `range` in order, in parallel; `progress` receives 1 per finished cell.
    pub fn cells<M: StanceMap + ?Sized>(
        &self,
        map: &M,
        range: std::ops::Range<usize>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<GaitCell>, SlipError> {
        range
            .into_par_iter()
            .map(|i| {
                let cell = self.cell(map, i);
                progress(1);
                cell
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::seyfarth;
    use super::*;
    use crate::stance::ExactStance;

    #[test]
    fn a_stable_gait_survives_and_a_steep_leg_does_not() {
        let grid = StabilityGrid {
            params: *seyfarth(20_000.0).params(),
            start: ApexState::new(1.0, 5.0).unwrap(),
            stiffness: vec![20_000.0],
            angle_of_attack_deg: vec![68.0, 85.0],
            options: FixedPointOptions::default(),
            survival_limit: 24,
            rule: FailureRule::default(),
        };
        let exact = ExactStance::default();
        let cells = grid.cells(&exact, 0..2, &|_| {}).unwrap();
        assert!(cells[0].stable().is_some(), "{:?}", cells[0]);
        assert_eq!(cells[0].survived_strides, 24);
        assert!(cells[1].stable().is_none());
        assert!(cells[1].survived_strides < 24, "{:?}", cells[1]);
    }
}
