//! Statistics of a study: per method over all valid conditions (paper Fig. 4), per relative
//! angle (Figs. 5–6), per (stiffness, relative angle) cell (Figs. 7–8) and, in a study that
//! varies the leg damping, per damping ratio.
//!
//! Everything is computed from [`Condition`] records in grid order, so a summary recomputed
//! from `conditions.csv`, or from merged shards, is the same to the bit.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::grid::Grid;
use super::study::{Condition, InvalidReason, Validity};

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
        let mut sample = Sample::default();
        values.iter().for_each(|&v| sample.add(v));
        sample.end_first_pass();
        values.iter().for_each(|&v| sample.add_deviation(v));
        sample.moments()
    }
}

/// A sample seen in two passes over the same values in the same order: first the sum and the
/// maximum, then the squared deviations from the mean. Sums run in the order the values come,
/// so a sample streamed from the grid in grid order is the same to the bit however the grid
/// was cut into chunks, shards or threads.
#[derive(Debug, Clone, Copy)]
struct Sample {
    count: usize,
    sum: f64,
    max: Option<f64>,
    mean: f64,
    squares: f64,
}

impl Default for Sample {
    fn default() -> Self {
        // −0 is the identity of addition, as in `Iterator::sum`.
        Sample {
            count: 0,
            sum: -0.0,
            max: None,
            mean: f64::NAN,
            squares: -0.0,
        }
    }
}

impl Sample {
    fn add(&mut self, v: f64) {
        self.count += 1;
        self.sum += v;
        self.max = Some(self.max.map_or(v, |m| m.max(v)));
    }

    fn end_first_pass(&mut self) {
        self.mean = self.sum / self.count as f64;
    }

    fn add_deviation(&mut self, v: f64) {
        self.squares += (v - self.mean).powi(2);
    }

    fn moments(&self) -> Moments {
        if self.count == 0 {
            return Moments::default();
        }
        Moments {
            count: self.count,
            mean: Some(self.mean),
            std: Some((self.squares / self.count as f64).sqrt()),
            max: self.max,
        }
    }
}

/// One method over all valid conditions (or those of one damping ratio).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// Valid conditions on which the method reached no next apex.
    pub failures: usize,
    /// Valid conditions on which the method was not evaluated because it does not model
    /// their leg losses (the damped conditions, for a lossless map; never in a lossless study,
    /// whose summary leaves the count out).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub not_evaluated: usize,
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

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// The valid conditions at one damping ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DampingBin {
    /// `ζ`.
    pub damping_ratio: f64,
    /// Valid conditions in the bin.
    pub count: usize,
    /// Per method key.
    pub methods: BTreeMap<String, MethodSummary>,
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
    /// Per damping ratio, in a study that varies it (otherwise empty and left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub by_damping_ratio: Vec<DampingBin>,
    /// Wall-clock seconds per phase.
    pub timing_s: BTreeMap<String, f64>,
}

/// One method's errors in one bin.
#[derive(Debug, Clone, Copy, Default)]
struct MethodSample {
    failures: usize,
    not_evaluated: usize,
    pe_ap: Sample,
    pe_lov: Sample,
}

impl MethodSample {
    fn summary(&self) -> MethodSummary {
        MethodSummary {
            failures: self.failures,
            not_evaluated: self.not_evaluated,
            pe_ap: self.pe_ap.moments(),
            pe_lov: self.pe_lov.moments(),
        }
    }

    fn bin_stats(&self) -> BinStats {
        let (a, l) = (self.pe_ap.moments(), self.pe_lov.moments());
        BinStats {
            pe_ap_mean: a.mean,
            pe_ap_std: a.std,
            pe_lov_mean: l.mean,
            pe_lov_std: l.std,
            failures: self.failures,
        }
    }
}

/// The valid conditions of one bin: their number and each method's errors.
#[derive(Debug, Clone)]
struct Bin {
    count: usize,
    methods: Vec<MethodSample>,
}

impl Bin {
    /// Each method's `stats`, by its key (`order` names the methods in `self.methods`' order).
    fn by_method<T>(&self, order: &[String], stats: fn(&MethodSample) -> T) -> BTreeMap<String, T> {
        order
            .iter()
            .zip(&self.methods)
            .map(|(key, m)| (key.clone(), stats(m)))
            .collect()
    }
}

/// What the statistics need of one method on one valid condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MethodErrors {
    /// The method reached a next apex: `PE_ap` and (when defined) `PE_lov`.
    Reached(f64, Option<f64>),
    /// The method reached no next apex.
    Failed,
    /// The method does not model the condition's leg losses and was not evaluated.
    NotEvaluated,
}

/// The errors of a valid condition `c`'s methods, in the study's order.
pub fn method_errors(c: &Condition) -> impl Iterator<Item = MethodErrors> + Clone + '_ {
    c.methods.iter().map(|r| match r {
        None => MethodErrors::NotEvaluated,
        Some(r) => r.pe_ap.map_or(MethodErrors::Failed, |ap| {
            MethodErrors::Reached(ap, r.pe_lov)
        }),
    })
}

/// Builds a [`Summary`] from conditions streamed twice in grid order (the two passes of the
/// standard deviation), holding only per-bin sums: memory does not grow with the grid.
///
/// Feed every condition to [`SummaryBuilder::add`], call [`SummaryBuilder::end_first_pass`],
/// feed the valid ones again, in the same order, to [`SummaryBuilder::add_deviations`], then
/// [`SummaryBuilder::finish`].
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    grid: Grid,
    parameters: Parameters,
    order: Vec<String>,
    total: usize,
    invalid_reasons: BTreeMap<String, usize>,
    /// All valid conditions, then one bin per relative angle, then one per (stiffness,
    /// relative angle) cell, then (in a damped study) one per damping ratio.
    bins: Vec<Bin>,
}

impl SummaryBuilder {
    /// An empty summary of `grid` for the methods `order`.
    pub fn new(grid: &Grid, parameters: Parameters, order: &[String]) -> Self {
        let (na, nk) = (grid.relative_angle.count, grid.stiffness.count);
        let bin = Bin {
            count: 0,
            methods: vec![MethodSample::default(); order.len()],
        };
        SummaryBuilder {
            grid: *grid,
            parameters,
            order: order.to_vec(),
            total: 0,
            invalid_reasons: BTreeMap::new(),
            bins: vec![bin; 1 + na + nk * na + Self::damping_bins(grid)],
        }
    }

    /// Number of damping-ratio bins: one per value in a damped study, none otherwise.
    fn damping_bins(grid: &Grid) -> usize {
        if grid.is_damped() {
            grid.damping_ratio.count
        } else {
            0
        }
    }

    /// The bins of grid condition `index`.
    fn bins_of(&self, index: usize) -> impl Iterator<Item = usize> {
        let i = self.grid.index(index);
        let (na, nk) = (self.grid.relative_angle.count, self.grid.stiffness.count);
        let damping = (Self::damping_bins(&self.grid) > 0).then_some(1 + na + nk * na + i.damping);
        [0, 1 + i.angle, 1 + na + i.stiffness * na + i.angle]
            .into_iter()
            .chain(damping)
    }

    /// First pass: condition `index` of the grid, `None` if valid or why it is not, and (for a
    /// valid one) its methods' errors in the study's order.
    pub fn add(
        &mut self,
        index: usize,
        invalid: Option<InvalidReason>,
        errors: impl IntoIterator<Item = MethodErrors> + Clone,
    ) {
        self.total += 1;
        if let Some(r) = invalid {
            *self
                .invalid_reasons
                .entry(r.as_str().to_string())
                .or_insert(0) += 1;
            return;
        }
        for b in self.bins_of(index) {
            let bin = &mut self.bins[b];
            bin.count += 1;
            for (m, e) in bin.methods.iter_mut().zip(errors.clone()) {
                match e {
                    MethodErrors::Reached(ap, lov) => {
                        m.pe_ap.add(ap);
                        if let Some(lov) = lov {
                            m.pe_lov.add(lov);
                        }
                    }
                    MethodErrors::Failed => m.failures += 1,
                    MethodErrors::NotEvaluated => m.not_evaluated += 1,
                }
            }
        }
    }

    /// Ends the first pass: the means are known.
    pub fn end_first_pass(&mut self) {
        for m in self.bins.iter_mut().flat_map(|b| &mut b.methods) {
            m.pe_ap.end_first_pass();
            m.pe_lov.end_first_pass();
        }
    }

    /// Second pass: a valid condition's errors again, as given to [`SummaryBuilder::add`].
    pub fn add_deviations(
        &mut self,
        index: usize,
        errors: impl IntoIterator<Item = MethodErrors> + Clone,
    ) {
        for b in self.bins_of(index) {
            for (m, e) in self.bins[b].methods.iter_mut().zip(errors.clone()) {
                if let MethodErrors::Reached(ap, lov) = e {
                    m.pe_ap.add_deviation(ap);
                    if let Some(lov) = lov {
                        m.pe_lov.add_deviation(lov);
                    }
                }
            }
        }
    }

    /// The summary, with the given timings.
    pub fn finish(self, timing_s: BTreeMap<String, f64>) -> Summary {
        let grid = self.grid;
        let order = &self.order;
        let (na, nk) = (grid.relative_angle.count, grid.stiffness.count);
        let per_method = |bin: &Bin| bin.by_method(order, MethodSample::bin_stats);
        let summaries = |bin: &Bin| bin.by_method(order, MethodSample::summary);
        let all = &self.bins[0];
        let methods = summaries(all);
        let by_relative_angle = self.bins[1..1 + na]
            .iter()
            .enumerate()
            .map(|(a, bin)| AngleBin {
                relative_angle: grid.relative_angle.value(a),
                count: bin.count,
                methods: per_method(bin),
            })
            .collect();
        let by_damping_ratio = self.bins[1 + na + nk * na..]
            .iter()
            .enumerate()
            .map(|(d, bin)| DampingBin {
                damping_ratio: grid.damping_ratio.value(d),
                count: bin.count,
                methods: summaries(bin),
            })
            .collect();
        let by_stiffness_and_angle = self.bins[1 + na..1 + na + nk * na]
            .iter()
            .enumerate()
            .map(|(cell, bin)| {
                let methods = per_method(bin);
                Cell {
                    stiffness: grid.stiffness.value(cell / na),
                    relative_angle: grid.relative_angle.value(cell % na),
                    count: bin.count,
                    best_pe_ap: best_method(&methods, order, |s| s.pe_ap_mean),
                    best_pe_lov: best_method(&methods, order, |s| s.pe_lov_mean),
                    methods,
                }
            })
            .collect();
        Summary {
            grid,
            parameters: self.parameters,
            total: self.total,
            valid: all.count,
            invalid_reasons: self.invalid_reasons,
            method_order: self.order,
            methods,
            by_relative_angle,
            by_stiffness_and_angle,
            by_damping_ratio,
            timing_s,
        }
    }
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
        let mut builder = SummaryBuilder::new(grid, parameters, order);
        for c in conditions {
            builder.add(c.index, c.invalid, method_errors(c));
        }
        builder.end_first_pass();
        for c in conditions.iter().filter(|c| c.is_valid()) {
            builder.add_deviations(c.index, method_errors(c));
        }
        builder.finish(timing_s)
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
