//! Semi-active control of the MR strut: laws that choose the valve's yield stress from what can
//! be measured on the gear, and an actuator that makes them realistic, as
//! [`touchdown_core::Control`].
//!
//! Laws ([`laws`]), with `v_u`, `v_l` the mass velocities (positive down) and `ṡ` the stroke
//! rate; a semi-active damper can only push along `ṡ`, so each law acts only when the force it
//! wants has that sign:
//! - [`Off`] and [`Constant`].
//! - [`Hook`]: skyhook (a damper to the sky on the sprung mass, wanted force `c v_u`, possible
//!   when `v_u ṡ > 0`), groundhook (on the unsprung mass, `c v_l`, possible when `v_l ṡ < 0`) and
//!   their hybrid blend `α sky + (1 - α) ground`, each either on/off (`τ_max` or 0) or continuous
//!   (the yield stress whose valve force equals the wanted force, by inverting the valve law).
//! - [`ForceTarget`]: while the aircraft sinks, the least constant strut force that absorbs the
//!   sprung mass's kinetic energy and its net weight's work before the stroke runs out and that
//!   the valve can hold (`F* >= F_g` where the plan stops, since a valve only adds to the gas
//!   force), realised by inverting the valve law for the hydraulic part `F* - F_g(s)`: it aims
//!   at the flat load-stroke curve of the ideal shock absorber, planning with the sprung mass
//!   alone. Once the aircraft stops sinking it applies `τ_max` to damp the rebound.
//!
//! The actuator ([`Actuated`]): saturation at `τ_max = τ_y(H_max)` of the fluid's field curve
//! (given as field or as coil current, `H = N I / l`), a first-order lag of the field
//! `T dH/dt = H_cmd - H` (the coil's L/R), a sample rate with zero-order hold, and a fail-safe
//! time after which the field is zero. Within a hold the applied yield stress has the closed
//! form `τ(t) = τ_y(H_cmd + (H_k - H_cmd) e^{-(t - t_k)/T})`.
//!
//! # Example
//! ```
//! use touchdown_core::{Control, Hold, Measurement};
//! use touchdown_control::{Actuated, Actuator, Constant};
//!
//! # struct Curve;
//! # impl touchdown_core::FieldResponse for Curve {
//! #     fn yield_stress(&self, h: f64) -> f64 { 47.86e3 * (6.33e-6 * h).tanh() }
//! #     fn field(&self, tau: f64) -> Option<f64> { let r = tau / 47.86e3; (r < 1.0).then(|| r.atanh() / 6.33e-6) }
//! # }
//! // 25 kPa through a coil with a 5 ms lag, sampled at 1 kHz, saturating at 250 kA/m.
//! let actuator = Actuator::new(Curve, 250.0e3, 5.0e-3, Some(1.0e3), None)?;
//! let law = Actuated::new(Constant::new(25.0e3)?, actuator);
//! assert_eq!(law.sample_period(), Some(1.0e-3));
//! let hold = Hold { time: 0.0, command: law.yield_stress(&Measurement::default()), initial: 0.0 };
//! let after = law.applied(&hold, 5.0e-3);  // one time constant: 63 % of the field
//! assert!(after > 0.5 * 25.0e3 && after < 25.0e3);
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

mod actuator;
pub mod laws;
pub mod surfaces;

pub use actuator::{Actuated, Actuator};
pub use laws::{Constant, ForceTarget, Hook, Off, Switching, yield_stress_for};
