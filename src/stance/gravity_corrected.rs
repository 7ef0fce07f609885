//! The gravity-corrected approximate stance map of Arslan, Saranlı and Morgül (SPEC §3.2;
//! paper Sec. III), built on the map of Geyer et al. ([`super::geyer`]).
//!
//! **Reference.** Ö. Arslan, U. Saranlı, Ö. Morgül, "An approximate stance map of the spring
//! mass hopper with gravity correction for nonsymmetric locomotions", Proc. IEEE
//! International Conference on Robotics and Automation (ICRA), 2009, Sec. III. It corrects
//! H. Geyer, A. Seyfarth, R. Blickhan, "Spring-mass running: simple approximate solution and
//! application to gait stability", *J. Theor. Biol.* 232 (2005) 315–328.
//!
//! # Assumptions
//!
//! Those of Geyer et al. (small angular sweep with gravity linearised, $g_s = g$;
//! $|\rho| \ll 1$ Taylor expansion), except that the angular momentum is not taken as
//! conserved: the gravity torque about the toe, $\tau = m g r \sin\theta$, changes it during
//! a non-symmetric stance. Its total effect $P_c$ is estimated once, by the two-point rule of
//! eq. (9) (the torques at touchdown and liftoff, averaged, times the stance time) with the
//! leg length replaced by its mean over the uncorrected trajectory. The corrected angular
//! momentum $\hat p_\theta = p_\theta + P_c$ is then treated as a constant that "replaces
//! $p_\theta$ in all derivations".
//!
//! # Equations (SPEC §3.2, exactly as printed)
//!
//! 1. Evaluate Geyer's map (eqs. 3–8) with $\omega = \dot\theta_{td}$; keep $a, b,
//!    \hat\omega_0, t_{td}, t_{lo}$ and $\theta_{lo}^{(0)} = \theta(t_{lo})$; $T = t_{lo} - t_{td}$.
//! 2. Mean leg length (Sec. III, $q_{r_{av}}$; the paper drops the $l_0$ of the second term,
//!    needed for units):
//!    $$\bar q = l_0 (1 + a) - \frac{l_0 b}{\hat\omega_0 T} \left( \cos \hat\omega_0 t_{lo} - \cos \hat\omega_0 t_{td} \right)$$
//! 3. Correction (Sec. III, $P_c$ with $t_i = t_{td}$, $t_f = t_{lo}$):
//!    $$P_c = \frac{T m g \bar q}{2} \left( \sin\theta_{td} + \sin\theta_{lo}^{(0)} \right), \qquad \hat p_\theta = m l_0^2 \omega + P_c, \qquad \hat\omega = \frac{\hat p_\theta}{m l_0^2}$$
//! 4. Evaluate Geyer's map again with $\hat\omega$ in place of $\omega$ everywhere,
//!    including $\epsilon = \dot\rho_{td}^2 + \hat\omega^2 + 2g/l_0$ (the touchdown radial
//!    rate is kept). Liftoff: $\theta_{lo}$ and $\dot r_{lo}$ of this evaluation,
//!    $\dot\theta_{lo} = \hat\omega$; stance time and maximum compression are also those of
//!    the second evaluation.
//!
//! The map equals Geyer's exactly when $P_c = 0$, e.g. hopping in place ($\theta_{td} = 0$,
//! $\dot\theta_{td} = 0$), and agrees with it closely near the neutral touchdown angle, where
//! $\theta_{lo}^{(0)} \approx -\theta_{td}$.
//!
//! # Outcomes
//!
//! `no_solution` when either evaluation has no real solution; `falls` as for
//! [`super::geyer`], judged on the second evaluation.

use super::geyer::{checked_trajectory, GeyerTrajectory, TouchdownConstants};
use super::{LiftoffResult, PathResult, StanceMap};
use crate::error::SlipError;
use crate::model::{PolarState, SlipParams};

/// The gravity-corrected stance map of Arslan, Saranlı and Morgül (2009) (see the
/// [module docs](self)).
///
/// ```
/// use slipmap::stance::{stance, Geyer, GravityCorrected};
/// use slipmap::{PolarState, SlipParams};
///
/// let params = SlipParams::paper(500.0)?;
/// // Leg placed far ahead: gravity slows the sweep, so the corrected |θ̇_lo| is smaller.
/// let td = PolarState { length: 1.0, angle: 0.5, length_rate: -1.5, angle_rate: -2.5 };
/// let geyer = stance(&Geyer, &params, &td)?.liftoff().unwrap();
/// let corrected = stance(&GravityCorrected, &params, &td)?.liftoff().unwrap();
/// assert!(corrected.angle_rate.abs() < geyer.angle_rate.abs());
/// # Ok::<(), slipmap::SlipError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GravityCorrected;

/// The gravity correction of one stance (SPEC §3.2 steps 1–3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GravityCorrection {
    /// $\theta_{lo}^{(0)}$, the liftoff angle of the uncorrected evaluation (rad).
    pub uncorrected_liftoff_angle: f64,
    /// $\bar q$, the mean leg length of the uncorrected evaluation (m).
    pub mean_leg_length: f64,
    /// $P_c$, the estimated change of the angular momentum by gravity (kg m²/s).
    pub angular_momentum_correction: f64,
    /// $\hat p_\theta = m l_0^2 \omega + P_c$ (kg m²/s).
    pub corrected_angular_momentum: f64,
    /// $\hat\omega = \hat p_\theta / (m l_0^2)$ (rad/s).
    pub corrected_angular_rate: f64,
}

impl GravityCorrection {
    /// Steps 2 and 3 from the first (uncorrected) evaluation of Geyer's map for `touchdown`.
    #[inline]
    pub fn from_uncorrected(
        params: &SlipParams,
        touchdown: &PolarState,
        uncorrected: &GeyerTrajectory,
    ) -> Self {
        let (m, l0) = (params.mass(), params.leg_length());
        let inertia = m * l0 * l0;
        let theta_lo0 = uncorrected.liftoff().angle;
        let q_bar = uncorrected.mean_leg_length(); // step 2
        let p_c = paper_correction(
            params,
            uncorrected.stance_time(),
            q_bar,
            touchdown.angle,
            theta_lo0,
        );
        let omega = uncorrected.angular_rate();
        GravityCorrection {
            uncorrected_liftoff_angle: theta_lo0,
            mean_leg_length: q_bar,
            angular_momentum_correction: p_c,
            corrected_angular_momentum: inertia * omega + p_c,
            // p̂/(m l0²), written so that P_c = 0 leaves ω unchanged to the last bit.
            corrected_angular_rate: omega + p_c / inertia,
        }
    }
}

/// Step 3's $P_c = \frac{T m g \bar q}{2} (\sin\theta_{td} + \sin\theta_{lo})$: eq. (9) with two
/// points (touchdown and liftoff), the leg length at its mean $\bar q$, over the stance time
/// $T$. Shared with the `trapezoid` torque rule of [`super::gravity_averaged`].
pub(super) fn paper_correction(
    params: &SlipParams,
    stance_time: f64,
    mean_leg_length: f64,
    touchdown_angle: f64,
    liftoff_angle: f64,
) -> f64 {
    stance_time
        * params.mass()
        * params.gravity()
        * mean_leg_length
        * (touchdown_angle.sin() + liftoff_angle.sin())
        / 2.0
}

impl GravityCorrected {
    /// The map (it has no options).
    pub fn new() -> Self {
        GravityCorrected
    }

    /// The correction and the corrected trajectory (the second evaluation of Geyer's map),
    /// for plotting and analysis.
    ///
    /// Errors on an invalid touchdown state (as [`super::stance`]); `None` when the leg does
    /// not compress at touchdown (`ṙ_td ≥ 0`) or either evaluation has no real solution.
    pub fn trajectory(
        &self,
        params: &SlipParams,
        touchdown: &PolarState,
    ) -> Result<Option<(GravityCorrection, GeyerTrajectory)>, SlipError> {
        checked_trajectory(params, touchdown, || corrected(params, touchdown))
    }
}

/// Steps 1–4 of SPEC §3.2.
#[inline]
fn corrected(
    params: &SlipParams,
    touchdown: &PolarState,
) -> Option<(GravityCorrection, GeyerTrajectory)> {
    let constants = TouchdownConstants::new(params, touchdown);
    let uncorrected = GeyerTrajectory::evaluate(&constants, touchdown.angle_rate)?; // step 1
    let correction = GravityCorrection::from_uncorrected(params, touchdown, &uncorrected);
    let trajectory = GeyerTrajectory::evaluate(&constants, correction.corrected_angular_rate)?; // step 4
    Some((correction, trajectory))
}

impl StanceMap for GravityCorrected {
    /// Closed form: one stance at a time is as fast.
    fn computes_stances_together(&self) -> bool {
        false
    }

    fn name(&self) -> &str {
        "gravity-corrected"
    }

    fn reference(&self) -> &str {
        "O. Arslan, U. Saranli, O. Morgul, An approximate stance map of the spring mass \
         hopper with gravity correction for nonsymmetric locomotions, Proc. IEEE ICRA 2009, \
         Sec. III (correcting Geyer, Seyfarth, Blickhan, J. Theor. Biol. 232 (2005) 315-328)"
    }

    #[inline]
    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        Ok(GeyerTrajectory::prediction(
            corrected(params, touchdown).map(|(_, trajectory)| trajectory),
        ))
    }

    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        Ok(corrected(params, touchdown).and_then(|(_, trajectory)| trajectory.path(samples)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stance::stance_path;
    use crate::stance::test_support::touchdown;
    use crate::stance::Geyer;
    use approx::assert_relative_eq;

    #[test]
    fn correction_follows_the_gravity_torque() {
        let params = SlipParams::paper(400.0).unwrap();
        // Leg ahead of the hip at both ends of the uncorrected stance: the torque m g r sin θ
        // is positive throughout and slows the (negative) sweep.
        let td = touchdown(0.6, -2.0, -1.0);
        let (c, tr) = GravityCorrected.trajectory(&params, &td).unwrap().unwrap();
        assert!(c.uncorrected_liftoff_angle > 0.0);
        assert!(c.angular_momentum_correction > 0.0);
        assert!(c.corrected_angular_rate > td.angle_rate);
        assert_relative_eq!(
            c.corrected_angular_momentum,
            c.corrected_angular_rate,
            max_relative = 1e-15
        );
        assert_eq!(tr.angular_rate(), c.corrected_angular_rate);
        let lo = GravityCorrected
            .liftoff(&params, &td)
            .unwrap()
            .liftoff
            .unwrap();
        assert_eq!(lo, tr.liftoff());
        assert_eq!(lo.angle_rate, c.corrected_angular_rate);
        // The mean leg length lies between the bottom and the rest length.
        let first = GeyerTrajectory::with_angular_rate(&params, &td, td.angle_rate).unwrap();
        assert!(c.mean_leg_length > first.bottom_length() && c.mean_leg_length < 1.0);
    }

    #[test]
    fn hopping_in_place_is_not_corrected() {
        let params = SlipParams::paper(700.0).unwrap();
        let td = touchdown(0.0, -2.5, 0.0);
        let (c, _) = GravityCorrected.trajectory(&params, &td).unwrap().unwrap();
        assert_eq!(c.angular_momentum_correction, 0.0);
        assert_eq!(
            GravityCorrected.liftoff(&params, &td).unwrap(),
            Geyer.liftoff(&params, &td).unwrap()
        );
    }

    #[test]
    fn paths_end_at_the_liftoff() {
        let params = SlipParams::paper(400.0).unwrap();
        let td = touchdown(0.3, -1.0, -3.0);
        let path = stance_path(&GravityCorrected, &params, &td, 9)
            .unwrap()
            .unwrap();
        let lo = GravityCorrected
            .liftoff(&params, &td)
            .unwrap()
            .liftoff
            .unwrap();
        assert_eq!(path.len(), 9);
        assert_relative_eq!(path[0].1.angle, td.angle, max_relative = 1e-15);
        assert_relative_eq!(path[8].1.angle, lo.angle, max_relative = 1e-14);
        let rising = PolarState {
            length_rate: 1.0,
            ..td
        };
        assert_eq!(
            stance_path(&GravityCorrected, &params, &rising, 9).unwrap(),
            None
        );
    }
}
