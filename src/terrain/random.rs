//! Seeded random terrain (SPEC §6.4) and the small generator behind it.

use serde::{Deserialize, Serialize};

use super::Terrain;
use crate::error::{finite, positive, SlipError};

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014; the constants of Vigna's reference implementation): a 64-bit state stepped by
/// a fixed odd increment and hashed on output. Small, fast, and the same numbers on every
/// platform, which is all a terrain needs.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// A generator for one of many independent streams of `seed`, named by `keys` (e.g. the
    /// trial and the roughness index): each key is mixed in through one output of the
    /// generator, so neighbouring keys give unrelated streams.
    pub fn stream(seed: u64, keys: &[u64]) -> Self {
        let mut state = seed;
        for &key in keys {
            state = SplitMix64::new(state ^ key.wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64();
        }
        SplitMix64::new(state)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`, with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)` (`lo` when the two are equal).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// Random steps: flat at `h = 0` for `run_up` metres after the start apex (`x = 0`), then
/// steps of uniform length in `step_length` with levels uniform in `[−A/2, A/2]`, `A =
/// roughness · l0`, up to `length` metres (the last level goes on beyond).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomTerrain {
    /// Largest change between neighbouring levels, as a fraction of the rest leg length.
    pub roughness: f64,
    /// Shortest and longest step (m).
    pub step_length: [f64; 2],
    /// Flat ground after the start apex (m).
    pub run_up: f64,
    /// Extent of the generated ground (m).
    pub length: f64,
}

impl RandomTerrain {
    /// Checks the ranges: roughness ≥ 0, `0 < ℓ_min ≤ ℓ_max`, run-up ≥ 0, length > 0, and
    /// no more than a million steps.
    pub fn validate(&self) -> Result<(), SlipError> {
        if finite("roughness", self.roughness)? < 0.0 {
            return Err(SlipError::invalid(
                "roughness",
                self.roughness,
                "must not be negative",
            ));
        }
        let [lo, hi] = self.step_length;
        positive("step_length", lo)?;
        if !(finite("step_length", hi)? >= lo) {
            return Err(SlipError::invalid(
                "step_length",
                hi,
                format!("the longest step must not be shorter than the shortest, {lo}"),
            ));
        }
        if finite("run_up", self.run_up)? < 0.0 {
            return Err(SlipError::invalid(
                "run_up",
                self.run_up,
                "must not be negative",
            ));
        }
        positive("terrain_length", self.length)?;
        if self.length / lo > 1e6 {
            return Err(SlipError::invalid(
                "terrain_length",
                self.length,
                format!("needs more than a million steps of {lo} m; shorten it"),
            ));
        }
        Ok(())
    }

    /// The terrain of `rng`'s stream for a runner of rest leg length `leg_length`.
    pub fn generate(&self, leg_length: f64, rng: &mut SplitMix64) -> Result<Terrain, SlipError> {
        self.validate()?;
        let half = 0.5 * self.roughness * leg_length;
        let [lo, hi] = self.step_length;
        let mut steps = Vec::new();
        let mut x = self.run_up;
        while x < self.length {
            steps.push((x, rng.uniform(-half, half)));
            x += rng.uniform(lo, hi);
        }
        if half == 0.0 {
            // Zero roughness is flat ground, exactly.
            return Ok(Terrain::flat());
        }
        Terrain::from_steps(0.0, &steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // First outputs for seed 1234567 of Vigna's splitmix64.c (prng.di.unimi.it).
        let mut r = SplitMix64::new(1234567);
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for e in expected {
            assert_eq!(r.next_u64(), e);
        }
    }

    #[test]
    fn streams_are_deterministic_and_distinct() {
        let a: Vec<u64> = (0..4)
            .map(|_| SplitMix64::stream(7, &[1, 2]).next_u64())
            .collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let b = SplitMix64::stream(7, &[2, 1]).next_u64();
        let c = SplitMix64::stream(8, &[1, 2]).next_u64();
        assert!(a[0] != b && a[0] != c && b != c);
        let mut r = SplitMix64::new(3);
        for _ in 0..1000 {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
        }
    }

    #[test]
    fn terrain_respects_its_ranges() {
        let spec = RandomTerrain {
            roughness: 0.3,
            step_length: [0.5, 1.5],
            run_up: 2.0,
            length: 200.0,
        };
        let t = spec.generate(1.2, &mut SplitMix64::new(11)).unwrap();
        assert_eq!(t.height_at(1.999), 0.0);
        let steps: Vec<_> = t.steps().collect();
        assert_eq!(steps[0].0, 2.0);
        for w in steps.windows(2) {
            let len = w[1].0 - w[0].0;
            assert!((0.5..1.5).contains(&len), "{len}");
        }
        assert!(steps.iter().all(|&(_, h)| h.abs() <= 0.18));
        assert!(t.largest_change() <= 0.36 && t.largest_change() > 0.25);
        assert!(steps.last().unwrap().0 < 200.0);
        let flat = RandomTerrain {
            roughness: 0.0,
            ..spec
        };
        assert!(flat
            .generate(1.0, &mut SplitMix64::new(11))
            .unwrap()
            .is_flat());
        let bad = RandomTerrain {
            step_length: [1.0, 0.5],
            ..spec
        };
        let e = bad.generate(1.0, &mut SplitMix64::new(1)).unwrap_err();
        assert!(
            e.to_string().starts_with("invalid step_length = 0.5"),
            "{e}"
        );
    }
}
