//! Newtonian fluid: Poiseuille flow between parallel plates.

use touchdown_core::{ParamError, Rheology, Slit, check_positive};

/// A Newtonian fluid of dynamic viscosity μ. Its slit flow is Poiseuille's,
/// `Q = b h³ Δp / (12 μ l)`. It has no field response: the yield stress argument is ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newtonian {
    viscosity: f64,
}

impl Newtonian {
    /// A fluid of `viscosity` [Pa·s] (positive, finite).
    pub fn new(viscosity: f64) -> Result<Self, ParamError> {
        Ok(Self {
            viscosity: check_positive("viscosity", viscosity)?,
        })
    }

    /// Dynamic viscosity μ [Pa·s].
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }
}

impl Rheology for Newtonian {
    fn slit_flow(&self, slit: &Slit, pressure_drop: f64, _yield_stress: f64) -> f64 {
        pressure_drop / (self.viscosity * slit.poiseuille_resistance())
    }

    fn slit_yield_pressure(&self, _slit: &Slit, _yield_stress: f64) -> f64 {
        0.0
    }

    fn slit_pressure_drop(&self, slit: &Slit, flow: f64, _yield_stress: f64) -> Option<f64> {
        Some(self.viscosity * slit.poiseuille_resistance() * flow)
    }

    fn linear_slit_resistance(&self, slit: &Slit) -> Option<f64> {
        Some(self.viscosity * slit.poiseuille_resistance())
    }

    fn slit_pressure_drop_slope(&self, slit: &Slit, _: f64, _: f64, _: f64) -> Option<f64> {
        self.linear_slit_resistance(slit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn poiseuille_known_answer() {
        // b = 0.1 m, h = 1 mm, l = 0.02 m, μ = 0.1 Pa·s, Q = 1e-4 m³/s:
        // Δp = 12 · 0.1 · 0.02 · 1e-4 / (0.1 · 1e-9) = 24 000 Pa.
        let slit = Slit::new(0.1, 1.0e-3, 0.02).unwrap();
        let fluid = Newtonian::new(0.1).unwrap();
        assert_relative_eq!(
            fluid.slit_pressure_drop(&slit, 1.0e-4, 0.0).unwrap(),
            24_000.0,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            fluid.slit_flow(&slit, 24_000.0, 5.0e3),
            1.0e-4,
            max_relative = 1e-14
        );
    }

    #[test]
    fn rejects_non_physical_viscosity() {
        for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            assert!(Newtonian::new(bad).is_err(), "{bad}");
        }
    }
}
