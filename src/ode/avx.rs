//! Four lanes in one AVX register, for the lockstep integrator on x86-64 processors that have
//! AVX ([`super::integrate_four_lanes`] chooses this at run time).
//!
//! Why explicit vectors: over the portable [`super::Lanes`] arrays the compiler's vectoriser
//! is free to group the stage sums' operations across a state's components instead of across
//! lanes, and does so in part, which costs shuffles between the two layouts. An [`Avx4`] is one
//! `__m256d` per state component, lanes = problems, so every operation of the stage sums and
//! the right-hand side is one vector instruction on the four problems, with no shuffles.
//!
//! The intrinsics are the IEEE operations of the scalar code, lane by lane (`vaddpd`,
//! `vmulpd`, `vdivpd` and `vsqrtpd` are correctly rounded; no fused multiply-adds), so the
//! bits are those of the scalar integrator.

use super::lanes::{Arithmetic, LaneVector};
use super::lockstep::{integrate_lanes, LaneProblem, LaneSystem};
use super::{EventFunctions, Observer, OdeError, Options, Solution};
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_andnot_pd, _mm256_blendv_pd, _mm256_cmp_pd, _mm256_div_pd,
    _mm256_loadu_pd, _mm256_max_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_set1_pd,
    _mm256_sqrt_pd, _mm256_sub_pd, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_UNORD_Q,
};
use std::ops::{Add, Div, Mul, Sub};

/// Four numbers in one AVX register.
///
/// Its operations execute AVX instructions, so a value may exist only once AVX has been
/// detected: the type is private to this module, made only inside [`integrate`] (whose caller
/// checks) and in this module's tests (after the same check).
#[derive(Clone, Copy)]
struct Avx4(__m256d);

macro_rules! avx_op {
    ($trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for Avx4 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                // SAFETY: an `Avx4` exists only where the processor has AVX (type doc).
                Avx4(unsafe { $intrinsic(self.0, other.0) })
            }
        }
    };
}

avx_op!(Add, add, _mm256_add_pd);
avx_op!(Sub, sub, _mm256_sub_pd);
avx_op!(Mul, mul, _mm256_mul_pd);
avx_op!(Div, div, _mm256_div_pd);

impl Arithmetic for Avx4 {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        // SAFETY: an `Avx4` exists only where the processor has AVX (type doc).
        Avx4(unsafe { _mm256_set1_pd(value) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: as in `splat`.
        Avx4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // Clearing the sign bit, as `f64::abs` does. SAFETY: as in `splat`.
        Avx4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // `f64::max`: the other number where one is NaN. `vmaxpd` gives its second operand
        // where either is NaN, so the lanes where `self` is NaN take `other`.
        // SAFETY: as in `splat`.
        unsafe {
            let max = _mm256_max_pd(other.0, self.0);
            let self_nan = _mm256_cmp_pd::<_CMP_UNORD_Q>(self.0, self.0);
            Avx4(_mm256_blendv_pd(max, other.0, self_nan))
        }
    }
    #[inline(always)]
    fn value_where_at_most(self, bound: Self, value: Self) -> Self {
        // An ordered comparison: false where either is NaN, as `<=` is. SAFETY: as in `splat`.
        unsafe {
            let at_most = _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, bound.0);
            Avx4(_mm256_blendv_pd(self.0, value.0, at_most))
        }
    }
}

impl LaneVector<4> for Avx4 {
    #[inline(always)]
    fn from_lanes(values: [f64; 4]) -> Self {
        // SAFETY: as in `splat`; `values` holds the four numbers the load reads.
        Avx4(unsafe { _mm256_loadu_pd(values.as_ptr()) })
    }
    #[inline(always)]
    fn lane(self, lane: usize) -> f64 {
        self.lanes()[lane]
    }
    #[inline(always)]
    fn set_lane(&mut self, lane: usize, value: f64) {
        let mut lanes = self.lanes();
        lanes[lane] = value;
        *self = Avx4::from_lanes(lanes);
    }
    #[inline(always)]
    fn finite_lanes(self) -> u32 {
        // |x| < ∞, false for NaN (ordered comparison). SAFETY: as in `splat`.
        let finite = unsafe {
            let infinity = _mm256_set1_pd(f64::INFINITY);
            _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(self.abs().0, infinity))
        };
        finite as u32
    }
    #[inline(always)]
    fn select(self, other: Self, lanes: u32) -> Self {
        // The blend's mask, all ones in the selected lanes, from a table of the sixteen.
        const MASKS: [[u64; 4]; 16] = {
            let mut masks = [[0; 4]; 16];
            let mut bits = 0;
            while bits < 16 {
                let mut lane = 0;
                while lane < 4 {
                    if bits & (1 << lane) != 0 {
                        masks[bits][lane] = u64::MAX;
                    }
                    lane += 1;
                }
                bits += 1;
            }
            masks
        };
        let mask = Avx4::from_lanes(MASKS[(lanes & 15) as usize].map(f64::from_bits));
        // SAFETY: as in `splat`.
        Avx4(unsafe { _mm256_blendv_pd(self.0, other.0, mask.0) })
    }
}

impl Avx4 {
    #[inline(always)]
    fn lanes(self) -> [f64; 4] {
        // SAFETY: `__m256d` and `[f64; 4]` have the same size, and any bits are an `f64`.
        unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) }
    }
}

/// [`integrate_lanes`] with four lanes in [`Avx4`] registers, the whole integrator compiled
/// for AVX.
#[target_feature(enable = "avx")]
pub(super) fn integrate<S, E, O, const N: usize, const M: usize>(
    problems: impl IntoIterator<Item = LaneProblem<S, E, O, N>>,
    options: Options,
    done: impl FnMut(LaneProblem<S, E, O, N>, Result<Solution<N>, OdeError>),
) where
    S: LaneSystem<N, 4>,
    E: EventFunctions<N, M>,
    O: Observer<N>,
{
    integrate_lanes::<S, E, O, Avx4, N, M, 4>(problems, options, done)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numbers that exercise every special case of the lane operations.
    const VALUES: [f64; 12] = [
        0.0,
        -0.0,
        1.0,
        -2.5,
        0.1,
        1e300,
        -1e-310, // subnormal
        f64::MIN_POSITIVE,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        3.0e-5,
    ];

    /// The same number, to the bit (any NaN matches any NaN).
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn every_lane_operation_gives_the_bits_of_the_scalar_one() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        // Lane i holds pairs (a, b) of VALUES, four at a time.
        let pairs: Vec<(f64, f64)> = VALUES
            .iter()
            .flat_map(|&a| VALUES.iter().map(move |&b| (a, b)))
            .collect();
        for chunk in pairs.chunks_exact(4) {
            let a = Avx4::from_lanes(std::array::from_fn(|i| chunk[i].0));
            let b = Avx4::from_lanes(std::array::from_fn(|i| chunk[i].1));
            let finite = a.finite_lanes();
            for (i, &(x, y)) in chunk.iter().enumerate() {
                let cases = [
                    ("+", (a + b).lane(i), x + y),
                    ("-", (a - b).lane(i), x - y),
                    ("*", (a * b).lane(i), x * y),
                    ("/", (a / b).lane(i), x / y),
                    ("sqrt", a.sqrt().lane(i), x.sqrt()),
                    ("abs", a.abs().lane(i), x.abs()),
                    ("splat", Avx4::splat(x).lane(i), x),
                    (
                        "value_where_at_most",
                        a.value_where_at_most(b, Avx4::splat(7.0)).lane(i),
                        x.value_where_at_most(y, 7.0),
                    ),
                ];
                for (op, lanes, scalar) in cases {
                    assert!(
                        same(lanes, scalar),
                        "{x:e} {op} {y:e}: {lanes:e} vs {scalar:e}"
                    );
                }
                // f64::max leaves the sign of a zero unspecified when both are zeros.
                let max = a.max(b).lane(i);
                assert!(
                    same(max, x.max(y)) || (x == 0.0 && y == 0.0 && max == 0.0),
                    "max({x:e}, {y:e}) = {max:e}"
                );
                assert_eq!(finite & (1 << i) != 0, x.is_finite(), "{x:e}");
                let next = (i + 1) % 4;
                let mut c = a;
                c.set_lane(i, y);
                assert!(same(c.lane(i), y) && same(c.lane(next), a.lane(next)));
                let selected = a.select(b, 1 << i | 1 << next);
                for lane in 0..4 {
                    let from = if lane == i || lane == next { b } else { a };
                    assert!(
                        same(selected.lane(lane), from.lane(lane)),
                        "select, lane {lane}"
                    );
                }
            }
        }
    }
}
