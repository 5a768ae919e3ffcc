//! Errors of the core: every variant names the field and what was expected, in one line.

use thiserror::Error;

/// A user-facing error raised by the core.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CoreError {
    /// A parameter is out of range, non-finite or inconsistent.
    #[error("{field}: expected {expected}")]
    Invalid {
        /// Name of the offending field as the user wrote it.
        field: String,
        /// What a valid value looks like.
        expected: String,
    },
    /// Input data (a log, a sample) is malformed.
    #[error("{location}: {message}")]
    Data {
        /// Where: "line 12", "sample 301 (t = 3.01 s)".
        location: String,
        /// What is wrong and what was expected.
        message: String,
    },
}

impl CoreError {
    /// An invalid parameter.
    pub fn invalid(field: impl Into<String>, expected: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            expected: expected.into(),
        }
    }

    /// Malformed data at a location.
    pub fn data(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Data {
            location: location.into(),
            message: message.into(),
        }
    }
}

/// Result alias of the core.
pub type CoreResult<T> = Result<T, CoreError>;

/// Require a finite value, naming the field otherwise.
pub fn finite(field: &str, value: f64) -> CoreResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoreError::invalid(field, "a finite number"))
    }
}

/// Require a finite, strictly positive value.
pub fn positive(field: &str, value: f64) -> CoreResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CoreError::invalid(field, "a finite number > 0"))
    }
}

/// Require a finite, non-negative value.
pub fn non_negative(field: &str, value: f64) -> CoreResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CoreError::invalid(field, "a finite number >= 0"))
    }
}
