//! The parameter error every constructor returns, and the checks that produce it.

/// A physical parameter that a constructor refused. Each variant names the parameter and carries
/// the offending value, so the message can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("{name} must be a finite number, got {}", Value(*value))]
    NotFinite {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must be strictly positive.
    #[error("{name} must be positive, got {}", Value(*value))]
    NotPositive {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value must not be negative.
    #[error("{name} must not be negative, got {}", Value(*value))]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The value is below the least value the model admits.
    #[error("{name} must be at least {}, got {}", Value(*min), Value(*value))]
    BelowMinimum {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The least admissible value.
        min: f64,
    },
    /// The value must be smaller than a bound set by another parameter.
    #[error("{name} must be below {} ({reason}), got {}", Value(*limit), Value(*value))]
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
    #[error("{name} must exceed {} ({reason}), got {}", Value(*limit), Value(*value))]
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

/// A number as a message shows it: at most 6 significant digits, plain between 1e-4 and 1e6
/// and in exponent form beyond (`0.0078`, `250000`, `1.5e-7`, `1e308`), `NaN`, `inf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value(pub f64);

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if !v.is_finite() || v == 0.0 {
            return write!(f, "{v}");
        }
        let scientific = format!("{v:.5e}");
        let (mantissa, exponent) = scientific.split_once('e').unwrap_or((&scientific, "0"));
        let exponent: i32 = exponent.parse().unwrap_or(0);
        let trim = |s: &str| {
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s.to_string()
            }
        };
        if (-4..6).contains(&exponent) {
            let decimals = usize::try_from(5 - exponent).unwrap_or(0);
            write!(f, "{}", trim(&format!("{v:.decimals$}")))
        } else {
            write!(f, "{}e{exponent}", trim(mantissa))
        }
    }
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
    fn values_show_at_most_six_significant_digits() {
        let shown = |v: f64| Value(v).to_string();
        assert_eq!(shown(0.0078), "0.0078");
        assert_eq!(shown(250_000.0), "250000");
        assert_eq!(shown(662_324.17), "662324");
        assert_eq!(shown(1_234_567.0), "1.23457e6");
        assert_eq!(shown(1e308), "1e308");
        assert_eq!(shown(-1e-308), "-1e-308");
        assert_eq!(shown(1.0 / 3.0), "0.333333");
        assert_eq!(shown(0.0001), "0.0001");
        assert_eq!(shown(0.00001234), "1.234e-5");
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::NEG_INFINITY), "-inf");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(3.0), "3");
    }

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
        assert_eq!(msg, "gap must be positive, got -1.5");
        let msg = check_positive("gap", -1e-300).unwrap_err().to_string();
        assert_eq!(msg, "gap must be positive, got -1e-300");
    }
}
