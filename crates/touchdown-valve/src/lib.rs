//! Strut valves: the hydraulic force of the fluid driven through the strut's orifice, as a
//! [`touchdown_core::Damper`].
//!
//! - [`MrValve`]: the seed's MR valve. The annular gap of mean diameter `d` and height `h` is a
//!   slit of width `b = π d`; the flow `Q = A_h ṡ` crosses an inactive length `l_i` (no field,
//!   Poiseuille, seed eq. 3) and an active length `l_mr` (the applied yield stress, seed eq. 4),
//!   so `F_h = A_h (Δp_i(Q) + Δp_mr(Q, τ_y))` (eq. 2). The pressure drops come from any
//!   [`touchdown_core::Rheology`]: its exact solve when it has one (Bingham's Buckingham root),
//!   otherwise a bracketed Brent inversion of its forward flow law (`roots`).
//!   With Bingham and `F_τ = l_mr A_h τ_y / h`, `F_μ = 12 μ_p l_mr A_h² |ṡ| / (b h³)` the active
//!   force is the largest root of `F³ - (3F_τ + F_μ) F² + 4F_τ³ = 0`.
//! - [`MeteringPin`]: an orifice whose compression area a pin sets along the stroke (a table,
//!   linear between its points, its kinks located as switches), with a recoil area.
//! - [`Orifice`]: the classic oleo, `F_h = ρ A_h³ / (2 (C_d A_o)²) ṡ|ṡ|`, with a separate recoil
//!   area for extension.
//!
//! # Example
//! The valve takes any rheology; here a fluid defined on the spot by its forward slit-flow
//! law only (a Bingham plastic), which the valve inverts itself. `touchdown-rheology` has the
//! ready-made models, with exact solves.
//! ```
//! use touchdown_core::{Damper, Rheology, Slit};
//! use touchdown_valve::MrValve;
//!
//! struct Plastic { mu: f64 }
//! impl Rheology for Plastic {
//!     fn slit_flow(&self, slit: &Slit, dp: f64, tau: f64) -> f64 {
//!         let x = (self.slit_yield_pressure(slit, tau) / dp.abs()).min(1.0);
//!         let newtonian = dp / (self.mu * slit.poiseuille_resistance());
//!         newtonian * (1.0 - x).powi(2) * (2.0 + x) / 2.0
//!     }
//!     fn slit_yield_pressure(&self, slit: &Slit, tau: f64) -> f64 {
//!         2.0 * tau * slit.length() / slit.height()
//!     }
//! }
//!
//! // The seed's valve: A_h = 0.0165 m², l_i = l_mr = 24 mm, h = 7.8 mm, d = 50 mm.
//! let valve = MrValve::new(Plastic { mu: 0.1 }, 0.0165, 0.024, 0.024, 0.0078, 0.05)?;
//! let tau = 25.0e3; // [Pa]
//! // At rest the fluid holds 2 F_τ = 2 l_mr A_h τ_y / h without flowing.
//! approx::assert_relative_eq!(valve.breakaway_force(tau), 2.0 * 0.024 * 0.0165 * tau / 0.0078);
//! assert!(valve.force(0.5, tau) > valve.breakaway_force(tau));
//! assert_eq!(valve.force(-0.5, tau).to_bits(), (-valve.force(0.5, tau)).to_bits()); // odd
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

mod metering_pin;
mod mr;
mod orifice;

pub use metering_pin::MeteringPin;
pub use mr::MrValve;
pub use orifice::Orifice;

/// A discharge coefficient in (0, 1]: no orifice discharges more than its area.
fn check_discharge_coefficient(value: f64) -> Result<f64, touchdown_core::ParamError> {
    let cd = touchdown_core::check_positive("discharge coefficient", value)?;
    if cd > 1.0 {
        return Err(touchdown_core::ParamError::AboveLimit {
            name: "discharge coefficient",
            value: cd,
            limit: 1.0,
            reason: "no orifice discharges more than its area",
        });
    }
    Ok(cd)
}

/// An orifice area [m²]: positive, and below the hydraulic area `hydraulic_area` [m²].
fn check_orifice_area(
    name: &'static str,
    area: f64,
    hydraulic_area: f64,
) -> Result<f64, touchdown_core::ParamError> {
    let area = touchdown_core::check_positive(name, area)?;
    if area >= hydraulic_area {
        return Err(touchdown_core::ParamError::AboveLimit {
            name,
            value: area,
            limit: hydraulic_area,
            reason: "the hydraulic area",
        });
    }
    Ok(area)
}
