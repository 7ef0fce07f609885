//! Real roots of polynomials of degree ≤ 4 in closed form.
//!
//! [`quartic_real_roots`] solves $a x^4 + b x^3 + c x^2 + d x + e = 0$ (leading coefficients
//! may be zero: the degree drops) and returns the real roots with multiplicity, in ascending
//! order, in a fixed-size [`RealRoots`] (no heap). The closed forms are Ferrari's for the
//! quartic (largest root of the resolvent cubic, then two quadratics), Cardano's and Viète's
//! for the cubic, and the cancellation-free quadratic formula. Three safeguards make them
//! robust:
//!
//! 1. **Exact scaling.** The closed forms run on the monic polynomial in $y = x / 2^s$, with
//!    $s$ chosen so that the largest root is of order one. Powers of two make the scaling
//!    exact, so a tiny leading coefficient (huge roots) or a tiny constant term (tiny roots)
//!    neither overflows nor loses digits.
//! 2. **Magnitude split.** The Newton polygon of the coefficients (the upper convex hull of
//!    the points $(i, \log_2|c_i|)$) predicts the root magnitudes. When they fall into groups
//!    more than $2^{12}$ apart, a lone extreme root is computed first and deflated (backward
//!    division for a large root, forward division for a small one: the stable directions),
//!    and two pairs of roots are split into two quadratic factors (Bairstow's method refines
//!    the factor of the small pair). Roots of very different sizes are thus each computed at
//!    their own scale; Ferrari's depressing shift would otherwise swamp the small ones.
//! 3. **Newton polish.** Every real root is refined by Newton's method on the original
//!    polynomial (a step is accepted only while $|p|$ decreases) and kept only when $|p|$ is
//!    then within rounding error of zero. A complex pair with a tiny imaginary part may be a
//!    double root, or a close pair of real roots, that rounding in the closed form turned
//!    complex: its real part is refined as a root of $p'$; where $|p|$ there is within
//!    rounding error of zero it is a double root (kept twice); where $p$ and $p''$ there have
//!    opposite signs, the quadratic model of $p$ places two real roots, which are then
//!    polished; otherwise the pair is complex.
//!
//! Accuracy (checked in the tests against bisection and against roots known by
//! construction): simple roots to within a few units of rounding times their condition
//! number; a double root to about $\sqrt{\epsilon} \approx 10^{-8}$ relative and a triple root
//! to about $\epsilon^{1/3} \approx 6 \cdot 10^{-6}$, the limits set by the rounding of the
//! coefficients themselves.

use super::float_bits::{approx_log2, ldexp, scaled_ratio};

const EPS: f64 = f64::EPSILON;

/// Root magnitudes further apart than this (in powers of two) are computed separately.
const GROUP_SEPARATION_LOG2: f64 = 12.0;

/// Two roots `c ± s` of one factor (`s` real, or imaginary for a complex pair) with
/// `|s| ≤ NEAR_REAL_RELATIVE |c| + NEAR_REAL_ABSOLUTE`, in scaled coordinates where the largest
/// root is of order one, are examined together as a possible multiple root or close real
/// pair. Rounding splits a double root by about `√ε ≈ 1.5e-8` there, a triple root by about
/// `ε^{1/3} ≈ 6e-6`; the bounds leave a margin. Pairs examined needlessly cost only time.
const NEAR_REAL_RELATIVE: f64 = 1e-3;
const NEAR_REAL_ABSOLUTE: f64 = 1e-4;

fn is_near_real(center: f64, half_gap: f64) -> bool {
    half_gap <= NEAR_REAL_RELATIVE * center.abs() + NEAR_REAL_ABSOLUTE
}

/// How far from the centre of a near-real pair (scaled coordinates) the extremum of `p`
/// between its roots may lie: the estimated spread, plus the same rounding allowance.
fn near_real_radius(center: f64, half_gap: f64) -> f64 {
    4.0 * half_gap + NEAR_REAL_RELATIVE * center.abs() + NEAR_REAL_ABSOLUTE
}

/// `|p(x)| ≤ ZERO_RESIDUAL · ε · Σ|c_i||x|^i` counts as zero: the rounding of the coefficients
/// and of Horner's rule (at most about `2 · degree · ε · Σ|c_i||x|^i`), with a margin.
const ZERO_RESIDUAL: f64 = 64.0;

/// Newton iterations stop earlier when `|p|` stops decreasing; this only bounds the slow,
/// linear convergence onto multiple roots.
const MAX_NEWTON_STEPS: usize = 64;

/// The real roots of a polynomial of degree ≤ 4, ascending, with multiplicity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RealRoots {
    roots: [f64; 4],
    len: usize,
}

impl RealRoots {
    /// The roots, ascending.
    pub fn as_slice(&self) -> &[f64] {
        &self.roots[..self.len]
    }

    /// Number of real roots found, counted with multiplicity.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no real root.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn push(&mut self, x: f64) {
        // A polynomial of degree ≤ 4 yields at most four roots; the guard keeps this panic-free.
        if let Some(slot) = self.roots.get_mut(self.len) {
            *slot = x;
            self.len += 1;
        }
    }
}

/// Real roots of $a x^4 + b x^3 + c x^2 + d x + e$, ascending, with multiplicity.
///
/// Leading zero coefficients lower the degree (`a = 0` gives a cubic, and so on). The
/// identically zero polynomial and polynomials with a non-finite coefficient have no roots
/// reported.
///
/// ```
/// use slipmap::math::quartic_real_roots;
/// let roots = quartic_real_roots(1.0, -2.0, -13.0, 14.0, 24.0); // (x+1)(x−2)(x+3)(x−4)
/// let expected = [-3.0, -1.0, 2.0, 4.0];
/// assert_eq!(roots.len(), 4);
/// for (r, e) in roots.as_slice().iter().zip(expected) {
///     assert!((r - e).abs() < 1e-14);
/// }
/// ```
pub fn quartic_real_roots(a: f64, b: f64, c: f64, d: f64, e: f64) -> RealRoots {
    let mut roots = RealRoots::default();
    let p = Poly {
        c: [e, d, c, b, a],
        degree: 4,
    };
    if !p.c.iter().all(|v| v.is_finite()) {
        return roots;
    }
    let mut estimates = Estimates::default();
    collect_estimates(p, &mut estimates);
    let mut stalled = Estimates::default();
    for &(x0, radius) in estimates.simple() {
        let x = polish_root(&p, x0);
        if p.is_zero_at(x) {
            roots.push(x);
        } else {
            stalled.push_simple(x0, radius);
        }
    }
    for &(x1, x2, radius) in estimates.close_pairs() {
        let (r1, r2) = (polish_root(&p, x1), polish_root(&p, x2));
        if r1 != r2 && p.is_zero_at(r1) && p.is_zero_at(r2) {
            roots.push(r1);
            roots.push(r2);
        } else {
            // Both estimates fell onto one root (or stalled between the two).
            resolve_near_real_pair(&p, 0.5 * (x1 + x2), radius, &mut roots);
        }
    }
    for &(re, radius) in estimates.near_real_pairs() {
        resolve_near_real_pair(&p, re, radius, &mut roots);
    }
    // An estimate that Newton cannot move lies between two roots too close for a full or
    // halved step (or it is spurious): look for the pair around it.
    for &(x0, radius) in stalled.simple() {
        resolve_near_real_pair(&p, x0, radius, &mut roots);
    }
    let len = roots.len;
    roots.roots[..len].sort_unstable_by(f64::total_cmp);
    roots
}

/// A polynomial of degree ≤ 4, coefficients in ascending powers (entries above `degree` are
/// ignored).
#[derive(Debug, Clone, Copy)]
struct Poly {
    c: [f64; 5],
    degree: usize,
}

impl Poly {
    /// `(p(x), p'(x))` by Horner's rule.
    fn value_and_slope(&self, x: f64) -> (f64, f64) {
        let mut p = self.c[self.degree];
        let mut dp = 0.0;
        for &ci in self.c[..self.degree].iter().rev() {
            dp = dp * x + p;
            p = p * x + ci;
        }
        (p, dp)
    }

    /// `(p'(x), p''(x))` by Horner's rule.
    fn slope_and_curvature(&self, x: f64) -> (f64, f64) {
        let mut p = self.c[self.degree];
        let mut dp = 0.0;
        let mut ddp = 0.0;
        for &ci in self.c[..self.degree].iter().rev() {
            ddp = ddp * x + dp;
            dp = dp * x + p;
            p = p * x + ci;
        }
        (dp, 2.0 * ddp)
    }

    /// `Σ |c_i| |x|^i`, the scale of the rounding error of `p(x)`.
    fn magnitude(&self, x: f64) -> f64 {
        let ax = x.abs();
        self.c[..=self.degree]
            .iter()
            .rev()
            .fold(0.0, |acc, ci| acc * ax + ci.abs())
    }

    /// True when `p(x)` is within rounding error of zero.
    fn is_zero_at(&self, x: f64) -> bool {
        self.value_and_slope(x).0.abs() <= ZERO_RESIDUAL * EPS * self.magnitude(x)
    }

    /// True when `p'(x)` is within rounding error of zero.
    fn is_critical_at(&self, x: f64) -> bool {
        let ax = x.abs();
        let slope_magnitude = (1..=self.degree)
            .rev()
            .fold(0.0, |acc, i| acc * ax + i as f64 * self.c[i].abs());
        self.value_and_slope(x).1.abs() <= ZERO_RESIDUAL * EPS * slope_magnitude
    }

    /// `p(x) / x`, for `c_0 = 0`.
    fn divided_by_x(&self) -> Poly {
        let mut c = [0.0; 5];
        c[..self.degree].copy_from_slice(&self.c[1..=self.degree]);
        Poly {
            c,
            degree: self.degree - 1,
        }
    }

    /// The polynomial without its leading term.
    fn without_leading_term(&self) -> Poly {
        Poly {
            c: self.c,
            degree: self.degree - 1,
        }
    }

    /// The quotient of the quartic `p` by `x² + αx + β` holding its two smallest roots, by
    /// forward division, which is stable in that case.
    fn divided_by_quadratic(&self, alpha: f64, beta: f64) -> Poly {
        let q2 = self.c[4];
        let q1 = self.c[3] - alpha * q2;
        let q0 = self.c[2] - alpha * q1 - beta * q2;
        Poly {
            c: [q0, q1, q2, 0.0, 0.0],
            degree: 2,
        }
    }

    /// `p(x) / (x − root)` for a root larger than all others, by backward division (from the
    /// constant term up), which is stable in that case.
    fn deflated_large(&self, root: f64) -> Poly {
        let mut q = [0.0; 5];
        q[0] = -self.c[0] / root;
        for j in 1..self.degree {
            q[j] = (q[j - 1] - self.c[j]) / root;
        }
        Poly {
            c: q,
            degree: self.degree - 1,
        }
    }

    /// `p(x) / (x − root)` for a root smaller than all others, by forward (synthetic)
    /// division, which is stable in that case.
    fn deflated_small(&self, root: f64) -> Poly {
        let n = self.degree;
        let mut q = [0.0; 5];
        q[n - 1] = self.c[n];
        for j in (1..n).rev() {
            q[j - 1] = self.c[j] + root * q[j];
        }
        Poly {
            c: q,
            degree: n - 1,
        }
    }
}

/// Root estimates collected before the final polish: real roots `(x, radius)`, pairs of close
/// real roots `(x₁, x₂, radius)` and near-real complex pairs `(Re, radius)`, where `radius`
/// bounds the distance to the extremum between the estimate's root and a close neighbour.
#[derive(Debug, Default)]
struct Estimates {
    simple: [(f64, f64); 4],
    n_simple: usize,
    close: [(f64, f64, f64); 2],
    n_close: usize,
    pairs: [(f64, f64); 2],
    n_pairs: usize,
}

impl Estimates {
    fn push_simple(&mut self, x: f64, radius: f64) {
        // Each estimate accounts for one of at most four roots; the guard keeps this panic-free.
        let finite = x.is_finite() && radius.is_finite();
        if let (true, Some(slot)) = (finite, self.simple.get_mut(self.n_simple)) {
            *slot = (x, radius);
            self.n_simple += 1;
        }
    }

    fn push_close_pair(&mut self, x1: f64, x2: f64, radius: f64) {
        let finite = x1.is_finite() && x2.is_finite() && radius.is_finite();
        if let (true, Some(slot)) = (finite, self.close.get_mut(self.n_close)) {
            *slot = (x1, x2, radius);
            self.n_close += 1;
        }
    }

    fn push_near_real_pair(&mut self, re: f64, radius: f64) {
        let finite = re.is_finite() && radius.is_finite();
        if let (true, Some(slot)) = (finite, self.pairs.get_mut(self.n_pairs)) {
            *slot = (re, radius);
            self.n_pairs += 1;
        }
    }

    fn simple(&self) -> &[(f64, f64)] {
        &self.simple[..self.n_simple]
    }

    fn close_pairs(&self) -> &[(f64, f64, f64)] {
        &self.close[..self.n_close]
    }

    fn near_real_pairs(&self) -> &[(f64, f64)] {
        &self.pairs[..self.n_pairs]
    }
}

/// Collects root estimates of `p`, splitting it by root magnitude where needed.
fn collect_estimates(mut p: Poly, estimates: &mut Estimates) {
    while p.degree > 0 && p.c[p.degree] == 0.0 {
        p.degree -= 1;
    }
    // Zero roots are exact, and the Newton polygon needs c_0 ≠ 0.
    while p.degree > 0 && p.c[0] == 0.0 {
        estimates.push_simple(0.0, 0.0);
        p = p.divided_by_x();
    }
    match p.degree {
        0 => {}
        1 => {
            let root = -p.c[0] / p.c[1];
            estimates.push_simple(root, NEAR_REAL_RELATIVE * root.abs());
        }
        _ => {
            let (groups, n_groups) = magnitude_groups(&p);
            let (bottom, top) = (groups[0], groups[n_groups - 1]);
            if n_groups == 1 {
                closed_form(&p, top.log2_magnitude, estimates);
            } else if top.high - top.low == 1 {
                let estimate = -p.c[p.degree - 1] / p.c[p.degree];
                if estimate.is_finite() {
                    let root = polish_root(&p, estimate);
                    estimates.push_simple(root, NEAR_REAL_RELATIVE * root.abs());
                    collect_estimates(p.deflated_large(root), estimates);
                } else {
                    // The lone huge root lies beyond the range of f64; the others are those
                    // of the polynomial without its leading term.
                    collect_estimates(p.without_leading_term(), estimates);
                }
            } else if bottom.high - bottom.low == 1 {
                let root = polish_root(&p, -p.c[0] / p.c[1]);
                estimates.push_simple(root, NEAR_REAL_RELATIVE * root.abs());
                collect_estimates(p.deflated_small(root), estimates);
            } else {
                // With lone extreme roots peeled off, what remains is a quartic with two pairs
                // of roots of very different sizes: split it into two quadratic factors.
                let (alpha, beta) = small_quadratic_factor(&p, bottom.log2_magnitude);
                let small = Poly {
                    c: [beta, alpha, 1.0, 0.0, 0.0],
                    degree: 2,
                };
                closed_form(&small, bottom.log2_magnitude, estimates);
                closed_form(
                    &p.divided_by_quadratic(alpha, beta),
                    top.log2_magnitude,
                    estimates,
                );
            }
        }
    }
}

/// A group of roots of similar magnitude: the Newton-polygon edges from coefficient `low` to
/// coefficient `high` (`high − low` roots), the largest of magnitude about `2^log2_magnitude`.
#[derive(Debug, Clone, Copy, Default)]
struct Group {
    low: usize,
    high: usize,
    log2_magnitude: f64,
}

/// Groups the roots of `p` (with `c_0 ≠ 0 ≠ c_degree`) by magnitude, smallest first.
fn magnitude_groups(p: &Poly) -> ([Group; 4], usize) {
    let mut log2 = [0.0; 5];
    for (l, &ci) in log2.iter_mut().zip(&p.c[..=p.degree]) {
        if ci != 0.0 {
            *l = approx_log2(ci);
        }
    }
    // Upper convex hull of (i, log2|c_i|) over the non-zero coefficients.
    let mut hull = [0usize; 5];
    let mut h = 0;
    for i in (0..=p.degree).filter(|&i| p.c[i] != 0.0) {
        while h >= 2 {
            let (o, a) = (hull[h - 2], hull[h - 1]);
            let cross = (a - o) as f64 * (log2[i] - log2[o]) - (log2[a] - log2[o]) * (i - o) as f64;
            if cross < 0.0 {
                break;
            }
            h -= 1;
        }
        hull[h] = i;
        h += 1;
    }
    // Edge (i, j) carries j − i roots of magnitude |c_i/c_j|^{1/(j−i)}; magnitudes increase
    // along the hull. Merge edges closer than the separation.
    let mut groups = [Group::default(); 4];
    let mut n = 0;
    for e in 0..h - 1 {
        let (i, j) = (hull[e], hull[e + 1]);
        let magnitude = (log2[i] - log2[j]) / (j - i) as f64;
        if n > 0 && magnitude - groups[n - 1].log2_magnitude < GROUP_SEPARATION_LOG2 {
            groups[n - 1].high = j;
            groups[n - 1].log2_magnitude = magnitude;
        } else {
            groups[n] = Group {
                low: i,
                high: j,
                log2_magnitude: magnitude,
            };
            n += 1;
        }
    }
    (groups, n)
}

/// Closed-form estimates of the roots of `p`, whose largest root is about `2^log2_magnitude`.
fn closed_form(p: &Poly, log2_magnitude: f64, estimates: &mut Estimates) {
    let d = p.degree;
    // y = x / 2^scale has its largest root of order one.
    let scale = log2_magnitude.ceil().clamp(-2000.0, 2000.0) as i32;
    let mut a = [0.0; 4];
    for (l, al) in a[..d].iter_mut().enumerate() {
        *al = scaled_ratio(p.c[l], p.c[d], scale * (l as i32 - d as i32));
    }
    let mut sink = ScaledSink { estimates, scale };
    match d {
        1 => sink.real(-a[0]),
        2 => sink.quadratic(quadratic_monic(a[1], a[0]), 0.0),
        3 => match cubic_monic(a[2], a[1], a[0]) {
            CubicRoots::One { real, pair } => {
                sink.real(real);
                sink.complex(pair.0, pair.1);
            }
            CubicRoots::Three(mut roots) => {
                // The two closest of the three may be a close pair.
                roots.sort_unstable_by(f64::total_cmp);
                let lone = if roots[1] - roots[0] < roots[2] - roots[1] {
                    2
                } else {
                    0
                };
                sink.real(roots[lone]);
                sink.reals(roots[1], roots[2 - lone]);
            }
        },
        _ => quartic_monic(a, &mut sink),
    }
}

/// The factor `x² + αx + β` of the quartic `p` holding its two smallest roots, of magnitude
/// about `2^log2_magnitude` and far smaller than the other two: `(α, β)`.
///
/// The factor of the lowest three coefficients is the first estimate; Bairstow's method
/// (Newton's method on the remainder of the division) refines it on the whole polynomial,
/// in coordinates where the small roots are of order one. The refined factor keeps a double
/// root double, which the estimate alone (perturbed by the neglected large roots) does not.
fn small_quadratic_factor(p: &Poly, log2_magnitude: f64) -> (f64, f64) {
    let scale = log2_magnitude.ceil().clamp(-2000.0, 2000.0) as i32;
    // p(2^scale y) / (c₂ 2^{2 scale}): coefficients of order one for the small roots.
    let mut b = [0.0; 5];
    for (l, bl) in b.iter_mut().enumerate() {
        *bl = scaled_ratio(p.c[l], p.c[2], scale * (l as i32 - 2));
    }
    // Divisor y² − u y − v, from y² + b₁ y + b₀.
    let (mut u, mut v) = (-b[1], -b[0]);
    for _ in 0..MAX_NEWTON_STEPS {
        // Quotient and remainder (q), and their derivatives with respect to u (d).
        let q4 = b[4];
        let q3 = b[3] + u * q4;
        let q2 = b[2] + u * q3 + v * q4;
        let q1 = b[1] + u * q2 + v * q3;
        let q0 = b[0] + u * q1 + v * q2;
        let d4 = q4;
        let d3 = q3 + u * d4;
        let d2 = q2 + u * d3 + v * d4;
        let d1 = q1 + u * d2 + v * d3;
        let det = d2 * d2 - d1 * d3;
        let du = (q0 * d3 - q1 * d2) / det;
        let dv = (q1 * d1 - q0 * d2) / det;
        if !(du.is_finite() && dv.is_finite()) {
            break;
        }
        u += du;
        v += dv;
        if du.abs() <= EPS * u.abs() && dv.abs() <= EPS * v.abs() {
            break;
        }
    }
    (-ldexp(u, scale), -ldexp(v, 2 * scale))
}

/// Receives roots in scaled coordinates `y` and stores `x = 2^scale y`.
struct ScaledSink<'a> {
    estimates: &'a mut Estimates,
    scale: i32,
}

impl ScaledSink<'_> {
    fn real(&mut self, y: f64) {
        let radius = ldexp(near_real_radius(y, 0.0), self.scale);
        self.estimates.push_simple(ldexp(y, self.scale), radius);
    }

    /// Two real roots of one factor, kept together when they are close.
    fn reals(&mut self, y1: f64, y2: f64) {
        let (center, half_gap) = (0.5 * (y1 + y2), 0.5 * (y1 - y2).abs());
        if is_near_real(center, half_gap) {
            let (x1, x2) = (ldexp(y1, self.scale), ldexp(y2, self.scale));
            let radius = ldexp(near_real_radius(center, half_gap), self.scale);
            self.estimates.push_close_pair(x1, x2, radius);
        } else {
            self.real(y1);
            self.real(y2);
        }
    }

    /// A complex pair `re ± i im`: kept when it is nearly real.
    fn complex(&mut self, re: f64, im: f64) {
        if is_near_real(re, im) {
            let radius = ldexp(near_real_radius(re, im), self.scale);
            self.estimates
                .push_near_real_pair(ldexp(re, self.scale), radius);
        }
    }

    /// The roots of a quadratic in `z = y + shift`.
    fn quadratic(&mut self, roots: QuadraticRoots, shift: f64) {
        match roots {
            QuadraticRoots::Real(z1, z2) => self.reals(z1 - shift, z2 - shift),
            QuadraticRoots::Complex(re, im) => self.complex(re - shift, im),
        }
    }
}

/// Ferrari: `y⁴ + a₃y³ + a₂y² + a₁y + a₀` (`a = [a₀, a₁, a₂, a₃]`).
fn quartic_monic(a: [f64; 4], sink: &mut ScaledSink) {
    let [a0, a1, a2, a3] = a;
    // Depressed quartic z⁴ + p z² + q z + r in z = y + shift.
    let shift = a3 / 4.0;
    let s2 = shift * shift;
    let p = a2 - 6.0 * s2;
    let q = a1 - 2.0 * a2 * shift + 8.0 * s2 * shift;
    let r = a0 - a1 * shift + a2 * s2 - 3.0 * s2 * s2;
    // (z² + p/2 + m)² = (w z − q/(2w))² with w = √(2m), for m a root of the resolvent
    // m³ + p m² + (p²/4 − r) m − q²/8 = 0; the largest root is the stable choice.
    let m = resolvent_root(p, q, r);
    if m > 0.0 {
        let w = (2.0 * m).sqrt();
        let h = q / (2.0 * w);
        sink.quadratic(quadratic_monic(-w, 0.5 * p + m + h), shift);
        sink.quadratic(quadratic_monic(w, 0.5 * p + m - h), shift);
    } else {
        // q = 0 (to rounding): biquadratic, z² = u with u² + p u + r = 0.
        if let QuadraticRoots::Real(u1, u2) = quadratic_monic(p, r) {
            for u in [u1, u2] {
                if u >= 0.0 {
                    sink.reals(u.sqrt() - shift, -u.sqrt() - shift);
                } else {
                    sink.complex(-shift, (-u).sqrt());
                }
            }
        }
    }
}

/// The largest real root of Ferrari's resolvent cubic, polished.
fn resolvent_root(p: f64, q: f64, r: f64) -> f64 {
    let (c2, c1, c0) = (p, 0.25 * p * p - r, -0.125 * q * q);
    let estimate = match cubic_monic(c2, c1, c0) {
        CubicRoots::One { real, .. } => real,
        CubicRoots::Three(roots) => roots.into_iter().fold(f64::NEG_INFINITY, f64::max),
    };
    newton(estimate, |m| {
        (((m + c2) * m + c1) * m + c0, (3.0 * m + 2.0 * c2) * m + c1)
    })
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum CubicRoots {
    /// One real root and a complex pair `(Re, |Im|)`.
    One {
        real: f64,
        pair: (f64, f64),
    },
    Three([f64; 3]),
}

/// Cardano (one real root) or Viète (three): `y³ + a₂y² + a₁y + a₀`.
fn cubic_monic(a2: f64, a1: f64, a0: f64) -> CubicRoots {
    // Depressed cubic t³ + p t + q in t = y + shift.
    let shift = a2 / 3.0;
    let p = a1 - a2 * shift;
    let q = a0 - a1 * shift + 2.0 * shift * shift * shift;
    let (half_q, third_p) = (0.5 * q, p / 3.0);
    let disc = half_q * half_q + third_p * third_p * third_p;
    if disc > 0.0 {
        // The cube root is taken of the sum without cancellation.
        let big = (half_q.abs() + disc.sqrt()).cbrt();
        let u = if half_q >= 0.0 { -big } else { big };
        let v = -third_p / u;
        CubicRoots::One {
            real: u + v - shift,
            pair: (-0.5 * (u + v) - shift, 0.5 * 3f64.sqrt() * (u - v).abs()),
        }
    } else if p >= 0.0 {
        // disc ≤ 0 with p ≥ 0 forces p = q = 0: a triple root.
        CubicRoots::Three([-shift; 3])
    } else {
        // t = 2√(−p/3) cos φ with cos 3φ = 3q / (p · 2√(−p/3)).
        let amplitude = 2.0 * (-third_p).sqrt();
        let phi = (3.0 * q / (p * amplitude)).clamp(-1.0, 1.0).acos() / 3.0;
        let third_turn = 2.0 * std::f64::consts::FRAC_PI_3;
        CubicRoots::Three([
            amplitude * phi.cos() - shift,
            amplitude * (phi - third_turn).cos() - shift,
            amplitude * (phi + third_turn).cos() - shift,
        ])
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum QuadraticRoots {
    Real(f64, f64),
    /// A complex pair `(Re, |Im|)`.
    Complex(f64, f64),
}

/// `y² + b y + c`, without cancellation between `−b/2` and the square root.
fn quadratic_monic(b: f64, c: f64) -> QuadraticRoots {
    let half_b = 0.5 * b;
    let disc = half_b * half_b - c;
    if disc >= 0.0 {
        let t = -(half_b + disc.sqrt().copysign(half_b));
        if t == 0.0 {
            QuadraticRoots::Real(0.0, 0.0)
        } else {
            QuadraticRoots::Real(t, c / t)
        }
    } else {
        QuadraticRoots::Complex(-half_b, (-disc).sqrt())
    }
}

/// Damped Newton's method on `f` from `x0`, `f_and_slope(x) = (f(x), f'(x))`: the step is
/// halved until `|f|` decreases, and the iteration stops when no step decreases it (the
/// rounding floor). Damping matters between two close roots, where the full step overshoots.
fn newton(x0: f64, f_and_slope: impl Fn(f64) -> (f64, f64)) -> f64 {
    const MAX_HALVINGS: usize = 8;
    let mut x = x0;
    let (mut f, mut slope) = f_and_slope(x);
    'steps: for _ in 0..MAX_NEWTON_STEPS {
        if f == 0.0 || slope == 0.0 {
            break;
        }
        let mut step = f / slope;
        for _ in 0..=MAX_HALVINGS {
            let next = x - step;
            let (f_next, slope_next) = f_and_slope(next);
            if f_next.abs() < f.abs() {
                (x, f, slope) = (next, f_next, slope_next);
                continue 'steps;
            }
            if step.abs() <= EPS * x.abs() {
                // Already at the last bit: halving cannot help.
                break;
            }
            step *= 0.5;
        }
        break;
    }
    x
}

fn polish_root(p: &Poly, x0: f64) -> f64 {
    newton(x0, |x| p.value_and_slope(x))
}

/// The real roots of a near-real pair estimated around `center`: a double root (a root of
/// `p'` at which `p` vanishes to rounding), two close simple roots (where that extremum of
/// `p` crosses zero), or none (a complex pair). A double root may coincide with a root of
/// another estimate (a triple root); two simple roots may not: roots already in `roots`
/// belong to other estimates, and a pair that would repeat one adds nothing.
fn resolve_near_real_pair(p: &Poly, center: f64, radius: f64, roots: &mut RealRoots) {
    let x = newton(center, |x| p.slope_and_curvature(x));
    // The extremum of a pair lies between its roots; Newton on p' may also run off to
    // another extremum, or stall, which says nothing about this pair.
    if !((x - center).abs() <= radius && p.is_critical_at(x)) {
        return;
    }
    let is_new = |r: f64, roots: &RealRoots| {
        roots
            .as_slice()
            .iter()
            .all(|&known| (known - r).abs() > ZERO_RESIDUAL * EPS * r.abs())
    };
    if p.is_zero_at(x) {
        roots.push(x);
        roots.push(x);
        return;
    }
    let value = p.value_and_slope(x).0;
    let curvature = p.slope_and_curvature(x).1;
    if value * curvature < 0.0 {
        // p ≈ value + curvature (t − x)²/2 vanishes at t = x ± half_gap.
        let half_gap = (-2.0 * value / curvature).sqrt();
        let (left, right) = (x - half_gap, x + half_gap);
        for start in [left, right] {
            let r = polish_root(p, start);
            // A root on this side of the extremum, not a neighbour further away.
            if (r - start).abs() <= half_gap && p.is_zero_at(r) && is_new(r, roots) {
                roots.push(r);
            }
        }
    }
}

#[cfg(test)]
mod tests;
