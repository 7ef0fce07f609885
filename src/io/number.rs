//! Numbers into and out of byte buffers without allocating: `f64` exactly as Rust's `{}` prints
//! it (the shortest decimal that parses back to the same bits, never in exponent form), but
//! computed with Żmij (a Schubfach variant), which is several times faster than the standard
//! formatter and about half the instructions of Ryū; and `f64` read exactly as `str::parse`
//! reads it, plain decimals (`-123.456`, up to 19 significant digits) in half its
//! instructions.

use std::io::Write as _;

/// Fractional binary digits of `v`'s exact value: `k` with `v·2^k` an odd integer, or 0 for
/// an integer.
#[inline]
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

/// Whether `v`'s shortest decimal, with `fractional_digits` digits after the point, may be one
/// of two equally near: Żmij and `{}` may break such a tie differently. A tie needs the exact
/// value (which has as many fractional decimal digits as binary ones) to end exactly one digit
/// after the shortest decimal; an exact value with no more fractional digits than the shortest
/// decimal (an integer, a grid value such as 187.5) is that decimal.
fn may_tie(v: f64, fractional_digits: i32) -> bool {
    fraction_bits(v) == fractional_digits + 1
}

/// The longest text Żmij writes (its buffer's size).
const ZMIJ_MAX_LEN: usize = 24;

/// Appends `v` to `out` byte for byte as `format!("{v}")` would.
#[inline]
pub(crate) fn push_f64(out: &mut Vec<u8>, v: f64) {
    // The common case in computed data. From 1e-5 on, Żmij writes fixed notation (`iii.fff`,
    // `0.000ddd`); at least `ZMIJ_MAX_LEN` fractional bits make `v` no integer (no `iii.0`),
    // leave no tie (which needs as many fractional bits as the text has digits after the point,
    // plus one) and bound `v` below 2^29 (no exponent above). That text is what `{}` prints.
    if fraction_bits(v) >= ZMIJ_MAX_LEN as i32 && v.abs() >= 1e-5 {
        let mut buffer = zmij::Buffer::new();
        push_short(out, buffer.format_finite(v).as_bytes());
        return;
    }
    push_f64_other(out, v);
}

/// Appends `bytes`, at most 32 of them, with two overlapping fixed-size copies instead of a
/// call to `memcpy`.
#[inline]
fn push_short(out: &mut Vec<u8>, bytes: &[u8]) {
    let len = bytes.len();
    assert!(len <= 32, "at most 32 bytes");
    out.reserve(32);
    let start = out.len();
    let spare = &mut out.spare_capacity_mut()[..32];
    let src = bytes.as_ptr();
    let dst = spare.as_mut_ptr().cast::<u8>();
    // SAFETY: the copies read within `bytes` (for `len` ≥ 16, `[0, 16)` and `[len − 16, len)`;
    // likewise for 8; byte by byte below) and write the same offsets of `spare`, its first
    // `len` of 32 bytes; these are then initialized, so the length may grow by them.
    unsafe {
        if len >= 16 {
            std::ptr::copy_nonoverlapping(src, dst, 16);
            std::ptr::copy_nonoverlapping(src.add(len - 16), dst.add(len - 16), 16);
        } else if len >= 8 {
            std::ptr::copy_nonoverlapping(src, dst, 8);
            std::ptr::copy_nonoverlapping(src.add(len - 8), dst.add(len - 8), 8);
        } else {
            for i in 0..len {
                *dst.add(i) = *src.add(i);
            }
        }
        out.set_len(start + len);
    }
}

/// [`push_f64`] of the values outside its common case.
fn push_f64_other(out: &mut Vec<u8>, v: f64) {
    if v == 0.0 {
        out.extend_from_slice(if v.is_sign_negative() { b"-0" } else { b"0" });
        return;
    }
    if !v.is_finite() {
        // NaN and the infinities: the standard formatter.
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let full = buffer.format_finite(v).as_bytes();
    // `iii.fff` or `0.000ddd` with a non-zero last digit is already what `{}` prints (tie
    // aside, see below). An exponent (`e-7` to `e+308`) is in the last five bytes;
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
        if !may_tie(v, (full.len() - dot - 1) as i32) {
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
    // Ties are rare in computed data and go through the standard formatter.
    if may_tie(v, len - point) {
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

/// Appends `n` in decimal, as `{}` prints it (without the formatting machinery, which costs
/// several times as much for one integer).
pub(crate) fn push_usize(out: &mut Vec<u8>, mut n: usize) {
    let mut digits = [0u8; 20];
    let mut start = digits.len();
    loop {
        start -= 1;
        digits[start] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&digits[start..]);
}

/// Appends `v`, or nothing for `None`.
#[inline]
pub(crate) fn push_opt(out: &mut Vec<u8>, v: Option<f64>) {
    if let Some(v) = v {
        push_f64(out, v);
    }
}

/// Appends a comma and the text of each of `values` (nothing for `None`). A value with the
/// bits of the one before it (a step's next apex speed is its liftoff's horizontal velocity,
/// which flight conserves) is copied from there instead of formatted again.
pub(crate) fn push_cells(out: &mut Vec<u8>, values: &[Option<f64>]) {
    let mut previous: Option<(u64, std::ops::Range<usize>)> = None;
    for &v in values {
        out.push(b',');
        let Some(v) = v else {
            previous = None;
            continue;
        };
        let start = out.len();
        match &previous {
            Some((bits, text)) if *bits == v.to_bits() => out.extend_from_within(text.clone()),
            _ => push_f64(out, v),
        }
        previous = Some((v.to_bits(), start..out.len()));
    }
}

/// `text` as `text.parse::<f64>()` reads it, bit for bit and with the same errors.
///
/// A plain decimal (an optional `-`, at most 19 digits with at most one `.`) is the integer `w`
/// of its digits divided by `10^n`, `n` the digits after the point. Up to 2^53, `w` and
/// `10^n` are exact `f64`s and one division rounds correctly (Clinger's fast path); above,
/// a multiplication by a 64-bit reciprocal of `5^n` and one correction step give the 64
/// leading bits of `w / 5^n` and whether any bit below them is set, which is all that correct
/// rounding needs. Anything else (exponents, more digits, `inf`, a `+`, errors) goes to
/// `str::parse`.
pub(crate) fn parse_f64(text: &str) -> Result<f64, std::num::ParseFloatError> {
    parse_plain(text.as_bytes()).map_or_else(|| text.parse(), Ok)
}

/// Most digits [`parse_plain`] takes: `u64` holds any 19.
const MAX_DIGITS: usize = 19;

/// `10^n` for `n` up to [`MAX_DIGITS`], exact in `f64` (up to `10^22` are).
const POWERS_OF_TEN: [f64; MAX_DIGITS + 1] = {
    let mut p = [1.0; MAX_DIGITS + 1];
    let mut i = 1;
    while i < p.len() {
        p[i] = 10.0 * p[i - 1];
        i += 1;
    }
    p
};

/// `5^n` shifted left to its top bit (`F`, in `[2^63, 2^64)`), the shift, and the reciprocal
/// `⌊(2^127 − 1) / F⌋`, for `n` up to [`MAX_DIGITS`].
struct ScaledFive {
    five: u64,
    shift: u32,
    reciprocal: u64,
}

/// [`ScaledFive`] of each `n`.
const SCALED_FIVES: [ScaledFive; MAX_DIGITS + 1] = {
    let mut table = [const {
        ScaledFive {
            five: 0,
            shift: 0,
            reciprocal: 0,
        }
    }; MAX_DIGITS + 1];
    let mut five = 1u64;
    let mut n = 0;
    while n < table.len() {
        let shift = five.leading_zeros();
        let scaled = five << shift;
        table[n] = ScaledFive {
            five: scaled,
            shift,
            reciprocal: ((u128::MAX >> 1) / scaled as u128) as u64,
        };
        five *= 5;
        n += 1;
    }
    table
};

/// The digits of `bytes` from `i` on appended to `w` (wrapping: the caller checks their
/// number); returns the index after them. Eight digits at a time where eight follow.
#[inline]
fn take_digits(bytes: &[u8], mut i: usize, w: &mut u64) -> usize {
    while let Some(eight) = bytes.get(i..i + 8) {
        let x = u64::from_le_bytes(eight.try_into().expect("eight bytes"));
        // Every byte is 0x30..=0x39: the high nibbles are 3, and adding 6 carries out of
        // none of the low ones.
        let high = 0xF0F0_F0F0_F0F0_F0F0;
        if (x & high) | ((x.wrapping_add(0x0606_0606_0606_0606) & high) >> 4)
            != 0x3333_3333_3333_3333
        {
            break;
        }
        // Pairs, then quadruples, then all eight digits combined by multiplication.
        let d = x - 0x3030_3030_3030_3030;
        let d = d.wrapping_mul(10).wrapping_add(d >> 8);
        let mask = 0x0000_00FF_0000_00FF;
        let d = ((d & mask)
            .wrapping_mul(100 + (1_000_000 << 32))
            .wrapping_add(((d >> 16) & mask).wrapping_mul(1 + (10_000 << 32))))
            >> 32;
        *w = w.wrapping_mul(100_000_000).wrapping_add(d);
        i += 8;
    }
    while let Some(&b) = bytes.get(i) {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        *w = w.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    i
}

/// [`parse_f64`] of a plain decimal, `None` for anything else.
#[inline]
pub(crate) fn parse_plain(bytes: &[u8]) -> Option<f64> {
    let negative = bytes.first() == Some(&b'-');
    let start = usize::from(negative);
    // All digits, leading zeros included, in `w`; `n` of them after the point.
    let mut w = 0u64;
    let int_end = take_digits(bytes, start, &mut w);
    let n = match bytes.get(int_end) {
        None => 0,
        Some(b'.') => {
            let end = take_digits(bytes, int_end + 1, &mut w);
            if end != bytes.len() {
                return None;
            }
            end - int_end - 1
        }
        Some(_) => return None,
    };
    // A number needs a digit; `u64` holds 19.
    let count = int_end - start + n;
    if count == 0 || count > MAX_DIGITS {
        return None;
    }
    if w <= 1 << 53 {
        let v = w as f64 / POWERS_OF_TEN[n];
        return Some(if negative { -v } else { v });
    }
    // w / 10^n = w / 5^n · 2^-n, and with both scaled to their top bit (`W`, `F`), the
    // quotient `Q = ⌊W·2^63 / F⌋` has 63 or 64 bits (W/F lies in (1/2, 2)). `R = ⌊(2^127 − 1)
    // / F⌋` falls short of `2^127 / F` by at most 1, so `W·R / 2^64` falls short of
    // `W·2^63 / F` by at most `W / 2^64 < 1`: its integer part is `Q` or `Q − 1`, and the
    // remainder tells which.
    let ScaledFive {
        five,
        shift: five_shift,
        reciprocal,
    } = SCALED_FIVES[n];
    let w_shift = w.leading_zeros();
    let scaled = w << w_shift;
    let dividend = u128::from(scaled) << 63;
    let mut quotient = ((u128::from(scaled) * u128::from(reciprocal)) >> 64) as u64;
    let mut remainder = dividend - u128::from(quotient) * u128::from(five);
    if remainder >= u128::from(five) {
        quotient += 1;
        remainder -= u128::from(five);
    }
    let inexact = remainder != 0;
    let lz = quotient.leading_zeros();
    let q = quotient << lz;
    // 53 bits of mantissa, a rounding bit and the rest; ties to even.
    let mut mantissa = q >> 11;
    let half = (q >> 10) & 1 == 1;
    let below_half = q & 0x3ff != 0 || inexact;
    // The value is `Q·2^(five_shift − w_shift − 63 − n)` (`w_shift`, `five_shift` the shifts
    // that scaled w and 5^n), and `mantissa` is `Q·2^(lz − 11)`.
    let mut exponent = five_shift as i32 - w_shift as i32 - 63 - n as i32 + 11 - lz as i32;
    if half && (below_half || mantissa & 1 == 1) {
        mantissa += 1;
        if mantissa == 1 << 53 {
            mantissa >>= 1;
            exponent += 1;
        }
    }
    // The value is mantissa · 2^exponent, between 2^53 · 10^-19 and 2^64: always a normal f64.
    let biased = (exponent + 52 + 1023) as u64;
    let bits = u64::from(negative) << 63 | biased << 52 | (mantissa & ((1 << 52) - 1));
    Some(f64::from_bits(bits))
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
            187.5,
            -0.4,
            2f64.powi(63),
            2f64.powi(70),
            1e22,
            1e23,
            123456789012345680000.0,
        ] {
            check(v);
        }
    }

    /// A vector of `k` bytes whose spare capacity is `spare` (none: `push_short` must grow it).
    fn prefilled(k: usize, spare: usize) -> Vec<u8> {
        let mut out = Vec::with_capacity(k + spare);
        out.extend((0..k).map(|i| b'a' + (i % 26) as u8));
        assert_eq!(
            out.capacity(),
            k + spare,
            "the allocator gave more than asked"
        );
        out
    }

    #[test]
    fn short_copies_append_after_the_bytes_already_there() {
        let text: Vec<u8> = (0..32).map(|i| b'0' + i % 10).collect();
        for len in 0..=32 {
            for k in 0..40 {
                for spare in [0, 1, 7, 31, 32, 33] {
                    let mut out = prefilled(k, spare);
                    let mut expected = out.clone();
                    push_short(&mut out, &text[..len]);
                    expected.extend_from_slice(&text[..len]);
                    assert_eq!(out, expected, "{len} bytes after {k}, {spare} spare");
                }
            }
        }
    }

    /// Values of the common case (see [`push_f64`]) written after other bytes, at full capacity
    /// among them, give those bytes and then `{}`'s text.
    #[test]
    fn common_values_append_as_display_writes_them() {
        let values = [
            0.1,
            -0.3,
            1.0 / 3.0,
            -123.456789,
            2.5e-5,
            0.30000000000000004,
        ];
        let mut lengths = Vec::new();
        for v in values {
            assert!(
                fraction_bits(v) >= ZMIJ_MAX_LEN as i32 && v.abs() >= 1e-5,
                "{v}"
            );
            let text = format!("{v}");
            lengths.push(text.len());
            for k in 0..40 {
                for spare in [0, 1, 31, 32] {
                    let mut out = prefilled(k, spare);
                    let mut expected = out.clone();
                    push_f64(&mut out, v);
                    expected.extend_from_slice(text.as_bytes());
                    assert_eq!(out, expected, "{v} after {k} bytes, {spare} spare");
                }
            }
        }
        // Texts of each of the copy's three sizes: under 8 bytes, 8 to 15, 16 and more.
        assert!(lengths.iter().any(|&n| n < 8), "{lengths:?}");
        assert!(lengths.iter().any(|&n| (8..16).contains(&n)), "{lengths:?}");
        assert!(lengths.iter().any(|&n| n >= 16), "{lengths:?}");
    }

    /// The digits of `odd · 2^e` exactly, and how many of them are after the point.
    fn exact_decimal(odd: u64, e: i32) -> (String, usize) {
        if e >= 0 {
            return ((u128::from(odd) << e).to_string(), 0);
        }
        // odd · 2^e = odd · 5^-e / 10^-e: multiply the digits (least significant first) by 5.
        let mut digits: Vec<u8> = odd.to_string().bytes().rev().map(|b| b - b'0').collect();
        for _ in 0..-e {
            let mut carry = 0;
            for d in &mut digits {
                let x = *d * 5 + carry;
                (*d, carry) = (x % 10, x / 10);
            }
            if carry > 0 {
                digits.push(carry);
            }
        }
        let text = digits.iter().rev().map(|d| char::from(b'0' + d)).collect();
        (text, (-e) as usize)
    }

    /// Cells as [`push_f64`] writes them one by one, repeated values among them (also 0 and
    /// -0, which are equal but not the same bits, and NaN, which is not equal to itself).
    #[test]
    fn cells_are_written_as_one_by_one() {
        let values = [
            Some(7.007043862624983),
            Some(7.007043862624983),
            Some(7.007043862624983),
            None,
            Some(7.007043862624983),
            Some(0.0),
            Some(-0.0),
            Some(-0.0),
            Some(f64::NAN),
            Some(f64::NAN),
            Some(1.5),
            None,
            None,
            Some(1.5),
            Some(2.5),
        ];
        for len in 0..=values.len() {
            for start in 0..len {
                let values = &values[start..len];
                let mut ours = b"ok".to_vec();
                push_cells(&mut ours, values);
                let mut expected = b"ok".to_vec();
                for &v in values {
                    expected.push(b',');
                    push_opt(&mut expected, v);
                }
                assert_eq!(ours, expected, "{values:?}");
            }
        }
    }

    fn check_parse(text: &str) {
        let ours = parse_f64(text);
        let std = text.parse::<f64>();
        match (&ours, &std) {
            (Ok(a), Ok(b)) => assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{text:?}: {a:e} against {b:e}"
            ),
            (Err(a), Err(b)) => assert_eq!(a, b, "{text:?}"),
            _ => panic!("{text:?}: {ours:?} against {std:?}"),
        }
    }

    #[test]
    fn parses_as_str_parse_on_edge_texts() {
        for text in [
            "",
            "-",
            ".",
            "-.",
            "..",
            "1..2",
            "1.2.3",
            "+1",
            "+.5",
            " 1",
            "1 ",
            "1_0",
            "0x1",
            "1e5",
            "1E-5",
            "-1e+300",
            "inf",
            "-inf",
            "NaN",
            "infinity",
            "0",
            "-0",
            "0.0",
            "-0.000",
            "000",
            "00.00100",
            "1.",
            "-1.",
            ".5",
            "-.5",
            "5",
            "9007199254740992",
            "9007199254740993",
            "9007199254740995",
            "18446744073709551615",
            "9999999999999999999",
            "10000000000000000000",
            "0.1",
            "0.2",
            "0.3",
            "1.0000000000000002",
            "1.00000000000000011102230246251565404236316680908203125",
            "2.2250738585072014e-308",
            "0.000000000000000000000000001",
            "0.0000000000000000000000000001",
            "1.7976931348623157",
            "123456789012345678.9",
            "1.2345678901234567",
            "0.012345678901234567",
            "999.99999999999999999",
            "4.4501477170144023",
            "1.9999999999999998",
            "1.99999999999999989",
            "1.999999999999999889",
            "1.9999999999999998889776975374843459",
            // Each side of 2^53, where one division of exact operands stops being enough.
            "9007199254740992",
            "9007199254740993",
            "900719925474099.2",
            "900719925474099.3",
            "0.9007199254740992",
            "0.9007199254740993",
            "-0.09007199254740993",
            // The largest 19-digit integer part and fraction.
            "9999999999999999999",
            "0.9999999999999999999",
            "-.9999999999999999999",
        ] {
            check_parse(text);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        #[test]
        fn integers_as_display(n in any::<usize>(), shift in 0u32..64) {
            for n in [n, n >> shift, 0, usize::MAX] {
                let mut out = Vec::new();
                push_usize(&mut out, n);
                prop_assert_eq!(String::from_utf8(out).unwrap(), n.to_string());
            }
        }

        #[test]
        fn matches_display_on_any_bits(bits in any::<u64>()) {
            check(f64::from_bits(bits));
        }

        #[test]
        fn matches_display_on_study_like_values(v in -1e4f64..1e4) {
            check(v);
        }

        /// Every f64 as `{}`, `{:e}` and with 1 to 20 digits, fixed and in exponent form.
        #[test]
        fn parses_as_str_parse_on_any_bits(bits in any::<u64>(), digits in 0usize..21) {
            let v = f64::from_bits(bits);
            for text in [
                format!("{v}"),
                format!("{v:e}"),
                format!("{v:.digits$}"),
                format!("{v:.digits$e}"),
            ] {
                check_parse(&text);
            }
        }

        /// Study-like values printed as `%.17g` prints them, and with fewer digits.
        #[test]
        fn parses_as_str_parse_on_study_like_values(v in -2e3f64..2e3, digits in 0usize..21) {
            check_parse(&format!("{v:.digits$}"));
            check_parse(&format!("{v:.16e}"));
        }

        /// Decimal strings of any digits, point and sign, including ties between two f64 and
        /// more digits than the fast path takes.
        #[test]
        fn parses_as_str_parse_on_digit_strings(
            sign in "-?", int in "[0-9]{0,22}", frac in proptest::option::of("[0-9]{0,30}"),
        ) {
            let text = match frac {
                Some(frac) => format!("{sign}{int}.{frac}"),
                None => format!("{sign}{int}"),
            };
            check_parse(&text);
        }

        /// Texts of digits mixed with other characters, numbers or not.
        #[test]
        fn parses_as_str_parse_on_any_text(text in "[0-9]{0,12}[0-9.+eE_ /:a-]{0,4}[0-9]{0,12}") {
            check_parse(&text);
        }

        /// Exact halfway points `(2m + 1)·2^(e - 1)` between neighbouring f64 (where rounding
        /// is hardest) written out in full, and every prefix of them (just below halfway).
        #[test]
        fn parses_as_str_parse_on_halfway_points(m in (1u64 << 52)..(1u64 << 53), e in -30i32..10) {
            let odd = u128::from(2 * m + 1);
            let text = if e >= 1 {
                (odd << (e - 1)).to_string()
            } else {
                // (2m + 1)·5^k / 10^k with k = 1 − e: below 2^126, exact in u128.
                let k = (1 - e) as usize;
                let digits = (odd * 5u128.pow(k as u32)).to_string();
                let digits = format!("{digits:0>width$}", width = k + 1);
                let (int, frac) = digits.split_at(digits.len() - k);
                format!("{int}.{frac}")
            };
            for end in 1..=text.len() {
                check_parse(&text[..end]);
            }
        }

        /// Decimals of 16 to 19 significant digits next to halfway points between neighbouring
        /// f64 (the halfway point cut to that many digits, and one unit of its last digit less
        /// and more), in the ranges of study data and beyond: the bits below the quotient's 64
        /// decide their rounding.
        #[test]
        fn parses_as_str_parse_next_to_halfway_points(
            m in (1u64 << 52)..(1u64 << 53), e in -70i32..12, digits in 16usize..20,
        ) {
            let (exact, point) = exact_decimal(2 * m + 1, e - 1);
            let cut = digits.min(exact.len());
            let prefix: u64 = exact[..cut].parse().unwrap();
            for candidate in [prefix - 1, prefix, prefix + 1] {
                let text = candidate.to_string();
                // The candidate's digits in place of the exact value's first `cut`, the point
                // as many digits from the end as in the exact value less those cut off.
                let after = point as i64 - (exact.len() - cut) as i64;
                let text = if after <= 0 {
                    format!("{text}{}", "0".repeat((-after) as usize))
                } else {
                    let padded = format!("{text:0>width$}", width = after as usize + 1);
                    let (int, frac) = padded.split_at(padded.len() - after as usize);
                    format!("{int}.{frac}")
                };
                check_parse(&text);
                check_parse(&format!("-{text}"));
            }
        }

        /// Values with few significant bits, where ties between shortest decimals occur.
        #[test]
        fn matches_display_on_short_binary_values(m in -(1i64 << 53)..(1i64 << 53), e in -80i32..80) {
            check(m as f64 * 2f64.powi(e));
        }

        /// Integers of any size, and grid values: integers over small powers of two.
        #[test]
        fn matches_display_on_integers_and_grid_steps(i in any::<i64>(), shift in 0u32..64, j in 0i32..12) {
            check((i >> shift) as f64);
            check((i >> shift) as f64 / 2f64.powi(j));
        }
    }
}
