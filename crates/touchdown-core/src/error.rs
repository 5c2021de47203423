//! The parameter error every constructor returns, and the checks that produce it.

/// A physical parameter that a constructor refused. Each variant names the parameter and carries
/// the offending value, so the message can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("{name} must be a finite number, got {value}")]
    NotFinite {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("{name} must be positive, got {value}")]
    NotPositive {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must not be negative.
    #[error("{name} must not be negative, got {value}")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is below the least value the model admits.
    #[error("{name} must be at least {min}, got {value}")]
    BelowMinimum {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The least admissible value.
        min: f64,
    },
    /// The value must be smaller than a bound set by another parameter.
    #[error("{name} must be below {limit} ({reason}), got {value}")]
    AboveLimit {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The bound it must stay below.
        limit: f64,
        /// What sets the bound, in words.
        reason: &'static str,
    },
    /// The value must be larger than a bound set by another parameter.
    #[error("{name} must exceed {limit} ({reason}), got {value}")]
    BelowLimit {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The bound it must exceed.
        limit: f64,
        /// What sets the bound, in words.
        reason: &'static str,
    },
    /// A table is malformed (too short, not increasing, ...).
    #[error("{name}: {problem} (at entry {index})")]
    BadTable {
        /// Parameter name.
        name: &'static str,
        /// Index of the first offending entry.
        index: usize,
        /// What is wrong with it.
        problem: &'static str,
    },
}

/// `value` if it is finite, else [`ParamError::NotFinite`].
pub fn check_finite(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::NotFinite { name, value })
    }
}

/// `value` if it is finite and `> 0`.
pub fn check_positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    check_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::NotPositive { name, value })
    }
}

/// `value` if it is finite and `>= 0`.
pub fn check_non_negative(name: &'static str, value: f64) -> Result<f64, ParamError> {
    check_finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::Negative { name, value })
    }
}

/// `value` if it is finite and `>= min`.
pub fn check_at_least(name: &'static str, value: f64, min: f64) -> Result<f64, ParamError> {
    check_finite(name, value)?;
    if value >= min {
        Ok(value)
    } else {
        Err(ParamError::BelowMinimum { name, value, min })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_parameter_and_value() {
        assert_eq!(
            check_positive("mass", -2.0),
            Err(ParamError::NotPositive {
                name: "mass",
                value: -2.0
            })
        );
        assert!(matches!(
            check_positive("mass", f64::NAN),
            Err(ParamError::NotFinite { name: "mass", .. })
        ));
        assert!(check_positive("mass", 0.0).is_err());
        assert_eq!(check_non_negative("damping", 0.0), Ok(0.0));
        assert!(check_non_negative("damping", -0.0).is_ok());
        assert!(check_non_negative("damping", f64::INFINITY).is_err());
        assert_eq!(
            check_at_least("polytropic_index", 0.9, 1.0),
            Err(ParamError::BelowMinimum {
                name: "polytropic_index",
                value: 0.9,
                min: 1.0
            })
        );
        let msg = check_positive("gap", -1.5).unwrap_err().to_string();
        assert!(msg.contains("gap") && msg.contains("-1.5"), "{msg}");
    }
}
