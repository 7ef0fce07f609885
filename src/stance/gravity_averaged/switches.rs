//! The research switches of the gravity-averaged map: each step of its derivation can be
//! switched back to the paper's choice, which is how `docs/improved-variants.toml` measures
//! them (an ablation study).

use super::GravityAveraged;
use crate::names::named_enum;

named_enum! {
    /// How the gravity torque integral is estimated (step i).
    pub enum TorqueRule as "torque" {
        /// The paper's eq. (9) with two points and the mean leg length: a constant torque.
        Trapezoid => "trapezoid",
        /// Simpson's rule on touchdown, bottom and liftoff: a quadratic torque in time.
        Simpson => "simpson",
    }
}

named_enum! {
    /// The angular momentum of the radial motion (step iii).
    pub enum TrajectoryMomentum as "trajectory_momentum" {
        /// $p_{td} + P_c$, the final value, as the paper.
        Corrected => "corrected",
        /// The stance mean $\bar p$.
        Mean => "mean",
    }
}

named_enum! {
    /// The angular momentum of the angle integral (step iv).
    pub enum AngleMomentum as "angle_momentum" {
        /// A constant momentum, that of the radial motion (step iii) from the pass's torque
        /// estimate.
        Constant => "constant",
        /// The modelled $p(t)$.
        Profile => "profile",
    }
}

named_enum! {
    /// The kernel $1/(1+\rho)^2$ of $\dot\theta = p/(I(1+\rho)^2)$ (step iv).
    pub enum AngleRate as "angle_rate" {
        /// Eq. (7)'s $1 - 2\rho$.
        Linear => "linear",
        /// The closed-form integral $J$.
        Exact => "exact",
    }
}

named_enum! {
    /// The radial component of gravity (step ii).
    pub enum RadialGravity as "radial_gravity" {
        /// $g_s = g$ (Geyer).
        Vertical => "vertical",
        /// $g_s = g \langle\cos\theta\rangle$.
        MeanCos => "mean-cos",
    }
}

named_enum! {
    /// Where the radial force is linearised (step iii).
    pub enum RadialLinearisation as "radial_linearisation" {
        /// Tangent at $\rho = 0$ (eq. 3).
        Touchdown => "touchdown",
        /// Tangent at half the previous pass's bottom compression.
        Midpoint => "midpoint",
        /// Secant through $\rho = 0$ and the previous pass's bottom.
        Secant => "secant",
        /// Tangent at the previous pass's mean compression $\bar\rho$.
        Mean => "mean",
    }
}

named_enum! {
    /// The liftoff radial rate.
    pub enum LiftoffRate as "liftoff_rate" {
        /// The harmonic's, $-\dot r_{td}$ (eq. 3).
        Harmonic => "harmonic",
        /// From the conserved energy.
        Energy => "energy",
    }
}

/// The options of [`GravityAveraged`]: each step of the derivation can be switched back to
/// the paper's choice, which is how `docs/improved-variants.toml` measures them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(default, rename_all = "kebab-case", deny_unknown_fields)]
pub struct GravityAveragedOptions {
    /// Full correction passes after Geyer's (1 to [`GravityAveraged::MAX_PASSES`]; default 1).
    pub passes: usize,
    /// Momentum passes after the last full one (0 to [`GravityAveraged::MAX_PASSES`];
    /// default 1): each re-estimates the torque on the previous pass's angles and updates the
    /// momentum and the angle on the same radial motion.
    pub momentum_passes: usize,
    /// Torque quadrature (default `simpson`).
    pub torque: TorqueRule,
    /// Momentum of the radial motion (default `mean`).
    pub trajectory_momentum: TrajectoryMomentum,
    /// Momentum of the angle integral (default `profile`).
    pub angle_momentum: AngleMomentum,
    /// Kernel of the angle integral (default `exact`).
    pub angle_rate: AngleRate,
    /// Radial gravity (default `mean-cos`).
    pub radial_gravity: RadialGravity,
    /// Linearisation point of the radial force (default `mean`).
    pub radial_linearisation: RadialLinearisation,
    /// Liftoff radial rate (default `energy`).
    pub liftoff_rate: LiftoffRate,
}

impl Default for GravityAveragedOptions {
    fn default() -> Self {
        GravityAveragedOptions {
            passes: GravityAveraged::DEFAULT_PASSES,
            momentum_passes: GravityAveraged::DEFAULT_MOMENTUM_PASSES,
            torque: TorqueRule::Simpson,
            trajectory_momentum: TrajectoryMomentum::Mean,
            angle_momentum: AngleMomentum::Profile,
            angle_rate: AngleRate::Exact,
            radial_gravity: RadialGravity::MeanCos,
            radial_linearisation: RadialLinearisation::Mean,
            liftoff_rate: LiftoffRate::Energy,
        }
    }
}

impl GravityAveragedOptions {
    /// Every step switched to the paper's choice: the gravity-corrected map (SPEC §3.2).
    pub fn paper() -> Self {
        GravityAveragedOptions {
            passes: 1,
            momentum_passes: 0,
            torque: TorqueRule::Trapezoid,
            trajectory_momentum: TrajectoryMomentum::Corrected,
            angle_momentum: AngleMomentum::Constant,
            angle_rate: AngleRate::Linear,
            radial_gravity: RadialGravity::Vertical,
            radial_linearisation: RadialLinearisation::Touchdown,
            liftoff_rate: LiftoffRate::Harmonic,
        }
    }
}
