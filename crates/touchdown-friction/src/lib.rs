//! Strut friction, as a [`touchdown_core::Friction`].
//!
//! [`Coulomb`]: a bearing force plus seal friction proportional to the gas force,
//! `F_f = F_b + μ_g F_g(s)`, the form gear-dynamics codes use for oleo-pneumatic struts
//! (seal drag grows with the gas pressure behind the seals). Sliding, it opposes the stroke
//! rate; at rest it holds up to `F_f`, so the strut sticks in a band around the gas force and
//! breaks out of its top stop only beyond `F_g(0) + F_f`. Nothing is smoothed: the driver
//! locates the stick and slip like the yield stress's.
//!
//! # Example
//! ```
//! use touchdown_core::Friction;
//! use touchdown_friction::Coulomb;
//!
//! let f = Coulomb::new(800.0, 0.02)?; // 800 N of bearing friction, 2 % of the gas force
//! assert_eq!(f.force(12_000.0), 800.0 + 240.0);
//! // Over 0.1 m of travel in which the gas took 1500 J: 80 J + 30 J.
//! assert_eq!(f.work(0.1, 1500.0), 110.0);
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

use touchdown_core::{Friction, ParamError, check_non_negative};

/// Coulomb friction: a bearing force and a seal friction coefficient on the gas force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coulomb {
    bearing: f64,
    gas_coefficient: f64,
}

impl Coulomb {
    /// Bearing friction `bearing` [N] >= 0 and seal friction `gas_coefficient` [-] >= 0 times
    /// the gas force.
    pub fn new(bearing: f64, gas_coefficient: f64) -> Result<Self, ParamError> {
        Ok(Self {
            bearing: check_non_negative("friction force", bearing)?,
            gas_coefficient: check_non_negative("friction gas coefficient", gas_coefficient)?,
        })
    }

    /// No friction.
    pub fn none() -> Self {
        Self {
            bearing: 0.0,
            gas_coefficient: 0.0,
        }
    }
}

impl Friction for Coulomb {
    #[inline]
    fn force(&self, gas_force: f64) -> f64 {
        self.bearing + self.gas_coefficient * gas_force.max(0.0)
    }

    #[inline]
    fn work(&self, travel: f64, gas_work: f64) -> f64 {
        self.bearing * travel.abs() + self.gas_coefficient * gas_work.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn bad_values_are_refused() {
        assert!(Coulomb::new(-1.0, 0.0).is_err());
        assert!(Coulomb::new(0.0, -0.1).is_err());
        assert!(Coulomb::new(f64::NAN, 0.0).is_err());
        assert!(Coulomb::none().force(1e4).abs() < f64::MIN_POSITIVE);
    }

    proptest! {
        /// Bearing 0..5 kN, coefficient 0..0.1, gas forces 0..1e6 N: the force is never
        /// negative and grows with the gas force; the work over a travel equals the integral
        /// of the force over it, for a gas force linear in the stroke (so `gas_work` is its
        /// trapezoid), and is the same in either direction (the band is symmetric).
        #[test]
        fn friction_laws(b in 0.0..5e3_f64, mu in 0.0..0.1_f64, g0 in 0.0..1e6_f64, g1 in 0.0..1e6_f64, travel in 0.0..0.3_f64) {
            let f = Coulomb::new(b, mu).unwrap();
            prop_assert!(f.force(g0) >= 0.0);
            if g1 > g0 { prop_assert!(f.force(g1) >= f.force(g0)); }
            let gas_work = 0.5 * (g0 + g1) * travel;
            let integral = 0.5 * (f.force(g0) + f.force(g1)) * travel;
            prop_assert!((f.work(travel, gas_work) - integral).abs() <= 1e-9 * integral.max(1.0));
            prop_assert_eq!(f.work(-travel, -gas_work).to_bits(), f.work(travel, gas_work).to_bits());
        }
    }
}
