//! Numbers the integrator's arithmetic is written over: `f64` for one problem, [`LaneVector`]s
//! for several side by side.
//!
//! Every step of DOP853 (its stage sums, error sums and dense output) is written once over
//! [`Arithmetic`]. A [`Lanes`] value is a plain `[f64; L]` whose operations act lane by lane,
//! which the compiler may turn into vector instructions; on x86-64 with AVX the lockstep
//! integrator uses explicit 256-bit vectors instead ([`super::integrate_four_lanes`]).
//! Each lane performs exactly the IEEE operations the scalar code performs, in the same order
//! (Rust never contracts `a * b + c` into a fused multiply-add on its own), so a problem
//! integrated in a lane gives the same bits as integrated alone.

use std::ops::{Add, Div, Mul, Sub};

/// The operations the integrator's arithmetic needs.
pub trait Arithmetic:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// `value` in every lane.
    fn splat(value: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// The larger of the two ([`f64::max`] lane by lane).
    fn max(self, other: Self) -> Self;
    /// `value` where this number is at most `bound`, this number elsewhere (NaN included),
    /// lane by lane.
    fn value_where_at_most(self, bound: Self, value: Self) -> Self;
}

impl Arithmetic for f64 {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn value_where_at_most(self, bound: Self, value: Self) -> Self {
        if self <= bound {
            value
        } else {
            self
        }
    }
}

/// `L` numbers operated on lane by lane ([`Arithmetic`]), each of which the integrator's
/// per-problem bookkeeping also reads and writes alone.
pub trait LaneVector<const L: usize>: Arithmetic {
    /// The numbers of `values`, one per lane.
    fn from_lanes(values: [f64; L]) -> Self;
    /// Lane `lane`.
    fn lane(self, lane: usize) -> f64;
    /// Sets lane `lane` to `value`.
    fn set_lane(&mut self, lane: usize, value: f64);
    /// The lanes whose number is finite, as the bits of a mask (bit `i` for lane `i`; `L` is
    /// at most 32).
    fn finite_lanes(self) -> u32;
    /// `other`'s number in the lanes whose bit is set in `lanes` (a mask as
    /// [`LaneVector::finite_lanes`] makes), this one's in the others.
    fn select(self, other: Self, lanes: u32) -> Self;
}

/// `L` numbers operated on lane by lane, written as arrays (portable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    #[inline(always)]
    fn map2(self, other: Self, op: impl Fn(f64, f64) -> f64) -> Self {
        Lanes(std::array::from_fn(|i| op(self.0[i], other.0[i])))
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.map2(other, |a, b| a $op b)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Arithmetic for Lanes<L> {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Lanes([value; L])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lanes(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lanes(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.map2(other, f64::max)
    }
    #[inline(always)]
    fn value_where_at_most(self, bound: Self, value: Self) -> Self {
        Lanes(std::array::from_fn(|i| {
            self.0[i].value_where_at_most(bound.0[i], value.0[i])
        }))
    }
}

impl<const L: usize> LaneVector<L> for Lanes<L> {
    #[inline(always)]
    fn from_lanes(values: [f64; L]) -> Self {
        Lanes(values)
    }
    #[inline(always)]
    fn lane(self, lane: usize) -> f64 {
        self.0[lane]
    }
    #[inline(always)]
    fn set_lane(&mut self, lane: usize, value: f64) {
        self.0[lane] = value;
    }
    #[inline(always)]
    fn finite_lanes(self) -> u32 {
        // The mask's bits, for the lanes' own use too (integrate_lanes checks any lane type).
        const { assert!(L <= 32, "at most 32 lanes in a 32-bit mask") };
        (0..L).fold(0, |mask, i| mask | (u32::from(self.0[i].is_finite()) << i))
    }
    #[inline(always)]
    fn select(self, other: Self, lanes: u32) -> Self {
        Lanes(std::array::from_fn(|i| {
            if lanes & (1 << i) != 0 {
                other.0[i]
            } else {
                self.0[i]
            }
        }))
    }
}
