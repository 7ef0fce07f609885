//! The library's error type: every variant names the offending value and the rule it breaks.

/// Errors returned by slipmap's library functions.
///
/// Physical outcomes of a step (a fall, a descending liftoff, …) are *not* errors; they are
/// reported as [`crate::Outcome`]. Errors are reserved for input that breaks a rule and for
/// numerical failures of the integrator.
#[derive(Debug, thiserror::Error)]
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
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error (or, where the file's content is at fault, its
        /// description as [`std::io::ErrorKind::Other`]).
        #[source]
        source: std::io::Error,
    },
    /// A result does not fit in a double: the inputs are too large in magnitude.
    #[error("{quantity} overflows (is not finite); the inputs are too large in magnitude")]
    Overflow {
        /// What overflowed.
        quantity: &'static str,
    },
    /// The integrator failed: an option breaks a rule, or the integration itself (step limit,
    /// step-size underflow, non-finite state).
    #[error(transparent)]
    Ode(#[from] crate::ode::OdeError),
    /// The leg's damper is too stiff for the explicit integrator of the exact stance: it holds
    /// the steps to about its time scale `m / c`, and the integration stopped (at its step
    /// limit, or with a step size that underflowed) before the stance ended. The integrator's
    /// error is kept as the source.
    #[error(
        "the damper (damping = {damping:e} N s/m, damping_ratio = {damping_ratio:e}) is too stiff \
         for the explicit integrator: it holds the steps to about its time scale \
         m/c = {time_scale:.3e} s, and the integration stopped {} at t = {time:.3e} s of the \
         stance",
        how_it_stopped(.source)
    )]
    StiffDamper {
        /// The damping coefficient `c` (N·s/m).
        damping: f64,
        /// The damping ratio `ζ = c / (2 sqrt(k m))`.
        damping_ratio: f64,
        /// The damper's time scale `m / c` (s).
        time_scale: f64,
        /// Time from touchdown reached (s).
        time: f64,
        /// The integrator's error.
        #[source]
        source: crate::ode::OdeError,
    },
    /// A numerical building block failed (a root finder's bracket).
    #[error(transparent)]
    Math(#[from] crate::math::MathError),
}

impl SlipError {
    /// A file error: the operating system's `source` for `path`.
    pub(crate) fn io(path: impl std::fmt::Display, source: std::io::Error) -> Self {
        SlipError::Io {
            path: path.to_string(),
            source,
        }
    }

    /// A file whose content is at fault: `message` kept as the error's source.
    pub(crate) fn file(path: impl std::fmt::Display, message: impl std::fmt::Display) -> Self {
        SlipError::io(path, std::io::Error::other(message.to_string()))
    }

    pub(crate) fn invalid(name: &'static str, value: f64, rule: impl Into<String>) -> Self {
        SlipError::InvalidValue {
            name,
            value,
            rule: rule.into(),
        }
    }
}

/// Why an integration stopped, for [`SlipError::StiffDamper`].
fn how_it_stopped(error: &crate::ode::OdeError) -> String {
    match error {
        crate::ode::OdeError::StepLimit { max_steps, .. } => {
            format!("after its limit of {max_steps} steps")
        }
        crate::ode::OdeError::StepSizeUnderflow { .. } => {
            "with a step size that underflowed".into()
        }
        other => format!("({other})"),
    }
}

/// Checks that `value` is finite, returning it.
#[inline]
pub fn finite(name: &'static str, value: f64) -> Result<f64, SlipError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SlipError::invalid(name, value, "must be a finite number"))
    }
}

/// Checks that `value` is finite and strictly positive, returning it.
#[inline]
pub fn positive(name: &'static str, value: f64) -> Result<f64, SlipError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(SlipError::invalid(name, value, "must be greater than zero"))
    }
}

/// Checks that `value` is finite and not negative, returning it.
#[inline]
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, SlipError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(SlipError::invalid(name, value, "must not be negative"))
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

    #[test]
    fn io_keeps_the_operating_systems_error_as_its_source() {
        let os = std::fs::File::open("/nonexistent/slipmap").unwrap_err();
        let message = os.to_string();
        let e = SlipError::io("/nonexistent/slipmap", os);
        assert_eq!(e.to_string(), format!("/nonexistent/slipmap: {message}"));
        let source = std::error::Error::source(&e).unwrap();
        let source = source.downcast_ref::<std::io::Error>().unwrap();
        assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
    }

    #[test]
    fn subsystem_errors_keep_their_messages() {
        let ode = crate::ode::Options::with_tolerance(-1.0).unwrap_err();
        let e = SlipError::from(ode.clone());
        assert_eq!(e.to_string(), ode.to_string());
        assert!(matches!(
            e,
            SlipError::Ode(crate::ode::OdeError::InvalidValue {
                name: "tolerance",
                ..
            })
        ));
        let math = crate::math::brent::brent(|x| x, (1.0, 1.0), (2.0, 2.0), 0.0, 10).unwrap_err();
        let e = SlipError::from(math);
        assert!(e.to_string().starts_with("invalid bracket = 2: "), "{e}");
    }
}
