//! The DOP853 stepper: one accepted adaptive step at a time, with the dense output of the last
//! step built on demand.

use super::lanes::Arithmetic;
use super::tableau::{A, BHH, C, D, E5, STAGES, STAGES_EXTENDED};
use super::OdeError;
use super::{OdeSystem, Options};

/// Step-size controller constants of `dop853.f`: safety factor and the bounds on the ratio
/// of successive step sizes (`1/6 ≤ h_new/h ≤ 1/0.333`).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 1.0 / 6.0;
const FAC_MAX: f64 = 1.0 / 0.333;

/// An adaptive Dormand–Prince 8(5,3) integrator for `y' = f(t, y)` with `N` components,
/// integrating forward in time. All state is on the stack; no step allocates.
pub struct Dop853<'a, S, const N: usize> {
    system: &'a S,
    options: Options,
    t: f64,
    y: [f64; N],
    /// Derivative at `(t, y)` (first stage of the next step).
    f: [f64; N],
    /// Proposed size of the next step.
    h: f64,
    t_old: f64,
    y_old: [f64; N],
    /// Stage derivatives of the last accepted step; stages 12.. are valid when `extended`.
    k: [[f64; N]; STAGES_EXTENDED],
    extended: bool,
    facold: f64,
    rejected: bool,
    steps: usize,
    rejected_steps: usize,
    evaluations: usize,
}

/// The 7th-order continuous extension of one accepted step, valid on `[t_old, t_old + h]`.
#[derive(Debug, Clone, Copy)]
pub struct DenseOutput<const N: usize, T = f64> {
    t_old: T,
    h: T,
    y_old: [T; N],
    coefficients: [[T; N]; 7],
}

impl<const N: usize> DenseOutput<N> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 {
        self.t_old
    }

    /// End of the step.
    pub fn t_end(&self) -> f64 {
        self.t_old + self.h
    }

    /// The interpolated state at `t` (exact at both ends of the step).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        let x = (t - self.t_old) / self.h;
        let x1 = 1.0 - x;
        let r = &self.coefficients;
        let mut y = [0.0; N];
        for i in 0..N {
            // Hairer's contd8 in nested form: y_old + x(r0 + x1(r1 + x(r2 + x1(r3 + …)))).
            let mut acc = r[6][i];
            acc = r[5][i] + acc * x;
            acc = r[4][i] + acc * x1;
            acc = r[3][i] + acc * x;
            acc = r[2][i] + acc * x1;
            acc = r[1][i] + acc * x;
            acc = r[0][i] + acc * x1;
            y[i] = self.y_old[i] + acc * x;
        }
        y
    }
}

/// Stage derivatives of one step: stages 0–11 of the step proper, 12 at the new point, 13–15
/// for the dense output.
pub(super) type Stages<T, const N: usize> = [[T; N]; STAGES_EXTENDED];

/// The first `S` weights of a row of the tableau, as an array whose length the compiler knows.
const fn row<const S: usize>(row: &[f64; STAGES_EXTENDED]) -> [f64; S] {
    let mut out = [0.0; S];
    let mut j = 0;
    while j < S {
        out[j] = row[j];
        j += 1;
    }
    out
}

/// `Σ_j w_j k_j[i]`. Inlined with a constant row of the tableau, the loop unrolls and the
/// terms of zero weight vanish: leaving out `0 · k_j` (`±0`) does not change a sum of finite
/// terms that starts at `+0`.
#[inline(always)]
fn weighted_sum<T: Arithmetic, const N: usize, const S: usize>(
    weights: &[f64; S],
    k: &Stages<T, N>,
    i: usize,
) -> T {
    let mut sum = T::splat(0.0);
    for j in 0..S {
        if weights[j] != 0.0 {
            sum = sum + T::splat(weights[j]) * k[j][i];
        }
    }
    sum
}

/// `y + h Σ_j w_j k_j` over the weights of one row of the tableau (the stage sums).
#[inline(always)]
fn axpy_stages<T: Arithmetic, const N: usize, const S: usize>(
    y: &[T; N],
    h: T,
    weights: &[f64; S],
    k: &Stages<T, N>,
) -> [T; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] = out[i] + h * weighted_sum(weights, k, i);
    }
    out
}

/// Stage `$s` (its weights on stages `0..$s`) from `(t, y)`, one evaluation.
macro_rules! stage {
    ($system:expr, $t:expr, $y:expr, $h:expr, $k:expr, $($s:literal)*) => {$(
        let ys = axpy_stages($y, $h, &const { row::<$s>(&A[$s]) }, $k);
        $k[$s] = $system.derivative($t + T::splat(C[$s]) * $h, &ys);
    )*};
}

/// The 8th-order solution at the end of a step: `y + h Σ_j b_j k_j`, with the weighted sums
/// `Σ_j b_j k_j` kept for the error estimate ([`error_sums`]), which starts from them.
pub(super) struct StepEnd<T, const N: usize> {
    pub(super) y: [T; N],
    slopes: [T; N],
}

/// Stages 1–11 of a step of size `h` from `(t, y)` (stage 0, the derivative at `(t, y)`, is
/// already in `k[0]`); returns the 8th-order solution at `t + h`. Eleven evaluations.
#[inline(always)]
pub(super) fn step_stages<T: Arithmetic, S: OdeSystem<N, T> + ?Sized, const N: usize>(
    system: &S,
    t: T,
    y: &[T; N],
    h: T,
    k: &mut Stages<T, N>,
) -> StepEnd<T, N> {
    stage!(system, t, y, h, k, 1 2 3 4 5 6 7 8 9 10 11);
    let b = const { row::<STAGES>(&A[STAGES]) };
    // A loop: the compiler may leave a closure out of line, compiled without the caller's
    // target features.
    let mut slopes = [T::splat(0.0); N];
    let mut y_new = *y;
    for i in 0..N {
        slopes[i] = weighted_sum(&b, k, i);
        y_new[i] = y_new[i] + h * slopes[i];
    }
    StepEnd { y: y_new, slopes }
}

/// Stages 13–15 of the step of size `h` from `(t_old, y_old)`, for its dense output. Three
/// evaluations.
#[inline(always)]
pub(super) fn extended_stages<T: Arithmetic, S: OdeSystem<N, T> + ?Sized, const N: usize>(
    system: &S,
    t_old: T,
    y_old: &[T; N],
    h: T,
    k: &mut Stages<T, N>,
) {
    stage!(system, t_old, y_old, h, k, 13 14 15);
}

/// The sums of squares of the scaled 5th- and 3rd-order error estimates of a step from `y` to
/// `end` (`dop853.f`), before [`error_norm`] combines them.
#[inline(always)]
pub(super) fn error_sums<T: Arithmetic, const N: usize>(
    options: &Options,
    y: &[T; N],
    end: &StepEnd<T, N>,
    k: &Stages<T, N>,
) -> (T, T) {
    let atol = T::splat(options.absolute_tolerance);
    let rtol = T::splat(options.relative_tolerance);
    let (mut err5, mut err3) = (T::splat(0.0), T::splat(0.0));
    for i in 0..N {
        let sk = atol + rtol * y[i].abs().max(end.y[i].abs());
        let e5 = weighted_sum(&E5, k, i);
        let mut e3 = end.slopes[i];
        for (j, bhh) in BHH {
            e3 = e3 - T::splat(bhh) * k[j][i];
        }
        let (q5, q3) = (e5 / sk, e3 / sk);
        err5 = err5 + q5 * q5;
        err3 = err3 + q3 * q3;
    }
    (err5, err3)
}

/// The error norm of the 8(5,3) pair in `dop853.f` from [`error_sums`], scaled so that `≤ 1`
/// is acceptable.
#[inline(always)]
pub(super) fn error_norm<T: Arithmetic>(n: usize, h: T, err5: T, err3: T) -> T {
    let one = T::splat(1.0);
    let deno = (err5 + T::splat(0.01) * err3).value_where_at_most(T::splat(0.0), one);
    h.abs() * err5 * (one / (T::splat(n as f64) * deno)).sqrt()
}

/// The coefficients of the dense output of the step of size `h` from `y_old` to `y` (Hairer's
/// `contd8`), from all sixteen stages.
#[inline(always)]
pub(super) fn dense_output<T: Arithmetic, const N: usize>(
    t_old: T,
    h: T,
    y_old: &[T; N],
    y: &[T; N],
    k: &Stages<T, N>,
) -> DenseOutput<N, T> {
    let mut r = [[T::splat(0.0); N]; 7];
    for i in 0..N {
        let dy = y[i] - y_old[i];
        let f_old = k[0][i];
        let f_new = k[STAGES][i];
        r[0][i] = dy;
        r[1][i] = h * f_old - dy;
        r[2][i] = T::splat(2.0) * dy - h * (f_new + f_old);
        for (row, d) in D.iter().enumerate() {
            r[3 + row][i] = h * weighted_sum(d, k, i);
        }
    }
    DenseOutput {
        t_old,
        h,
        y_old: *y_old,
        coefficients: r,
    }
}

/// Whether every component of `a` and `b` is finite (no early exit: the check is cheaper
/// than a branch per component).
#[inline(always)]
fn all_finite<const N: usize>(a: &[f64; N], b: &[f64; N]) -> bool {
    a.iter().zip(b).fold(true, |finite, (a, b)| {
        finite & a.is_finite() & b.is_finite()
    })
}

/// The size of the next attempt from `t` towards `t_bound` with proposed size `h`, and the
/// distance left; errors when `steps` reached the limit or the step size underflows.
#[inline]
pub(super) fn attempt_size(
    options: &Options,
    steps: usize,
    t: f64,
    h: f64,
    t_bound: f64,
) -> Result<(f64, f64), OdeError> {
    if steps >= options.max_steps {
        return Err(OdeError::StepLimit {
            max_steps: options.max_steps,
            t,
        });
    }
    let remaining = t_bound - t;
    let mut h = h.min(options.max_step);
    // Stretch a step that would leave a sliver before t_bound.
    if 1.01 * h >= remaining {
        h = remaining;
    }
    if !(h > 10.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE)) {
        return Err(OdeError::StepSizeUnderflow { t, step: h });
    }
    Ok((h, remaining))
}

/// The step-size controller's verdict on an attempt.
pub(super) enum Verdict {
    /// Accepted; the next step's proposed size and `facold`.
    Accept { h_new: f64, facold: f64 },
    /// Rejected; the size to try again with.
    Reject { h_new: f64 },
}

/// The controller of `dop853.f` on an attempt of size `h` with error norm `err`;
/// `after_rejection` when the previous attempt was rejected.
#[inline]
pub(super) fn verdict(err: f64, h: f64, after_rejection: bool) -> Verdict {
    let fac11 = err.powf(0.125);
    if err.is_finite() && err <= 1.0 {
        let fac = FAC_MIN.max(FAC_MAX.min(fac11 / SAFETY));
        let mut h_new = h / fac;
        if after_rejection {
            h_new = h_new.min(h);
        }
        Verdict::Accept {
            h_new,
            facold: err.max(1e-4),
        }
    } else {
        Verdict::Reject {
            h_new: if err.is_finite() {
                h / FAC_MAX.min(fac11 / SAFETY)
            } else {
                0.1 * h
            },
        }
    }
}

/// The start of an integration at `(t0, y0)`: the derivative there, the first step size
/// (`options.initial_step` or Hairer's automatic estimate, `hinit` in `dop853.f`) and the
/// evaluations they took.
#[inline]
pub(super) fn first_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: &[f64; N],
    options: &Options,
) -> Result<([f64; N], f64, usize), OdeError> {
    if !t0.is_finite() {
        return Err(OdeError::invalid("t0", t0, "must be a finite number"));
    }
    if let Some(bad) = y0.iter().find(|v| !v.is_finite()) {
        return Err(OdeError::invalid("initial_state", *bad, "must be finite"));
    }
    let f0 = system.derivative(t0, y0);
    Ok(match options.initial_step {
        Some(h) => (f0, h.min(options.max_step), 1),
        None => (f0, initial_step(system, t0, y0, &f0, options), 2),
    })
}

/// Hairer's estimate of the first step size (`hinit` in `dop853.f`); one evaluation.
fn initial_step<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    options: &Options,
) -> f64 {
    let scale = |a: f64| options.absolute_tolerance + options.relative_tolerance * a.abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        let sk = scale(y0[i]);
        dnf += (f0[i] / sk).powi(2);
        dny += (y0[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * (dny / dnf).sqrt()
    };
    h = h.min(options.max_step);
    let mut y1 = *y0;
    for i in 0..N {
        y1[i] += h * f0[i];
    }
    let f1 = system.derivative(t0 + h, &y1);
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / scale(y0[i])).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 8.0)
    };
    (100.0 * h).min(h1).min(options.max_step)
}

impl<'a, S: OdeSystem<N>, const N: usize> Dop853<'a, S, N> {
    /// Starts at `(t0, y0)`. The first step size is `options.initial_step` or Hairer's
    /// automatic estimate (`hinit` in `dop853.f`).
    pub fn new(system: &'a S, t0: f64, y0: [f64; N], options: Options) -> Result<Self, OdeError> {
        let (f, h, evaluations) = first_step(system, t0, &y0, &options)?;
        Ok(Dop853 {
            system,
            options,
            t: t0,
            y: y0,
            f,
            h,
            t_old: t0,
            y_old: y0,
            k: [[0.0; N]; STAGES_EXTENDED],
            extended: false,
            facold: 1e-4,
            rejected: false,
            steps: 0,
            rejected_steps: 0,
            evaluations,
        })
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Start time of the last accepted step.
    pub fn t_previous(&self) -> f64 {
        self.t_old
    }

    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// Accepted steps so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Rejected step attempts so far (all of them; `dop853.f`'s `NREJCT` leaves out those
    /// before the first accepted step).
    pub fn rejected_steps(&self) -> usize {
        self.rejected_steps
    }

    /// Evaluations of the right-hand side so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    fn eval(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.evaluations += 1;
        self.system.derivative(t, y)
    }

    /// Takes one accepted step, not past `t_bound` (which must lie ahead of the current time).
    ///
    /// Errors when the step limit is reached, the step size underflows, or the state stops
    /// being finite.
    ///
    /// Always inlined, like [`super::integrate`], so that a caller compiled for wider vector
    /// registers (`#[target_feature]`) gets the stage sums compiled for them.
    #[inline(always)]
    pub fn step(&mut self, t_bound: f64) -> Result<(), OdeError> {
        loop {
            let (h, remaining) = attempt_size(&self.options, self.steps, self.t, self.h, t_bound)?;
            self.k[0] = self.f;
            let end = step_stages(self.system, self.t, &self.y, h, &mut self.k);
            let y_new = end.y;
            self.evaluations += STAGES - 1;
            let (err5, err3) = error_sums(&self.options, &self.y, &end, &self.k);
            match verdict(error_norm(N, h, err5, err3), h, self.rejected) {
                Verdict::Accept { h_new, facold } => {
                    let f_new = self.eval(self.t + h, &y_new);
                    self.k[STAGES] = f_new;
                    self.facold = facold;
                    self.rejected = false;
                    self.t_old = self.t;
                    self.y_old = self.y;
                    self.t = if h == remaining { t_bound } else { self.t + h };
                    self.y = y_new;
                    self.f = f_new;
                    self.h = h_new;
                    self.extended = false;
                    self.steps += 1;
                    if !all_finite(&self.f, &self.y) {
                        return Err(OdeError::NonFinite { t: self.t });
                    }
                    return Ok(());
                }
                Verdict::Reject { h_new } => {
                    self.rejected = true;
                    self.rejected_steps += 1;
                    self.h = h_new;
                }
            }
        }
    }

    /// The dense output of the last accepted step (three extra evaluations the first time it
    /// is asked for after a step).
    pub fn dense_output(&mut self) -> DenseOutput<N> {
        let h = self.t - self.t_old;
        if !self.extended {
            extended_stages(self.system, self.t_old, &self.y_old, h, &mut self.k);
            self.evaluations += STAGES_EXTENDED - STAGES - 1;
            self.extended = true;
        }
        dense_output(self.t_old, h, &self.y_old, &self.y, &self.k)
    }
}
