//! A validated scenario turned into parts: the gear and the integration settings. The
//! values were checked against their ranges first ([`super::validate`]), so a constructor
//! that still refuses one is reported under the section it builds.

use touchdown_control::{Actuated, Actuator, Constant, ForceTarget, Hook, Off};
use touchdown_core::{Control, ParamError, Rheology};
use touchdown_dynamics::{Aircraft, Gear, Settings, SpinUp, Stops};
use touchdown_friction::Coulomb;
use touchdown_gas::Polytropic;
use touchdown_lift::{ConstantLift, TableLift, TanhLift};
use touchdown_rheology::{Bingham, FieldCurve, HerschelBulkley, Newtonian};
use touchdown_tyre::{LinearTyre, TableTyre};
use touchdown_valve::{MeteringPin, MrValve, Orifice};

use super::check::{Problem, Problems};
use super::parts::{ScenarioLift, ScenarioTyre, ScenarioValve};
use super::sections::{
    ActuatorSpec, ControlSpec, DEFAULT_MAX_FIELD, FluidSpec, FrictionSpec, LiftSpec, StopsSpec,
    Switching, TyreSpec, ValveSpec,
};
use super::{DynGear, Scenario};
use crate::Error;

/// A constructor's refusal, reported under the section it was building.
fn refused(section: &'static str) -> impl Fn(ParamError) -> Error {
    move |source| {
        Error::Invalid(Problems(vec![Problem {
            key: section.to_string(),
            message: source.to_string(),
            related: Vec::new(),
        }]))
    }
}

pub(super) fn settings(s: &Scenario) -> Result<Settings, Error> {
    let m = &s.simulation;
    let settings = Settings {
        duration: m.duration,
        output_interval: m.output_interval,
        rtol: m.rtol,
        atol: m.atol,
        max_step: m.max_step,
        max_steps: usize::try_from(m.max_steps).unwrap_or(usize::MAX),
        max_events: usize::try_from(m.max_events).unwrap_or(usize::MAX),
        redecide_rtol: m.redecide_rtol,
    };
    settings.validate().map_err(|e| {
        Error::Invalid(Problems(vec![Problem {
            key: "simulation".into(),
            message: e.to_string(),
            related: Vec::new(),
        }]))
    })?;
    Ok(settings)
}

pub(super) fn gear(s: &Scenario) -> Result<DynGear, Error> {
    let a = &s.aircraft;
    let aircraft = Aircraft::new(a.upper_mass, a.lower_mass, a.sink_speed, a.gravity)
        .map_err(refused("aircraft"))?;
    let weight = aircraft.total_weight();
    let lift = match &s.lift {
        LiftSpec::Seed {} => ScenarioLift::Seed(TanhLift::seed(weight).map_err(refused("lift"))?),
        LiftSpec::Constant { ratio } => {
            ScenarioLift::Constant(ConstantLift::new(weight, *ratio).map_err(refused("lift"))?)
        }
        LiftSpec::Table { times, ratios } => ScenarioLift::Table(
            TableLift::new(weight, times.clone(), ratios.clone()).map_err(refused("lift"))?,
        ),
    };
    let gas = gas_spring(s)?;
    let damper = match &s.damper {
        // The valve stays the laws' model of the strut; the damper takes its place in it.
        Some(section) => section.build().map_err(|e| {
            // The parameter's name leads the message: the key is `damper.NAME`.
            let text = e.to_string();
            let name = text.split_whitespace().next().unwrap_or("");
            Error::Invalid(Problems(vec![Problem {
                key: format!("damper.{name}"),
                message: text,
                related: Vec::new(),
            }]))
        })?,
        None => damper(s)?,
    };
    let control = control(s, &aircraft)?;
    let tyre = match &s.tyre {
        TyreSpec::Linear {
            stiffness,
            damping,
            tension,
        } => ScenarioTyre::Linear(
            LinearTyre::new(*stiffness, *damping, *tension).map_err(refused("tyre"))?,
        ),
        TyreSpec::Table {
            deflections,
            forces,
            damping,
            tension,
        } => ScenarioTyre::Table(
            TableTyre::new(deflections.clone(), forces.clone(), *damping, *tension)
                .map_err(refused("tyre"))?,
        ),
    };
    let friction = match s.friction {
        None => Coulomb::none(),
        Some(FrictionSpec::Coulomb {
            force,
            gas_coefficient,
        }) => Coulomb::new(force, gas_coefficient).map_err(refused("friction"))?,
    };
    let stops = match s.stops {
        StopsSpec::Rigid {} => Stops::Rigid,
        StopsSpec::Elastic { stiffness, damping } => {
            Stops::elastic(stiffness, damping).map_err(refused("stops"))?
        }
    };
    let spin_up = match s.spin_up {
        None => None,
        Some(w) => Some(
            SpinUp::new(
                w.forward_speed,
                w.friction,
                w.static_friction.unwrap_or(w.friction),
                w.wheel_inertia,
                w.rolling_radius,
                w.pre_rotation,
                w.fore_aft_stiffness,
                w.fore_aft_damping,
                w.fore_aft_mass.unwrap_or(s.aircraft.lower_mass),
            )
            .map_err(refused("spin_up"))?,
        ),
    };
    Ok(Gear::new(aircraft, gas, damper, tyre, lift, control)
        .with_friction(friction)
        .with_stops(stops)
        .with_spin_up(spin_up))
}

fn gas_spring(s: &Scenario) -> Result<Polytropic, Error> {
    let g = &s.gas;
    Polytropic::new(g.area, g.pressure, g.volume, g.polytropic_index, g.stroke)
        .map_err(refused("gas"))
}

/// The valve (a fresh one each call: the laws that invert the valve need their own).
fn damper(s: &Scenario) -> Result<ScenarioValve, Error> {
    Ok(match s.valve.clone() {
        ValveSpec::MeteringPin {
            hydraulic_area,
            strokes,
            areas,
            recoil_area,
            discharge_coefficient,
            density,
        } => ScenarioValve::MeteringPin(
            MeteringPin::new(
                hydraulic_area,
                strokes,
                areas,
                recoil_area,
                discharge_coefficient,
                density,
            )
            .map_err(refused("valve"))?,
        ),
        ValveSpec::Mr {
            hydraulic_area,
            inactive_length,
            active_length,
            gap,
            diameter,
        } => {
            let dims = [
                hydraulic_area,
                inactive_length,
                active_length,
                gap,
                diameter,
            ];
            match s.fluid {
                Some(FluidSpec::Newtonian { viscosity }) => ScenarioValve::MrNewtonian(mr_valve(
                    Newtonian::new(viscosity).map_err(refused("fluid"))?,
                    dims,
                )?),
                Some(FluidSpec::Bingham { viscosity }) => ScenarioValve::MrBingham(mr_valve(
                    Bingham::new(viscosity).map_err(refused("fluid"))?,
                    dims,
                )?),
                Some(FluidSpec::HerschelBulkley {
                    consistency,
                    flow_index,
                }) => ScenarioValve::MrHerschelBulkley(mr_valve(
                    HerschelBulkley::new(consistency, flow_index).map_err(refused("fluid"))?,
                    dims,
                )?),
                None => {
                    return Err(Error::Invalid(Problems(vec![Problem {
                        key: "fluid".into(),
                        message: "the MR valve needs a [fluid] section".into(),
                        related: Vec::new(),
                    }])));
                }
            }
        }
        ValveSpec::Orifice {
            hydraulic_area,
            area,
            recoil_area,
            discharge_coefficient,
            density,
        } => ScenarioValve::Orifice(
            Orifice::new(
                hydraulic_area,
                area,
                recoil_area,
                discharge_coefficient,
                density,
            )
            .map_err(refused("valve"))?,
        ),
    })
}

/// An MR valve of `fluid` with its hydraulic area, inactive and active lengths, gap and
/// diameter.
fn mr_valve<R: Rheology>(fluid: R, dims: [f64; 5]) -> Result<MrValve<R>, Error> {
    let [
        hydraulic_area,
        inactive_length,
        active_length,
        gap,
        diameter,
    ] = dims;
    MrValve::new(
        fluid,
        hydraulic_area,
        inactive_length,
        active_length,
        gap,
        diameter,
    )
    .map_err(refused("valve"))
}

/// The control law with its actuator. The hooks and the force target always run through
/// an actuator (they need its τ_max); a constant yield stress only when `[actuator]` is
/// given, so that it is applied exactly otherwise.
fn control(s: &Scenario, aircraft: &Aircraft) -> Result<Box<dyn Control + Send + Sync>, Error> {
    let refused = refused("control");
    if let ControlSpec::Off {} = s.control {
        return Ok(Box::new(Off));
    }
    if let (ControlSpec::Constant { yield_stress }, None) = (s.control, &s.actuator) {
        return Ok(Box::new(Constant::new(yield_stress).map_err(&refused)?));
    }
    let actuator = actuator(&s.actuator.unwrap_or_default(), &s.control)?;
    let tau_max = actuator.max_yield_stress();
    let hook = |gain: f64, alpha: f64, switching: Switching| -> Result<_, Error> {
        let switching = match switching {
            Switching::Continuous => touchdown_control::Switching::Continuous,
            Switching::OnOff => touchdown_control::Switching::OnOff,
        };
        Hook::hybrid(damper(s)?, gain, alpha, tau_max, switching).map_err(&refused)
    };
    Ok(match s.control {
        ControlSpec::Off {} => Box::new(Off),
        ControlSpec::Constant { yield_stress } => Box::new(Actuated::new(
            Constant::new(yield_stress).map_err(&refused)?,
            actuator,
        )),
        ControlSpec::Skyhook { gain, switching } => {
            Box::new(Actuated::new(hook(gain, 1.0, switching)?, actuator))
        }
        ControlSpec::Groundhook { gain, switching } => {
            Box::new(Actuated::new(hook(gain, 0.0, switching)?, actuator))
        }
        ControlSpec::Hybrid {
            gain,
            alpha,
            switching,
        } => Box::new(Actuated::new(hook(gain, alpha, switching)?, actuator)),
        ControlSpec::ForceTarget {
            stroke_margin,
            assumed_lift_ratio,
        } => {
            let law = ForceTarget::new(
                damper(s)?,
                gas_spring(s)?,
                aircraft.upper_mass(),
                aircraft.gravity(),
                assumed_lift_ratio,
                stroke_margin,
                tau_max,
            )
            .map_err(&refused)?;
            Box::new(Actuated::new(law, actuator))
        }
    })
}

/// The coil and fluid: field curve, saturation (as field or as current), lag, sampling.
fn actuator(a: &ActuatorSpec, control: &ControlSpec) -> Result<Actuator<FieldCurve>, Error> {
    let refused = refused("actuator");
    let curve = FieldCurve::new(a.volume_fraction, a.curve_scale).map_err(&refused)?;
    let max_field = match (a.max_field, a.max_current, a.coil_turns, a.coil_length) {
        (Some(h), ..) => h,
        (None, Some(current), Some(turns), Some(length)) => current * turns / length,
        _ => DEFAULT_MAX_FIELD,
    };
    Actuator::new(
        curve,
        max_field,
        a.time_constant,
        a.effective_sample_rate(control),
        a.fail_time,
    )
    .map_err(&refused)
}
