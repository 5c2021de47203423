//! Semi-active control laws: the yield stress the MR valve is given as the landing proceeds,
//! as a [`touchdown_core::Control`].
//!
//! - [`Off`]: no field, the inactive strut (τ_y = 0).
//! - [`Constant`]: one yield stress for the whole landing.
//!
//! # Example
//! ```
//! use touchdown_core::{Control, Measurement};
//! use touchdown_control::Constant;
//!
//! let law = Constant::new(25.0e3)?; // [Pa]
//! assert_eq!(law.yield_stress(&Measurement::default()), 25.0e3);
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

use touchdown_core::{Control, Measurement, ParamError, check_non_negative};

/// The field off: zero yield stress throughout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Off;

impl Control for Off {
    fn yield_stress(&self, _measurement: &Measurement) -> f64 {
        0.0
    }
}

/// A constant yield stress for the whole landing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant {
    yield_stress: f64,
}

impl Constant {
    /// Apply `yield_stress` [Pa] (finite, non-negative) throughout.
    pub fn new(yield_stress: f64) -> Result<Self, ParamError> {
        Ok(Self {
            yield_stress: check_non_negative("yield stress", yield_stress)?,
        })
    }
}

impl Control for Constant {
    fn yield_stress(&self, _measurement: &Measurement) -> f64 {
        self.yield_stress
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_and_off() {
        let m = Measurement {
            stroke_rate: 3.0,
            ..Measurement::default()
        };
        assert_eq!(
            Constant::new(1.0e4).unwrap().yield_stress(&m).to_bits(),
            1.0e4_f64.to_bits()
        );
        assert_eq!(Off.yield_stress(&m).to_bits(), 0.0_f64.to_bits());
        assert!(Constant::new(-1.0).is_err());
        assert!(Constant::new(f64::NAN).is_err());
    }
}
