//! The reference gear of docs/model.md, built from the component crates.

use touchdown_control::Constant;
use touchdown_core::{Control, Damper};
use touchdown_dynamics::{Aircraft, Gear};
use touchdown_gas::Polytropic;
use touchdown_lift::TanhLift;
use touchdown_rheology::Bingham;
use touchdown_tyre::LinearTyre;
use touchdown_valve::{MrValve, Orifice};

pub const UPPER_MASS: f64 = 1139.1;
pub const LOWER_MASS: f64 = 16.45;
pub const SINK_SPEED: f64 = 3.2;
pub const GRAVITY: f64 = 9.80665;

pub fn aircraft() -> Aircraft {
    Aircraft::new(UPPER_MASS, LOWER_MASS, SINK_SPEED, GRAVITY).unwrap()
}

pub fn gas() -> Polytropic {
    Polytropic::new(0.0182, 662_324.17, 0.010, 1.1, 0.30).unwrap()
}

/// The seed's valve geometry filled with `fluid`.
pub fn seed_valve<R: touchdown_core::Rheology>(fluid: R) -> MrValve<R> {
    MrValve::new(fluid, 0.0165, 0.024, 0.024, 0.0078, 0.05).unwrap()
}

pub fn mr_valve() -> MrValve<Bingham> {
    seed_valve(Bingham::new(0.1).unwrap())
}

pub fn orifice() -> Orifice {
    Orifice::new(0.0165, 1.2e-3, 3.6e-4, 0.7, 850.0).unwrap()
}

pub fn tyre() -> LinearTyre {
    LinearTyre::new(5.0e5, 500.0, false).unwrap()
}

pub fn seed_lift() -> TanhLift {
    TanhLift::seed(aircraft().total_weight()).unwrap()
}

pub type ReferenceGear<D, C> = Gear<Polytropic, D, LinearTyre, TanhLift, C>;

pub fn gear<D: Damper, C: Control>(damper: D, control: C) -> ReferenceGear<D, C> {
    Gear::new(aircraft(), gas(), damper, tyre(), seed_lift(), control)
}

pub fn mr_gear(yield_stress: f64) -> ReferenceGear<MrValve<Bingham>, Constant> {
    gear(mr_valve(), Constant::new(yield_stress).unwrap())
}
