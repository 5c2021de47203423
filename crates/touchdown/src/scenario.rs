//! The scenario file: a gear and a landing in TOML, SI units. Every key is documented in the
//! README and in the default scenario ([`DEFAULT_SCENARIO`]).

use serde::{Deserialize, Serialize};
use touchdown_control::{Constant, Off};
use touchdown_core::{Control, Damper, GasSpring, Lift, ParamError, Rheology, Tyre};
use touchdown_dynamics::{Aircraft, Gear, Settings};
use touchdown_gas::Polytropic;
use touchdown_lift::{ConstantLift, TableLift, TanhLift};
use touchdown_rheology::{Bingham, HerschelBulkley, Newtonian};
use touchdown_tyre::LinearTyre;
use touchdown_valve::{MrValve, Orifice};

use crate::Error;

/// The embedded default scenario: the reference gear with a constant 25 kPa yield stress.
pub const DEFAULT_SCENARIO: &str = include_str!("default.toml");

/// A gear whose parts were chosen at run time.
pub type DynGear =
    Gear<Box<dyn GasSpring>, Box<dyn Damper>, Box<dyn Tyre>, Box<dyn Lift>, Box<dyn Control>>;

/// A landing scenario, as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[aircraft]`.
    pub aircraft: AircraftSpec,
    /// `[lift]`.
    pub lift: LiftSpec,
    /// `[gas]`.
    pub gas: GasSpec,
    /// `[valve]`.
    pub valve: ValveSpec,
    /// `[fluid]`, required by the MR valve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fluid: Option<FluidSpec>,
    /// `[control]`.
    pub control: ControlSpec,
    /// `[tyre]`.
    pub tyre: TyreSpec,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// `[aircraft]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftSpec {
    /// Sprung mass [kg].
    pub upper_mass: f64,
    /// Unsprung mass [kg].
    pub lower_mass: f64,
    /// Sink speed [m/s].
    pub sink_speed: f64,
    /// Gravity [m/s²].
    #[serde(default = "standard_gravity")]
    pub gravity: f64,
}

fn standard_gravity() -> f64 {
    9.80665
}

/// `[lift]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LiftSpec {
    /// The seed's eq. 8.
    Seed,
    /// A constant ratio of the total weight.
    Constant {
        /// Lift / total weight [-].
        ratio: f64,
    },
    /// Ratios tabulated against time.
    Table {
        /// Times [s], increasing.
        times: Vec<f64>,
        /// Lift / total weight at those times [-].
        ratios: Vec<f64>,
    },
}

/// `[gas]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSpec {
    /// Pneumatic area [m²].
    pub area: f64,
    /// Pressure, fully extended [Pa].
    pub pressure: f64,
    /// Volume, fully extended [m³].
    pub volume: f64,
    /// Polytropic index [-].
    pub polytropic_index: f64,
    /// Total stroke [m].
    pub stroke: f64,
}

/// `[valve]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ValveSpec {
    /// The MR valve.
    Mr {
        /// Hydraulic area [m²].
        hydraulic_area: f64,
        /// Inactive length [m].
        inactive_length: f64,
        /// Active length [m].
        active_length: f64,
        /// Gap height [m].
        gap: f64,
        /// Valve diameter [m].
        diameter: f64,
    },
    /// The square-law orifice.
    Orifice {
        /// Hydraulic area [m²].
        hydraulic_area: f64,
        /// Orifice area [m²].
        area: f64,
        /// Recoil orifice area [m²].
        recoil_area: f64,
        /// Discharge coefficient [-].
        discharge_coefficient: f64,
        /// Fluid density [kg/m³].
        density: f64,
    },
}

/// `[fluid]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FluidSpec {
    /// Newtonian oil (no field response).
    Newtonian {
        /// Viscosity [Pa·s].
        viscosity: f64,
    },
    /// Bingham plastic.
    Bingham {
        /// Plastic viscosity [Pa·s].
        viscosity: f64,
    },
    /// Herschel-Bulkley.
    HerschelBulkley {
        /// Consistency K [Pa·sⁿ].
        viscosity: f64,
        /// Flow index n [-].
        flow_index: f64,
    },
}

/// `[control]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ControlSpec {
    /// Field off.
    Off,
    /// A constant yield stress.
    Constant {
        /// Yield stress [Pa].
        yield_stress: f64,
    },
}

/// `[tyre]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TyreSpec {
    /// Linear spring-damper with lift-off.
    Linear {
        /// Stiffness [N/m].
        stiffness: f64,
        /// Damping [N·s/m].
        damping: f64,
        /// Whether the force may go negative on the ground.
        #[serde(default)]
        tension: bool,
    },
}

/// `[simulation]`; every key optional.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time [s].
    pub duration: f64,
    /// History interval [s].
    pub output_interval: f64,
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance [m, m/s].
    pub atol: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Step bound.
    pub max_steps: usize,
    /// Event bound.
    pub max_events: usize,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let s = Settings::new(1.0);
        Self {
            duration: s.duration,
            output_interval: s.output_interval,
            rtol: s.rtol,
            atol: s.atol,
            max_step: s.max_step,
            max_steps: s.max_steps,
            max_events: s.max_events,
        }
    }
}

impl Default for Scenario {
    /// The embedded default scenario ([`DEFAULT_SCENARIO`]; a test keeps the two equal).
    fn default() -> Self {
        Self {
            aircraft: AircraftSpec {
                upper_mass: 1139.1,
                lower_mass: 16.45,
                sink_speed: 3.2,
                gravity: standard_gravity(),
            },
            lift: LiftSpec::Seed,
            gas: GasSpec {
                area: 0.0182,
                pressure: 662_324.17,
                volume: 0.010,
                polytropic_index: 1.1,
                stroke: 0.30,
            },
            valve: ValveSpec::Mr {
                hydraulic_area: 0.0165,
                inactive_length: 0.024,
                active_length: 0.024,
                gap: 0.0078,
                diameter: 0.05,
            },
            fluid: Some(FluidSpec::Bingham { viscosity: 0.1 }),
            control: ControlSpec::Constant {
                yield_stress: 25_000.0,
            },
            tyre: TyreSpec::Linear {
                stiffness: 5.0e5,
                damping: 500.0,
                tension: false,
            },
            simulation: SimulationSpec::default(),
        }
    }
}

impl Scenario {
    /// Parse a scenario from TOML text. Unknown keys, missing keys and wrong types are errors
    /// that quote the line.
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| Error::Syntax(e.to_string()))
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The same landing with the field off: the inactive strut.
    pub fn inactive(&self) -> Self {
        Self {
            control: ControlSpec::Off,
            ..self.clone()
        }
    }

    /// Integration settings.
    pub fn settings(&self) -> Result<Settings, Error> {
        let s = &self.simulation;
        let settings = Settings {
            duration: s.duration,
            output_interval: s.output_interval,
            rtol: s.rtol,
            atol: s.atol,
            max_step: s.max_step,
            max_steps: s.max_steps,
            max_events: s.max_events,
        };
        settings.validate().map_err(|e| match e {
            touchdown_dynamics::SolveError::InvalidSetting { name, value } => {
                Error::Setting { name, value }
            }
            other => Error::Solve(other),
        })?;
        Ok(settings)
    }

    /// Build the gear, validating every value; the error names the key.
    pub fn gear(&self) -> Result<DynGear, Error> {
        let a = &self.aircraft;
        let aircraft =
            Aircraft::new(a.upper_mass, a.lower_mass, a.sink_speed, a.gravity).map_err(invalid)?;
        let weight = aircraft.total_weight();
        let lift: Box<dyn Lift> = match &self.lift {
            LiftSpec::Seed => Box::new(TanhLift::seed(weight).map_err(invalid)?),
            LiftSpec::Constant { ratio } => {
                Box::new(ConstantLift::new(weight, *ratio).map_err(invalid)?)
            }
            LiftSpec::Table { times, ratios } => {
                Box::new(TableLift::new(weight, times.clone(), ratios.clone()).map_err(invalid)?)
            }
        };
        let g = &self.gas;
        let gas = Polytropic::new(g.area, g.pressure, g.volume, g.polytropic_index, g.stroke)
            .map_err(invalid)?;
        let damper: Box<dyn Damper> = match self.valve {
            ValveSpec::Mr {
                hydraulic_area,
                inactive_length,
                active_length,
                gap,
                diameter,
            } => {
                let fluid = self.fluid.ok_or(Error::Missing {
                    key: "fluid",
                    reason: "the MR valve (valve.model = \"mr\") needs a [fluid] section",
                })?;
                let rheology: Box<dyn Rheology> = match fluid {
                    FluidSpec::Newtonian { viscosity } => {
                        Box::new(Newtonian::new(viscosity).map_err(invalid)?)
                    }
                    FluidSpec::Bingham { viscosity } => {
                        Box::new(Bingham::new(viscosity).map_err(invalid)?)
                    }
                    FluidSpec::HerschelBulkley {
                        viscosity,
                        flow_index,
                    } => Box::new(HerschelBulkley::new(viscosity, flow_index).map_err(invalid)?),
                };
                Box::new(
                    MrValve::new(
                        rheology,
                        hydraulic_area,
                        inactive_length,
                        active_length,
                        gap,
                        diameter,
                    )
                    .map_err(invalid)?,
                )
            }
            ValveSpec::Orifice {
                hydraulic_area,
                area,
                recoil_area,
                discharge_coefficient,
                density,
            } => Box::new(
                Orifice::new(
                    hydraulic_area,
                    area,
                    recoil_area,
                    discharge_coefficient,
                    density,
                )
                .map_err(invalid)?,
            ),
        };
        let control: Box<dyn Control> = match self.control {
            ControlSpec::Off => Box::new(Off),
            ControlSpec::Constant { yield_stress } => {
                Box::new(Constant::new(yield_stress).map_err(invalid)?)
            }
        };
        let tyre: Box<dyn Tyre> = match self.tyre {
            TyreSpec::Linear {
                stiffness,
                damping,
                tension,
            } => Box::new(LinearTyre::new(stiffness, damping, tension).map_err(invalid)?),
        };
        Ok(Gear::new(
            aircraft,
            Box::new(gas) as Box<dyn GasSpring>,
            damper,
            tyre,
            lift,
            control,
        ))
    }
}

/// A component's parameter error, attributed to the scenario key it came from.
fn invalid(source: ParamError) -> Error {
    Error::Invalid {
        key: scenario_key(&source),
        source,
    }
}

/// The scenario key of each parameter name the component constructors use.
fn scenario_key(e: &ParamError) -> &'static str {
    let name = match e {
        ParamError::NotFinite { name, .. }
        | ParamError::NotPositive { name, .. }
        | ParamError::Negative { name, .. }
        | ParamError::BelowMinimum { name, .. }
        | ParamError::AboveLimit { name, .. }
        | ParamError::BelowLimit { name, .. }
        | ParamError::BadTable { name, .. } => *name,
        _ => "",
    };
    match name {
        "upper mass" => "aircraft.upper_mass",
        "lower mass" => "aircraft.lower_mass",
        "sink speed" => "aircraft.sink_speed",
        "gravity" => "aircraft.gravity",
        "weight" => "aircraft",
        "lift ratio" => "lift.ratio",
        "lift table" => "lift.times",
        "lift table time" => "lift.times",
        "lift table ratio" => "lift.ratios",
        "pneumatic area" => "gas.area",
        "gas pressure" => "gas.pressure",
        "gas volume" => "gas.volume",
        "polytropic index" => "gas.polytropic_index",
        "stroke" => "gas.stroke",
        "hydraulic area" => "valve.hydraulic_area",
        "inactive length" => "valve.inactive_length",
        "active length" => "valve.active_length",
        "gap" => "valve.gap",
        "valve diameter" => "valve.diameter",
        "orifice area" => "valve.area",
        "recoil area" => "valve.recoil_area",
        "discharge coefficient" => "valve.discharge_coefficient",
        "density" => "valve.density",
        "viscosity" | "plastic viscosity" | "consistency" => "fluid.viscosity",
        "flow index" => "fluid.flow_index",
        "yield stress" => "control.yield_stress",
        "tyre stiffness" => "tyre.stiffness",
        "tyre damping" => "tyre.damping",
        _ => "scenario",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scenario_parses_and_builds() {
        let s = Scenario::from_toml(DEFAULT_SCENARIO).unwrap();
        assert_eq!(s, Scenario::default());
        assert!(s.gear().is_ok());
        assert!(s.settings().is_ok());
        assert_eq!(
            s.control,
            ControlSpec::Constant {
                yield_stress: 25_000.0
            }
        );
        // Round trip through TOML.
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    }

    #[test]
    fn errors_name_the_key_and_value() {
        let bad = DEFAULT_SCENARIO.replace("volume = 0.010 ", "volume = 0.004 ");
        let e = Scenario::from_toml(&bad)
            .unwrap()
            .gear()
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("gas.volume") && e.contains("0.004"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("upper_mass = 1139.1", "upper_mass = -5.0");
        let e = Scenario::from_toml(&bad)
            .unwrap()
            .gear()
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("aircraft.upper_mass") && e.contains("-5"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("gap = 0.0078", "gap = nan");
        let e = Scenario::from_toml(&bad)
            .unwrap()
            .gear()
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("valve.gap") && e.contains("NaN"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("damping = 500.0", "damping = 500.0\ncolour = 3");
        let e = Scenario::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("colour"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("stiffness = 5.0e5", "stiffness = \"stiff\"");
        let e = Scenario::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("stiff"), "{e}");
    }
}
