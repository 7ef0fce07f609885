//! An independent reference for the exact stance: classical fixed-step RK4 in *polar*
//! coordinates (the library integrates Cartesian coordinates with adaptive DOP853), with
//! events located by bisection on the length of a single RK4 step from the last state before
//! the crossing.

use slipmap::{PolarState, SlipParams};

/// What the reference integration found.
#[derive(Debug, Clone, Copy)]
pub enum Reference {
    /// Lifted off: state, stance time (s), minimum leg length (m).
    Liftoff(PolarState, f64, f64),
    /// The body reached the ground.
    Falls,
}

type Q = [f64; 4]; // r, θ, ṙ, θ̇ in units of l0 and sqrt(l0/g)

fn rhs(kappa: f64, q: &Q) -> Q {
    let [r, th, rd, thd] = *q;
    // r̈ = r θ̇² + κ(1 − r) − cos θ;  d(r² θ̇)/dt = r sin θ  ⇒  θ̈ = (sin θ − 2 ṙ θ̇)/r.
    [
        rd,
        thd,
        r * thd * thd + kappa * (1.0 - r) - th.cos(),
        (th.sin() - 2.0 * rd * thd) / r,
    ]
}

fn rk4(kappa: f64, q: &Q, h: f64) -> Q {
    let add = |a: &Q, b: &Q, s: f64| -> Q { std::array::from_fn(|i| a[i] + s * b[i]) };
    let k1 = rhs(kappa, q);
    let k2 = rhs(kappa, &add(q, &k1, h / 2.0));
    let k3 = rhs(kappa, &add(q, &k2, h / 2.0));
    let k4 = rhs(kappa, &add(q, &k3, h));
    std::array::from_fn(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Bisects the length of one RK4 step from `q` so that `guard` changes sign at its end.
fn locate(kappa: f64, q: &Q, h: f64, guard: impl Fn(&Q) -> f64) -> (f64, Q) {
    let g0 = guard(q);
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if guard(&rk4(kappa, q, mid)).signum() == g0.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (hi, rk4(kappa, q, hi))
}

/// Integrates the stance from `touchdown` with dimensionless step `h`.
pub fn stance(params: &SlipParams, touchdown: &PolarState, h: f64) -> Reference {
    let l0 = params.leg_length();
    let tu = (l0 / params.gravity()).sqrt();
    let kappa = params.dimensionless_stiffness();
    let mut q: Q = [
        1.0,
        touchdown.angle,
        touchdown.length_rate * tu / l0,
        touchdown.angle_rate * tu,
    ];
    let mut t = 0.0;
    let mut r_min = 1.0f64;
    let ground = |q: &Q| q[0] * q[1].cos();
    for _ in 0..10_000_000 {
        let next = rk4(kappa, &q, h);
        if ground(&next) <= 0.0 {
            return Reference::Falls;
        }
        if q[2] < 0.0 && next[2] >= 0.0 {
            let (_, b) = locate(kappa, &q, h, |q| q[2]);
            r_min = r_min.min(b[0]);
        }
        if q[0] < 1.0 && next[0] >= 1.0 && t > 0.0 {
            let (dt, lo) = locate(kappa, &q, h, |q| q[0] - 1.0);
            let state = PolarState {
                length: l0,
                angle: lo[1],
                length_rate: lo[2] * l0 / tu,
                angle_rate: lo[3] / tu,
            };
            return Reference::Liftoff(state, (t + dt) * tu, r_min * l0);
        }
        q = next;
        t += h;
    }
    Reference::Falls
}
