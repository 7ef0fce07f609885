//! Errors of the numerical building blocks.

/// Errors of [`crate::math`]. [`crate::SlipError`] wraps them unchanged (`SlipError::Math`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MathError {
    /// The values given to a root finder do not bracket a root, or the function is not
    /// finite inside the bracket.
    #[error("invalid {name} = {value}: {rule}")]
    InvalidBracket {
        /// `bracket` (the end values) or `root_function` (a value inside).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The rule it breaks, in words.
        rule: String,
    },
}
