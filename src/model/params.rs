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
    /// The paper's body mass `m` (kg, Table II).
    pub const PAPER_MASS: f64 = 1.0;
    /// The paper's rest leg length `l0` (m, Table II).
    pub const PAPER_LEG_LENGTH: f64 = 1.0;
    /// The paper's gravitational acceleration `g` (m/s², Table II).
    pub const PAPER_GRAVITY: f64 = 9.81;

    /// Starts parameters with leg stiffness `k` (N/m) and the paper's body
    /// ([`PAPER_MASS`](Self::PAPER_MASS), [`PAPER_LEG_LENGTH`](Self::PAPER_LEG_LENGTH),
    /// [`PAPER_GRAVITY`](Self::PAPER_GRAVITY)); set the others by name, then
    /// [`build`](SlipParamsBuilder::build):
    ///
    /// ```
    /// let params = slipmap::SlipParams::builder(3000.0).mass(2.0).leg_length(0.8).build()?;
    /// assert_eq!((params.mass(), params.gravity()), (2.0, 9.81));
    /// # Ok::<(), slipmap::SlipError>(())
    /// ```
    #[inline]
    pub fn builder(stiffness: f64) -> SlipParamsBuilder {
        SlipParamsBuilder {
            mass: Self::PAPER_MASS,
            leg_length: Self::PAPER_LEG_LENGTH,
            stiffness,
            gravity: Self::PAPER_GRAVITY,
        }
    }

    /// The paper's parameters (`m = 1` kg, `l0 = 1` m, `g = 9.81` m/s², Table II) with the
    /// given leg stiffness.
    pub fn paper(stiffness: f64) -> Result<Self, SlipError> {
        Self::builder(stiffness).build()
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

/// Named construction of [`SlipParams`], started by [`SlipParams::builder`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "call build() to get the parameters"]
pub struct SlipParamsBuilder {
    mass: f64,
    leg_length: f64,
    stiffness: f64,
    gravity: f64,
}

impl SlipParamsBuilder {
    /// Body mass `m` (kg).
    #[inline]
    pub fn mass(self, mass: f64) -> Self {
        SlipParamsBuilder { mass, ..self }
    }

    /// Rest leg length `l0` (m).
    #[inline]
    pub fn leg_length(self, leg_length: f64) -> Self {
        SlipParamsBuilder { leg_length, ..self }
    }

    /// Gravitational acceleration `g` (m/s²).
    #[inline]
    pub fn gravity(self, gravity: f64) -> Self {
        SlipParamsBuilder { gravity, ..self }
    }

    /// Checks the four values (finite and strictly positive; the first one that is not is
    /// named in the error, in the order mass, leg_length, stiffness, gravity).
    #[inline]
    pub fn build(self) -> Result<SlipParams, SlipError> {
        Ok(SlipParams {
            mass: positive("mass", self.mass)?,
            leg_length: positive("leg_length", self.leg_length)?,
            stiffness: positive("stiffness", self.stiffness)?,
            gravity: positive("gravity", self.gravity)?,
        })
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
                let err = SlipParams::builder(v[2])
                    .mass(v[0])
                    .leg_length(v[1])
                    .gravity(v[3])
                    .build()
                    .unwrap_err();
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
