//! The library's error type: every variant names the offending value and the rule it breaks.

/// Errors returned by slipmap's library functions.
///
/// Physical outcomes of a step (a fall, a descending liftoff, …) are *not* errors; they are
/// reported as [`crate::Outcome`]. Errors are reserved for input that breaks a rule and for
/// numerical failures of the integrator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SlipError {
    /// A numeric input breaks a rule (not finite, not positive, out of range …).
    #[error("invalid {name} = {value}: {rule}")]
    InvalidValue {
        /// Name of the input, as in the public API (`stiffness`, `touchdown_angle`, …).
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The rule it breaks, in words.
        rule: String,
    },
    /// A named option (method name, mean-point rule, …) is not recognised.
    #[error("invalid {name} = {value:?}: {rule}")]
    InvalidOption {
        /// Name of the option.
        name: &'static str,
        /// The value that was given.
        value: String,
        /// What is accepted.
        rule: String,
    },
    /// An input file is malformed: a missing column, an unparsable number, a ragged row …
    #[error("line {line}, column {column}: {message}")]
    MalformedInput {
        /// 1-based line number in the file (the header is line 1).
        line: u64,
        /// The column's name (or number, when the header itself is at fault).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A study configuration file is not valid TOML or does not fit the schema.
    #[error("study configuration, line {line}: {message}")]
    Config {
        /// 1-based line of the offending text.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A result does not fit in a double: the inputs are too large in magnitude.
    #[error("{quantity} overflows (is not finite); the inputs are too large in magnitude")]
    Overflow {
        /// What overflowed.
        quantity: &'static str,
    },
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

impl SlipError {
    pub(crate) fn invalid(name: &'static str, value: f64, rule: impl Into<String>) -> Self {
        SlipError::InvalidValue {
            name,
            value,
            rule: rule.into(),
        }
    }
}

/// Checks that `value` is finite, returning it.
#[inline]
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, SlipError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SlipError::invalid(name, value, "must be a finite number"))
    }
}

/// Checks that `value` is finite and strictly positive, returning it.
#[inline]
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, SlipError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(SlipError::invalid(name, value, "must be greater than zero"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_value_and_the_rule() {
        let e = positive("stiffness", -3.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid stiffness = -3: must be greater than zero"
        );
        let e = finite("apex_height", f64::NAN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid apex_height = NaN: must be a finite number"
        );
    }
}
