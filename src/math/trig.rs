//! Sine and cosine of one angle in one call.

/// `(sin x, cos x)`, bit for bit `(x.sin(), x.cos())`.
///
/// glibc's `sincos` shares its argument reduction and polynomials with its `sin` and `cos`
/// (the functions `f64::sin` and `f64::cos` call on this target), so one call gives the same
/// bits for about a fifth fewer instructions than two. The compiler fuses `x.sin_cos()` into
/// it only when both results are used in one basic block, which a loop with an early exit
/// between the two uses defeats.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    extern "C" {
        fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
    }
    let (mut sin, mut cos) = (0.0, 0.0);
    // SAFETY: `sincos` only writes one double through each pointer, both valid and exclusive.
    unsafe { sincos(x, &mut sin, &mut cos) };
    (sin, cos)
}

/// `(sin x, cos x)`, bit for bit `(x.sin(), x.cos())`.
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

#[cfg(test)]
mod tests {
    use std::hint::black_box;

    use super::sin_cos;

    /// The same bits as `sin` and `cos` called apart, over the angles the maps meet (a fine
    /// sweep of ±π/2 and beyond), the thresholds of glibc's argument ranges (2⁻²⁷, 2⁻²⁶,
    /// 0.126, 0.855469, 2.426265), large arguments and the special values.
    #[test]
    fn sin_cos_has_the_bits_of_sin_and_cos() {
        let sweep = (-200_000..=200_000).map(|i| f64::from(i) * 2e-5);
        let special = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            2f64.powi(-27),
            2f64.powi(-26),
            0.126,
            0.855469,
            2.426265,
            std::f64::consts::FRAC_PI_2,
            105414350.0,
            1e22,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let near = special.iter().flat_map(|&x| {
            [
                x,
                -x,
                f64::from_bits(x.to_bits().wrapping_add(1)),
                f64::from_bits(x.to_bits().wrapping_sub(1)),
            ]
        });
        for x in sweep.chain(near) {
            let x = black_box(x);
            let (sin, cos) = sin_cos(x);
            let (s, c) = (black_box(x).sin(), black_box(x).cos());
            assert_eq!(
                (sin.to_bits(), cos.to_bits()),
                (s.to_bits(), c.to_bits()),
                "x = {x:e}"
            );
        }
    }
}
