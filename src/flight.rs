//! Closed-form ballistic flight, both ways: apex → touchdown and liftoff → next apex.
//!
//! Flight is never integrated: between stances the body follows
//! $x(t) = x_0 + \dot x\,t$, $y(t) = y_0 + \dot y_0 t - \tfrac12 g t^2$.

use crate::error::{finite, SlipError};
use crate::math::sin_cos;
use crate::model::{ApexState, CartesianState, PolarState, SlipParams};

/// The touchdown reached from an apex with a given touchdown angle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Touchdown {
    /// Time from the apex to touchdown (s).
    pub fall_time: f64,
    /// Horizontal position of the toe, with the apex at `x = 0` (m).
    pub toe_x: f64,
    /// Polar state at touchdown: `r = l0`, `θ = θ_td`, `ṙ_td`, `θ̇_td`.
    pub state: PolarState,
}

/// The flight from a liftoff to the next apex.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Ascent {
    /// Time from liftoff to the apex (s).
    pub rise_time: f64,
    /// Horizontal distance covered from liftoff to the apex (m).
    pub distance: f64,
    /// Apex height (m).
    pub height: f64,
    /// Horizontal speed at the apex, equal to the liftoff horizontal velocity (m/s).
    pub speed: f64,
}

/// Validates a touchdown angle: finite and `|θ_td| < π/2`.
#[inline]
pub fn check_touchdown_angle(touchdown_angle: f64) -> Result<f64, SlipError> {
    if finite("touchdown_angle", touchdown_angle)?.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(SlipError::invalid(
            "touchdown_angle",
            touchdown_angle,
            "must satisfy |θ_td| < π/2 (rad, from the vertical)",
        ));
    }
    Ok(touchdown_angle)
}

/// The body height at touchdown, `y_td = l0 cos θ_td`: an apex must be above it to touch
/// down at `touchdown_angle` (checked as in [`check_touchdown_angle`]).
#[inline]
pub fn touchdown_height(params: &SlipParams, touchdown_angle: f64) -> Result<f64, SlipError> {
    Ok(params.leg_length() * check_touchdown_angle(touchdown_angle)?.cos())
}

/// Falls from `apex` until the toe, held at `touchdown_angle` from the vertical, touches the
/// ground at body height `y_td = l0 cos θ_td`.
///
/// $t_f = \sqrt{2 (y_a - y_{td}) / g}$, $\dot y_{td} = -g t_f$, $\dot x_{td} = \dot x_a$.
///
/// Errors when the angle is not in `(−π/2, π/2)` or the apex is not above `y_td`.
#[inline]
pub fn apex_to_touchdown(
    params: &SlipParams,
    apex: &ApexState,
    touchdown_angle: f64,
) -> Result<Touchdown, SlipError> {
    let theta = check_touchdown_angle(touchdown_angle)?;
    let l0 = params.leg_length();
    let g = params.gravity();
    let (s, c) = sin_cos(theta);
    let drop = apex.height() - l0 * c;
    if !(drop > 0.0) {
        return Err(SlipError::invalid(
            "apex_height",
            apex.height(),
            format!(
                "must be above the touchdown height l0 cos θ_td = {} for touchdown_angle = {}",
                l0 * c,
                theta
            ),
        ));
    }
    let fall_time = (2.0 * drop / g).sqrt();
    let (vx, vy) = (apex.speed(), -g * fall_time);
    // SPEC §1 at r = l0 and θ = θ_td, exact by construction: no atan2/hypot round trip.
    let state = PolarState {
        length: l0,
        angle: theta,
        length_rate: -vx * s + vy * c,
        angle_rate: (-vx * c - vy * s) / l0,
    };
    let toe_x = apex.speed() * fall_time + l0 * s;
    if !(state.is_finite() && toe_x.is_finite() && fall_time.is_finite()) {
        return Err(SlipError::Overflow {
            quantity: "the touchdown state",
        });
    }
    Ok(Touchdown {
        fall_time,
        toe_x,
        state,
    })
}

/// Rises from a liftoff state (polar, about the toe) to the next apex. `None` when the body
/// is not moving up (`ẏ ≤ 0`): there is no apex ahead.
///
/// $t_r = \dot y_{lo}/g$, $y_a' = y_{lo} + \dot y_{lo}^2/(2g)$, $\Delta x = \dot x_{lo} t_r$.
#[inline]
pub fn liftoff_to_apex(params: &SlipParams, liftoff: &PolarState) -> Option<Ascent> {
    ascent(params, &liftoff.to_cartesian())
}

/// [`liftoff_to_apex`] from the liftoff in Cartesian coordinates (about the toe).
pub(crate) fn ascent(params: &SlipParams, c: &CartesianState) -> Option<Ascent> {
    if !(c.vy > 0.0) {
        return None;
    }
    let g = params.gravity();
    let rise_time = c.vy / g;
    Some(Ascent {
        rise_time,
        distance: c.vx * rise_time,
        // ẏ² / (2g) as ẏ t_r / 2: no intermediate overflow of ẏ².
        height: c.y + 0.5 * c.vy * rise_time,
        speed: c.vx,
    })
}

/// The ballistic state `t` seconds after `start`.
pub fn ballistic(start: &CartesianState, gravity: f64, t: f64) -> CartesianState {
    CartesianState {
        x: start.x + start.vx * t,
        y: start.y + start.vy * t - 0.5 * gravity * t * t,
        vx: start.vx,
        vy: start.vy - gravity * t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn params() -> SlipParams {
        SlipParams::builder(3000.0)
            .mass(2.0)
            .leg_length(0.8)
            .gravity(9.5)
            .build()
            .unwrap()
    }

    #[test]
    fn touchdown_matches_free_fall_formulas() {
        let p = params();
        let apex = ApexState::new(1.0, 3.0).unwrap();
        let th: f64 = 0.35;
        let td = apex_to_touchdown(&p, &apex, th).unwrap();
        let drop = 1.0 - 0.8 * th.cos();
        let t = (2.0 * drop / 9.5).sqrt();
        assert_relative_eq!(td.fall_time, t, max_relative = 1e-15);
        assert_relative_eq!(td.toe_x, 3.0 * t + 0.8 * th.sin(), max_relative = 1e-15);
        let vy = -9.5 * t;
        assert_relative_eq!(
            td.state.length_rate,
            -3.0 * th.sin() + vy * th.cos(),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            td.state.angle_rate * 0.8,
            -3.0 * th.cos() - vy * th.sin(),
            max_relative = 1e-14
        );
        // Energy is conserved through the fall.
        let e_apex = 0.5 * 2.0 * 9.0 + 2.0 * 9.5 * 1.0;
        assert_relative_eq!(td.state.stance_energy(&p), e_apex, max_relative = 1e-14);
    }

    #[test]
    fn ascent_reaches_the_ballistic_apex() {
        let p = params();
        let lo = PolarState {
            length: 0.8,
            angle: -0.3,
            length_rate: 1.5,
            angle_rate: -3.0,
        };
        let a = liftoff_to_apex(&p, &lo).unwrap();
        let c = lo.to_cartesian();
        let at_apex = ballistic(&c, 9.5, a.rise_time);
        assert!(at_apex.vy.abs() < 1e-14);
        assert_relative_eq!(at_apex.y, a.height, max_relative = 1e-14);
        assert_relative_eq!(at_apex.x - c.x, a.distance, max_relative = 1e-14);
        assert_eq!(a.speed, c.vx);
        let falling = PolarState {
            length_rate: -1.5,
            ..lo
        };
        assert!(liftoff_to_apex(&p, &falling).is_none());
    }

    #[test]
    fn rejects_bad_angles_and_low_apexes() {
        let p = params();
        let apex = ApexState::new(0.7, 1.0).unwrap();
        let e = apex_to_touchdown(&p, &apex, 0.1).unwrap_err().to_string();
        assert!(e.contains("apex_height = 0.7"), "{e}");
        for bad in [1.6, -1.6, f64::NAN] {
            let e = apex_to_touchdown(&p, &apex, bad).unwrap_err().to_string();
            assert!(e.contains("touchdown_angle"), "{e}");
        }
        // A steep enough angle makes the low apex admissible.
        assert!(apex_to_touchdown(&p, &apex, 0.6).is_ok());
    }
}
