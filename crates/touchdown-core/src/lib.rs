//! Shared vocabulary of the touchdown workspace: the traits every physical part implements, the
//! plain value types they exchange, and the parameter error their constructors return.
//!
//! No physics lives here; each trait is implemented in its own crate (`touchdown-rheology`,
//! `touchdown-valve`, `touchdown-gas`, `touchdown-tyre`, `touchdown-lift`, `touchdown-control`)
//! and composed by `touchdown-dynamics`, which depends on these traits only. The one algorithm
//! here is shared arithmetic: [`elementary`], the exponential and logarithm the force laws take
//! at every stage.
//!
//! # Sign conventions (one place for the whole workspace)
//! - SI units, `f64` everywhere; each item states its unit in brackets.
//! - Displacements `x_u` (upper, sprung mass) and `x_l` (lower, unsprung mass) and their
//!   velocities are positive **downward**, measured from the position at first tyre contact.
//! - Stroke `s = x_u - x_l` is positive in compression, `0 <= s <= S_tot`; stroke rate `ṡ`.
//! - Strut forces ([`Damper::force`], [`GasSpring::force`]) are positive when they push the two
//!   masses apart. The tyre force ([`Tyre::force`]) is positive when the ground pushes the wheel
//!   up; the lift ([`Lift::force`]) is positive upward.
//!
//! # Example
//! A part is a type implementing one of the traits; consumers are generic over the trait and
//! work the same with a boxed model chosen at run time:
//! ```
//! use touchdown_core::{Damper, ParamError, check_positive};
//!
//! /// A linear dashpot: force = c ṡ, no yield.
//! struct Dashpot { c: f64 }
//! impl Dashpot {
//!     fn new(c: f64) -> Result<Self, ParamError> {
//!         Ok(Self { c: check_positive("damping", c)? })
//!     }
//! }
//! impl Damper for Dashpot {
//!     fn force(&self, rate: f64, _yield_stress: f64) -> f64 { self.c * rate }
//!     fn breakaway_force(&self, _yield_stress: f64) -> f64 { 0.0 }
//! }
//!
//! let boxed: Box<dyn Damper> = Box::new(Dashpot::new(2.0e3)?);
//! assert_eq!(boxed.force(0.5, 0.0), 1.0e3);
//! assert!(Dashpot::new(-1.0).is_err());
//! # Ok::<(), ParamError>(())
//! ```

mod damper;
pub mod elementary;
mod error;
mod slit;
mod table;
mod traits;

pub use error::{
    ParamError, Value, check_at_least, check_finite, check_non_negative, check_positive,
};
pub use slit::Slit;
pub use table::{Beyond, PiecewiseLinear};
pub use traits::{
    Control, Damper, DamperStates, FieldResponse, Friction, GasSpring, Hold, Lift, Measurement,
    NoFriction, Rheology, Tyre,
};
