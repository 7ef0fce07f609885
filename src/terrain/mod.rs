//! Uneven ground: piecewise-constant terrain, the stride over it, and the seeded random
//! generator (SPEC §6).
//!
//! The ground height $h(x)$ is constant between edges $x_1 < x_2 < \dots$: $h = h_0$ for
//! $x < x_1$ and $h = h_i$ on $[x_i, x_{i+1})$. Only the toe touches the ground; the stance
//! runs on the level the toe lands on ([`stride::terrain_stride`]). Flat ground gives strides
//! bit-identical to the flat-ground apex return map.
//!
//! ```
//! use slipmap::terrain::Terrain;
//!
//! // Flat up to x = 2 m, then a 0.1 m step up, and back down at x = 3.5 m.
//! let ground = Terrain::from_steps(0.0, &[(2.0, 0.1), (3.5, 0.0)])?;
//! assert_eq!(ground.height_at(1.0), 0.0);
//! assert_eq!(ground.height_at(2.0), 0.1);
//! assert_eq!(ground.height_at(4.0), 0.0);
//! # Ok::<(), slipmap::SlipError>(())
//! ```

pub mod random;
pub mod stride;

use std::io::Read;

use crate::error::{finite, SlipError};

pub use crate::simulate::WorldApex;
pub use random::{RandomTerrain, SplitMix64};
pub use stride::{terrain_stride, Landing, LegPlacement, StrideEnd, TerrainStep};

/// Piecewise-constant ground height `h(x)` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    /// Edges `x_1 < x_2 < …`, strictly increasing.
    edges: Vec<f64>,
    /// Levels `h_0, h_1, …`: one more than the edges.
    levels: Vec<f64>,
}

impl Terrain {
    /// Flat ground at `h = 0`.
    pub fn flat() -> Self {
        Terrain {
            edges: Vec::new(),
            levels: vec![0.0],
        }
    }

    /// The ground at `first_level` up to the first step, then each step `(x, level)`: the
    /// ground is at `level` from `x` on. The edges must be finite and strictly increasing, the
    /// levels finite.
    pub fn from_steps(first_level: f64, steps: &[(f64, f64)]) -> Result<Self, SlipError> {
        let mut levels = vec![finite("ground_height", first_level)?];
        let mut edges = Vec::with_capacity(steps.len());
        for &(x, level) in steps {
            finite("step_x", x)?;
            if edges.last().is_some_and(|&last| !(x > last)) {
                return Err(SlipError::invalid(
                    "step_x",
                    x,
                    format!(
                        "step edges must be strictly increasing (the previous edge is at {})",
                        edges.last().expect("checked")
                    ),
                ));
            }
            edges.push(x);
            levels.push(finite("ground_height", level)?);
        }
        Ok(Terrain { edges, levels })
    }

    /// A CSV profile with the columns `x` and `height` (m): the ground is at `height` from `x`
    /// on, and at the first row's height before it. Rows in strictly increasing `x`; other
    /// columns are ignored. Errors name the line and column at fault.
    pub fn from_csv<R: Read>(reader: R) -> Result<Self, SlipError> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(reader);
        let malformed = |line: u64, column: &str, message: String| SlipError::MalformedInput {
            line,
            column: column.to_string(),
            message,
        };
        let headers = rdr
            .headers()
            .map_err(|e| malformed(1, "header", e.to_string()))?
            .clone();
        let column = |name: &str| {
            headers
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| malformed(1, name, format!("the profile needs a column {name:?}")))
        };
        let (ix, ih) = (column("x")?, column("height")?);
        let mut steps = Vec::new();
        for (row, record) in rdr.records().enumerate() {
            let line = row as u64 + 2;
            let record = record.map_err(|e| malformed(line, "row", e.to_string()))?;
            let number = |i: usize, name: &str| -> Result<f64, SlipError> {
                let text = record.get(i).unwrap_or("");
                let v: f64 = text
                    .parse()
                    .map_err(|_| malformed(line, name, format!("{text:?} is not a number")))?;
                finite(
                    if name == "x" {
                        "step_x"
                    } else {
                        "ground_height"
                    },
                    v,
                )
                .map_err(|e| malformed(line, name, e.to_string()))
            };
            let (x, h) = (number(ix, "x")?, number(ih, "height")?);
            if steps.last().is_some_and(|&(last, _)| !(x > last)) {
                return Err(malformed(
                    line,
                    "x",
                    format!("x = {x} must be greater than the previous row's"),
                ));
            }
            steps.push((x, h));
        }
        let Some(&(_, first)) = steps.first() else {
            return Err(malformed(2, "x", "the profile has no rows".into()));
        };
        Terrain::from_steps(first, &steps[1..])
    }

    /// The ground height at `x`.
    #[inline]
    pub fn height_at(&self, x: f64) -> f64 {
        self.levels[self.segment(x)]
    }

    /// Index of the level under `x` (`edges[i − 1] ≤ x < edges[i]`).
    #[inline]
    pub(crate) fn segment(&self, x: f64) -> usize {
        self.edges.partition_point(|&e| e <= x)
    }

    /// The level of segment `i`.
    #[inline]
    pub(crate) fn level(&self, i: usize) -> f64 {
        self.levels[i]
    }

    /// Where segment `i` ends (`None` for the last one, which goes on forever).
    #[inline]
    pub(crate) fn segment_end(&self, i: usize) -> Option<f64> {
        self.edges.get(i).copied()
    }

    /// The steps `(x, level from x on)`, in order.
    pub fn steps(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.edges
            .iter()
            .copied()
            .zip(self.levels[1..].iter().copied())
    }

    /// The level before the first step.
    pub fn first_level(&self) -> f64 {
        self.levels[0]
    }

    /// Whether the ground is flat (one level).
    pub fn is_flat(&self) -> bool {
        self.edges.is_empty()
    }

    /// The largest height change between neighbouring levels (m).
    pub fn largest_change(&self) -> f64 {
        self.levels
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    }

    /// The terrain as a CSV profile that [`Terrain::from_csv`] reads back identically.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("x,height\n");
        // The first row carries the first level; it is not an edge.
        let start = self.edges.first().map_or(0.0, |&e| e.min(0.0) - 1.0);
        out.push_str(&format!("{start:?},{:?}\n", self.levels[0]));
        for (x, h) in self.steps() {
            out.push_str(&format!("{x:?},{h:?}\n"));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heights_are_looked_up_by_edge() {
        let t = Terrain::from_steps(0.5, &[(1.0, 0.2), (2.0, -0.1)]).unwrap();
        assert_eq!(t.height_at(-10.0), 0.5);
        assert_eq!(t.height_at(0.999), 0.5);
        assert_eq!(t.height_at(1.0), 0.2);
        assert_eq!(t.height_at(1.5), 0.2);
        assert_eq!(t.height_at(2.0), -0.1);
        assert_eq!(t.height_at(1e9), -0.1);
        assert!((t.largest_change() - 0.3).abs() < 1e-15);
        assert!(!t.is_flat() && Terrain::flat().is_flat());
    }

    #[test]
    fn bad_steps_are_refused_by_name() {
        let e = Terrain::from_steps(0.0, &[(1.0, 0.1), (1.0, 0.2)]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
        let e = Terrain::from_steps(0.0, &[(1.0, f64::NAN)]).unwrap_err();
        assert!(
            e.to_string().starts_with("invalid ground_height = NaN"),
            "{e}"
        );
    }

    #[test]
    fn csv_profiles_round_trip_and_errors_name_the_line() {
        let t = Terrain::from_steps(0.0, &[(1.25, 0.1), (3.0, -0.05)]).unwrap();
        let back = Terrain::from_csv(t.to_csv().as_bytes()).unwrap();
        assert_eq!(back, t);
        let e = Terrain::from_csv("x,height\n0,0\n1,abc\n".as_bytes()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3, column height: \"abc\" is not a number"
        );
        let e = Terrain::from_csv("x,height\n1,0\n0.5,0\n".as_bytes()).unwrap_err();
        assert!(e.to_string().starts_with("line 3, column x"), "{e}");
        let e = Terrain::from_csv("x,h\n1,0\n".as_bytes()).unwrap_err();
        assert!(e.to_string().contains("\"height\""), "{e}");
        assert!(Terrain::from_csv("x,height\n".as_bytes()).is_err());
    }
}
