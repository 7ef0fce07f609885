//! Viability on a state–action grid, after Heim & Spröwitz, "Beyond basins of attraction:
//! quantifying robustness of natural dynamics", IEEE T-RO 35 (2019), and their toolbox vibly.
//!
//! The state is the normalised apex height $s = m g y_a / E$ at a fixed energy $E$ (the speed
//! follows), the action the touchdown angle. For every grid pair the step is taken once: it
//! fails under the [`FailureRule`] or reaches a next state $s'$ (vibly's `xp2s`: the fraction
//! of the next apex's own energy that is potential, so an approximate map that does not
//! conserve energy is judged by where its prediction lands). The kernel follows vibly's
//! `compute_QV` exactly, so results compare cell by cell:
//!
//! - the next state's *bin* is vibly's `np.digitize(s', states)`: the number of grid states
//!   `≤ s'` (bin `b` lies between states `b − 1` and `b`);
//! - a pair is viable while it does not fail, its bin is not 0 (below the grid), and every
//!   grid state bounding its bin (`b − 1` and `b`, those that exist) is viable;
//! - a state is viable when some action from it is viable; pairs are pruned until the viable
//!   states stop changing (the largest such set: the viability kernel of the grid);
//! - the measure of a state is the fraction of its actions that are viable (vibly's
//!   `project_Q2S(Q_V, mean)`).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{step_fate, EnergyLevel, Failure, FailureRule, Fate};
use crate::error::SlipError;
use crate::stance::StanceMap;

/// A state–action grid at fixed energy.
#[derive(Debug, Clone, PartialEq)]
pub struct ViabilityGrid {
    /// The body and its energy.
    pub level: EnergyLevel,
    /// Normalised apex heights `s` in `(0, 1]`, increasing.
    pub states: Vec<f64>,
    /// Touchdown angles `θ_td` (rad from the vertical).
    pub actions: Vec<f64>,
    /// What counts as a failure.
    pub rule: FailureRule,
}

/// One step of the grid: where it lands, or why it fails.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Transition {
    /// The next normalised height `s'`, when the step does not fail.
    pub next_state: Option<f64>,
    /// Why the step fails, when it does.
    pub failure: Option<Failure>,
}

/// The viability kernel of a grid and what it is computed from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kernel {
    /// Per (state, action): the bin of the next state (`None` for a failure).
    pub next_bin: Vec<Vec<Option<usize>>>,
    /// Per (state, action): the pair is viable.
    pub viable: Vec<Vec<bool>>,
    /// Per state: some action keeps the runner viable (the kernel).
    pub viable_states: Vec<bool>,
    /// Per state: the fraction of actions that are viable.
    pub measure: Vec<f64>,
}

impl ViabilityGrid {
    /// Checks the grid: states increasing in `(0, 1]`, angles valid, both non-empty.
    pub fn check(&self) -> Result<(), SlipError> {
        if self.states.is_empty() || self.actions.is_empty() {
            return Err(SlipError::invalid(
                "viability grid",
                0.0,
                "needs at least one state and one action",
            ));
        }
        for (i, &s) in self.states.iter().enumerate() {
            if !(s > 0.0 && s <= 1.0) {
                return Err(SlipError::invalid("state", s, "must be in (0, 1]"));
            }
            if i > 0 && !(s > self.states[i - 1]) {
                return Err(SlipError::invalid("state", s, "states must increase"));
            }
        }
        for &a in &self.actions {
            crate::flight::check_touchdown_angle(a)?;
        }
        Ok(())
    }

    /// The transitions from state `index` under every action.
    pub fn row<M: StanceMap + ?Sized>(
        &self,
        map: &M,
        index: usize,
    ) -> Result<Vec<Transition>, SlipError> {
        let params = self.level.params();
        let apex = self
            .level
            .apex(self.states[index] * self.level.max_height())?;
        self.actions
            .iter()
            .map(|&angle| {
                Ok(match step_fate(map, params, &apex, angle, self.rule)? {
                    Fate::Continues(next) => Transition {
                        next_state: Some(EnergyLevel::normalised_apex(
                            params,
                            next.height,
                            next.speed,
                        )),
                        failure: None,
                    },
                    Fate::Fails(why) => Transition {
                        next_state: None,
                        failure: Some(why),
                    },
                })
            })
            .collect()
    }

    /// The rows of the states `range`, in parallel; `progress` receives 1 per finished row.
    pub fn rows<M: StanceMap + ?Sized>(
        &self,
        map: &M,
        range: std::ops::Range<usize>,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Vec<Transition>>, SlipError> {
        self.check()?;
        range
            .into_par_iter()
            .map(|i| {
                let row = self.row(map, i);
                progress(1);
                row
            })
            .collect()
    }
}

/// vibly's bin of `s` on the increasing grid `states`: how many grid states are `≤ s`.
pub fn bin(states: &[f64], s: f64) -> usize {
    states.partition_point(|&g| g <= s)
}

/// The viability kernel of the transitions `rows[state][action]` on the grid `states`.
pub fn kernel(states: &[f64], rows: &[Vec<Transition>]) -> Kernel {
    let n = states.len();
    let next_bin: Vec<Vec<Option<usize>>> = rows
        .iter()
        .map(|row| {
            row.iter()
                .map(|t| t.next_state.map(|s| bin(states, s)))
                .collect()
        })
        .collect();
    let mut viable: Vec<Vec<bool>> = next_bin
        .iter()
        .map(|row| row.iter().map(|b| b.is_some_and(|b| b > 0)).collect())
        .collect();
    let any = |viable: &[Vec<bool>]| -> Vec<bool> {
        viable.iter().map(|row| row.iter().any(|&v| v)).collect()
    };
    let mut states_viable = any(&viable);
    loop {
        for (row, bins) in viable.iter_mut().zip(&next_bin) {
            for (v, b) in row.iter_mut().zip(bins) {
                if *v {
                    let b = b.expect("a viable pair does not fail");
                    // The grid states bounding bin b: b − 1 (exists since b > 0) and b if < n.
                    *v = states_viable[b - 1] && (b >= n || states_viable[b]);
                }
            }
        }
        let next = any(&viable);
        if next == states_viable {
            break;
        }
        states_viable = next;
    }
    let measure = viable
        .iter()
        .map(|row| row.iter().filter(|&&v| v).count() as f64 / row.len().max(1) as f64)
        .collect();
    Kernel {
        next_bin,
        viable,
        viable_states: states_viable,
        measure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn to(s: f64) -> Transition {
        Transition {
            next_state: Some(s),
            failure: None,
        }
    }

    const FALL: Transition = Transition {
        next_state: None,
        failure: Some(Failure::Backwards),
    };

    #[test]
    fn bins_follow_numpy_digitize() {
        let states = [0.1, 0.2, 0.3];
        assert_eq!(bin(&states, 0.05), 0);
        assert_eq!(bin(&states, 0.1), 1);
        assert_eq!(bin(&states, 0.25), 2);
        assert_eq!(bin(&states, 0.3), 3);
        assert_eq!(bin(&states, 0.9), 3);
    }

    #[test]
    fn the_kernel_is_the_largest_set_that_can_stay_in_itself() {
        // State 0 only fails; state 1 can only go to state 0; states 2 and 3 map into each
        // other (between them: bin 3 is bounded by states 2 and 3).
        let states = [0.2, 0.4, 0.6, 0.8];
        let rows = vec![
            vec![FALL, FALL],
            vec![to(0.2), FALL],
            vec![to(0.7), to(0.3)],
            vec![to(0.65), FALL],
        ];
        let k = kernel(&states, &rows);
        assert_eq!(k.viable_states, vec![false, false, true, true]);
        assert_eq!(k.viable[2], vec![true, false]);
        assert_eq!(k.measure, vec![0.0, 0.0, 0.5, 0.5]);
        assert_eq!(k.next_bin[1][0], Some(1));
        // Landing below the grid is outside it.
        let k = kernel(&[0.5], &[vec![to(0.4), to(0.5)]]);
        assert_eq!(k.viable, vec![vec![false, true]]);
    }
}
