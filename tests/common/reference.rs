//! An independent reference for the exact stance: classical fixed-step RK4 in *polar*
//! coordinates (the library integrates Cartesian coordinates with adaptive DOP853), with
//! events located by bisection on the length of a single RK4 step from the last state before
//! the crossing. It models the leg's damping, the energy input (the stiffness switch at the
//! first bottom) and both liftoff rules, and integrates the energy the damper dissipates,
//! `∫ c ṙ² dt`, along as a fifth component.

use slipmap::{LiftoffRule, PolarState, SlipParams};

/// What the reference integration found.
#[derive(Debug, Clone, Copy)]
pub enum Reference {
    /// Lifted off: state, stance time (s), minimum leg length (m).
    Liftoff(PolarState, f64, f64),
    /// The body reached the ground.
    Falls,
}

/// Everything [`stance_losses`] reports.
#[derive(Debug, Clone, Copy)]
pub struct Losses {
    /// The stance.
    pub reference: Reference,
    /// Energy dissipated by the damper until the stance ended, `∫ c ṙ² dt` (J).
    pub dissipated: f64,
}

type Q = [f64; 5]; // r, θ, ṙ, θ̇ in units of l0 and sqrt(l0/g); dissipated energy over m g l0

/// Scaled stiffness κ = k l0/(m g) and damping β = c sqrt(l0/g)/m.
#[derive(Clone, Copy)]
struct Leg {
    kappa: f64,
    beta: f64,
}

impl Leg {
    fn force(&self, q: &Q) -> f64 {
        self.kappa * (1.0 - q[0]) - self.beta * q[2]
    }
}

fn rhs(leg: Leg, q: &Q) -> Q {
    let [r, th, rd, thd, _] = *q;
    // r̈ = r θ̇² + κ(1 − r) − β ṙ − cos θ;  d(r² θ̇)/dt = r sin θ  ⇒  θ̈ = (sin θ − 2 ṙ θ̇)/r.
    [
        rd,
        thd,
        r * thd * thd + leg.force(q) - th.cos(),
        (th.sin() - 2.0 * rd * thd) / r,
        leg.beta * rd * rd,
    ]
}

fn rk4(leg: Leg, q: &Q, h: f64) -> Q {
    let add = |a: &Q, b: &Q, s: f64| -> Q { std::array::from_fn(|i| a[i] + s * b[i]) };
    let k1 = rhs(leg, q);
    let k2 = rhs(leg, &add(q, &k1, h / 2.0));
    let k3 = rhs(leg, &add(q, &k2, h / 2.0));
    let k4 = rhs(leg, &add(q, &k3, h));
    std::array::from_fn(|i| q[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Bisects the length of one RK4 step from `q` so that `guard` changes sign at its end.
fn locate(leg: Leg, q: &Q, h: f64, guard: impl Fn(&Q) -> f64) -> (f64, Q) {
    let g0 = guard(q);
    let (mut lo, mut hi) = (0.0, h);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if guard(&rk4(leg, q, mid)).signum() == g0.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (hi, rk4(leg, q, hi))
}

/// Integrates the stance from `touchdown` with dimensionless step `h`.
pub fn stance(params: &SlipParams, touchdown: &PolarState, h: f64) -> Reference {
    stance_losses(params, touchdown, h).reference
}

/// [`stance`] with the energy the damper dissipates.
pub fn stance_losses(params: &SlipParams, touchdown: &PolarState, h: f64) -> Losses {
    let l0 = params.leg_length();
    let tu = (l0 / params.gravity()).sqrt();
    let energy_unit = params.mass() * params.gravity() * l0;
    let mut leg = Leg {
        kappa: params.dimensionless_stiffness(),
        beta: params.damping() * tu / params.mass(),
    };
    let zero_force = params.liftoff() == LiftoffRule::ZeroForce && leg.beta > 0.0;
    let mut input = params.energy_input() / energy_unit;
    let mut q: Q = [
        1.0,
        touchdown.angle,
        touchdown.length_rate * tu / l0,
        touchdown.angle_rate * tu,
        0.0,
    ];
    let mut t = 0.0;
    let mut r_min = 1.0f64;
    let ground = |q: &Q| q[0] * q[1].cos();
    let falls = |q: &Q| Losses {
        reference: Reference::Falls,
        dissipated: q[4] * energy_unit,
    };
    for _ in 0..10_000_000 {
        let mut next = rk4(leg, &q, h);
        if ground(&next) <= 0.0 {
            return falls(&next);
        }
        if q[2] < 0.0 && next[2] >= 0.0 {
            let (dt, b) = locate(leg, &q, h, |q| q[2]);
            r_min = r_min.min(b[0]);
            if input != 0.0 {
                // The stiffness switch: continue from the located bottom with k_d.
                leg.kappa += 2.0 * input / (1.0 - b[0]).powi(2);
                input = 0.0;
                (q, t) = (b, t + dt);
                continue;
            }
        }
        let guard = move |q: &Q| if zero_force { leg.force(q) } else { q[0] - 1.0 };
        let crossed = if zero_force {
            guard(&q) > 0.0 && guard(&next) <= 0.0
        } else {
            guard(&q) < 0.0 && guard(&next) >= 0.0 && t > 0.0
        };
        if crossed {
            let (dt, lo) = locate(leg, &q, h, guard);
            next = lo;
            let state = PolarState {
                length: if zero_force { next[0] * l0 } else { l0 },
                angle: next[1],
                length_rate: next[2] * l0 / tu,
                angle_rate: next[3] / tu,
            };
            return Losses {
                reference: Reference::Liftoff(state, (t + dt) * tu, r_min * l0),
                dissipated: next[4] * energy_unit,
            };
        }
        q = next;
        t += h;
    }
    falls(&q)
}
