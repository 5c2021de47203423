//! The reference gear of docs/model.md, built from the component crates with the values of the
//! embedded default scenario (its one statement), so the statically typed gears of these tests
//! are the same gear the scenario format builds.

use std::sync::LazyLock;

use touchdown::Scenario;
use touchdown::scenario::{FluidSpec, TyreSpec, ValveSpec};
use touchdown_control::Constant;
use touchdown_core::{Control, Damper};
use touchdown_dynamics::{Aircraft, Gear};
use touchdown_gas::Polytropic;
use touchdown_lift::TanhLift;
use touchdown_rheology::Bingham;
use touchdown_tyre::LinearTyre;
use touchdown_valve::{MrValve, Orifice};

static DEFAULT: LazyLock<Scenario> = LazyLock::new(Scenario::default);

/// The default scenario's sprung mass [kg].
pub static UPPER_MASS: LazyLock<f64> = LazyLock::new(|| DEFAULT.aircraft.upper_mass);
/// The default scenario's unsprung mass [kg].
pub static LOWER_MASS: LazyLock<f64> = LazyLock::new(|| DEFAULT.aircraft.lower_mass);
/// The default scenario's sink speed [m/s].
pub static SINK_SPEED: LazyLock<f64> = LazyLock::new(|| DEFAULT.aircraft.sink_speed);
/// The default scenario's gravity [m/s²].
pub static GRAVITY: LazyLock<f64> = LazyLock::new(|| DEFAULT.aircraft.gravity);

pub fn aircraft() -> Aircraft {
    Aircraft::new(*UPPER_MASS, *LOWER_MASS, *SINK_SPEED, *GRAVITY).unwrap()
}

pub fn gas() -> Polytropic {
    let g = DEFAULT.gas;
    Polytropic::new(g.area, g.pressure, g.volume, g.polytropic_index, g.stroke).unwrap()
}

/// The seed's valve geometry filled with `fluid`.
pub fn seed_valve<R: touchdown_core::Rheology>(fluid: R) -> MrValve<R> {
    let ValveSpec::Mr {
        hydraulic_area,
        inactive_length,
        active_length,
        gap,
        diameter,
    } = DEFAULT.valve
    else {
        unreachable!("the default valve is the MR valve")
    };
    MrValve::new(
        fluid,
        hydraulic_area,
        inactive_length,
        active_length,
        gap,
        diameter,
    )
    .unwrap()
}

pub fn mr_valve() -> MrValve<Bingham> {
    let Some(FluidSpec::Bingham { viscosity }) = DEFAULT.fluid else {
        unreachable!("the default fluid is Bingham")
    };
    seed_valve(Bingham::new(viscosity).unwrap())
}

/// The passive orifice of `scenarios/reference-orifice.toml`.
pub fn orifice() -> Orifice {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenarios/reference-orifice.toml"
    );
    let scenario = Scenario::load(std::path::Path::new(file)).unwrap();
    let ValveSpec::Orifice {
        hydraulic_area,
        area,
        recoil_area,
        discharge_coefficient,
        density,
    } = scenario.valve
    else {
        unreachable!("the orifice scenario has an orifice")
    };
    Orifice::new(
        hydraulic_area,
        area,
        recoil_area,
        discharge_coefficient,
        density,
    )
    .unwrap()
}

pub fn tyre() -> LinearTyre {
    let TyreSpec::Linear {
        stiffness,
        damping,
        tension,
    } = DEFAULT.tyre
    else {
        unreachable!("the default tyre is linear")
    };
    LinearTyre::new(stiffness, damping, tension).unwrap()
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
