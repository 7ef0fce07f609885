//! Stance maps: touchdown state → liftoff state, behind one small trait.
//!
//! [`StanceMap`] is the single door through which the exact simulator and every approximation
//! are compared. Implement it for your own map and it plugs into the apex return map
//! ([`crate::apex_map`]), the `map` command's library core and the accuracy study:
//!
//! ```
//! use slipmap::stance::{StanceMap, StanceResult};
//! use slipmap::{PolarState, SlipError, SlipParams};
//!
//! /// A "map" that reflects the touchdown state: exact only for symmetric stances.
//! struct Mirror;
//!
//! impl StanceMap for Mirror {
//!     fn name(&self) -> &str { "mirror" }
//!     fn reference(&self) -> &str { "none: a toy for the documentation" }
//!     fn liftoff(&self, params: &SlipParams, td: &PolarState) -> Result<StanceResult, SlipError> {
//!         let lo = PolarState { angle: -td.angle, length_rate: -td.length_rate, ..*td };
//!         Ok(StanceResult::lifted_off(lo, None, None))
//!     }
//! }
//!
//! let params = SlipParams::paper(500.0)?;
//! let apex = slipmap::ApexState::new(1.2, 3.0)?;
//! let step = slipmap::apex_map::apex_return_map(&Mirror, &params, &apex, 0.2)?;
//! assert!((step.next_apex.unwrap().height - 1.2).abs() < 1e-12);
//! # Ok::<(), SlipError>(())
//! ```

use crate::error::SlipError;
pub mod exact;
pub mod method;

pub use exact::ExactStance;
pub use method::MethodSpec;

use crate::model::{CartesianState, Outcome, PolarState, SlipParams};

pub mod damped;
pub mod geyer;
pub mod gravity_averaged;
pub mod gravity_corrected;
pub mod schwind;
#[cfg(test)]
mod test_support;

pub use damped::{Damped, DampedOptions};
pub use geyer::{Geyer, GeyerTrajectory};
pub use gravity_averaged::{GravityAveraged, GravityAveragedOptions};
pub use gravity_corrected::{GravityCorrected, GravityCorrection};
pub use schwind::{BottomRule, MeanPoint, Schwind, SchwindOptions};

/// What a stance map predicts for one stance.
///
/// Built only by [`StanceResult::lifted_off`] (the outcome then follows from the liftoff
/// velocity) and [`StanceResult::without_liftoff`] (an outcome without a liftoff state), so a
/// result is never `Ok` without a liftoff.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StanceResult {
    outcome: Outcome,
    liftoff: Option<PolarState>,
    liftoff_cartesian: Option<CartesianState>,
    stance_time: Option<f64>,
    max_compression: Option<f64>,
}

/// Why a stance ends without liftoff: the outcomes [`StanceResult::without_liftoff`] takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NoLiftoff {
    /// [`Outcome::Falls`].
    Falls,
    /// [`Outcome::NoStance`].
    NoStance,
    /// [`Outcome::NoSolution`].
    NoSolution,
}

impl From<NoLiftoff> for Outcome {
    #[inline]
    fn from(reason: NoLiftoff) -> Outcome {
        match reason {
            NoLiftoff::Falls => Outcome::Falls,
            NoLiftoff::NoStance => Outcome::NoStance,
            NoLiftoff::NoSolution => Outcome::NoSolution,
        }
    }
}

impl StanceResult {
    /// A stance that ends in liftoff; the outcome is `Ok` when the body rises (`ẏ > 0`)
    /// moving forward (`ẋ ≥ 0`), `Reverses` when it rises moving backwards and
    /// `DescendingLiftoff` when it does not rise.
    #[inline]
    pub fn lifted_off(
        liftoff: PolarState,
        stance_time: Option<f64>,
        max_compression: Option<f64>,
    ) -> Self {
        Self::lifted_off_with_body(
            liftoff,
            liftoff.to_cartesian(),
            stance_time,
            max_compression,
        )
    }

    /// [`lifted_off`](Self::lifted_off) with the liftoff's Cartesian `body` state already
    /// computed.
    #[inline]
    pub(crate) fn lifted_off_with_body(
        liftoff: PolarState,
        body: CartesianState,
        stance_time: Option<f64>,
        max_compression: Option<f64>,
    ) -> Self {
        let outcome = if !(body.vy > 0.0) {
            Outcome::DescendingLiftoff
        } else if body.vx < 0.0 {
            Outcome::Reverses
        } else {
            Outcome::Ok
        };
        StanceResult {
            outcome,
            liftoff: Some(liftoff),
            liftoff_cartesian: Some(body),
            stance_time,
            max_compression,
        }
    }

    /// A stance without liftoff (`Falls`, `NoStance`, `NoSolution`).
    #[inline]
    pub fn without_liftoff(reason: NoLiftoff) -> Self {
        StanceResult {
            outcome: reason.into(),
            liftoff: None,
            liftoff_cartesian: None,
            stance_time: None,
            max_compression: None,
        }
    }

    /// `Ok`, `Reverses` or `DescendingLiftoff` when the leg lifts off; otherwise why it does
    /// not.
    #[inline]
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }

    /// Liftoff state, present exactly when the leg lifts off: `r = l0` under the rest-length
    /// [liftoff rule](crate::LiftoffRule), shorter under the zero-force rule with damping.
    #[inline]
    pub fn liftoff(&self) -> Option<PolarState> {
        self.liftoff
    }

    /// The same liftoff state in Cartesian coordinates about the toe (body position and
    /// velocity), computed once when the result is built.
    #[inline]
    pub fn liftoff_cartesian(&self) -> Option<CartesianState> {
        self.liftoff_cartesian
    }

    /// Duration of the stance (s), where the map predicts it.
    #[inline]
    pub fn stance_time(&self) -> Option<f64> {
        self.stance_time
    }

    /// Maximum relative compression `(l0 − r_min)/l0`, where the map predicts it.
    #[inline]
    pub fn max_compression(&self) -> Option<f64> {
        self.max_compression
    }
}

/// A predicted stance trajectory: pairs `(time since touchdown, state)` from touchdown to
/// liftoff.
pub type StancePath = Vec<(f64, PolarState)>;

/// What [`StanceMap::path`] and [`stance_path`] return: the predicted trajectory, `None` when
/// there is none to give (the map predicts only the liftoff state, or the stance does not lift
/// off), or an error on invalid input.
pub type PathResult = Result<Option<StancePath>, SlipError>;

/// What [`StanceMap::liftoff`] and [`stance`] return: the liftoff state with the stance's
/// outcome, or an error on invalid input.
pub type LiftoffResult = Result<StanceResult, SlipError>;

/// A map from the touchdown state to the liftoff state of one stance.
///
/// Implementations receive a touchdown state that [`stance`] has validated: finite, leg at
/// rest length, `|θ_td| < π/2` and compressing (`ṙ_td < 0`). Call maps through [`stance`] (or
/// [`crate::apex_map::apex_return_map`]), which also turns any non-finite prediction into an
/// explicit [`Outcome::NoSolution`].
pub trait StanceMap: Send + Sync {
    /// Short name, as used on the command line and in output files.
    fn name(&self) -> &str;

    /// The literature reference of the method (by default none is given).
    fn reference(&self) -> &str {
        "no reference given"
    }

    /// True when the map models leg damping and the energy input of [`SlipParams`]; a map
    /// that does not (the default) is refused by [`stance`] for parameters that are not
    /// [lossless](SlipParams::is_lossless), rather than silently ignoring the losses.
    fn models_losses(&self) -> bool {
        false
    }

    /// Predicts the liftoff state from the touchdown state.
    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult;

    /// [`StanceMap::liftoff`] of every stance of `stances`, in order (the default calls it on
    /// each). A map that computes several stances faster together overrides it, with the same
    /// results; [`ExactStance`] integrates them in lockstep. Call maps through [`stances`].
    fn liftoffs(&self, stances: &[(SlipParams, PolarState)]) -> Vec<LiftoffResult> {
        stances
            .iter()
            .map(|(params, touchdown)| self.liftoff(params, touchdown))
            .collect()
    }

    /// Whether [`StanceMap::liftoffs`] is worth giving many stances at once. Batch callers
    /// ([`crate::io::batch`]) gather a chunk's stances for it when it is (the default), and
    /// evaluate the rows one by one, straight into their output, when it is not, as for a
    /// closed-form map: the same results either way.
    fn computes_stances_together(&self) -> bool {
        true
    }

    /// The predicted stance trajectory for plotting: about `samples` pairs `(time since
    /// touchdown, state)` from touchdown to liftoff; `None` for maps that predict only the
    /// liftoff state.
    ///
    /// Implementations receive a touchdown state that [`stance_path`] has validated as
    /// [`stance`] does and whose stance lifts off; call maps through [`stance_path`].
    fn path(&self, _params: &SlipParams, _touchdown: &PolarState, _samples: usize) -> PathResult {
        Ok(None)
    }
}

/// A boxed map is a map (so a map chosen by name at run time can be a controller's model).
impl<T: StanceMap + ?Sized> StanceMap for Box<T> {
    fn name(&self) -> &str {
        (**self).name()
    }

    fn reference(&self) -> &str {
        (**self).reference()
    }

    fn models_losses(&self) -> bool {
        (**self).models_losses()
    }

    #[inline]
    fn liftoff(&self, params: &SlipParams, touchdown: &PolarState) -> LiftoffResult {
        (**self).liftoff(params, touchdown)
    }

    fn liftoffs(&self, stances: &[(SlipParams, PolarState)]) -> Vec<LiftoffResult> {
        (**self).liftoffs(stances)
    }

    fn computes_stances_together(&self) -> bool {
        (**self).computes_stances_together()
    }

    fn path(&self, params: &SlipParams, touchdown: &PolarState, samples: usize) -> PathResult {
        (**self).path(params, touchdown, samples)
    }
}

/// Relative tolerance on `r_td = l0` accepted by [`stance`] (touchdown states computed in
/// Cartesian coordinates carry rounding error).
const TOUCHDOWN_LENGTH_TOLERANCE: f64 = 1e-12;

/// Runs `map` on a validated touchdown state.
///
/// Errors on invalid input (non-finite values, `r_td ≠ l0`, `|θ_td| ≥ π/2`) and on leg
/// damping or an energy input given to a map that does not model them
/// ([`StanceMap::models_losses`]). Returns [`Outcome::NoStance`] when `ṙ_td ≥ 0`, and
/// [`Outcome::NoSolution`] when the map's prediction is not finite.
#[inline]
pub fn stance<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    touchdown: &PolarState,
) -> LiftoffResult {
    Ok(match before_stance(map, params, touchdown)? {
        Some(result) => result,
        None => checked(map.liftoff(params, touchdown)?),
    })
}

/// [`stance`] on every stance of `stances`, in order, through [`StanceMap::liftoffs`] (the
/// same results, faster for a map that computes stances together).
pub fn stances<M: StanceMap + ?Sized>(
    map: &M,
    stances: &[(SlipParams, PolarState)],
) -> Vec<LiftoffResult> {
    let mut out: Vec<Option<LiftoffResult>> = Vec::with_capacity(stances.len());
    let mut pending = Vec::with_capacity(stances.len());
    for (params, touchdown) in stances {
        match before_stance(map, params, touchdown) {
            Ok(None) => {
                out.push(None);
                pending.push((*params, *touchdown));
            }
            decided => out.push(Some(decided.map(|r| r.expect("decided")))),
        }
    }
    let mut results = map.liftoffs(&pending).into_iter();
    out.into_iter()
        .map(|r| match r {
            Some(decided) => decided,
            None => results.next().expect("one result per stance").map(checked),
        })
        .collect()
}

/// The map and touchdown checked ([`stance`]'s errors), and the result when there is no
/// stance to map (`ṙ_td ≥ 0`).
#[inline]
fn before_stance<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    touchdown: &PolarState,
) -> Result<Option<StanceResult>, SlipError> {
    check_models_losses(map, params)?;
    check_touchdown(params, touchdown)?;
    Ok((touchdown.length_rate >= 0.0).then(|| StanceResult::without_liftoff(NoLiftoff::NoStance)))
}

/// A map's `result`, or [`Outcome::NoSolution`] when it is not finite.
#[inline]
fn checked(result: StanceResult) -> StanceResult {
    let finite = |v: Option<f64>| v.is_none_or(f64::is_finite);
    let sane = result.liftoff.is_none_or(|lo| lo.is_finite())
        && result
            .liftoff_cartesian
            .is_none_or(|c| [c.x, c.y, c.vx, c.vy].iter().all(|v| v.is_finite()))
        && finite(result.stance_time)
        && finite(result.max_compression);
    if sane {
        result
    } else {
        StanceResult::without_liftoff(NoLiftoff::NoSolution)
    }
}

/// The predicted stance trajectory of `map` (see [`StanceMap::path`]) from a touchdown state
/// checked as by [`stance`]: errors on invalid input, `None` when the stance does not lift
/// off or the map predicts only the liftoff state.
pub fn stance_path<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
    touchdown: &PolarState,
    samples: usize,
) -> PathResult {
    if stance(map, params, touchdown)?.liftoff.is_none() {
        return Ok(None);
    }
    map.path(params, touchdown, samples)
}

/// Refuses damping or an energy input for a map that would ignore them.
#[inline]
fn check_models_losses<M: StanceMap + ?Sized>(
    map: &M,
    params: &SlipParams,
) -> Result<(), SlipError> {
    if params.is_lossless() || map.models_losses() {
        return Ok(());
    }
    let (name, value, what) = if params.damping() != 0.0 {
        ("damping", params.damping(), "leg damping")
    } else {
        ("energy_input", params.energy_input(), "an energy input")
    };
    let others = match loss_modelling_methods().join(", ") {
        list if list.is_empty() => "no method does".to_string(),
        list => format!("use one that does ({list})"),
    };
    Err(SlipError::invalid(
        name,
        value,
        format!("method {} does not model {what}; {others}", map.name()),
    ))
}

/// The named methods ([`MethodSpec::NAMES`]) whose maps model losses.
fn loss_modelling_methods() -> Vec<&'static str> {
    MethodSpec::NAMES
        .into_iter()
        .filter(|name| {
            MethodSpec::from_name(name)
                .and_then(|spec| spec.build())
                .is_ok_and(|map| map.models_losses())
        })
        .collect()
}

#[inline]
fn check_touchdown(params: &SlipParams, td: &PolarState) -> Result<(), SlipError> {
    use crate::error::finite;
    crate::flight::check_touchdown_angle(td.angle)?;
    finite("touchdown_leg_length_rate", td.length_rate)?;
    finite("touchdown_leg_angle_rate", td.angle_rate)?;
    let l0 = params.leg_length();
    if !((finite("touchdown_leg_length", td.length)? - l0).abs() <= TOUCHDOWN_LENGTH_TOLERANCE * l0)
    {
        return Err(SlipError::invalid(
            "touchdown_leg_length",
            td.length,
            format!("must equal the rest leg length {l0} at touchdown"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_that_do_not_model_losses_refuse_damping_and_energy_input_by_name() {
        let lossless = SlipParams::paper(2000.0).unwrap();
        let td = crate::flight::apex_to_touchdown(
            &lossless,
            &crate::ApexState::new(1.1, 4.0).unwrap(),
            0.3,
        )
        .unwrap()
        .state;
        let damped = SlipParams::builder(2000.0).damping(12.0).build().unwrap();
        let actuated = SlipParams::builder(2000.0)
            .energy_input(-0.5)
            .build()
            .unwrap();
        let ratio = SlipParams::builder(2000.0)
            .damping_ratio(0.1)
            .energy_input(1.0)
            .build()
            .unwrap();
        for name in MethodSpec::NAMES {
            let map = MethodSpec::from_name(name).unwrap().build().unwrap();
            assert!(stance(&map, &lossless, &td).is_ok(), "{name}");
            if map.models_losses() {
                for params in [damped, actuated, ratio] {
                    assert!(stance(&map, &params, &td).is_ok(), "{name}");
                }
                continue;
            }
            let e = stance(&map, &damped, &td).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!(
                    "invalid damping = 12: method {name} does not model leg damping; use one \
                     that does (exact"
                )),
                "{e}"
            );
            let e = stance(&map, &actuated, &td).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!(
                    "invalid energy_input = -0.5: method {name} does not model an energy input"
                )),
                "{e}"
            );
            // Damping is named first when both are given.
            let e = stance(&map, &ratio, &td).unwrap_err().to_string();
            assert!(e.starts_with("invalid damping = "), "{e}");
            // The apex map and the path go through the same check.
            let apex = crate::ApexState::new(1.1, 4.0).unwrap();
            assert!(crate::apex_map::apex_return_map(&map, &damped, &apex, 0.3).is_err());
            assert!(stance_path(&map, &actuated, &td, 10).is_err());
        }
        assert!(loss_modelling_methods().contains(&"exact"));
    }
}
