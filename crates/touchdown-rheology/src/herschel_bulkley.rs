//! Herschel-Bulkley fluid: a yield stress followed by a power law.

use touchdown_core::{ParamError, Rheology, Slit, check_positive};

/// A Herschel-Bulkley fluid, `τ = τ_y + K γ̇ⁿ` beyond yield. `n = 1` is the Bingham plastic of
/// plastic viscosity `K`; `n < 1` shear-thins as MR fluids do at high shear rates.
///
/// Only the forward slit-flow relation is closed form (Wang & Gordaninejad 1999):
/// with wall stress `τ_w = Δp h / (2 l)`, `Δ = τ_w - τ_y`, `m = 1/n`,
/// `Q = 2 b (h / 2 τ_w)² K^(-m) [Δ^(m+2) / (m+2) + τ_y Δ^(m+1) / (m+1)]`.
/// [`Rheology::slit_pressure_drop`] is left to its default, so valves invert it numerically.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerschelBulkley {
    consistency: f64,
    flow_index: f64,
}

impl HerschelBulkley {
    /// A fluid of `consistency` K [Pa·sⁿ] and `flow_index` n (both positive, finite).
    pub fn new(consistency: f64, flow_index: f64) -> Result<Self, ParamError> {
        Ok(Self {
            consistency: check_positive("consistency", consistency)?,
            flow_index: check_positive("flow index", flow_index)?,
        })
    }

    /// Consistency K [Pa·sⁿ].
    pub fn consistency(&self) -> f64 {
        self.consistency
    }

    /// Flow index n [-].
    pub fn flow_index(&self) -> f64 {
        self.flow_index
    }
}

impl Rheology for HerschelBulkley {
    fn slit_flow(&self, slit: &Slit, pressure_drop: f64, yield_stress: f64) -> f64 {
        let tau_y = yield_stress.max(0.0);
        let wall = pressure_drop.abs() * slit.height() / (2.0 * slit.length());
        let excess = wall - tau_y;
        if excess <= 0.0 {
            return 0.0;
        }
        let m = 1.0 / self.flow_index;
        let half = slit.height() / 2.0;
        let integral = excess.powf(m + 2.0) / (m + 2.0) + tau_y * excess.powf(m + 1.0) / (m + 1.0);
        let q = 2.0 * slit.width() * (half / wall).powi(2) * integral / self.consistency.powf(m);
        q.copysign(pressure_drop)
    }

    fn slit_yield_pressure(&self, slit: &Slit, yield_stress: f64) -> f64 {
        2.0 * yield_stress.max(0.0) * slit.aspect_ratio()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Bingham;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    proptest! {
        /// With n = 1 the forward law is Bingham's (Buckingham's) over the physical range.
        #[test]
        fn unit_index_is_bingham(dp in 1.0..1.0e7_f64, tau in 0.0..1.0e5_f64, k in 0.01..1.0_f64) {
            let slit = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
            let hb = HerschelBulkley::new(k, 1.0).unwrap();
            let b = Bingham::new(k).unwrap();
            let (q_hb, q_b) = (hb.slit_flow(&slit, dp, tau), b.slit_flow(&slit, dp, tau));
            prop_assert!((q_hb - q_b).abs() <= 1e-9 * q_b.abs().max(1e-300), "{q_hb} {q_b}");
        }

        /// Flow is odd and increasing in pressure drop.
        #[test]
        fn flow_is_odd_and_increasing(dp in 1.0..1.0e7_f64, tau in 0.0..5.0e4_f64, n in 0.3..1.5_f64) {
            let slit = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
            let hb = HerschelBulkley::new(0.1, n).unwrap();
            let q = hb.slit_flow(&slit, dp, tau);
            prop_assert!((hb.slit_flow(&slit, -dp, tau) + q).abs() <= 1e-15 * q.abs());
            prop_assert!(hb.slit_flow(&slit, dp * 1.01, tau) >= q);
        }
    }

    #[test]
    fn no_flow_below_yield_and_no_closed_inverse() {
        let slit = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
        let hb = HerschelBulkley::new(0.1, 0.8).unwrap();
        let yield_drop = hb.slit_yield_pressure(&slit, 1.0e4);
        assert_relative_eq!(yield_drop, 2.0 * 1.0e4 * 0.024 / 0.0078);
        assert!(hb.slit_flow(&slit, 0.999 * yield_drop, 1.0e4).abs() < 1e-300);
        assert!(hb.slit_pressure_drop(&slit, 1e-3, 1.0e4).is_none());
        assert!(HerschelBulkley::new(0.1, 0.0).is_err());
    }
}
