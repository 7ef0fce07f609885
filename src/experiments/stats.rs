//! Statistics of a study: per method over all valid conditions (paper Fig. 4), per relative
//! angle (Figs. 5–6) and per (stiffness, relative angle) cell (Figs. 7–8).
//!
//! Everything is computed from [`Condition`] records in grid order, so a summary recomputed
//! from `conditions.csv`, or from merged shards, is the same to the bit.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::grid::Grid;
use super::study::{Condition, Validity};

/// Mean, population standard deviation and maximum of a sample; `None` when it is empty.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Sample size.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Population standard deviation (divides by `count`).
    pub std: Option<f64>,
    /// Maximum.
    pub max: Option<f64>,
}

impl Moments {
    /// Two-pass moments of `values` (in the order given).
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Moments::default();
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        Moments {
            count: values.len(),
            mean: Some(mean),
            std: Some(var.sqrt()),
            max: values.iter().copied().reduce(f64::max),
        }
    }
}

/// One method over all valid conditions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// Valid conditions on which the method reached no next apex.
    pub failures: usize,
    /// `PE_ap` (%).
    pub pe_ap: Moments,
    /// `PE_lov` (%).
    pub pe_lov: Moments,
}

/// One method in one bin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BinStats {
    /// Mean `PE_ap` (%).
    pub pe_ap_mean: Option<f64>,
    /// Standard deviation of `PE_ap` (%).
    pub pe_ap_std: Option<f64>,
    /// Mean `PE_lov` (%).
    pub pe_lov_mean: Option<f64>,
    /// Standard deviation of `PE_lov` (%).
    pub pe_lov_std: Option<f64>,
    /// Valid conditions in the bin on which the method failed.
    pub failures: usize,
}

/// The valid conditions at one relative angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AngleBin {
    /// `θ_rel` (rad).
    pub relative_angle: f64,
    /// Valid conditions in the bin.
    pub count: usize,
    /// Per method key.
    #[serde(flatten)]
    pub methods: BTreeMap<String, BinStats>,
}

/// The valid conditions at one (stiffness, relative angle) cell and the best method there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// `k` (N/m).
    pub stiffness: f64,
    /// `θ_rel` (rad).
    pub relative_angle: f64,
    /// Valid conditions in the cell.
    pub count: usize,
    /// Method with the lowest mean `PE_ap`.
    pub best_pe_ap: Option<String>,
    /// Method with the lowest mean `PE_lov`.
    pub best_pe_lov: Option<String>,
    /// Per method key.
    pub methods: BTreeMap<String, BinStats>,
}

/// The study's parameters, as recorded in the summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// `m` (kg).
    pub mass: f64,
    /// `l0` (m).
    pub leg_length: f64,
    /// `g` (m/s²).
    pub gravity: f64,
    /// Validity limits.
    pub validity: Validity,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The grid.
    pub grid: Grid,
    /// Parameters and validity limits.
    pub parameters: Parameters,
    /// Number of conditions.
    pub total: usize,
    /// Valid conditions.
    pub valid: usize,
    /// Invalid conditions by reason.
    pub invalid_reasons: BTreeMap<String, usize>,
    /// Method keys in the study's order.
    pub method_order: Vec<String>,
    /// Per method key.
    pub methods: BTreeMap<String, MethodSummary>,
    /// Per relative angle (Figs. 5–6).
    pub by_relative_angle: Vec<AngleBin>,
    /// Per (stiffness, relative angle) cell (Figs. 7–8).
    pub by_stiffness_and_angle: Vec<Cell>,
    /// Wall-clock seconds per phase.
    pub timing_s: BTreeMap<String, f64>,
}

fn bin_stats(conditions: &[&Condition], m: usize) -> BinStats {
    let (ap, lov, failures) = errors(conditions, m);
    let (a, l) = (Moments::of(&ap), Moments::of(&lov));
    BinStats {
        pe_ap_mean: a.mean,
        pe_ap_std: a.std,
        pe_lov_mean: l.mean,
        pe_lov_std: l.std,
        failures,
    }
}

/// Method `m`'s `PE_ap` and `PE_lov` over the (valid) conditions, and its failures.
fn errors(conditions: &[&Condition], m: usize) -> (Vec<f64>, Vec<f64>, usize) {
    let mut ap = Vec::with_capacity(conditions.len());
    let mut lov = Vec::with_capacity(conditions.len());
    let mut failures = 0;
    for c in conditions {
        match c.methods.get(m).copied().flatten() {
            Some(r) if r.pe_ap.is_some() => {
                ap.extend(r.pe_ap);
                lov.extend(r.pe_lov);
            }
            _ => failures += 1,
        }
    }
    (ap, lov, failures)
}

/// The method of `order` with the lowest `key` in `stats` (the first of equals).
pub(crate) fn best_method(
    stats: &BTreeMap<String, BinStats>,
    order: &[String],
    key: fn(&BinStats) -> Option<f64>,
) -> Option<String> {
    order
        .iter()
        .filter_map(|m| key(&stats[m]).map(|v| (m, v)))
        .fold(None, |acc: Option<(&String, f64)>, (m, v)| match acc {
            Some((_, best)) if best <= v => acc,
            _ => Some((m, v)),
        })
        .map(|(m, _)| m.clone())
}

impl Summary {
    /// Statistics of `conditions` (the whole grid, in grid order) for the methods `order`.
    pub fn from_conditions(
        grid: &Grid,
        parameters: Parameters,
        order: &[String],
        conditions: &[Condition],
        timing_s: BTreeMap<String, f64>,
    ) -> Self {
        let valid: Vec<&Condition> = conditions.iter().filter(|c| c.is_valid()).collect();
        let mut invalid_reasons = BTreeMap::new();
        for c in conditions {
            if let Some(r) = c.invalid {
                *invalid_reasons.entry(r.as_str().to_string()).or_insert(0) += 1;
            }
        }
        let methods = order
            .iter()
            .enumerate()
            .map(|(m, key)| {
                let (ap, lov, failures) = errors(&valid, m);
                (
                    key.clone(),
                    MethodSummary {
                        failures,
                        pe_ap: Moments::of(&ap),
                        pe_lov: Moments::of(&lov),
                    },
                )
            })
            .collect();
        let per_method = |subset: &[&Condition]| -> BTreeMap<String, BinStats> {
            order
                .iter()
                .enumerate()
                .map(|(m, key)| (key.clone(), bin_stats(subset, m)))
                .collect()
        };
        // One pass sorts the valid conditions into their bins, each in grid order.
        let (na, nk) = (grid.relative_angle.count, grid.stiffness.count);
        let mut by_angle: Vec<Vec<&Condition>> = vec![Vec::new(); na];
        let mut by_cell: Vec<Vec<&Condition>> = vec![Vec::new(); nk * na];
        for c in &valid {
            let i = grid.index(c.index);
            by_angle[i.angle].push(c);
            by_cell[i.stiffness * na + i.angle].push(c);
        }
        let by_relative_angle = by_angle
            .iter()
            .enumerate()
            .map(|(a, subset)| AngleBin {
                relative_angle: grid.relative_angle.value(a),
                count: subset.len(),
                methods: per_method(subset),
            })
            .collect();
        let by_stiffness_and_angle = by_cell
            .iter()
            .enumerate()
            .map(|(cell, subset)| {
                let methods = per_method(subset);
                Cell {
                    stiffness: grid.stiffness.value(cell / na),
                    relative_angle: grid.relative_angle.value(cell % na),
                    count: subset.len(),
                    best_pe_ap: best_method(&methods, order, |s| s.pe_ap_mean),
                    best_pe_lov: best_method(&methods, order, |s| s.pe_lov_mean),
                    methods,
                }
            })
            .collect();
        Summary {
            grid: *grid,
            parameters,
            total: conditions.len(),
            valid: valid.len(),
            invalid_reasons,
            method_order: order.to_vec(),
            methods,
            by_relative_angle,
            by_stiffness_and_angle,
            timing_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_a_known_sample() {
        let m = Moments::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m.count, 8);
        assert_eq!(m.mean, Some(5.0));
        assert_eq!(m.std, Some(2.0)); // the textbook population example
        assert_eq!(m.max, Some(9.0));
        assert_eq!(Moments::of(&[]), Moments::default());
    }
}
