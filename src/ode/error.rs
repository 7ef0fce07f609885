//! The integrator's errors: options that break a rule and numerical failures.

use crate::math::MathError;

/// Errors of the ODE solver. [`crate::SlipError`] wraps them unchanged (`SlipError::Ode`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// An option or an input of the integrator breaks a rule.
    #[error("invalid {name} = {value}: {rule}")]
    InvalidValue {
        /// Name of the input (`tolerance`, `max_step`, `t_end`, …).
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The rule it breaks, in words.
        rule: String,
    },
    /// Locating an event failed (its guard is not finite inside the step).
    #[error(transparent)]
    Event(#[from] MathError),
    /// The integrator took its maximum number of steps without reaching a terminal event.
    #[error("integrator stopped after its limit of {max_steps} steps at t = {t}")]
    StepLimit {
        /// The limit that was hit.
        max_steps: usize,
        /// Time reached.
        t: f64,
    },
    /// The integrator's step size fell below the resolution of `t`.
    #[error("integrator step size {step} underflowed at t = {t}")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        step: f64,
    },
    /// The state became non-finite during integration.
    #[error("integration produced a non-finite state at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
    },
}

impl OdeError {
    pub(crate) fn invalid(name: &'static str, value: f64, rule: impl Into<String>) -> Self {
        OdeError::InvalidValue {
            name,
            value,
            rule: rule.into(),
        }
    }
}
