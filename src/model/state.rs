use crate::error::{finite, SlipError};

/// Apex of a flight phase: height `y_a` above the ground (m) and horizontal speed `ẋ_a ≥ 0`
/// (m/s). The apex is at `x = 0` by convention.
///
/// Built only by [`ApexState::new`], so every apex is finite, above the ground and not
/// running backwards.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ApexState {
    height: f64,
    speed: f64,
}

impl ApexState {
    /// An apex with finite, positive height and finite, non-negative speed.
    ///
    /// Whether the height is above the touchdown height depends on the touchdown angle and is
    /// checked by [`crate::flight::apex_to_touchdown`].
    #[inline]
    pub fn new(height: f64, speed: f64) -> Result<Self, SlipError> {
        if finite("apex_height", height)? <= 0.0 {
            return Err(SlipError::invalid(
                "apex_height",
                height,
                "must be above the ground (> 0)",
            ));
        }
        if finite("apex_speed", speed)? < 0.0 {
            return Err(SlipError::invalid(
                "apex_speed",
                speed,
                "must be non-negative (x points in the running direction)",
            ));
        }
        Ok(ApexState { height, speed })
    }

    /// Apex height `y_a` (m).
    #[inline]
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Horizontal speed `ẋ_a` (m/s).
    #[inline]
    pub fn speed(&self) -> f64 {
        self.speed
    }
}

/// Body state in polar coordinates about the toe: leg length `r`, leg angle `θ` (from the
/// vertical, positive with the toe ahead of the hip) and their rates.
///
/// The fields are free: a polar state is any point of the state space (maps build them
/// mid-stance, tests build them from formulas). The rules hold where a state becomes an
/// input: [`crate::stance::stance`] checks a touchdown state (finite, `r = l0`,
/// `|θ| < π/2`) before any map sees it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PolarState {
    /// Leg length `r` (m).
    pub length: f64,
    /// Leg angle `θ` (rad).
    pub angle: f64,
    /// Leg length rate `ṙ` (m/s).
    pub length_rate: f64,
    /// Leg angle rate `θ̇` (rad/s).
    pub angle_rate: f64,
}

/// Body position and velocity in Cartesian coordinates (`x` forward, `y` up from the ground).
///
/// The fields are free for the same reason as [`PolarState`]'s: this is any state, and inputs
/// are checked where they enter a computation.
///
/// In stance the position is relative to the toe; in flight (trajectories) it is in the world
/// frame with the first apex at `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CartesianState {
    /// Horizontal position (m).
    pub x: f64,
    /// Height above the ground (m).
    pub y: f64,
    /// Horizontal velocity (m/s).
    pub vx: f64,
    /// Vertical velocity (m/s).
    pub vy: f64,
}

impl PolarState {
    /// The polar state of a body at `(x, y)` relative to the toe with velocity `(vx, vy)`
    /// (SPEC §1: `ṙ = −ẋ sin θ + ẏ cos θ`, `r θ̇ = −ẋ cos θ − ẏ sin θ`).
    #[inline]
    pub fn from_cartesian(c: &CartesianState) -> Self {
        let r = c.x.hypot(c.y);
        let angle = (-c.x).atan2(c.y);
        let (s, co) = angle.sin_cos();
        PolarState {
            length: r,
            angle,
            length_rate: -c.vx * s + c.vy * co,
            angle_rate: (-c.vx * co - c.vy * s) / r,
        }
    }

    /// The Cartesian state relative to the toe (SPEC §1: `ẋ = −ṙ sin θ − r θ̇ cos θ`,
    /// `ẏ = ṙ cos θ − r θ̇ sin θ`).
    #[inline]
    pub fn to_cartesian(&self) -> CartesianState {
        self.cartesian_given(self.angle.sin_cos())
    }

    /// [`to_cartesian`](Self::to_cartesian) given `(sin θ, cos θ)`, for a caller that has
    /// them already.
    #[inline]
    pub(crate) fn cartesian_given(&self, (s, c): (f64, f64)) -> CartesianState {
        let (vx, vy) = self.velocity_at(s, c);
        CartesianState {
            x: -self.length * s,
            y: self.length * c,
            vx,
            vy,
        }
    }

    /// Cartesian body velocity `(ẋ, ẏ)`.
    #[inline]
    pub fn velocity(&self) -> (f64, f64) {
        let (s, c) = self.angle.sin_cos();
        self.velocity_at(s, c)
    }

    /// The velocity given `sin θ` and `cos θ`, so that callers needing both the position and
    /// the velocity evaluate them once.
    fn velocity_at(&self, s: f64, c: f64) -> (f64, f64) {
        let tangential = self.length * self.angle_rate;
        (
            -self.length_rate * s - tangential * c,
            self.length_rate * c - tangential * s,
        )
    }

    /// Angular momentum about the toe, `p_θ = m r² θ̇`.
    pub fn angular_momentum(&self, mass: f64) -> f64 {
        mass * self.length * self.length * self.angle_rate
    }

    /// Total mechanical energy in stance (kinetic + spring + gravity), with the leg spring at
    /// rest length `leg_length` and stiffness `stiffness`.
    pub fn stance_energy(&self, params: &crate::SlipParams) -> f64 {
        let m = params.mass();
        let kinetic = 0.5
            * m
            * (self.length_rate * self.length_rate + (self.length * self.angle_rate).powi(2));
        let spring = 0.5 * params.stiffness() * (params.leg_length() - self.length).powi(2);
        kinetic + spring + m * params.gravity() * self.length * self.angle.cos()
    }

    /// True when every field is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.length.is_finite()
            && self.angle.is_finite()
            && self.length_rate.is_finite()
            && self.angle_rate.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn polar_and_cartesian_round_trip() {
        let p = PolarState {
            length: 0.9,
            angle: 0.3,
            length_rate: -1.2,
            angle_rate: -2.5,
        };
        let c = p.to_cartesian();
        // Toe ahead of the hip for θ > 0: the body is behind the toe.
        assert!(c.x < 0.0 && c.y > 0.0);
        let q = PolarState::from_cartesian(&c);
        assert_relative_eq!(q.length, p.length, max_relative = 1e-15);
        assert_relative_eq!(q.angle, p.angle, max_relative = 1e-15);
        assert_relative_eq!(q.length_rate, p.length_rate, max_relative = 1e-14);
        assert_relative_eq!(q.angle_rate, p.angle_rate, max_relative = 1e-14);
    }

    #[test]
    fn polar_velocity_matches_spec_formulas() {
        // Running forward horizontally over a vertical leg: ṙ = 0, r θ̇ = −ẋ.
        let c = CartesianState {
            x: 0.0,
            y: 1.0,
            vx: 3.0,
            vy: 0.0,
        };
        let p = PolarState::from_cartesian(&c);
        assert_relative_eq!(p.angle, 0.0);
        assert_relative_eq!(p.length_rate, 0.0);
        assert_relative_eq!(p.angle_rate, -3.0);
        // Falling straight down onto a leg at θ: ṙ = ẏ cos θ, r θ̇ = −ẏ sin θ.
        let th: f64 = 0.2;
        let c = CartesianState {
            x: -th.sin(),
            y: th.cos(),
            vx: 0.0,
            vy: -2.0,
        };
        let p = PolarState::from_cartesian(&c);
        assert_relative_eq!(p.length_rate, -2.0 * th.cos(), max_relative = 1e-15);
        assert_relative_eq!(p.angle_rate, 2.0 * th.sin(), max_relative = 1e-15);
    }

    #[test]
    fn apex_is_validated() {
        assert!(ApexState::new(1.2, 0.0).is_ok());
        let e = ApexState::new(1.2, -0.1).unwrap_err().to_string();
        assert!(e.contains("apex_speed = -0.1"), "{e}");
        assert!(ApexState::new(f64::NAN, 1.0).is_err());
        assert!(ApexState::new(0.0, 1.0).is_err());
    }
}
