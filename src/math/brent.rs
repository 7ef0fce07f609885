//! Brent's root finder (R. P. Brent, *Algorithms for Minimization without Derivatives*,
//! Prentice-Hall 1973, ch. 4; the `zeroin` algorithm): inverse quadratic interpolation and
//! secant steps safeguarded by bisection, so it never leaves the bracket and converges at
//! least as fast as bisection.

use super::MathError;

/// Finds a root of `f` in `[a, b]` given `fa = f(a)` and `fb = f(b)` of opposite signs (or one
/// of them zero), to within `tolerance + 4 ε |x|` in `x`.
///
/// Returns an error when the values do not bracket a root or are not finite.
/// At most `max_iterations` evaluations of `f` are made; the best estimate so far is
/// returned when they run out (bisection alone needs about 60 to resolve a double).
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: (f64, f64),
    b: (f64, f64),
    tolerance: f64,
    max_iterations: usize,
) -> Result<f64, MathError> {
    let mut search = Brent::new(a, b, tolerance, max_iterations)?;
    loop {
        match search.next_point() {
            BrentStep::Evaluate(x) => search.feed(f(x))?,
            BrentStep::Root(x) => return Ok(x),
        }
    }
}

/// What [`Brent`] needs next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BrentStep {
    /// The function's value at this point, given to [`Brent::feed`].
    Evaluate(f64),
    /// The root found.
    Root(f64),
}

/// [`brent`] as a resumable search, for callers that evaluate the functions of several
/// searches together: ask [`Brent::next_point`] where to evaluate, give the value to
/// [`Brent::feed`], until it gives the root. The same points and root as [`brent`].
#[derive(Debug, Clone)]
pub struct Brent {
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    c: f64,
    fc: f64,
    d: f64,
    e: f64,
    tolerance: f64,
    evaluations_left: usize,
    root: Option<f64>,
}

impl Brent {
    /// The search on `[a, b]` (see [`brent`]); errors as [`brent`] does on a bad bracket.
    pub fn new(
        (a, fa): (f64, f64),
        (b, fb): (f64, f64),
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<Self, MathError> {
        if !(fa.is_finite() && fb.is_finite() && a.is_finite() && b.is_finite()) {
            return Err(bracket_error(
                "bracket",
                if fa.is_finite() { fb } else { fa },
                "root bracket values must be finite",
            ));
        }
        let root = if fa == 0.0 {
            Some(a)
        } else if fb == 0.0 {
            Some(b)
        } else if fa.signum() == fb.signum() {
            return Err(bracket_error(
                "bracket",
                fb,
                format!("f(a) = {fa} and f(b) = {fb} must have opposite signs"),
            ));
        } else {
            None
        };
        Ok(Self {
            a,
            fa,
            b,
            fb,
            c: a,
            fc: fa,
            d: b - a,
            e: b - a,
            tolerance,
            evaluations_left: max_iterations,
            root,
        })
    }

    /// The next point to evaluate, or the root.
    pub fn next_point(&mut self) -> BrentStep {
        if let Some(root) = self.root {
            return BrentStep::Root(root);
        }
        if self.evaluations_left == 0 {
            return BrentStep::Root(self.b);
        }
        // The textbook's variables, written back with the next point.
        let Self {
            mut a,
            mut fa,
            mut b,
            mut fb,
            mut c,
            mut fc,
            mut d,
            mut e,
            tolerance,
            ..
        } = *self;
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tolerance;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            // The search is over: the bracket is not needed again.
            self.root = Some(b);
            return BrentStep::Root(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                // Secant step.
                (2.0 * xm * s, 1.0 - s)
            } else {
                // Inverse quadratic interpolation.
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < 3.0 * xm * q - (tol1 * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        (self.a, self.fa, self.b, self.fb) = (a, fa, b, fb);
        (self.c, self.fc, self.d, self.e) = (c, fc, d, e);
        BrentStep::Evaluate(b)
    }

    /// The function's value at the point [`Brent::next_point`] asked for; errors when it is not
    /// finite.
    pub fn feed(&mut self, value: f64) -> Result<(), MathError> {
        self.fb = value;
        self.evaluations_left -= 1;
        if !value.is_finite() {
            return Err(bracket_error(
                "root_function",
                value,
                format!("must be finite inside the bracket (at x = {})", self.b),
            ));
        }
        Ok(())
    }
}

fn bracket_error(name: &'static str, value: f64, rule: impl Into<String>) -> MathError {
    MathError::InvalidBracket {
        name,
        value,
        rule: rule.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, usize) {
        let mut n = 0;
        let x = brent(
            |x| {
                n += 1;
                f(x)
            },
            (a, f(a)),
            (b, f(b)),
            0.0,
            200,
        )
        .unwrap();
        (x, n)
    }

    #[test]
    fn finds_known_roots_to_machine_precision() {
        let (x, n) = solve(|x| x * x - 2.0, 0.0, 2.0);
        assert!((x - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON, "{x}");
        assert!(n < 15, "{n} evaluations");
        let (x, _) = solve(|x| x.cos() - x, 0.0, 1.0);
        // Dottie number, the fixed point of cos (OEIS A003957).
        assert!((x - 0.739_085_133_215_160_6).abs() < 1e-15, "{x}");
        // A root at an endpoint, and a flat, badly scaled function.
        assert_eq!(solve(|x| x - 1.0, 1.0, 3.0).0, 1.0);
        let (x, n) = solve(|x| (x - 0.3).powi(9), -1.0, 2.0);
        assert!((x - 0.3).abs() < 1e-3, "{x}");
        assert!(n <= 200);
    }

    #[test]
    fn rejects_a_non_bracket() {
        let e = brent(|x| x * x + 1.0, (-1.0, 2.0), (1.0, 2.0), 0.0, 100).unwrap_err();
        assert!(e.to_string().contains("opposite signs"), "{e}");
    }
}
