//! Numbers into byte buffers without allocating: `f64` exactly as Rust's `{}` prints it (the
//! shortest decimal that parses back to the same bits, never in exponent form), but computed
//! with Żmij (a Schubfach variant), which is several times faster than the standard formatter
//! and about half the instructions of Ryū.

use std::io::Write as _;

/// Fractional binary digits of `v`'s exact value: `k` with `v·2^k` an odd integer, or 0 for
/// an integer.
fn fraction_bits(v: f64) -> i32 {
    let bits = v.to_bits();
    let (exponent, fraction) = (((bits >> 52) & 0x7ff) as i32, bits & ((1 << 52) - 1));
    let (m, q) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), exponent - 1075)
    };
    (-(q + m.trailing_zeros() as i32)).max(0)
}

/// Appends `v` to `out` byte for byte as `format!("{v}")` would.
pub(crate) fn push_f64(out: &mut Vec<u8>, v: f64) {
    if !v.is_finite() || v == 0.0 {
        // Zero's sign, NaN and the infinities: the standard formatter.
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let full = buffer.format_finite(v).as_bytes();
    // The common case, `iii.fff` or `0.000ddd` with a non-zero last digit, is already what `{}`
    // prints (tie aside, see below). An exponent (`e-7` to `e+308`) is in the last five bytes;
    // `contains` would call `memchr`, several times the cost of this loop on five bytes.
    #[allow(clippy::manual_contains)]
    let exponent = full[full.len().saturating_sub(5)..]
        .iter()
        .any(|&b| b == b'e');
    if !exponent && full[full.len() - 1] != b'0' {
        let dot = full
            .iter()
            .position(|&b| b == b'.')
            .expect("zmij writes a point");
        if fraction_bits(v) > (full.len() - dot) as i32 {
            out.extend_from_slice(full);
            return;
        }
    }
    let (negative, s) = match full.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, full),
    };
    // Żmij writes `d.ddde±x`, `de±x`, `iii.fff`, `iii.0` or `0.000ddd`; reduce all of them to significant
    // digits and the position of the decimal point relative to their start.
    let (mantissa, exponent) = match s.iter().position(|&b| b == b'e') {
        Some(e) => {
            let exp: i32 = std::str::from_utf8(&s[e + 1..])
                .ok()
                .and_then(|t| t.parse().ok())
                .expect("zmij writes a decimal exponent");
            (&s[..e], exp + 1)
        }
        None => {
            let dot = s.iter().position(|&b| b == b'.').unwrap_or(s.len());
            (s, dot as i32)
        }
    };
    let mut digits = [0u8; 32];
    let mut n = 0;
    for &b in mantissa.iter().filter(|&&b| b != b'.') {
        digits[n] = b;
        n += 1;
    }
    // Leading zeros ("0.000ddd") move the point left; trailing zeros ("123.0") are not
    // significant.
    let lead = digits[..n].iter().take_while(|&&b| b == b'0').count();
    let point = exponent - lead as i32;
    let digits = &digits[lead..n];
    let digits = &digits[..digits.iter().rposition(|&b| b != b'0').map_or(0, |i| i + 1)];
    let len = digits.len() as i32;
    // Where two shortest decimals are equally near `v`, Żmij and `{}` may break the tie
    // differently.
    // A tie needs the exact value (which has as many fractional decimal digits as binary ones)
    // to end one digit after the shortest decimal; such values (integers among them) are rare
    // in computed data and go through the standard formatter.
    if fraction_bits(v) <= len - point + 1 {
        let _ = write!(out, "{v}");
        return;
    }
    if negative {
        out.push(b'-');
    }
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.extend(std::iter::repeat_n(b'0', (-point) as usize));
        out.extend_from_slice(digits);
    } else if point >= len {
        out.extend_from_slice(digits);
        out.extend(std::iter::repeat_n(b'0', (point - len) as usize));
    } else {
        out.extend_from_slice(&digits[..point as usize]);
        out.push(b'.');
        out.extend_from_slice(&digits[point as usize..]);
    }
}

/// Appends `v`, or nothing for `None`.
pub(crate) fn push_opt(out: &mut Vec<u8>, v: Option<f64>) {
    if let Some(v) = v {
        push_f64(out, v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check(v: f64) {
        let mut out = Vec::new();
        push_f64(&mut out, v);
        assert_eq!(
            String::from_utf8(out).unwrap(),
            format!("{v}"),
            "bits {:x}",
            v.to_bits()
        );
    }

    #[test]
    fn matches_display_on_edge_values() {
        for v in [
            1.0,
            -1.0,
            0.5,
            0.1,
            0.3,
            125.0,
            1000.0,
            1e15,
            1e16,
            1e17,
            1e21,
            1.5e300,
            1793024642459127.2,
            562949953421311.9,
            1e-5,
            1e-6,
            1e-7,
            1.2345e-7,
            123456.789,
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -2.5e-310,
            9007199254740993.0,
            0.30000000000000004,
        ] {
            check(v);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        #[test]
        fn matches_display_on_any_bits(bits in any::<u64>()) {
            check(f64::from_bits(bits));
        }

        #[test]
        fn matches_display_on_study_like_values(v in -1e4f64..1e4) {
            check(v);
        }

        /// Values with few significant bits, where ties between shortest decimals occur.
        #[test]
        fn matches_display_on_short_binary_values(m in -(1i64 << 53)..(1i64 << 53), e in -80i32..80) {
            check(m as f64 * 2f64.powi(e));
        }
    }
}
