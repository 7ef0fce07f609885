use crate::error::{positive, SlipError};

/// Physical parameters of the SLIP: body mass, rest leg length, leg stiffness and gravity.
///
/// Validated on construction: all four must be finite and strictly positive, so every
/// function that takes a `SlipParams` can rely on that.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SlipParams {
    mass: f64,
    leg_length: f64,
    stiffness: f64,
    gravity: f64,
}

impl SlipParams {
    /// Mass `m` (kg), rest leg length `l0` (m), leg stiffness `k` (N/m), gravity `g` (m/s²).
    #[inline]
    pub fn new(
        mass: f64,
        leg_length: f64,
        stiffness: f64,
        gravity: f64,
    ) -> Result<Self, SlipError> {
        Ok(SlipParams {
            mass: positive("mass", mass)?,
            leg_length: positive("leg_length", leg_length)?,
            stiffness: positive("stiffness", stiffness)?,
            gravity: positive("gravity", gravity)?,
        })
    }

    /// The paper's parameters (`m = 1` kg, `l0 = 1` m, `g = 9.81` m/s², Table II) with the
    /// given leg stiffness.
    pub fn paper(stiffness: f64) -> Result<Self, SlipError> {
        SlipParams::new(1.0, 1.0, stiffness, 9.81)
    }

    /// The same parameters with another leg stiffness (the stiffness is a control input).
    #[inline]
    pub fn with_stiffness(self, stiffness: f64) -> Result<Self, SlipError> {
        Ok(SlipParams {
            stiffness: positive("stiffness", stiffness)?,
            ..self
        })
    }

    /// Body mass `m` (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Rest leg length `l0` (m).
    pub fn leg_length(&self) -> f64 {
        self.leg_length
    }

    /// Leg stiffness `k` (N/m).
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Gravitational acceleration `g` (m/s²).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Dimensionless stiffness `k l0 / (m g)` (paper Sec. IV-A).
    pub fn dimensionless_stiffness(&self) -> f64 {
        self.stiffness * self.leg_length / (self.mass * self.gravity)
    }

    /// Spring natural frequency `ω0 = sqrt(k/m)` (rad/s).
    pub fn spring_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_is_validated_by_name() {
        for (i, name) in ["mass", "leg_length", "stiffness", "gravity"]
            .iter()
            .enumerate()
        {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut v = [1.0, 1.0, 100.0, 9.81];
                v[i] = bad;
                let err = SlipParams::new(v[0], v[1], v[2], v[3]).unwrap_err();
                assert!(
                    err.to_string().starts_with(&format!("invalid {name} = ")),
                    "{err}"
                );
            }
        }
    }

    #[test]
    fn dimensionless_stiffness_of_the_paper_range() {
        let p = SlipParams::paper(981.0).unwrap();
        assert!((p.dimensionless_stiffness() - 100.0).abs() < 1e-12);
        assert!(p.with_stiffness(-1.0).is_err());
    }
}
