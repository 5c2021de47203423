//! The sections of a scenario file as types. Each section with a choice of model is an enum
//! tagged by its `model` key, so a key the chosen model does not take, or one it needs and
//! lacks, is a parse error that quotes its line. Defaults are filled in here, so a parsed
//! scenario (and its echo in a result file) states every value the run used.

use serde::{Deserialize, Serialize};

/// `[aircraft]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftSpec {
    /// Sprung mass m_u [kg].
    pub upper_mass: f64,
    /// Unsprung mass m_l [kg].
    pub lower_mass: f64,
    /// Vertical speed at first contact [m/s], downward.
    pub sink_speed: f64,
    /// Gravity [m/s²].
    #[serde(default = "standard_gravity")]
    pub gravity: f64,
}

/// Standard gravity [m/s²].
pub fn standard_gravity() -> f64 {
    9.80665
}

/// `[lift]`: the lift schedule, as a ratio of the total weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LiftSpec {
    /// The seed's schedule `(1.2 - 0.9 tanh(3t)) W`.
    Seed {},
    /// A constant ratio of the total weight.
    Constant {
        /// Lift / total weight [-].
        ratio: f64,
    },
    /// Ratios tabulated against time, linear between, held beyond the ends.
    Table {
        /// Times [s], increasing.
        times: Vec<f64>,
        /// Lift / total weight at those times [-].
        ratios: Vec<f64>,
    },
}

/// `[gas]`: the polytropic gas spring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasSpec {
    /// Pneumatic area A_a [m²].
    pub area: f64,
    /// Pressure, fully extended [Pa].
    pub pressure: f64,
    /// Volume, fully extended [m³].
    pub volume: f64,
    /// Polytropic index n [-].
    pub polytropic_index: f64,
    /// Total stroke S_tot [m].
    pub stroke: f64,
}

/// `[valve]`: the orifice between the strut's chambers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ValveSpec {
    /// The MR valve: an annular slit of width π d, partly inside the field.
    Mr {
        /// Hydraulic area A_h [m²].
        hydraulic_area: f64,
        /// Length outside the field l_i [m].
        inactive_length: f64,
        /// Length inside the field l_mr [m].
        active_length: f64,
        /// Gap height h [m].
        gap: f64,
        /// Valve diameter d [m].
        diameter: f64,
    },
    /// The square-law orifice of a passive oleo strut.
    Orifice {
        /// Hydraulic area A_h [m²].
        hydraulic_area: f64,
        /// Orifice area in compression [m²].
        area: f64,
        /// Orifice area in extension [m²].
        recoil_area: f64,
        /// Discharge coefficient C_d [-].
        discharge_coefficient: f64,
        /// Fluid density [kg/m³].
        density: f64,
    },
    /// A square-law orifice whose compression area a metering pin sets along the stroke.
    MeteringPin {
        /// Hydraulic area A_h [m²].
        hydraulic_area: f64,
        /// Strokes of the pin's profile [m], increasing.
        strokes: Vec<f64>,
        /// Net orifice area in compression at each stroke [m²].
        areas: Vec<f64>,
        /// Orifice area in extension [m²].
        recoil_area: f64,
        /// Discharge coefficient C_d [-].
        discharge_coefficient: f64,
        /// Fluid density [kg/m³].
        density: f64,
    },
}

impl ValveSpec {
    /// The `model` key's value.
    pub fn model(&self) -> &'static str {
        match self {
            Self::Mr { .. } => "mr",
            Self::Orifice { .. } => "orifice",
            Self::MeteringPin { .. } => "metering-pin",
        }
    }

    /// Whether the valve is an orifice of the fluid's own density, with no field.
    pub fn is_orifice(&self) -> bool {
        !matches!(self, Self::Mr { .. })
    }
}

/// `[fluid]`: the MR valve's fluid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FluidSpec {
    /// Newtonian oil: no yield stress, no field response.
    Newtonian {
        /// Viscosity μ [Pa·s].
        viscosity: f64,
    },
    /// Bingham plastic.
    Bingham {
        /// Plastic viscosity μ_p [Pa·s].
        viscosity: f64,
    },
    /// Herschel-Bulkley: `τ = τ_y + K γ̇ⁿ` beyond yield.
    HerschelBulkley {
        /// Consistency K [Pa·sⁿ].
        consistency: f64,
        /// Flow index n [-].
        flow_index: f64,
    },
}

/// `[control]`: the law that sets the valve's yield stress. Absent: `off`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ControlSpec {
    /// The field off.
    Off {},
    /// One yield stress for the whole landing.
    Constant {
        /// Yield stress [Pa].
        yield_stress: f64,
    },
    /// A damper between the sprung mass and the sky.
    Skyhook {
        /// Gain c of the wanted force c·v_u [N·s/m].
        gain: f64,
        /// Continuous or on/off.
        #[serde(default)]
        switching: Switching,
    },
    /// A damper between the wheel and the ground.
    Groundhook {
        /// Gain c of the wanted force c·v_l [N·s/m].
        gain: f64,
        /// Continuous or on/off.
        #[serde(default)]
        switching: Switching,
    },
    /// `α · skyhook + (1 - α) · groundhook`.
    Hybrid {
        /// Gain c [N·s/m].
        gain: f64,
        /// Skyhook weight α in [0, 1].
        alpha: f64,
        /// Continuous or on/off.
        #[serde(default)]
        switching: Switching,
    },
    /// The constant strut force that absorbs the sprung mass's energy over the stroke left.
    ForceTarget {
        /// Stroke kept in reserve [m].
        #[serde(default)]
        stroke_margin: f64,
        /// Lift assumed as a ratio of the sprung weight [-].
        #[serde(default = "one")]
        assumed_lift_ratio: f64,
    },
}

fn one() -> f64 {
    1.0
}

impl Default for ControlSpec {
    fn default() -> Self {
        Self::Off {}
    }
}

/// How a hook law switches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Switching {
    /// The valve force follows the wanted force.
    #[default]
    Continuous,
    /// Full field or none.
    OnOff,
}

impl ControlSpec {
    /// The field off.
    pub fn off() -> Self {
        Self::Off {}
    }

    /// A constant yield stress [Pa].
    pub fn constant(yield_stress: f64) -> Self {
        Self::Constant { yield_stress }
    }

    /// The `model` key's value.
    pub fn model(&self) -> &'static str {
        match self {
            Self::Off {} => "off",
            Self::Constant { .. } => "constant",
            Self::Skyhook { .. } => "skyhook",
            Self::Groundhook { .. } => "groundhook",
            Self::Hybrid { .. } => "hybrid",
            Self::ForceTarget { .. } => "force-target",
        }
    }

    /// Whether the law switches on the sign of a measured velocity (the hooks on `v ṡ`, the
    /// force target on `v_u`). Continuous, such a switch has no solution where the velocity
    /// is zero but a sliding mode the integrator would chatter on, so these laws run as
    /// digital controllers.
    pub fn switches_on_a_sign(&self) -> bool {
        matches!(
            self,
            Self::Skyhook { .. }
                | Self::Groundhook { .. }
                | Self::Hybrid { .. }
                | Self::ForceTarget { .. }
        )
    }

    fn switching(&self) -> Switching {
        match self {
            Self::Skyhook { switching, .. }
            | Self::Groundhook { switching, .. }
            | Self::Hybrid { switching, .. } => *switching,
            _ => Switching::Continuous,
        }
    }

    /// A short description for tables: the law and its main parameter.
    pub fn label(&self) -> String {
        let on_off = if self.switching() == Switching::OnOff {
            " on-off"
        } else {
            ""
        };
        match self {
            Self::Off {} => "field off".to_string(),
            Self::Constant { yield_stress } => format!("{:.0} kPa", yield_stress / 1e3),
            Self::Skyhook { .. } => format!("skyhook{on_off}"),
            Self::Groundhook { .. } => format!("groundhook{on_off}"),
            Self::Hybrid { alpha, .. } => format!("hybrid α={alpha}{on_off}"),
            Self::ForceTarget { .. } => "force-target".to_string(),
        }
    }
}

/// `[actuator]`: the coil and fluid between a law's command and the valve. Every key has a
/// default; without the section a constant yield stress is applied exactly and the other
/// laws get the default actuator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Field at saturation of the command [A/m]; absent with `max_current`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_field: Option<f64>,
    /// Coil current at saturation [A], instead of `max_field` (with the coil keys).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_current: Option<f64>,
    /// Coil turns N [-], with `max_current`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coil_turns: Option<f64>,
    /// Magnetic path length across the gap l [m], with `max_current` (H = N I / l).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coil_length: Option<f64>,
    /// Particle volume fraction φ of the fluid's field curve [-].
    pub volume_fraction: f64,
    /// Calibration factor C of the field curve [-].
    pub curve_scale: f64,
    /// First-order field lag [s]; needs `sample_rate`.
    pub time_constant: f64,
    /// Controller sample rate [Hz] with zero-order hold; continuous if absent, except for
    /// the laws that switch on a sign.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_rate: Option<f64>,
    /// Time [s] from which the field is zero (fail-safe).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fail_time: Option<f64>,
}

/// The actuator's saturation field when none is given [A/m]: 250 kA/m, where MRF-132DG
/// gives about 44 kPa.
pub const DEFAULT_MAX_FIELD: f64 = 250.0e3;

/// The sample rate of the laws that switch on a sign when none is given [Hz].
pub const DEFAULT_SWITCHING_SAMPLE_RATE: f64 = 1000.0;

impl Default for ActuatorSpec {
    fn default() -> Self {
        Self {
            max_field: None,
            max_current: None,
            coil_turns: None,
            coil_length: None,
            volume_fraction: 0.32,
            curve_scale: 1.0,
            time_constant: 0.0,
            sample_rate: None,
            fail_time: None,
        }
    }
}

impl ActuatorSpec {
    /// A label's suffix: lag, sample rate and fail time where they are set.
    pub fn label(&self, control: &ControlSpec) -> String {
        let mut label = String::new();
        if self.time_constant > 0.0 {
            label.push_str(&format!(", lag {:.0} ms", self.time_constant * 1e3));
        }
        if let Some(f) = self.effective_sample_rate(control) {
            label.push_str(&format!(", {f:.0} Hz"));
        }
        if let Some(t) = self.fail_time {
            label.push_str(&format!(", fails at {t} s"));
        }
        label
    }

    /// The sample rate [Hz] `control` runs at: the one given, else
    /// [`DEFAULT_SWITCHING_SAMPLE_RATE`] for the laws that switch on a sign.
    pub fn effective_sample_rate(&self, control: &ControlSpec) -> Option<f64> {
        self.sample_rate.or(control
            .switches_on_a_sign()
            .then_some(DEFAULT_SWITCHING_SAMPLE_RATE))
    }
}

/// `[friction]`: friction in the strut's bearings and seals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FrictionSpec {
    /// `F_f = force + gas_coefficient · F_g(s)`, opposing the stroke rate, holding up to
    /// `F_f` at rest.
    Coulomb {
        /// Bearing friction [N].
        force: f64,
        /// Seal friction as a fraction of the gas force [-].
        #[serde(default)]
        gas_coefficient: f64,
    },
}

/// `[stops]`: the ends of the stroke.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum StopsSpec {
    /// Rigid stops: plastic impacts, the strut locks on them.
    Rigid {},
    /// Elastic stops beyond the ends: `k δ + c δ̇` while in contact.
    Elastic {
        /// Stiffness [N/m].
        stiffness: f64,
        /// Damping [N·s/m], only while in contact.
        damping: f64,
    },
}

impl Default for StopsSpec {
    fn default() -> Self {
        Self::Rigid {}
    }
}

/// `[spin_up]`: the wheel's spin-up and the gear's fore-aft motion at the axle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpinUpSpec {
    /// V_H, the ground speed at touch-down, held constant [m/s].
    pub forward_speed: f64,
    /// μ of the sliding tyre on the runway [-].
    pub friction: f64,
    /// μ_s >= μ, the most a rolling tyre holds [-]; absent: `friction`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_friction: Option<f64>,
    /// I_w of the wheel(s), tyre(s) and brake rotor about the axle [kg m²].
    pub wheel_inertia: f64,
    /// r_e, the rolling radius [m].
    pub rolling_radius: f64,
    /// V_c, the tyre's peripheral speed at contact [m/s].
    #[serde(default)]
    pub pre_rotation: f64,
    /// k_x, the gear's fore-aft stiffness at the axle [N/m].
    pub fore_aft_stiffness: f64,
    /// c_x, its damping [N s/m].
    #[serde(default)]
    pub fore_aft_damping: f64,
    /// m_x, the mass moving fore-aft with the axle [kg]; absent: `aircraft.lower_mass`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fore_aft_mass: Option<f64>,
}

/// `[tyre]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TyreSpec {
    /// Linear spring-damper with lift-off.
    Linear {
        /// Stiffness k_t [N/m].
        stiffness: f64,
        /// Damping c_t [N·s/m].
        damping: f64,
        /// Whether the force may go negative on the ground (the seed's form).
        #[serde(default)]
        tension: bool,
    },
    /// A measured static force-deflection curve with linear damping.
    Table {
        /// Deflections [m], from 0, increasing.
        deflections: Vec<f64>,
        /// Static force at each deflection [N], from 0, increasing.
        forces: Vec<f64>,
        /// Damping c_t [N·s/m].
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
    pub max_steps: u64,
    /// Event bound.
    pub max_events: u64,
    /// The tightest relative tolerance a branch-sensitive landing is solved again at [-].
    pub redecide_rtol: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        let s = touchdown_dynamics::Settings::new(1.0);
        Self {
            duration: s.duration,
            output_interval: s.output_interval,
            rtol: s.rtol,
            atol: s.atol,
            max_step: s.max_step,
            max_steps: s.max_steps as u64,
            max_events: s.max_events as u64,
            redecide_rtol: s.redecide_rtol,
        }
    }
}
