//! Constitutive laws of the strut fluid, each as its flow relation through a plane slit
//! ([`touchdown_core::Rheology`]).
//!
//! - [`Newtonian`]: Poiseuille slit flow, `Δp = 12 μ l Q / (b h³)`.
//! - [`Bingham`]: Bingham plastic `τ = τ_y + μ_p γ̇`, whose slit flow is the Buckingham(-Reiner)
//!   relation. With `P_τ = τ_y l / h` and the Newtonian drop `P_μ = 12 μ_p l |Q| / (b h³)` the
//!   pressure drop `P` is the largest root of `P³ - (3 P_τ + P_μ) P² + 4 P_τ³ = 0`, unique in
//!   `[2 P_τ, 3 P_τ + P_μ]`; [`buckingham_root`] solves it to full precision for every Bingham
//!   number `Bn = P_τ / P_μ` from the Newtonian limit (`Bn -> 0`) to the plug limit
//!   (`Bn -> ∞`, `P -> 2 P_τ`).
//! - [`HerschelBulkley`]: `τ = τ_y + K γ̇ⁿ`; only its forward flow relation is known in closed
//!   form, so a valve inverts it numerically. It shows a new model joins without valve changes.
//! - [`FieldCurve`]: the MR fluid's yield stress against magnetic field (an MRF-132DG-type fit).
//!
//! Reference: Buckingham (1921); Wang & Gordaninejad, *Flow analysis of field-controllable,
//! electro- and magneto-rheological fluids using Herschel-Bulkley model*, J. Intell. Mater.
//! Syst. Struct. 10 (1999).
//!
//! # Example
//! ```
//! use touchdown_core::{Rheology, Slit};
//! use touchdown_rheology::Bingham;
//!
//! let fluid = Bingham::new(0.1)?; // plastic viscosity [Pa·s]
//! let slit = Slit::annulus(0.05, 0.0078, 0.024)?;
//! let yield_stress = 25.0e3; // [Pa]
//! let dp = fluid.slit_pressure_drop(&slit, 1.0e-3, yield_stress).unwrap();
//! // Never below the yield pressure 2 τ_y l / h, and the forward law gives back the flow.
//! assert!(dp > fluid.slit_yield_pressure(&slit, yield_stress));
//! approx::assert_relative_eq!(fluid.slit_flow(&slit, dp, yield_stress), 1.0e-3, max_relative = 1e-12);
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

mod bingham;
mod field;
mod herschel_bulkley;
mod newtonian;

pub use bingham::{Bingham, buckingham_root};
pub use field::FieldCurve;
pub use herschel_bulkley::HerschelBulkley;
pub use newtonian::Newtonian;
