//! The study grid: four dimensions of evenly spaced values, endpoints included, and a fifth,
//! the leg's damping ratio, which is a single `0` (the lossless SLIP) unless a study gives it.

use serde::{Deserialize, Serialize};

use crate::error::{finite, SlipError};

/// `count` evenly spaced values from `min` to `max`, both included (`count = 1` gives `min`).
/// A study file gives an axis whole: `{ min, max, count }`, all three keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// First value.
    pub min: f64,
    /// Last value.
    pub max: f64,
    /// Number of values (≥ 1).
    pub count: usize,
}

/// A `deserialize_with` function that reads an [`Axis`] and checks it under its name, so that
/// a bad axis in a study file is reported at its own line.
macro_rules! checked_axis {
    ($fn_name:ident, $name:literal) => {
        fn $fn_name<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Axis, D::Error> {
            let axis = Axis::deserialize(deserializer)?;
            axis.check($name).map_err(serde::de::Error::custom)?;
            Ok(axis)
        }
    };
}
checked_axis!(apex_height_axis, "grid.apex_height");
checked_axis!(apex_speed_axis, "grid.apex_speed");
checked_axis!(stiffness_axis, "grid.stiffness");
checked_axis!(relative_angle_axis, "grid.relative_angle");
checked_axis!(damping_ratio_axis, "grid.damping_ratio");

impl Axis {
    /// The damping axis of a lossless study: the single value `0`.
    pub const LOSSLESS: Axis = Axis::new(0.0, 0.0, 1);

    /// True for [`Axis::LOSSLESS`] (also written `{ min = 0, max = 0, count = 1 }`).
    pub fn is_lossless(&self) -> bool {
        self.count == 1 && self.min == 0.0 && self.max == 0.0
    }

    /// An axis of `count` values from `min` to `max`.
    pub const fn new(min: f64, max: f64, count: usize) -> Self {
        Axis { min, max, count }
    }

    /// Value `i` (`0 ≤ i < count`), computed the same way everywhere so that shards agree.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.min
        } else if i + 1 == self.count {
            self.max
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.count - 1) as f64
        }
    }

    /// All values.
    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }

    /// Checks the axis under `name`: finite ends, `max ≥ min`, at least one value.
    pub fn check(&self, name: &'static str) -> Result<(), SlipError> {
        finite(name, self.min)?;
        finite(name, self.max)?;
        if self.count == 0 {
            return Err(SlipError::invalid(name, 0.0, "count must be at least 1"));
        }
        if name == "grid.damping_ratio" && self.min < 0.0 {
            return Err(SlipError::invalid(
                name,
                self.min,
                "min must not be negative (the damping ratio is at least 0)",
            ));
        }
        if self.max < self.min {
            return Err(SlipError::invalid(
                name,
                self.max,
                format!("max must not be below min = {}", self.min),
            ));
        }
        Ok(())
    }
}

/// The dimensions of the study (SPEC §4). Each axis a study file leaves out is the paper's
/// ([`Grid::PAPER`]); the damping ratio, which the paper does not vary, is then a single `0`
/// and left out of the study's files, which therefore read as those of a lossless study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Grid {
    /// Apex height `y_a` (m).
    #[serde(deserialize_with = "apex_height_axis")]
    pub apex_height: Axis,
    /// Apex speed `ẋ_a` (m/s).
    #[serde(deserialize_with = "apex_speed_axis")]
    pub apex_speed: Axis,
    /// Leg stiffness `k` (N/m).
    #[serde(deserialize_with = "stiffness_axis")]
    pub stiffness: Axis,
    /// Relative touchdown angle `θ_rel = θ_td − θ_n` (rad).
    #[serde(deserialize_with = "relative_angle_axis")]
    pub relative_angle: Axis,
    /// Leg damping ratio `ζ = c / (2 sqrt(k m))` (outermost; default a single `0`).
    #[serde(
        deserialize_with = "damping_ratio_axis",
        skip_serializing_if = "Axis::is_lossless"
    )]
    pub damping_ratio: Axis,
}

/// The indices of one grid point, in the order of the nested loops (damping ratio outermost,
/// then height, relative angle innermost).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GridIndex {
    /// Index into [`Grid::apex_height`].
    pub height: usize,
    /// Index into [`Grid::apex_speed`].
    pub speed: usize,
    /// Index into [`Grid::stiffness`].
    pub stiffness: usize,
    /// Index into [`Grid::relative_angle`].
    pub angle: usize,
    /// Index into [`Grid::damping_ratio`].
    pub damping: usize,
}

impl Default for Grid {
    fn default() -> Self {
        Grid::PAPER
    }
}

impl Grid {
    /// The paper's grid as reconstructed in SPEC §4: `y_a` 5 values in [1.1, 1.5] m, `ẋ_a` 17
    /// in [0, 8] m/s, `k` 15 in [125, 1000] N/m, `θ_rel` 20 in [−0.4, 0.4] rad: 25 500 points.
    pub const PAPER: Grid = Grid {
        apex_height: Axis::new(1.1, 1.5, 5),
        apex_speed: Axis::new(0.0, 8.0, 17),
        stiffness: Axis::new(125.0, 1000.0, 15),
        relative_angle: Axis::new(-0.4, 0.4, 20),
        damping_ratio: Axis::LOSSLESS,
    };

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.apex_height.count
            * self.apex_speed.count
            * self.stiffness.count
            * self.relative_angle.count
            * self.damping_ratio.count
    }

    /// True when the grid has no points (never, for a validated grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of `(ζ, y_a, ẋ_a, k)` points (triples `(y_a, ẋ_a, k)` of a lossless study),
    /// each with one neutral angle.
    pub fn neutral_len(&self) -> usize {
        self.len() / self.relative_angle.count
    }

    /// The indices of point `i` (`0 ≤ i < len`).
    pub fn index(&self, i: usize) -> GridIndex {
        let na = self.relative_angle.count;
        let nk = self.stiffness.count;
        let nv = self.apex_speed.count;
        let nh = self.apex_height.count;
        GridIndex {
            angle: i % na,
            stiffness: (i / na) % nk,
            speed: (i / (na * nk)) % nv,
            height: (i / (na * nk * nv)) % nh,
            damping: i / (na * nk * nv * nh),
        }
    }

    /// The neutral-angle triple of point `i`: its index among the `(ζ, y_a, ẋ_a, k)` points.
    pub fn neutral_index(&self, i: usize) -> usize {
        i / self.relative_angle.count
    }

    /// Checks every axis.
    pub fn check(&self) -> Result<(), SlipError> {
        self.apex_height.check("grid.apex_height")?;
        self.apex_speed.check("grid.apex_speed")?;
        self.stiffness.check("grid.stiffness")?;
        self.relative_angle.check("grid.relative_angle")?;
        self.damping_ratio.check("grid.damping_ratio")
    }

    /// True when the grid varies the leg damping (its damping axis is not the single `0`).
    pub fn is_damped(&self) -> bool {
        !self.damping_ratio.is_lossless()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_grid_has_25500_points_with_exact_endpoints() {
        let g = Grid::PAPER;
        assert_eq!(g.len(), 25_500);
        assert_eq!(g.neutral_len(), 1275);
        assert_eq!(g.apex_speed.values()[0], 0.0);
        assert_eq!(g.apex_speed.values()[16], 8.0);
        assert_eq!(g.apex_speed.value(2), 1.0);
        assert_eq!(g.relative_angle.value(19), 0.4);
        let last = g.index(g.len() - 1);
        assert_eq!(
            (
                last.height,
                last.speed,
                last.stiffness,
                last.angle,
                last.damping
            ),
            (4, 16, 14, 19, 0)
        );
        let i = g.index(20 * 15 + 20 + 3);
        assert_eq!((i.height, i.speed, i.stiffness, i.angle), (0, 1, 1, 3));
        assert_eq!(g.neutral_index(20 * 15 + 20 + 3), 15 + 1);
    }

    #[test]
    fn axes_are_validated() {
        assert!(Axis::new(1.0, 0.0, 3).check("a").is_err());
        assert!(Axis::new(0.0, 1.0, 0).check("a").is_err());
        assert!(Axis::new(f64::NAN, 1.0, 2).check("a").is_err());
        assert_eq!(Axis::new(2.0, 2.0, 1).values(), [2.0]);
        let e = Axis::new(-0.1, 0.3, 4)
            .check("grid.damping_ratio")
            .unwrap_err();
        assert!(e.to_string().contains("grid.damping_ratio = -0.1"), "{e}");
    }

    #[test]
    fn the_damping_ratio_is_the_outermost_dimension() {
        let g = Grid {
            damping_ratio: Axis::new(0.0, 0.3, 4),
            ..Grid::PAPER
        };
        assert_eq!(g.len(), 4 * 25_500);
        assert_eq!(g.neutral_len(), 4 * 1275);
        let i = g.index(2 * 25_500 + 20 * 15 + 20 + 3);
        assert_eq!(
            (i.damping, i.height, i.speed, i.stiffness, i.angle),
            (2, 0, 1, 1, 3)
        );
        assert!(g.is_damped() && !Grid::PAPER.is_damped());
        // A lossless grid's points are those of the four-dimensional grid.
        assert_eq!(Grid::PAPER.index(25_499).damping, 0);
    }
}
