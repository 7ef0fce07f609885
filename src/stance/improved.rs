//! PROTOTYPE (docs to follow): an improved closed-form stance map.

use super::geyer::{approximate_stance_result, GeyerTrajectory};
use super::{check_touchdown, StanceMap, StanceResult};
use crate::error::SlipError;
use crate::model::{Outcome, PolarState, SlipParams};

/// How the gravity torque integral is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TorqueRule {
    /// Paper eq. (9) with two points and the mean leg length: a constant torque.
    Trapezoid,
    /// Simpson: touchdown, bottom and liftoff torques; a quadratic torque in time.
    Simpson,
}

/// Which angular momentum the radial motion sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectoryMomentum {
    /// $p_{td} + P_c$ (the paper).
    Corrected,
    /// The time mean of $p(t)$.
    Mean,
}

/// Which angular momentum the angle integral sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleMomentum {
    /// The trajectory's constant momentum.
    Constant,
    /// The modelled $p(t)$.
    Profile,
}

/// The kernel $1/(1+\rho)^2$ of $\dot\theta = \omega/(1+\rho)^2$.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AngleRate {
    /// $1 - 2\rho$ (eq. 7).
    Linear,
    /// The exact integral.
    Exact,
}

/// The radial component of gravity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RadialGravity {
    /// $g_s = g$.
    Vertical,
    /// $g_s = g \langle\cos\theta\rangle$ (Simpson).
    MeanCos,
}

/// Linearisation of the radial force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Centrifugal {
    /// Tangent at $\rho = 0$ (Geyer).
    Touchdown,
    /// Tangent at half the previous bottom compression.
    Midpoint,
    /// Secant through $\rho = 0$ and the previous bottom.
    Secant,
}

/// Liftoff radial rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LiftoffRate {
    /// The harmonic's ($-\dot r_{td}$).
    Harmonic,
    /// From the energy.
    Energy,
}

/// Which torque estimate the liftoff momentum uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LiftoffTorque {
    /// The estimate that built the final trajectory.
    LastEstimate,
    /// A fresh estimate on the final trajectory.
    Final,
}

/// Options.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(default, rename_all = "kebab-case", deny_unknown_fields)]
pub struct ImprovedOptions {
    /// passes
    pub passes: usize,
    /// torque
    pub torque: TorqueRule,
    /// trajectory momentum
    pub trajectory_momentum: TrajectoryMomentum,
    /// angle momentum
    pub angle_momentum: AngleMomentum,
    /// angle rate
    pub angle_rate: AngleRate,
    /// radial gravity
    pub radial_gravity: RadialGravity,
    /// centrifugal
    pub centrifugal: Centrifugal,
    /// liftoff rate
    pub liftoff_rate: LiftoffRate,
    /// liftoff torque
    pub liftoff_torque: LiftoffTorque,
}

impl Default for ImprovedOptions {
    fn default() -> Self {
        ImprovedOptions {
            passes: 2,
            torque: TorqueRule::Simpson,
            trajectory_momentum: TrajectoryMomentum::Mean,
            angle_momentum: AngleMomentum::Profile,
            angle_rate: AngleRate::Exact,
            radial_gravity: RadialGravity::MeanCos,
            centrifugal: Centrifugal::Midpoint,
            liftoff_rate: LiftoffRate::Energy,
            liftoff_torque: LiftoffTorque::Final,
        }
    }
}

/// The map.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Improved {
    options: ImprovedOptions,
}

impl Improved {
    /// The map with `options`.
    pub fn new(options: ImprovedOptions) -> Result<Self, SlipError> {
        if !(1..=8).contains(&options.passes) {
            return Err(SlipError::InvalidOption {
                name: "passes",
                value: options.passes.to_string(),
                rule: "must be 1 to 8".into(),
            });
        }
        Ok(Improved { options })
    }
}

/// Torque model $\tau(s) = \tau_b + \tau_1 s + \tau_2 s^2$, $s$ from the bottom.
#[derive(Debug, Clone, Copy)]
struct Torque {
    p_td: f64,
    tau_b: f64,
    tau1: f64,
    tau2: f64,
    duration: f64,
}

impl Torque {
    fn correction(&self) -> f64 {
        let t = self.duration;
        self.tau_b * t + self.tau2 * t * t * t / 12.0
    }
    fn mean(&self) -> f64 {
        let t = self.duration;
        self.p_td + self.tau_b * t / 2.0 - self.tau1 * t * t / 12.0 + self.tau2 * t * t * t / 24.0
    }
    fn at_bottom(&self) -> f64 {
        let t = self.duration;
        self.p_td + self.tau_b * t / 2.0 - self.tau1 * t * t / 8.0 + self.tau2 * t * t * t / 24.0
    }
}

/// One pass's stance.
#[derive(Debug, Clone, Copy)]
struct Pass {
    radial: GeyerTrajectory,
    bottom_angle: f64,
    liftoff_angle: f64,
}

impl Pass {
    fn bottom_rho(&self) -> f64 {
        self.radial.a() - self.radial.b()
    }
}

fn estimate(params: &SlipParams, td: &PolarState, pass: &Pass, rule: TorqueRule) -> Torque {
    let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
    let p_td = m * l0 * l0 * td.angle_rate;
    let duration = pass.radial.stance_time();
    match rule {
        TorqueRule::Trapezoid => {
            let q_bar = pass.radial.mean_leg_length();
            let tau = m * g * q_bar * (td.angle.sin() + pass.liftoff_angle.sin()) / 2.0;
            Torque {
                p_td,
                tau_b: tau,
                tau1: 0.0,
                tau2: 0.0,
                duration,
            }
        }
        TorqueRule::Simpson => {
            let tau_td = m * g * l0 * td.angle.sin();
            let tau_b = m * g * pass.radial.bottom_length() * pass.bottom_angle.sin();
            let tau_lo = m * g * l0 * pass.liftoff_angle.sin();
            Torque {
                p_td,
                tau_b,
                tau1: (tau_lo - tau_td) / duration,
                tau2: 2.0 * (tau_lo + tau_td - 2.0 * tau_b) / (duration * duration),
                duration,
            }
        }
    }
}

/// $\int_0^y d\sigma / (c - b\cos\sigma)^2$ or its linearisation.
fn kernel(rate: AngleRate, a: f64, b: f64, y: f64) -> Option<f64> {
    match rate {
        AngleRate::Linear => Some((1.0 - 2.0 * a) * y + 2.0 * b * y.sin()),
        AngleRate::Exact => {
            let c = 1.0 + a;
            let d_sq = (c - b) * (c + b);
            if !(d_sq > 0.0) {
                return None;
            }
            let d = d_sq.sqrt();
            let (sin, cos) = y.sin_cos();
            let half_tan = sin / (1.0 + cos);
            Some(
                b / d_sq * sin / (c - b * cos)
                    + 2.0 * c / (d_sq * d) * (((c + b) / (c - b)).sqrt() * half_tan).atan(),
            )
        }
    }
}

/// $\int y^n ((1-2a) + 2b\cos y) dy$, antiderivatives for $n = 1, 2, 3$.
fn moments(a: f64, b: f64, y: f64) -> [f64; 3] {
    let (s, c) = y.sin_cos();
    let c0 = 1.0 - 2.0 * a;
    let c1 = 2.0 * b;
    [
        c0 * y * y / 2.0 + c1 * (y * s + c),
        c0 * y * y * y / 3.0 + c1 * (y * y * s + 2.0 * y * c - 2.0 * s),
        c0 * y.powi(4) / 4.0 + c1 * (y * y * y * s + 3.0 * y * y * c - 6.0 * y * s - 6.0 * c),
    ]
}

impl Improved {
    fn build_pass(
        &self,
        params: &SlipParams,
        td: &PolarState,
        torque: &Torque,
        prev: &Pass,
    ) -> Option<Pass> {
        let o = &self.options;
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let inertia = m * l0 * l0;
        let omega0_sq = params.stiffness() / m;
        let omega = match o.trajectory_momentum {
            TrajectoryMomentum::Corrected => td.angle_rate + torque.correction() / inertia,
            TrajectoryMomentum::Mean => torque.mean() / inertia,
        };
        let g_s = match o.radial_gravity {
            RadialGravity::Vertical => g,
            RadialGravity::MeanCos => {
                g * (td.angle.cos() + 4.0 * prev.bottom_angle.cos() + prev.liftoff_angle.cos())
                    / 6.0
            }
        };
        let w2 = omega * omega;
        let force = |rho: f64| w2 / (1.0 + rho).powi(3) - omega0_sq * rho - g_s / l0;
        let (k, a) = match o.centrifugal {
            Centrifugal::Touchdown => {
                let k = omega0_sq + 3.0 * w2;
                (k, (w2 - g_s / l0) / k)
            }
            Centrifugal::Midpoint => {
                let rho = prev.bottom_rho() / 2.0;
                if !(rho > -1.0) {
                    return None;
                }
                let k = omega0_sq + 3.0 * w2 / (1.0 + rho).powi(4);
                (k, rho + force(rho) / k)
            }
            Centrifugal::Secant => {
                let rho = prev.bottom_rho();
                if !(rho > -1.0 && rho < 0.0) {
                    return None;
                }
                let k = (force(rho) - force(0.0)) / (-rho);
                (k, force(0.0) / k)
            }
        };
        if !(k > 0.0) {
            return None;
        }
        let wh = k.sqrt();
        let radial = GeyerTrajectory::with_radial_motion(params, td, omega, wh, a)?;
        let (a, b) = (radial.a(), radial.b());
        let y_td = wh * radial.stance_time() / 2.0;
        let j = |y: f64| kernel(o.angle_rate, a, b, y);
        let j_td = j(y_td)?;
        let angle_at = |y: f64| -> Option<f64> {
            let base = j(y)? + j_td;
            Some(match o.angle_momentum {
                AngleMomentum::Constant => td.angle + omega / wh * base,
                AngleMomentum::Profile => {
                    let p0 = torque.at_bottom();
                    let alpha = [
                        torque.tau_b / wh,
                        torque.tau1 / (2.0 * wh * wh),
                        torque.tau2 / (3.0 * wh * wh * wh),
                    ];
                    let hi = moments(a, b, y);
                    let lo = moments(a, b, -y_td);
                    let extra: f64 = (0..3).map(|i| alpha[i] * (hi[i] - lo[i])).sum();
                    td.angle + (p0 * base + extra) / (inertia * wh)
                }
            })
        };
        Some(Pass {
            radial,
            bottom_angle: angle_at(0.0)?,
            liftoff_angle: angle_at(y_td)?,
        })
    }

    fn predict(&self, params: &SlipParams, td: &PolarState) -> Option<StanceResult> {
        let o = &self.options;
        let geyer = GeyerTrajectory::with_angular_rate(params, td, td.angle_rate)?;
        let mut pass = Pass {
            radial: geyer,
            bottom_angle: geyer.leg_angle_at(geyer.bottom_time()),
            liftoff_angle: geyer.liftoff().angle,
        };
        let mut torque = estimate(params, td, &pass, o.torque);
        for i in 0..o.passes {
            if i > 0 {
                torque = estimate(params, td, &pass, o.torque);
            }
            pass = self.build_pass(params, td, &torque, &pass)?;
        }
        if o.liftoff_torque == LiftoffTorque::Final {
            torque = estimate(params, td, &pass, o.torque);
        }
        let (m, l0, g) = (params.mass(), params.leg_length(), params.gravity());
        let inertia = m * l0 * l0;
        let angle_rate = td.angle_rate + torque.correction() / inertia;
        let length_rate = match o.liftoff_rate {
            LiftoffRate::Harmonic => pass.radial.liftoff().length_rate,
            LiftoffRate::Energy => {
                let sq = td.length_rate * td.length_rate
                    + l0 * l0 * (td.angle_rate * td.angle_rate - angle_rate * angle_rate)
                    + 2.0 * g * l0 * (td.angle.cos() - pass.liftoff_angle.cos());
                if !(sq >= 0.0) {
                    return Some(StanceResult::without_liftoff(Outcome::NoSolution));
                }
                sq.sqrt()
            }
        };
        let liftoff = PolarState {
            length: l0,
            angle: pass.liftoff_angle,
            length_rate,
            angle_rate,
        };
        Some(approximate_stance_result(
            l0,
            liftoff,
            pass.radial.bottom_length(),
            Some(pass.bottom_angle),
            pass.radial.stance_time(),
        ))
    }
}

impl StanceMap for Improved {
    fn name(&self) -> &str {
        "improved"
    }

    fn reference(&self) -> &str {
        "slipmap"
    }

    fn liftoff(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<StanceResult, SlipError> {
        check_touchdown(params, touchdown)?;
        Ok(self
            .predict(params, touchdown)
            .unwrap_or(StanceResult::without_liftoff(Outcome::NoSolution)))
    }
}
