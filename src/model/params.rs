use crate::error::{finite, non_negative, positive, SlipError};
use crate::names::named_enum;

named_enum! {
    /// When a stance ends (SPEC, "Losses and actuation"). Without leg damping the two rules
    /// coincide: the leg force $k (l_0 - r)$ vanishes exactly at $r = l_0$.
    #[derive(Default)]
    pub enum LiftoffRule as "liftoff" {
        /// The toe leaves the ground when the extending leg is back at its rest length,
        /// $r = l_0$ (the lossless model's rule, and that of Saranlı et al. 2010). With
        /// damping the leg force is then $-c \dot r < 0$: the ground pulls on the toe for the
        /// end of the stance.
        #[default]
        RestLength => "rest-length",
        /// The toe leaves the ground when the leg force $k (l_0 - r) - c \dot r$ falls to zero
        /// while extending (the ground cannot pull); with damping that is before $r = l_0$,
        /// and the leg then extends to its rest length in flight.
        ZeroForce => "zero-force",
    }
}

/// Physical parameters of the SLIP: body mass, rest leg length, leg stiffness and gravity,
/// and the leg's losses and actuation: viscous damping, the energy input per stance and the
/// liftoff rule.
///
/// Validated on construction: mass, leg length, stiffness and gravity must be finite and
/// strictly positive, the damping finite and not negative, the energy input finite, so every
/// function that takes a `SlipParams` can rely on that. The defaults (no damping, no energy
/// input, liftoff at rest length) are the lossless SLIP of the paper.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SlipParams {
    mass: f64,
    leg_length: f64,
    stiffness: f64,
    gravity: f64,
    #[serde(skip_serializing_if = "is_zero")]
    damping: f64,
    #[serde(skip_serializing_if = "is_zero")]
    energy_input: f64,
    #[serde(skip_serializing_if = "is_rest_length")]
    liftoff: LiftoffRule,
}

// The lossless defaults are left out of serialized parameters and configurations, which
// therefore read as before losses were modelled.
pub(crate) fn is_zero(value: &f64) -> bool {
    *value == 0.0
}

pub(crate) fn is_rest_length(rule: &LiftoffRule) -> bool {
    *rule == LiftoffRule::RestLength
}

/// How the leg damping was given to the builder: as the coefficient `c` or as the ratio `ζ`
/// (resolved to `c` by [`SlipParamsBuilder::build`], once the stiffness and mass are known).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Damping {
    Coefficient(f64),
    Ratio(f64),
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
            damping: Damping::Coefficient(0.0),
            energy_input: 0.0,
            liftoff: LiftoffRule::RestLength,
        }
    }

    /// The paper's parameters (`m = 1` kg, `l0 = 1` m, `g = 9.81` m/s², Table II) with the
    /// given leg stiffness.
    pub fn paper(stiffness: f64) -> Result<Self, SlipError> {
        Self::builder(stiffness).build()
    }

    /// The same parameters with another leg stiffness (the stiffness is a control input). The
    /// damping coefficient `c` is kept (so the damping ratio changes with the stiffness).
    #[inline]
    pub fn with_stiffness(self, stiffness: f64) -> Result<Self, SlipError> {
        Ok(SlipParams {
            stiffness: positive("stiffness", stiffness)?,
            ..self
        })
    }

    /// The same parameters with another energy input per stance `ΔE` (J; the energy input is a
    /// control input, like the stiffness). Any finite value; see
    /// [`energy_input`](Self::energy_input).
    #[inline]
    pub fn with_energy_input(self, energy_input: f64) -> Result<Self, SlipError> {
        Ok(SlipParams {
            energy_input: finite("energy_input", energy_input)? + 0.0,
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

    /// Linear viscous leg damping `c` (N·s/m): the leg force is $k (l_0 - r) - c \dot r$.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// Damping ratio $\zeta = c / (2 \sqrt{k m})$ of the leg as a mass-spring-damper
    /// (dimensionless; `1` is critical damping).
    pub fn damping_ratio(&self) -> f64 {
        self.damping / (2.0 * (self.stiffness * self.mass).sqrt())
    }

    /// Energy `ΔE` (J) the leg actuator adds in each stance (negative: removes). It is added
    /// at maximum compression $r_b$ by switching the leg stiffness to
    /// $k_d = k + 2 \Delta E / (l_0 - r_b)^2$ for the decompression (SPEC, "Losses and
    /// actuation"); a stance whose spring stores less than $-\Delta E$ at the bottom is an
    /// error naming `energy_input`.
    pub fn energy_input(&self) -> f64 {
        self.energy_input
    }

    /// When the stance ends: at rest length (the default) or at zero leg force.
    pub fn liftoff(&self) -> LiftoffRule {
        self.liftoff
    }

    /// True when the leg neither loses nor gains energy (`damping = 0`, `energy_input = 0`):
    /// the lossless SLIP, for which every stance map is built.
    pub fn is_lossless(&self) -> bool {
        self.damping == 0.0 && self.energy_input == 0.0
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
    damping: Damping,
    energy_input: f64,
    liftoff: LiftoffRule,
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

    /// Linear viscous leg damping `c` (N·s/m, default 0). Replaces a damping ratio given
    /// before.
    #[inline]
    pub fn damping(self, damping: f64) -> Self {
        SlipParamsBuilder {
            damping: Damping::Coefficient(damping),
            ..self
        }
    }

    /// Leg damping as the ratio $\zeta = c / (2 \sqrt{k m})$, turned into `c` by
    /// [`build`](Self::build) with the stiffness and mass given. Replaces a damping coefficient
    /// given before.
    #[inline]
    pub fn damping_ratio(self, damping_ratio: f64) -> Self {
        SlipParamsBuilder {
            damping: Damping::Ratio(damping_ratio),
            ..self
        }
    }

    /// Energy `ΔE` (J) added by the leg actuator in each stance (default 0); see
    /// [`SlipParams::energy_input`].
    #[inline]
    pub fn energy_input(self, energy_input: f64) -> Self {
        SlipParamsBuilder {
            energy_input,
            ..self
        }
    }

    /// The liftoff rule (default [`LiftoffRule::RestLength`]).
    #[inline]
    pub fn liftoff(self, liftoff: LiftoffRule) -> Self {
        SlipParamsBuilder { liftoff, ..self }
    }

    /// Checks the values; the first one that breaks its rule is named in the error, in the
    /// order mass, leg_length, stiffness, gravity (finite and strictly positive), then damping
    /// or damping_ratio (finite and not negative) and energy_input (finite).
    #[inline]
    pub fn build(self) -> Result<SlipParams, SlipError> {
        let mass = positive("mass", self.mass)?;
        let leg_length = positive("leg_length", self.leg_length)?;
        let stiffness = positive("stiffness", self.stiffness)?;
        let gravity = positive("gravity", self.gravity)?;
        // `+ 0.0` turns a −0 into 0, so that no sign shows in the parameters.
        let damping = match self.damping {
            Damping::Coefficient(c) => non_negative("damping", c)? + 0.0,
            Damping::Ratio(zeta) => {
                let c = 2.0 * non_negative("damping_ratio", zeta)? * (stiffness * mass).sqrt();
                if !c.is_finite() {
                    return Err(SlipError::invalid(
                        "damping_ratio",
                        zeta,
                        format!(
                            "gives a damping coefficient 2 ζ sqrt(k m) that overflows \
                             (k = {stiffness}, m = {mass})"
                        ),
                    ));
                }
                c + 0.0
            }
        };
        Ok(SlipParams {
            mass,
            leg_length,
            stiffness,
            gravity,
            damping,
            energy_input: finite("energy_input", self.energy_input)? + 0.0,
            liftoff: self.liftoff,
        })
    }
}

/// The leg's losses and actuation as given by a user (command-line flags, a study file, a CSV
/// row, Python keywords), before the body's stiffness and mass are known: applied to a
/// [`SlipParamsBuilder`] by [`apply`](Self::apply). The default is the lossless leg.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Losses {
    /// Damping coefficient `c` (N·s/m), if given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Damping ratio `ζ`, if given (instead of `damping`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// Energy input per stance `ΔE` (J).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub energy_input: f64,
    /// The liftoff rule.
    #[serde(default, skip_serializing_if = "is_rest_length")]
    pub liftoff: LiftoffRule,
}

impl Losses {
    /// True for the lossless default (nothing given).
    pub fn is_default(&self) -> bool {
        *self == Losses::default()
    }

    /// True when the leg neither loses nor gains energy (no damping, no energy input; the
    /// liftoff rules then coincide), as [`SlipParams::is_lossless`].
    pub fn is_lossless(&self) -> bool {
        self.damping.unwrap_or(0.0) == 0.0
            && self.damping_ratio.unwrap_or(0.0) == 0.0
            && self.energy_input == 0.0
    }

    /// The builder with these values; an error when both `damping` and `damping_ratio` are
    /// given (the values themselves are checked by [`SlipParamsBuilder::build`]).
    pub fn apply(&self, builder: SlipParamsBuilder) -> Result<SlipParamsBuilder, SlipError> {
        let builder = match (self.damping, self.damping_ratio) {
            (Some(_), Some(zeta)) => {
                return Err(SlipError::invalid(
                    "damping_ratio",
                    zeta,
                    "give the damping as damping or as damping_ratio, not both",
                ))
            }
            (Some(c), None) => builder.damping(c),
            (None, Some(zeta)) => builder.damping_ratio(zeta),
            (None, None) => builder,
        };
        Ok(builder
            .energy_input(self.energy_input)
            .liftoff(self.liftoff))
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
    fn the_defaults_are_the_lossless_slip() {
        let p = SlipParams::paper(500.0).unwrap();
        assert_eq!(
            (p.damping(), p.damping_ratio(), p.energy_input()),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(p.liftoff(), LiftoffRule::RestLength);
        assert!(p.is_lossless());
        // Serialized parameters of the lossless SLIP have only the four body values.
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            r#"{"mass":1.0,"leg_length":1.0,"stiffness":500.0,"gravity":9.81}"#
        );
    }

    #[test]
    fn damping_is_a_coefficient_or_a_ratio_and_the_last_one_given_wins() {
        // ζ = c / (2 sqrt(k m)): k = 400, m = 4 gives sqrt(k m) = 40.
        let b = SlipParams::builder(400.0).mass(4.0);
        let p = b.damping_ratio(0.25).build().unwrap();
        assert_eq!((p.damping(), p.damping_ratio()), (20.0, 0.25));
        let p = b.damping_ratio(0.25).damping(8.0).build().unwrap();
        assert_eq!((p.damping(), p.damping_ratio()), (8.0, 0.1));
        let p = b.damping(8.0).damping_ratio(0.5).build().unwrap();
        assert_eq!(p.damping(), 40.0);
        assert!(!p.is_lossless());
        // The coefficient is the body's: a new stiffness keeps c and changes ζ.
        let q = p.with_stiffness(1600.0).unwrap();
        assert_eq!((q.damping(), q.damping_ratio()), (40.0, 0.25));
        let p = b.damping(-0.0).build().unwrap();
        assert!(p.damping().is_sign_positive() && p.is_lossless());
        assert!(serde_json::to_string(&b.damping(8.0).build().unwrap())
            .unwrap()
            .contains(r#""damping":8.0"#));
    }

    #[test]
    fn damping_and_energy_input_are_validated_by_name() {
        let b = SlipParams::builder(400.0);
        for bad in [-1e-300, -2.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = b.damping(bad).build().unwrap_err().to_string();
            assert!(e.starts_with("invalid damping = "), "{e}");
            let e = b.damping_ratio(bad).build().unwrap_err().to_string();
            assert!(e.starts_with("invalid damping_ratio = "), "{e}");
        }
        let e = b.damping(-2.0).build().unwrap_err().to_string();
        assert_eq!(e, "invalid damping = -2: must not be negative");
        let e = SlipParams::builder(1e300)
            .mass(1e300)
            .damping_ratio(1e300)
            .build()
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("invalid damping_ratio = ") && e.contains("overflows"),
            "{e}"
        );
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = b.energy_input(bad).build().unwrap_err().to_string();
            assert!(e.starts_with("invalid energy_input = "), "{e}");
            let p = b.build().unwrap();
            let e = p.with_energy_input(bad).unwrap_err().to_string();
            assert!(e.starts_with("invalid energy_input = "), "{e}");
        }
        // The body's values are checked first.
        let e = SlipParams::builder(-1.0).damping(-1.0).build().unwrap_err();
        assert!(e.to_string().starts_with("invalid stiffness"), "{e}");
    }

    #[test]
    fn energy_input_of_either_sign_and_the_liftoff_rule() {
        let p = SlipParams::builder(400.0)
            .energy_input(-3.0)
            .liftoff(LiftoffRule::ZeroForce)
            .build()
            .unwrap();
        assert_eq!(
            (p.energy_input(), p.liftoff()),
            (-3.0, LiftoffRule::ZeroForce)
        );
        assert!(!p.is_lossless());
        let p = p
            .with_energy_input(2.5)
            .unwrap()
            .with_stiffness(500.0)
            .unwrap();
        assert_eq!(
            (p.energy_input(), p.liftoff()),
            (2.5, LiftoffRule::ZeroForce)
        );
        assert!(p.with_energy_input(0.0).unwrap().is_lossless());
        for rule in LiftoffRule::ALL {
            assert_eq!(rule.as_str().parse::<LiftoffRule>().unwrap(), rule);
            assert_eq!(serde_json::to_string(&rule).unwrap(), format!("\"{rule}\""));
        }
        assert_eq!(
            LiftoffRule::ALL.map(LiftoffRule::as_str),
            ["rest-length", "zero-force"]
        );
        let e = "zero".parse::<LiftoffRule>().unwrap_err().to_string();
        assert!(
            e.contains("liftoff") && e.contains("rest-length, zero-force"),
            "{e}"
        );
    }

    #[test]
    fn losses_apply_to_a_builder_and_refuse_two_dampings() {
        let b = SlipParams::builder(400.0).mass(4.0);
        assert_eq!(
            Losses::default().apply(b).unwrap().build().unwrap(),
            b.build().unwrap()
        );
        assert!(Losses::default().is_default());
        let losses = Losses {
            damping_ratio: Some(0.25),
            energy_input: 2.0,
            liftoff: LiftoffRule::ZeroForce,
            ..Losses::default()
        };
        let p = losses.apply(b).unwrap().build().unwrap();
        assert_eq!(
            (p.damping(), p.energy_input(), p.liftoff()),
            (20.0, 2.0, LiftoffRule::ZeroForce)
        );
        let both = Losses {
            damping: Some(1.0),
            ..losses
        };
        let e = both.apply(b).unwrap_err().to_string();
        assert!(
            e.contains("damping_ratio = 0.25") && e.contains("not both"),
            "{e}"
        );
        let e = Losses {
            damping: Some(-1.0),
            ..Losses::default()
        }
        .apply(b)
        .unwrap()
        .build()
        .unwrap_err();
        assert!(e.to_string().starts_with("invalid damping = -1"), "{e}");
        assert_eq!(serde_json::to_string(&Losses::default()).unwrap(), "{}");
    }

    #[test]
    fn dimensionless_stiffness_of_the_paper_range() {
        let p = SlipParams::paper(981.0).unwrap();
        assert!((p.dimensionless_stiffness() - 100.0).abs() < 1e-12);
        assert!(p.with_stiffness(-1.0).is_err());
    }
}
