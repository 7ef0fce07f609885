//! Exact power-of-two arithmetic on the bits of a double: splitting off the binary exponent,
//! scaling by powers of two without rounding, ratios without intermediate overflow.

/// `log2 |x|` to within 0.09, from the binary exponent, for finite non-zero `x`.
pub(crate) fn approx_log2(x: f64) -> f64 {
    let (mantissa, exponent) = frexp(x);
    // log2 m ≈ m − 1 on [1, 2).
    exponent as f64 + mantissa.abs() - 1.0
}

/// `(m, e)` with `x = m 2^e` and `1 ≤ |m| < 2`, for finite non-zero `x`.
fn frexp(x: f64) -> (f64, i32) {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: normalise first.
        let (m, e) = frexp(x * pow2(64));
        return (m, e - 64);
    }
    let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52));
    (mantissa, biased - 1023)
}

/// `(num / den) 2^e` without intermediate overflow or underflow.
pub(crate) fn scaled_ratio(num: f64, den: f64, e: i32) -> f64 {
    if num == 0.0 {
        return 0.0;
    }
    let (mn, en) = frexp(num);
    let (md, ed) = frexp(den);
    ldexp(mn / md, en - ed + e)
}

/// `x 2^n`, exact unless the result over- or underflows.
pub(crate) fn ldexp(mut x: f64, mut n: i32) -> f64 {
    const STEP: i32 = 1000;
    while n > STEP {
        x *= pow2(STEP);
        n -= STEP;
    }
    while n < -STEP {
        x *= pow2(-STEP);
        n += STEP;
    }
    x * pow2(n)
}

/// `2^n` for `−1022 ≤ n ≤ 1023`.
fn pow2(n: i32) -> f64 {
    f64::from_bits(((n + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values are exact by construction: powers of two and the smallest subnormal
    /// `5e-324 = 2^-1074`.
    #[test]
    fn exponents_and_exact_scaling() {
        assert_eq!(frexp(-12.0), (-1.5, 3));
        assert_eq!(frexp(5e-324), (1.0, -1074));
        assert_eq!(ldexp(1.0, -1074), 5e-324);
        assert_eq!(ldexp(1.0, 1500), f64::INFINITY);
        assert_eq!(ldexp(3.0, 1), 6.0);
        // (3e300 / 1.5e-300) 2^-2000 overflows if done naively; the exact value is
        // 2 · (1e300 · 2^-1000) / (1e-300 · 2^1000), with both factors normal.
        let expected = 2.0 * (1e300 * pow2(-1000)) / (1e-300 * pow2(1000));
        assert!((scaled_ratio(3e300, 1.5e-300, -2000) / expected - 1.0).abs() < 1e-15);
        assert_eq!(approx_log2(1.0), 0.0);
        assert!((approx_log2(-3.0) - 3f64.log2()).abs() < 0.09);
    }
}
