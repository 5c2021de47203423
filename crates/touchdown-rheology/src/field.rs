//! Yield stress of an MR fluid against the applied magnetic field.

use touchdown_core::{FieldResponse, ParamError, check_positive};

/// Prefactor of the MRF-132DG-type fit [Pa].
const FIT_PREFACTOR: f64 = 271_700.0;
/// Exponent of the volume fraction in the fit [-].
const FIT_EXPONENT: f64 = 1.5239;
/// Field scale of the fit's tanh [m/A].
const FIT_FIELD_SCALE: f64 = 6.33e-6;

/// The yield stress of an MR fluid as a function of field strength H, in the published fit
/// `τ_y(H) = C · 271700 · φ^1.5239 · tanh(6.33e-6 H)` [Pa], H in [A/m], φ the particle volume
/// fraction and C a calibration factor near 1. It saturates at `C · 271700 · φ^1.5239`
/// (about 47.9 kPa for φ = 0.32, C = 1), as MRF-132DG does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldCurve {
    saturation: f64,
}

impl FieldCurve {
    /// The fit for volume fraction `volume_fraction` φ in (0, 1) and calibration `scale` C > 0.
    pub fn new(volume_fraction: f64, scale: f64) -> Result<Self, ParamError> {
        let phi = check_positive("volume fraction", volume_fraction)?;
        if phi >= 1.0 {
            return Err(ParamError::AboveLimit {
                name: "volume fraction",
                value: phi,
                limit: 1.0,
                reason: "a fraction",
            });
        }
        let c = check_positive("field curve scale", scale)?;
        Ok(Self {
            saturation: c * FIT_PREFACTOR * phi.powf(FIT_EXPONENT),
        })
    }

    /// The MRF-132DG fit: φ = 0.32, C = 1.
    pub fn mrf_132dg() -> Self {
        Self {
            saturation: FIT_PREFACTOR * 0.32_f64.powf(FIT_EXPONENT),
        }
    }

    /// Saturation yield stress [Pa], the limit as H -> ∞.
    pub fn saturation(&self) -> f64 {
        self.saturation
    }

    /// Yield stress [Pa] at field `field` H [A/m]; the field's sign does not matter.
    pub fn yield_stress(&self, field: f64) -> f64 {
        self.saturation * (FIT_FIELD_SCALE * field.abs()).tanh()
    }

    /// The field [A/m] that gives `yield_stress` [Pa]; `None` at or beyond saturation.
    pub fn field(&self, yield_stress: f64) -> Option<f64> {
        let ratio = yield_stress.max(0.0) / self.saturation;
        (ratio < 1.0).then(|| ratio.atanh() / FIT_FIELD_SCALE)
    }
}

impl FieldResponse for FieldCurve {
    fn yield_stress(&self, field: f64) -> f64 {
        FieldCurve::yield_stress(self, field)
    }

    fn field(&self, yield_stress: f64) -> Option<f64> {
        FieldCurve::field(self, yield_stress)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mrf_132dg_values() {
        let curve = FieldCurve::mrf_132dg();
        // 271700 · 0.32^1.5239 = 47.86 kPa; at 250 kA/m tanh(1.5825) = 0.919 -> 43.98 kPa, the
        // datasheet's "about 44 kPa".
        assert_relative_eq!(curve.saturation(), 47_861.65, max_relative = 1e-6);
        assert_relative_eq!(curve.yield_stress(250.0e3), 43_984.45, max_relative = 1e-6);
        assert_relative_eq!(curve.yield_stress(0.0), 0.0);
        let h = curve.field(25.0e3).unwrap();
        assert_relative_eq!(curve.yield_stress(h), 25.0e3, max_relative = 1e-12);
        assert!(curve.field(curve.saturation()).is_none());
        assert!(FieldCurve::new(1.2, 1.0).is_err());
        assert!(FieldCurve::new(0.32, f64::NAN).is_err());
    }
}
