//! Tyre contact, as a [`touchdown_core::Tyre`].
//!
//! [`TableTyre`] follows a measured static force-deflection curve (NACA Report 1154's
//! approach), with linear damping; its kinks are switches an integrator locates.
//!
//! [`LinearTyre`] is the seed's eq. 9: `F_t = k_t x_l + c_t ẋ_l` while the wheel is on the
//! ground (`x_l >= 0`), zero off it. By default the force is also clamped at zero, since the
//! ground cannot pull the wheel down; the paper's unclamped form (the sum may go negative) is
//! the option `tension = true`.
//!
//! # Example
//! ```
//! use touchdown_core::Tyre;
//! use touchdown_tyre::LinearTyre;
//!
//! let tyre = LinearTyre::new(5.0e5, 500.0, false)?; // k_t [N/m], c_t [N·s/m], no tension
//! assert_eq!(tyre.force(0.01, 1.0), 5.0e5 * 0.01 + 500.0);
//! assert_eq!(tyre.force(-0.01, 1.0), 0.0); // off the ground
//! assert_eq!(tyre.force(0.001, -10.0), 0.0); // unloading faster than the tyre recovers
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

mod table;

pub use table::TableTyre;
use touchdown_core::{ParamError, Tyre, check_non_negative, check_positive};

/// A linear spring-damper tyre with lift-off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearTyre {
    stiffness: f64,
    damping: f64,
    tension: bool,
}

impl LinearTyre {
    /// A tyre of `stiffness` k_t [N/m] (positive) and `damping` c_t [N·s/m] (non-negative);
    /// `tension` lets the force go negative while the wheel is on the ground.
    pub fn new(stiffness: f64, damping: f64, tension: bool) -> Result<Self, ParamError> {
        Ok(Self {
            stiffness: check_positive("tyre stiffness", stiffness)?,
            damping: check_non_negative("tyre damping", damping)?,
            tension,
        })
    }

    /// Stiffness k_t [N/m].
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// Damping c_t [N·s/m].
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// Whether the force may go negative on the ground.
    pub fn tension(&self) -> bool {
        self.tension
    }
}

impl Tyre for LinearTyre {
    fn force(&self, deflection: f64, rate: f64) -> f64 {
        ground_force(deflection, self.tension, || {
            self.contact_force(deflection, rate)
        })
    }

    fn contact_force(&self, deflection: f64, rate: f64) -> f64 {
        self.stiffness * deflection + self.damping * rate
    }

    fn contact_margin(&self, deflection: f64, rate: f64) -> f64 {
        if self.tension {
            deflection
        } else {
            // Positive iff x > 0 and k x + c v > 0; continuous across both switches.
            deflection.min(deflection + self.damping / self.stiffness * rate)
        }
    }

    fn stored_energy(&self, deflection: f64) -> f64 {
        let x = deflection.max(0.0);
        0.5 * self.stiffness * x * x
    }
}

/// The ground's force on a wheel at `deflection` [m] from its contact law `contact`: none off
/// the ground, and without `tension` never pulling the wheel down.
fn ground_force(deflection: f64, tension: bool, contact: impl FnOnce() -> f64) -> f64 {
    if deflection < 0.0 {
        return 0.0;
    }
    let force = contact();
    if tension { force } else { force.max(0.0) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn tension_option_follows_the_paper() {
        let paper = LinearTyre::new(5.0e5, 500.0, true).unwrap();
        assert_relative_eq!(paper.force(0.001, -10.0), 500.0 - 5000.0);
        assert_relative_eq!(paper.force(-0.001, -10.0), 0.0);
        assert!(LinearTyre::new(0.0, 500.0, false).is_err());
        assert!(LinearTyre::new(5e5, -1.0, false).is_err());
        assert!(LinearTyre::new(5e5, f64::NAN, false).is_err());
        assert!(LinearTyre::new(5e5, 0.0, false).is_ok());
    }

    proptest! {
        /// Deflections ±0.5 m, rates ±20 m/s, k in [1e4, 1e7] N/m, c in [0, 1e4] N·s/m.
        #[test]
        fn force_laws(x in -0.5..0.5_f64, v in -20.0..20.0_f64, k in 1e4..1e7_f64, c in 0.0..1e4_f64) {
            let tyre = LinearTyre::new(k, c, false).unwrap();
            let f = tyre.force(x, v);
            prop_assert!(f >= 0.0);
            if x < 0.0 { prop_assert!(f == 0.0); }
            // The margin is positive exactly where the tyre carries load.
            prop_assert_eq!(tyre.contact_margin(x, v) > 0.0, f > 0.0);
            if tyre.contact_margin(x, v) > 0.0 { prop_assert_eq!(tyre.contact_force(x, v).to_bits(), f.to_bits()); }
            // Dissipation rate F v - d/dt(k x²/2) = F v - k x⁺ v is never negative.
            prop_assert!(f * v - k * x.max(0.0) * v >= -1e-9 * (k * x.abs() * v.abs()));
            let t = LinearTyre::new(k, c, true).unwrap();
            if x < 0.0 { prop_assert!(t.force(x, v) == 0.0); }
            if t.contact_margin(x, v) > 0.0 { prop_assert_eq!(t.contact_force(x, v).to_bits(), t.force(x, v).to_bits()); }
        }
    }
}
