//! The scenario file: a gear and a landing in TOML, SI units. Every key is documented in the
//! README and in the default scenario ([`DEFAULT_SCENARIO`]).

use serde::{Deserialize, Serialize};
use touchdown_control::{Actuated, Actuator, Constant, ForceTarget, Hook, Off, Switching};
use touchdown_core::{Control, Damper, Lift, ParamError, Rheology};
use touchdown_dynamics::{Aircraft, Gear, Settings};
use touchdown_gas::Polytropic;
use touchdown_lift::{ConstantLift, TableLift, TanhLift};
use touchdown_rheology::{Bingham, FieldCurve, HerschelBulkley, Newtonian};
use touchdown_tyre::LinearTyre;
use touchdown_valve::{MrValve, Orifice};

use crate::Error;

/// The actuator's saturation field when none is given [A/m]: 250 kA/m, where MRF-132DG
/// gives about 44 kPa.
pub const DEFAULT_MAX_FIELD: f64 = 250.0e3;

/// The sample rate of the switching laws (hooks, force target) when none is given [Hz].
pub const DEFAULT_SWITCHING_SAMPLE_RATE: f64 = 1000.0;

/// The embedded default scenario: the reference gear with a constant 25 kPa yield stress.
pub const DEFAULT_SCENARIO: &str = include_str!("default.toml");

/// A gear whose parts were chosen at run time.
/// The gas spring and the tyre have one model each, so they stay concrete (and inline into
/// the right-hand side); the valve, lift and control law are chosen at run time. A built gear
/// is `Send + Sync`: design studies may share or move gears across threads.
pub type DynGear = Gear<
    Polytropic,
    Box<dyn Damper + Send + Sync>,
    LinearTyre,
    Box<dyn Lift + Send + Sync>,
    Box<dyn Control + Send + Sync>,
>;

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

/// `[lift]`: `model` and the keys of that model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftSpec {
    /// `"seed"`, `"constant"` or `"table"`.
    pub model: LiftModel,
    /// constant: lift / total weight [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// table: times [s], increasing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub times: Option<Vec<f64>>,
    /// table: lift / total weight at those times [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratios: Option<Vec<f64>>,
}

/// The lift models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LiftModel {
    /// The seed's eq. 8.
    Seed,
    /// A constant ratio of the total weight.
    Constant,
    /// Ratios tabulated against time.
    Table,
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

/// `[valve]`: `model` and the keys of that model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveSpec {
    /// `"mr"` or `"orifice"`.
    pub model: ValveModel,
    /// Hydraulic area [m²] (both models).
    pub hydraulic_area: f64,
    /// mr: inactive length [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inactive_length: Option<f64>,
    /// mr: active length [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub active_length: Option<f64>,
    /// mr: gap height [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap: Option<f64>,
    /// mr: valve diameter [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<f64>,
    /// orifice: orifice area [m²].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// orifice: recoil orifice area [m²].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recoil_area: Option<f64>,
    /// orifice: discharge coefficient [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discharge_coefficient: Option<f64>,
    /// orifice: fluid density [kg/m³].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
}

/// The valve models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ValveModel {
    /// The MR valve.
    Mr,
    /// The square-law orifice.
    Orifice,
}

/// `[fluid]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// `"newtonian"`, `"bingham"` or `"herschel-bulkley"`.
    pub model: FluidModel,
    /// (Plastic) viscosity [Pa·s]; Herschel-Bulkley: consistency K [Pa·sⁿ].
    pub viscosity: f64,
    /// herschel-bulkley: flow index n [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow_index: Option<f64>,
}

/// The fluid models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FluidModel {
    /// Newtonian oil (no field response).
    Newtonian,
    /// Bingham plastic.
    Bingham,
    /// Herschel-Bulkley.
    HerschelBulkley,
}

/// `[control]`: `model`, the keys of that law, and the actuator's keys.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// The law.
    pub model: ControlModel,
    /// constant: yield stress [Pa].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yield_stress: Option<f64>,
    /// skyhook, groundhook, hybrid: gain c [N·s/m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
    /// hybrid: skyhook weight α in [0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// skyhook, groundhook, hybrid: `"continuous"` (default) or `"on-off"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub switching: Option<SwitchingSpec>,
    /// force-target: stroke kept in reserve [m], default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stroke_margin: Option<f64>,
    /// force-target: lift assumed as a ratio of the sprung weight [-], default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assumed_lift_ratio: Option<f64>,
    /// Actuator: field at saturation of the command [A/m] (default 250 kA/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_field: Option<f64>,
    /// Actuator: coil current at saturation [A], instead of `max_field` (needs the coil keys).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_current: Option<f64>,
    /// Actuator: coil turns N [-], with `max_current`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coil_turns: Option<f64>,
    /// Actuator: magnetic path length across the gap l [m], with `max_current` (H = N I / l).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coil_length: Option<f64>,
    /// Actuator: particle volume fraction of the fluid's field curve [-], default 0.32.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_fraction: Option<f64>,
    /// Actuator: calibration factor C of the field curve [-], default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_scale: Option<f64>,
    /// Actuator: first-order field lag [s], default 0; needs `sample_rate`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_constant: Option<f64>,
    /// Actuator: controller sample rate [Hz] with zero-order hold; continuous if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate: Option<f64>,
    /// Actuator: fail-safe time [s] from which the field is zero.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fail_time: Option<f64>,
}

impl ControlSpec {
    /// The field off.
    pub fn off() -> Self {
        Self::default()
    }

    /// A constant yield stress [Pa].
    pub fn constant(yield_stress: f64) -> Self {
        Self {
            model: ControlModel::Constant,
            yield_stress: Some(yield_stress),
            ..Self::default()
        }
    }

    /// Parse one `[control]` table written inline, as `model = "skyhook", gain = 2e3`.
    pub fn from_inline(text: &str) -> Result<Self, Error> {
        #[derive(Deserialize)]
        struct Wrapper {
            control: ControlSpec,
        }
        toml::from_str::<Wrapper>(&format!("control = {{ {text} }}"))
            .map(|w| w.control)
            .map_err(|e| Error::Syntax(format!("control {text:?}: {}", e.message())))
    }

    /// A short description for tables: the law and its main parameter.
    pub fn label(&self) -> String {
        let switching = match self.switching {
            Some(SwitchingSpec::OnOff) => " on-off",
            _ => "",
        };
        let mut label = match self.model {
            ControlModel::Off => "field off".to_string(),
            ControlModel::Constant => format!("{:.0} kPa", self.yield_stress.unwrap_or(0.0) / 1e3),
            ControlModel::Skyhook => format!("skyhook{switching}"),
            ControlModel::Groundhook => format!("groundhook{switching}"),
            ControlModel::Hybrid => format!("hybrid α={}{switching}", self.alpha.unwrap_or(0.5)),
            ControlModel::ForceTarget => "force-target".to_string(),
        };
        if let Some(t) = self.time_constant.filter(|&t| t > 0.0) {
            label.push_str(&format!(", lag {:.0} ms", t * 1e3));
        }
        if let Some(f) = self.effective_sample_rate() {
            label.push_str(&format!(", {f:.0} Hz"));
        }
        if let Some(t) = self.fail_time {
            label.push_str(&format!(", fails at {t} s"));
        }
        label
    }

    /// The sample rate [Hz] the law runs at: the one given, else the default of the laws that
    /// switch on the sign of a measured velocity (the hooks on `v ṡ`, the force target on
    /// `v_u`). Continuous, such a switch has no solution where the velocity is zero but a
    /// sliding mode the integrator would chatter on, so they run as digital controllers.
    pub fn effective_sample_rate(&self) -> Option<f64> {
        let switching = matches!(
            self.model,
            ControlModel::Skyhook
                | ControlModel::Groundhook
                | ControlModel::Hybrid
                | ControlModel::ForceTarget
        );
        self.sample_rate
            .or(switching.then_some(DEFAULT_SWITCHING_SAMPLE_RATE))
    }

    fn has_actuator_keys(&self) -> bool {
        [
            self.max_field,
            self.max_current,
            self.coil_turns,
            self.coil_length,
            self.volume_fraction,
            self.curve_scale,
            self.time_constant,
            self.sample_rate,
            self.fail_time,
        ]
        .iter()
        .any(Option::is_some)
    }
}

/// The control laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControlModel {
    /// Field off.
    #[default]
    Off,
    /// A constant yield stress.
    Constant,
    /// Skyhook on the sprung mass.
    Skyhook,
    /// Groundhook on the unsprung mass.
    Groundhook,
    /// Hybrid skyhook-groundhook.
    Hybrid,
    /// The constant-force (efficiency-optimal) target.
    ForceTarget,
}

/// How a hook law switches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SwitchingSpec {
    /// Continuous: the valve force follows the wanted force.
    Continuous,
    /// On/off: full field or none.
    OnOff,
}

/// `[tyre]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreSpec {
    /// `"linear"`.
    pub model: TyreModel,
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N·s/m].
    pub damping: f64,
    /// Whether the force may go negative on the ground.
    #[serde(default)]
    pub tension: bool,
}

/// The tyre models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TyreModel {
    /// Linear spring-damper with lift-off.
    Linear,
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
            lift: LiftSpec {
                model: LiftModel::Seed,
                ratio: None,
                times: None,
                ratios: None,
            },
            gas: GasSpec {
                area: 0.0182,
                pressure: 662_324.17,
                volume: 0.010,
                polytropic_index: 1.1,
                stroke: 0.30,
            },
            valve: ValveSpec {
                model: ValveModel::Mr,
                hydraulic_area: 0.0165,
                inactive_length: Some(0.024),
                active_length: Some(0.024),
                gap: Some(0.0078),
                diameter: Some(0.05),
                area: None,
                recoil_area: None,
                discharge_coefficient: None,
                density: None,
            },
            fluid: Some(FluidSpec {
                model: FluidModel::Bingham,
                viscosity: 0.1,
                flow_index: None,
            }),
            control: ControlSpec::constant(25_000.0),
            tyre: TyreSpec {
                model: TyreModel::Linear,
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
            control: ControlSpec::off(),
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
        let l = &self.lift;
        let lift: Box<dyn Lift + Send + Sync> = match l.model {
            LiftModel::Seed => {
                keys(
                    "seed",
                    &[
                        ("lift.ratio", l.ratio.is_some()),
                        ("lift.times", l.times.is_some()),
                        ("lift.ratios", l.ratios.is_some()),
                    ],
                )?;
                Box::new(TanhLift::seed(weight).map_err(invalid)?)
            }
            LiftModel::Constant => {
                keys(
                    "constant",
                    &[
                        ("lift.times", l.times.is_some()),
                        ("lift.ratios", l.ratios.is_some()),
                    ],
                )?;
                Box::new(
                    ConstantLift::new(weight, need("lift.ratio", "constant", l.ratio)?)
                        .map_err(invalid)?,
                )
            }
            LiftModel::Table => {
                keys("table", &[("lift.ratio", l.ratio.is_some())])?;
                let times = need("lift.times", "table", l.times.clone())?;
                let ratios = need("lift.ratios", "table", l.ratios.clone())?;
                Box::new(TableLift::new(weight, times, ratios).map_err(invalid)?)
            }
        };
        let gas = self.gas_spring()?;
        let damper = self.damper()?;
        let control = self.control(&aircraft)?;
        let t = &self.tyre;
        let tyre = match t.model {
            TyreModel::Linear => {
                LinearTyre::new(t.stiffness, t.damping, t.tension).map_err(invalid)?
            }
        };
        Ok(Gear::new(aircraft, gas, damper, tyre, lift, control))
    }

    /// The valve (a fresh one each call: the force-targeting law needs its own).
    fn damper(&self) -> Result<Box<dyn Damper + Send + Sync>, Error> {
        let v = &self.valve;
        let damper: Box<dyn Damper + Send + Sync> = match v.model {
            ValveModel::Mr => {
                keys(
                    "mr",
                    &[
                        ("valve.area", v.area.is_some()),
                        ("valve.recoil_area", v.recoil_area.is_some()),
                        (
                            "valve.discharge_coefficient",
                            v.discharge_coefficient.is_some(),
                        ),
                        ("valve.density", v.density.is_some()),
                    ],
                )?;
                let fluid = self.fluid.ok_or_else(|| Error::Missing {
                    key: "fluid",
                    reason: "the MR valve (valve.model = \"mr\") needs a [fluid] section".into(),
                })?;
                let rheology: Box<dyn Rheology + Send + Sync> = match fluid.model {
                    FluidModel::Newtonian => {
                        keys(
                            "newtonian",
                            &[("fluid.flow_index", fluid.flow_index.is_some())],
                        )?;
                        Box::new(Newtonian::new(fluid.viscosity).map_err(invalid)?)
                    }
                    FluidModel::Bingham => {
                        keys(
                            "bingham",
                            &[("fluid.flow_index", fluid.flow_index.is_some())],
                        )?;
                        Box::new(Bingham::new(fluid.viscosity).map_err(invalid)?)
                    }
                    FluidModel::HerschelBulkley => {
                        let n = need("fluid.flow_index", "herschel-bulkley", fluid.flow_index)?;
                        Box::new(HerschelBulkley::new(fluid.viscosity, n).map_err(invalid)?)
                    }
                };
                Box::new(
                    MrValve::new(
                        rheology,
                        v.hydraulic_area,
                        need("valve.inactive_length", "mr", v.inactive_length)?,
                        need("valve.active_length", "mr", v.active_length)?,
                        need("valve.gap", "mr", v.gap)?,
                        need("valve.diameter", "mr", v.diameter)?,
                    )
                    .map_err(invalid)?,
                )
            }
            ValveModel::Orifice => {
                keys(
                    "orifice",
                    &[
                        ("valve.inactive_length", v.inactive_length.is_some()),
                        ("valve.active_length", v.active_length.is_some()),
                        ("valve.gap", v.gap.is_some()),
                        ("valve.diameter", v.diameter.is_some()),
                    ],
                )?;
                Box::new(
                    Orifice::new(
                        v.hydraulic_area,
                        need("valve.area", "orifice", v.area)?,
                        need("valve.recoil_area", "orifice", v.recoil_area)?,
                        need(
                            "valve.discharge_coefficient",
                            "orifice",
                            v.discharge_coefficient,
                        )?,
                        need("valve.density", "orifice", v.density)?,
                    )
                    .map_err(invalid)?,
                )
            }
        };
        Ok(damper)
    }

    /// The gas spring.
    fn gas_spring(&self) -> Result<Polytropic, Error> {
        let g = &self.gas;
        Polytropic::new(g.area, g.pressure, g.volume, g.polytropic_index, g.stroke).map_err(invalid)
    }

    /// The control law with its actuator. Hooks and force targeting always run through the
    /// actuator (they need its τ_max); a constant yield stress only when an actuator key is
    /// given, so that it is applied exactly otherwise.
    fn control(&self, aircraft: &Aircraft) -> Result<Box<dyn Control + Send + Sync>, Error> {
        let c = &self.control;
        let model = c.model;
        let name = self.control_model_name();
        let law_keys: [(&'static str, bool); 6] = [
            ("control.yield_stress", c.yield_stress.is_some()),
            ("control.gain", c.gain.is_some()),
            ("control.alpha", c.alpha.is_some()),
            ("control.switching", c.switching.is_some()),
            ("control.stroke_margin", c.stroke_margin.is_some()),
            ("control.assumed_lift_ratio", c.assumed_lift_ratio.is_some()),
        ];
        let allowed: &[&str] = match model {
            ControlModel::Off => &[],
            ControlModel::Constant => &["control.yield_stress"],
            ControlModel::Skyhook | ControlModel::Groundhook => {
                &["control.gain", "control.switching"]
            }
            ControlModel::Hybrid => &["control.gain", "control.alpha", "control.switching"],
            ControlModel::ForceTarget => &["control.stroke_margin", "control.assumed_lift_ratio"],
        };
        let foreign: Vec<(&'static str, bool)> = law_keys
            .iter()
            .copied()
            .filter(|(k, _)| !allowed.contains(k))
            .collect();
        keys(name, &foreign)?;
        if model == ControlModel::Off {
            if let Some(key) = c.has_actuator_keys().then_some("control.max_field") {
                return Err(Error::NotForModel { key, model: name });
            }
            return Ok(Box::new(Off));
        }
        if model == ControlModel::Constant && !c.has_actuator_keys() {
            let tau = need("control.yield_stress", name, c.yield_stress)?;
            return Ok(Box::new(Constant::new(tau).map_err(invalid)?));
        }
        let actuator = self.actuator()?;
        let tau_max = actuator.max_yield_stress();
        let switching = match c.switching {
            Some(SwitchingSpec::OnOff) => Switching::OnOff,
            _ => Switching::Continuous,
        };
        let control: Box<dyn Control + Send + Sync> = match model {
            ControlModel::Off => Box::new(Off),
            ControlModel::Constant => {
                let tau = need("control.yield_stress", name, c.yield_stress)?;
                Box::new(Actuated::new(
                    Constant::new(tau).map_err(invalid)?,
                    actuator,
                ))
            }
            ControlModel::Skyhook | ControlModel::Groundhook | ControlModel::Hybrid => {
                let gain = need("control.gain", name, c.gain)?;
                let alpha = match model {
                    ControlModel::Skyhook => 1.0,
                    ControlModel::Groundhook => 0.0,
                    _ => need("control.alpha", name, c.alpha)?,
                };
                let law = Hook::hybrid(self.damper()?, gain, alpha, tau_max, switching)
                    .map_err(invalid)?;
                Box::new(Actuated::new(law, actuator))
            }
            ControlModel::ForceTarget => {
                let law = ForceTarget::new(
                    self.damper()?,
                    self.gas_spring()?,
                    aircraft.upper_mass(),
                    aircraft.gravity(),
                    c.assumed_lift_ratio.unwrap_or(1.0),
                    c.stroke_margin.unwrap_or(0.0),
                    tau_max,
                )
                .map_err(invalid)?;
                Box::new(Actuated::new(law, actuator))
            }
        };
        Ok(control)
    }

    fn control_model_name(&self) -> &'static str {
        match self.control.model {
            ControlModel::Off => "off",
            ControlModel::Constant => "constant",
            ControlModel::Skyhook => "skyhook",
            ControlModel::Groundhook => "groundhook",
            ControlModel::Hybrid => "hybrid",
            ControlModel::ForceTarget => "force-target",
        }
    }

    /// The coil and fluid: field curve, saturation (as field or as current), lag, sampling.
    fn actuator(&self) -> Result<Actuator<FieldCurve>, Error> {
        let c = &self.control;
        let curve = FieldCurve::new(
            c.volume_fraction.unwrap_or(0.32),
            c.curve_scale.unwrap_or(1.0),
        )
        .map_err(invalid)?;
        let max_field = match (c.max_field, c.max_current) {
            (Some(_), Some(_)) => {
                return Err(Error::NotForModel {
                    key: "control.max_current",
                    model: "max_field given",
                });
            }
            (Some(h), None) => h,
            (None, Some(current)) => {
                let turns = need("control.coil_turns", "max_current", c.coil_turns)?;
                let length = need("control.coil_length", "max_current", c.coil_length)?;
                let turns = touchdown_core::check_positive("coil turns", turns).map_err(invalid)?;
                let length =
                    touchdown_core::check_positive("coil length", length).map_err(invalid)?;
                touchdown_core::check_positive("maximum current", current).map_err(invalid)? * turns
                    / length
            }
            (None, None) => {
                keys(
                    "max_field",
                    &[
                        ("control.coil_turns", c.coil_turns.is_some()),
                        ("control.coil_length", c.coil_length.is_some()),
                    ],
                )?;
                DEFAULT_MAX_FIELD
            }
        };
        let sample_rate = c.effective_sample_rate();
        Actuator::new(
            curve,
            max_field,
            c.time_constant.unwrap_or(0.0),
            sample_rate,
            c.fail_time,
        )
        .map_err(invalid)
    }
}

/// The value of a key the chosen model requires.
fn need<T>(key: &'static str, model: &'static str, value: Option<T>) -> Result<T, Error> {
    value.ok_or_else(|| Error::Missing {
        key,
        reason: format!("model \"{model}\" requires it"),
    })
}

/// Refuse keys that belong to another model than the chosen one.
fn keys(model: &'static str, others: &[(&'static str, bool)]) -> Result<(), Error> {
    match others.iter().find(|(_, present)| *present) {
        Some((key, _)) => Err(Error::NotForModel { key, model }),
        None => Ok(()),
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
        "slit resistance 12 l / (b h³)" => "valve.gap",
        "orifice area" => "valve.area",
        "recoil area" => "valve.recoil_area",
        "discharge coefficient" => "valve.discharge_coefficient",
        "density" => "valve.density",
        "viscosity" | "plastic viscosity" | "consistency" => "fluid.viscosity",
        "flow index" => "fluid.flow_index",
        "yield stress" => "control.yield_stress",
        "gain" => "control.gain",
        "alpha" => "control.alpha",
        "stroke margin" => "control.stroke_margin",
        "assumed lift ratio" => "control.assumed_lift_ratio",
        "maximum field" => "control.max_field",
        "maximum current" => "control.max_current",
        "coil turns" => "control.coil_turns",
        "coil length" => "control.coil_length",
        "volume fraction" => "control.volume_fraction",
        "field curve scale" => "control.curve_scale",
        "time constant" => "control.time_constant",
        "sample rate" => "control.sample_rate",
        "fail time" => "control.fail_time",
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
        assert_eq!(s.control, ControlSpec::constant(25_000.0));
        // Round trip through TOML.
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
    }

    #[test]
    fn built_gears_cross_threads() {
        fn shareable<T: Send + Sync>(_: &T) {}
        shareable(&Scenario::default().gear().unwrap());
    }

    #[test]
    fn errors_name_the_key_and_value() {
        let gear_error = |from: &str, to: &str| {
            let text = DEFAULT_SCENARIO.replace(from, to);
            Scenario::from_toml(&text)
                .unwrap()
                .gear()
                .err()
                .unwrap()
                .to_string()
        };
        let e = gear_error("volume = 0.010 ", "volume = 0.004 ");
        assert!(e.contains("gas.volume") && e.contains("0.004"), "{e}");
        let e = gear_error("upper_mass = 1139.1", "upper_mass = -5.0");
        assert!(e.contains("aircraft.upper_mass") && e.contains("-5"), "{e}");
        let e = gear_error("gap = 0.0078", "gap = nan");
        assert!(e.contains("valve.gap") && e.contains("NaN"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("damping = 500.0", "damping = 500.0\ncolour = 3");
        let e = Scenario::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("colour"), "{e}");
        let bad = DEFAULT_SCENARIO.replace("stiffness = 5.0e5", "stiffness = \"stiff\"");
        let e = Scenario::from_toml(&bad).unwrap_err().to_string();
        assert!(e.contains("stiff"), "{e}");
    }
}
