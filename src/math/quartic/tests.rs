//! Tests of the quartic solver against references that share none of its code: bisection on
//! the intervals where the polynomial is monotone, and polynomials built from known roots.

use super::*;

/// SplitMix64 (Steele, Lea, Flood 2014): a small deterministic generator, so that failures
/// reproduce.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 {
            1.0
        } else {
            -1.0
        }
    }

    /// ±10^u with u uniform in [lo, hi).
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.sign() * 10f64.powf(self.uniform(lo, hi))
    }
}

fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * x + ci)
}

/// The real roots of `c` (ascending, non-zero leading coefficient) at which it changes sign:
/// bisection on each interval between consecutive real roots of the derivative (found the
/// same way), inside the Cauchy bound. Finds every simple root; shares no code with the
/// solver.
fn bisection_roots(c: &[f64]) -> Vec<f64> {
    let n = c.len() - 1;
    if n == 0 {
        return vec![];
    }
    // Twice Cauchy's bound: p does not vanish there, and its sign there is certain.
    let bound = 2.0
        * (1.0
            + c[..n]
                .iter()
                .map(|ci| (ci / c[n]).abs())
                .fold(0.0, f64::max));
    let mut ends = vec![-bound];
    if n > 1 {
        let derivative: Vec<f64> = (1..=n).map(|i| i as f64 * c[i]).collect();
        ends.extend(bisection_roots(&derivative));
    }
    ends.push(bound);
    let mut roots = vec![];
    for w in ends.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (f_lo, f_hi) = (horner(c, lo), horner(c, hi));
        if f_hi == 0.0 {
            roots.push(hi);
            continue;
        }
        if f_lo == 0.0 || f_lo.signum() == f_hi.signum() {
            continue;
        }
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if horner(c, mid).signum() == f_lo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        roots.push(0.5 * (lo + hi));
    }
    roots
}

fn solve(c: &[f64; 5]) -> Vec<f64> {
    quartic_real_roots(c[4], c[3], c[2], c[1], c[0])
        .as_slice()
        .to_vec()
}

fn magnitude(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, ci| acc * x.abs() + ci.abs())
}

fn derivative_at(c: &[f64], x: f64) -> f64 {
    (1..c.len())
        .rev()
        .fold(0.0, |acc, i| acc * x + i as f64 * c[i])
}

#[test]
fn textbook_cases() {
    // (x² − 1)(x² − 9)
    assert_eq!(
        solve(&[9.0, 0.0, -10.0, 0.0, 1.0]),
        vec![-3.0, -1.0, 1.0, 3.0]
    );
    // x⁴ + 1: no real root.
    assert!(solve(&[1.0, 0.0, 0.0, 0.0, 1.0]).is_empty());
    // x⁴: a quadruple root at zero, exact.
    assert_eq!(solve(&[0.0, 0.0, 0.0, 0.0, 1.0]), vec![0.0; 4]);
    // Degree drops: 2x − 4, x² − 2x, cubic (x − 1)(x − 2)(x − 3).
    assert_eq!(solve(&[-4.0, 2.0, 0.0, 0.0, 0.0]), vec![2.0]);
    assert_eq!(solve(&[0.0, -2.0, 1.0, 0.0, 0.0]), vec![0.0, 2.0]);
    let cubic = solve(&[-6.0, 11.0, -6.0, 1.0, 0.0]);
    for (r, e) in cubic.iter().zip([1.0, 2.0, 3.0]) {
        assert!((r - e).abs() < 1e-14, "{cubic:?}");
    }
    // Constants and the zero polynomial have no roots; nor do non-finite coefficients.
    assert!(solve(&[3.0, 0.0, 0.0, 0.0, 0.0]).is_empty());
    assert!(solve(&[0.0; 5]).is_empty());
    assert!(solve(&[1.0, f64::NAN, 0.0, 0.0, 1.0]).is_empty());
    assert!(solve(&[1.0, 0.0, f64::INFINITY, 0.0, 1.0]).is_empty());
}

#[test]
fn closed_forms_of_the_helpers() {
    assert_eq!(quadratic_monic(-3.0, 2.0), QuadraticRoots::Real(2.0, 1.0));
    assert_eq!(quadratic_monic(0.0, 4.0), QuadraticRoots::Complex(0.0, 2.0));
    // (y − 1)(y² + 1): one real root, pair 0 ± i.
    match cubic_monic(-1.0, 1.0, -1.0) {
        CubicRoots::One { real, pair } => {
            assert!((real - 1.0).abs() < 1e-15);
            assert!(pair.0.abs() < 1e-15 && (pair.1 - 1.0).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(cubic_monic(-3.0, 3.0, -1.0), CubicRoots::Three([1.0; 3]));
}

/// Random coefficients, random degree, coefficient magnitudes spread over many decades: the
/// solver and the bisection reference find the same real roots.
#[test]
fn agrees_with_bisection_on_random_polynomials() {
    let mut rng = Rng(0x5eed_0001);
    let mut roots_seen = 0;
    for case in 0..20_000 {
        let mut c = [0.0; 5];
        let spread = [1.0, 3.0, 8.0][case % 3];
        for ci in &mut c {
            *ci = rng.log_uniform(-spread, spread);
        }
        // Some lower degrees and some zero interior coefficients.
        if case % 7 == 0 {
            c[4] = 0.0;
        }
        if case % 11 == 0 {
            c[1] = 0.0;
        }
        let degree = c.iter().rposition(|&v| v != 0.0).unwrap();
        let reference = bisection_roots(&c[..=degree]);
        let got = solve(&c);
        assert_eq!(
            got.len(),
            reference.len(),
            "case {case}: {c:?}\n got {got:?}\n ref {reference:?}"
        );
        for (x, r) in got.iter().zip(&reference) {
            // First-order error bound of a root: rounding of p near it over the slope.
            let slope = derivative_at(&c[..=degree], *r).abs();
            let tol = 256.0 * EPS * magnitude(&c[..=degree], *r) / slope + 8.0 * EPS * r.abs();
            assert!(
                (x - r).abs() <= tol,
                "case {case}: {c:?}\n got {got:?}\n ref {reference:?}"
            );
        }
        roots_seen += got.len();
    }
    // The set is not degenerate: most polynomials have real roots.
    assert!(roots_seen > 20_000, "{roots_seen}");
}

/// A polynomial with known roots: `lead · Π (x − r)^m · Π (x² − 2αx + α² + β²)`.
struct Known {
    lead: f64,
    real: Vec<(f64, usize)>,
    complex: Vec<(f64, f64)>,
}

impl Known {
    fn coefficients(&self) -> [f64; 5] {
        let mut c = vec![self.lead];
        let mut times = |factor: &[f64]| {
            let mut out = vec![0.0; c.len() + factor.len() - 1];
            for (i, a) in c.iter().enumerate() {
                for (j, b) in factor.iter().enumerate() {
                    out[i + j] += a * b;
                }
            }
            c = out;
        };
        for &(r, m) in &self.real {
            for _ in 0..m {
                times(&[-r, 1.0]);
            }
        }
        for &(re, im) in &self.complex {
            times(&[re * re + im * im, -2.0 * re, 1.0]);
        }
        let mut out = [0.0; 5];
        out[..c.len()].copy_from_slice(&c);
        out
    }

    /// `|p^{(m)}(r) / m!|` for the root `r` of multiplicity `m`, from the factored form.
    fn taylor_coefficient(&self, root: f64) -> f64 {
        let mut q = self.lead.abs();
        for &(r, m) in &self.real {
            if r != root {
                q *= (root - r).abs().powi(m as i32);
            }
        }
        for &(re, im) in &self.complex {
            q *= (root - re).powi(2) + im * im;
        }
        q
    }

    /// Checks the solver: every real root, with multiplicity, within the accuracy its
    /// multiplicity allows.
    fn check(&self, what: &str) {
        let c = self.coefficients();
        let got = solve(&c);
        let mut expected: Vec<(f64, usize)> = vec![];
        for &(r, m) in &self.real {
            expected.extend(std::iter::repeat_n((r, m), m));
        }
        expected.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(
            got.len(),
            expected.len(),
            "{what}: {c:?}\n got {got:?}\n expected {expected:?}"
        );
        for (x, &(r, m)) in got.iter().zip(&expected) {
            // The coefficients are rounded: p is known to about ε Σ|c_i||r|^i, which moves an
            // m-fold root by (that / |p^{(m)}(r)/m!|)^{1/m}.
            let noise = 64.0 * EPS * magnitude(&c, r) / self.taylor_coefficient(r);
            let tol = 4.0 * noise.powf(1.0 / m as f64) + 4.0 * EPS * r.abs();
            assert!(
                (x - r).abs() <= tol,
                "{what}: root {r} (×{m}) got {x}, error {:e} > {tol:e}\n {c:?}\n got {got:?}",
                (x - r).abs()
            );
        }
    }
}

#[test]
fn roots_known_by_construction() {
    let mut rng = Rng(0x5eed_0002);
    for case in 0..20_000 {
        let lead = rng.log_uniform(-12.0, 12.0);
        // Magnitude decades of the roots: similar, spread, or widely separated.
        let spread = [1.0, 4.0, 8.0][case % 3];
        let mut root = || rng.log_uniform(-spread, spread);
        let known = match case % 8 {
            0 => Known {
                lead,
                real: vec![(root(), 1), (root(), 1), (root(), 1), (root(), 1)],
                complex: vec![],
            },
            1 => Known {
                lead,
                real: vec![(root(), 2), (root(), 1), (root(), 1)],
                complex: vec![],
            },
            2 => Known {
                lead,
                real: vec![(root(), 2), (root(), 2)],
                complex: vec![],
            },
            3 => Known {
                lead,
                real: vec![(root(), 3), (root(), 1)],
                complex: vec![],
            },
            // Complex pairs clearly off the real axis (|Im/Re| ≥ 10⁻²; a pair with
            // |Im/Re| ≲ 10⁻⁸ is a double real root to the precision of the coefficients).
            4 => {
                let re = root();
                let im = re.abs() * 10f64.powf(rng.uniform(-2.0, 0.5));
                Known {
                    lead,
                    real: vec![
                        (rng.log_uniform(-spread, spread), 1),
                        (rng.log_uniform(-spread, spread), 1),
                    ],
                    complex: vec![(re, im)],
                }
            }
            5 => {
                let re = root();
                let im = re.abs() * 10f64.powf(rng.uniform(-2.0, 0.5));
                Known {
                    lead,
                    real: vec![(rng.log_uniform(-spread, spread), 2)],
                    complex: vec![(re, im)],
                }
            }
            6 => {
                // A cluster: two roots 1e-6 apart relative, and two others.
                let r = root();
                Known {
                    lead,
                    real: vec![(r, 1), (r * (1.0 + 1e-6), 1), (root(), 1), (root(), 1)],
                    complex: vec![],
                }
            }
            _ => {
                // A zero root and a cubic of roots.
                Known {
                    lead,
                    real: vec![(0.0, 1), (root(), 1), (root(), 1), (root(), 1)],
                    complex: vec![],
                }
            }
        };
        // Distinct simple roots drawn at random may coincide closely; that is case 6's job.
        if known.real.iter().enumerate().any(|(i, a)| {
            known.real[..i]
                .iter()
                .any(|b| (a.0 - b.0).abs() < 1e-3 * a.0.abs().max(b.0.abs()))
        }) && case % 8 != 6
        {
            continue;
        }
        known.check(&format!("case {case}"));
    }
}

#[test]
fn adversarial_polynomials() {
    let k = |lead, real: &[(f64, usize)], complex: &[(f64, f64)]| Known {
        lead,
        real: real.to_vec(),
        complex: complex.to_vec(),
    };
    k(1.0, &[(1.0, 4)], &[]).check("quadruple root");
    k(3.0, &[(-2.5, 2), (0.5, 2)], &[]).check("two double roots");
    k(1.0, &[(1e-8, 1), (1.0, 1), (1e4, 1), (1e8, 1)], &[]).check("sixteen decades");
    k(1.0, &[(1e-5, 2), (1.0, 1), (2.0, 1)], &[]).check("small double root");
    k(1e-9, &[(-7.0, 1), (2.0, 3)], &[]).check("triple root, tiny leading coefficient");
    k(1.0, &[(1e6, 1), (-1e-6, 1)], &[(1.0, 1e-3)]).check("near-real pair far from the others");
    k(1.0, &[(0.0, 2), (5.0, 2)], &[]).check("double zero root");
    k(-2.0, &[], &[(1.0, 1.0), (-3.0, 0.5)]).check("two complex pairs");
    k(1.0, &[(1.0, 1), (1.0 + 1e-7, 1), (3.0, 1), (4.0, 1)], &[]).check("close pair");
    // Leading coefficient tiny relative to the others: roots near 1, 2, 3 and one near −1e20.
    let got = solve(&[-6.0, 11.0, -6.0, 1.0, 1e-20]);
    assert_eq!(got.len(), 4, "{got:?}");
    assert!((got[0] / -1e20 - 1.0).abs() < 1e-14, "{got:?}");
    for (x, r) in got[1..].iter().zip([1.0, 2.0, 3.0]) {
        assert!((x - r).abs() < 1e-13, "{got:?}");
    }
    // And extreme: 1e-300 leading, a root near −1e300.
    let got = solve(&[-6.0, 11.0, -6.0, 1.0, 1e-300]);
    assert_eq!(got.len(), 4, "{got:?}");
    assert!((got[0] / -1e300 - 1.0).abs() < 1e-14, "{got:?}");
    for (x, r) in got[1..].iter().zip([1.0, 2.0, 3.0]) {
        assert!((x - r).abs() < 1e-13, "{got:?}");
    }
    // The huge root −c₃/c₄ = −1e310 is outside the range of f64: the other three remain.
    let got = solve(&[-6e10, 11e10, -6e10, 1e10, 1e-300]);
    assert_eq!(got.len(), 3, "{got:?}");
    for (x, r) in got.iter().zip([1.0, 2.0, 3.0]) {
        assert!((x - r).abs() < 1e-13, "{got:?}");
    }
    // Tiny constant term: a root near −1e-30 besides 1, 2, 3.
    let got = solve(&[1e-30, -6.0, 11.0, -6.0, 1.0]);
    assert_eq!(got.len(), 4, "{got:?}");
    assert!((got[0] / (1e-30 / 6.0) - 1.0).abs() < 1e-14, "{got:?}");
    // Exactly double roots stay double (not a complex pair) under scaling by any power.
    for e in [-200, -50, 0, 50, 200] {
        let s = 2f64.powi(e);
        let got = solve(&[s * s * s * s * 4.0, 0.0, -s * s * 4.0, 0.0, 1.0]); // (x² − 2s²)²
        assert_eq!(got.len(), 4, "{got:?}");
        let r = s * 2f64.sqrt();
        for (x, e) in got.iter().zip([-r, -r, r, r]) {
            assert!((x - e).abs() <= 1e-7 * r, "{got:?}");
        }
    }
}

#[test]
fn never_panics_on_extreme_coefficients() {
    let mut rng = Rng(0x5eed_0003);
    let specials = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        -f64::MAX,
        1.0,
        -1.0,
    ];
    for _ in 0..20_000 {
        let mut c = [0.0; 5];
        for ci in &mut c {
            *ci = if rng.next_u64().is_multiple_of(3) {
                specials[(rng.next_u64() % specials.len() as u64) as usize]
            } else {
                rng.log_uniform(-300.0, 300.0)
            };
        }
        let roots = solve(&c);
        assert!(roots.iter().all(|r| r.is_finite()), "{c:?}: {roots:?}");
        assert!(roots.windows(2).all(|w| w[0] <= w[1]), "{c:?}: {roots:?}");
    }
}
