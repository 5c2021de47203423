//! The square-law orifice of a classic (passive) oleo-pneumatic strut.

use touchdown_core::{Damper, ParamError, check_positive};

/// A sharp-edged orifice of area `A_o` (compression) and recoil area `A_r` (extension):
/// `F_h = ρ A_h³ / (2 (C_d A)²) ṡ|ṡ|`, the turbulent orifice law with discharge coefficient
/// `C_d`. No yield: the stick band is empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orifice {
    compression: f64,
    extension: f64,
}

impl Orifice {
    /// An orifice of `area` A_o [m²] and `recoil_area` [m²] in a strut of `hydraulic_area`
    /// A_h [m²], with `discharge_coefficient` C_d (0 < C_d <= 1) and fluid `density` ρ [kg/m³].
    pub fn new(
        hydraulic_area: f64,
        area: f64,
        recoil_area: f64,
        discharge_coefficient: f64,
        density: f64,
    ) -> Result<Self, ParamError> {
        let a_h = check_positive("hydraulic area", hydraulic_area)?;
        let a_o = crate::check_orifice_area("orifice area", area, a_h)?;
        let a_r = crate::check_orifice_area("recoil area", recoil_area, a_h)?;
        let cd = crate::check_discharge_coefficient(discharge_coefficient)?;
        let rho = check_positive("density", density)?;
        let coefficient = |a: f64| rho * a_h.powi(3) / (2.0 * (cd * a).powi(2));
        Ok(Self {
            compression: coefficient(a_o),
            extension: coefficient(a_r),
        })
    }

    /// Damping coefficient in compression, `F_h / ṡ²` [N·s²/m²].
    pub fn compression_coefficient(&self) -> f64 {
        self.compression
    }

    /// Damping coefficient in extension, `F_h / ṡ²` [N·s²/m²].
    pub fn extension_coefficient(&self) -> f64 {
        self.extension
    }
}

impl Damper for Orifice {
    fn force(&self, rate: f64, _yield_stress: f64) -> f64 {
        let c = if rate >= 0.0 {
            self.compression
        } else {
            self.extension
        };
        c * rate * rate.abs()
    }

    fn breakaway_force(&self, _yield_stress: f64) -> f64 {
        0.0
    }

    fn rate_slope(&self, rate: f64, _yield_stress: f64, _force: f64) -> Option<f64> {
        let c = if rate >= 0.0 {
            self.compression
        } else {
            self.extension
        };
        Some(2.0 * c * rate.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn reference() -> Orifice {
        Orifice::new(0.0165, 1.2e-3, 3.6e-4, 0.7, 850.0).unwrap()
    }

    #[test]
    fn square_law_known_answer() {
        // 850 · 0.0165³ / (2 (0.7 · 1.2e-3)²) = 2705.72 N·s²/m².
        let o = reference();
        assert_relative_eq!(o.force(1.0, 0.0), 2705.716, max_relative = 1e-6);
        assert_relative_eq!(
            o.force(2.0, 0.0),
            4.0 * o.force(1.0, 0.0),
            max_relative = 1e-15
        );
        // Recoil: smaller area, (1.2 / 0.36)² times the coefficient.
        assert_relative_eq!(
            -o.force(-1.0, 0.0),
            o.force(1.0, 0.0) * (1.2_f64 / 0.36).powi(2),
            max_relative = 1e-12
        );
        assert_relative_eq!(o.breakaway_force(1e5), 0.0);
    }

    #[test]
    fn rejects_non_physical_values() {
        assert!(Orifice::new(0.0165, 0.0, 3.6e-4, 0.7, 850.0).is_err());
        assert!(Orifice::new(0.0165, 1.2e-3, 3.6e-4, 1.3, 850.0).is_err());
        assert!(Orifice::new(0.0165, 0.02, 3.6e-4, 0.7, 850.0).is_err());
        assert!(Orifice::new(0.0165, 1.2e-3, 3.6e-4, 0.7, f64::NAN).is_err());
    }

    proptest! {
        #[test]
        fn sign_follows_rate_and_magnitude_grows(rate in 1e-6..20.0_f64, f in 1.001..3.0_f64) {
            let o = reference();
            prop_assert!(o.force(rate, 0.0) > 0.0 && o.force(-rate, 0.0) < 0.0);
            prop_assert!(o.force(rate * f, 0.0) > o.force(rate, 0.0));
            prop_assert!(o.force(-rate * f, 0.0) < o.force(-rate, 0.0));
        }
    }
}
