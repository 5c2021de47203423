//! The touchdown of a main landing gear as a hybrid ODE (Milwitzky & Cook's 2-DOF gear,
//! NACA TR 1154, 1953, with the seed's MR strut), integrated exactly through every switch.
//!
//! The gear ([`Gear`]) composes, through the traits of `touchdown-core` only, a gas spring, a
//! damper (valve), a tyre, a lift schedule and a control law. Its state is
//! `[x_u, ẋ_u, x_l, ẋ_l]` (positive downward from first contact) and its equations are
//! `m_u ẍ_u = W_u - F_L - F_s`, `m_l ẍ_l = W_l + F_s - F_t` with `F_s = F_g(s) + F_h(ṡ)`.
//!
//! The strut has four modes ([`Mode`]): locked at the top stop until the load exceeds the
//! breakout force `F_g(0) + F_b` (`F_b` the valve's breakaway force `2F_τ`), stroking,
//! stuck (pre-yield: `ṡ = 0` while `|F_lock - F_g| <= F_b`, `F_lock` the force that keeps
//! `s̈ = 0`), and locked at the bottom stop. [`simulate`] integrates each mode with an
//! adaptive Tsitouras 5(4) step ([`rk`]), locates every switch (breakout, stick, slip,
//! reversal, top-out, bottoming, rebound, tyre lift-off and contact) on the dense output with
//! Illinois regula falsi, redoes the step up to it, and applies it: a stop is a plastic impact that
//! keeps momentum. Nothing is regularised.
//!
//! The low-level right-hand side, [`Gear::evaluate`], is public for use with another
//! integrator.
//!
//! # Example
//! A rigid (locked) strut on a linear tyre, built from parts defined on the spot:
//! ```
//! use touchdown_core::{Control, Damper, GasSpring, Lift, Measurement, Tyre};
//! use touchdown_dynamics::{Aircraft, Gear, Settings, simulate};
//!
//! struct Spring;     // a stiff gas spring with a high preload: the strut never breaks out
//! impl GasSpring for Spring {
//!     fn force(&self, s: f64) -> f64 { 1.0e6 + 1.0e6 * s }
//!     fn stiffness(&self, _s: f64) -> f64 { 1.0e6 }
//!     fn energy(&self, s: f64) -> f64 { 1.0e6 * s + 0.5e6 * s * s }
//!     fn stroke_limit(&self) -> f64 { 0.3 }
//! }
//! struct NoValve;
//! impl Damper for NoValve {
//!     fn force(&self, rate: f64, _tau: f64) -> f64 { 100.0 * rate }
//!     fn breakaway_force(&self, _tau: f64) -> f64 { 0.0 }
//! }
//! struct Ground;
//! impl Tyre for Ground {
//!     fn force(&self, x: f64, v: f64) -> f64 { if x < 0.0 { 0.0 } else { self.contact_force(x, v).max(0.0) } }
//!     fn contact_force(&self, x: f64, v: f64) -> f64 { 5e5 * x + 500.0 * v }
//!     fn contact_margin(&self, x: f64, v: f64) -> f64 { x.min(x + 1e-3 * v) }
//!     fn stored_energy(&self, x: f64) -> f64 { 0.5 * 5e5 * x.max(0.0).powi(2) }
//! }
//! struct NoLift;
//! impl Lift for NoLift { fn force(&self, _t: f64) -> f64 { 0.0 } }
//! struct Off;
//! impl Control for Off { fn yield_stress(&self, _m: &Measurement) -> f64 { 0.0 } }
//!
//! let aircraft = Aircraft::new(1000.0, 20.0, 2.0, 9.81)?;
//! let gear = Gear::new(aircraft, Spring, NoValve, Ground, NoLift, Off);
//! let run = simulate(&gear, &Settings::new(0.5)).expect("integrates");
//! assert_eq!(run.metrics.stroke_max, 0.0);        // never broke out
//! assert!(run.metrics.tyre_force_max > 1.0e4);
//! assert!(run.energy.residual.abs() < 1e-6); // of the touch-down energy
//! # Ok::<(), touchdown_core::ParamError>(())
//! ```

mod findings;
mod gear;
pub mod rk;
mod settings;
mod simulate;
mod spin_up;

pub use findings::{HARD_TOP_OUT_SPEED, Impact, RESIDUAL_WARNING, Stop, Warning, WarningKind};
pub use gear::{Aircraft, Direction, Evaluation, Forces, Gear, Mode, State, Stops};
pub use settings::{REDECIDE_RTOL, REDECIDE_STEP, Settings, SolveError};
pub use simulate::{simulate, simulate_to_failure};
pub use spin_up::{Drag, ForeAftEnergy, Grip, LoadPeak, Spin, SpinUp, SpinUpMetrics};

/// A switch of the hybrid system.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// First tyre contact, t = 0.
    Touchdown,
    /// The load exceeded `F_g(0) + F_b`: the strut leaves the top stop.
    Breakout,
    /// The stroke rate reached zero inside the stick band: the fluid locks.
    Stick,
    /// The load left the stick band: the strut strokes in this direction.
    Slip(Direction),
    /// The stroke rate reached zero outside the stick band: the stroke turns.
    Reversal(Direction),
    /// The strut reached full extension (a plastic impact on a rigid top stop, or the start of
    /// contact with an elastic one).
    TopOut,
    /// The strut reached full compression (a plastic impact on a rigid bottom stop, or the
    /// start of contact with an elastic one).
    Bottoming,
    /// The strut left an elastic stop (its deflection or its force reached zero).
    StopRelease,
    /// The strut left the bottom stop.
    Rebound,
    /// The tyre stopped carrying load (wheel off the ground).
    LiftOff,
    /// The tyre carries load again.
    Contact,
    /// Not a switch: the located peak strut force of the first compression stroke or of the
    /// landing (`strut_force_max`, `strut_force_peak`), so that the history shows it.
    PeakStrutForce,
    /// Not a switch: the located peak tyre force (`tyre_force_max`).
    PeakTyreForce,
    /// Not a switch: where the max stroke is first reached (`stroke_max`).
    MaxStroke,
    /// The wheel's rim reached ground speed (`v_s = 0`): the tyre rolls, or slides the other way.
    SpinUp,
    /// The tyre starts to slide: a rolling tyre's drag reached `μ_s N`, or a spun-up tyre
    /// cannot roll.
    Skid,
    /// Not a switch: the largest aft drag of the ground on the tyre (`ground_drag_max`).
    PeakGroundDrag,
    /// Not a switch: the largest forward drag of the ground (`ground_drag_forward_max`).
    PeakGroundDragForward,
    /// Not a switch: the largest aft axle load, the spin-up load (`axle_load_aft_max`).
    PeakAxleLoadAft,
    /// Not a switch: the largest forward axle load, the springback load
    /// (`axle_load_forward_max`).
    PeakAxleLoadForward,
    /// Not a switch: the largest aft deflection of the axle (`axle_deflection_max`).
    MaxAxleDeflection,
    /// Not a switch: the most forward deflection of the axle (`axle_deflection_min`).
    MinAxleDeflection,
}

impl EventKind {
    /// A short name for tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Touchdown => "touchdown",
            Self::Breakout => "breakout",
            Self::Stick => "stick",
            Self::Slip(Direction::Compression) => "slip-compression",
            Self::Slip(Direction::Extension) => "slip-extension",
            Self::Reversal(Direction::Compression) => "reversal-compression",
            Self::Reversal(Direction::Extension) => "reversal-extension",
            Self::TopOut => "top-out",
            Self::StopRelease => "stop-release",
            Self::Bottoming => "bottoming",
            Self::Rebound => "rebound",
            Self::LiftOff => "lift-off",
            Self::Contact => "contact",
            Self::PeakStrutForce => "peak-strut-force",
            Self::PeakTyreForce => "peak-tyre-force",
            Self::MaxStroke => "max-stroke",
            Self::SpinUp => "spin-up",
            Self::Skid => "skid",
            Self::PeakGroundDrag => "peak-ground-drag",
            Self::PeakGroundDragForward => "peak-ground-drag-forward",
            Self::PeakAxleLoadAft => "peak-axle-load-aft",
            Self::PeakAxleLoadForward => "peak-axle-load-forward",
            Self::MaxAxleDeflection => "max-axle-deflection",
            Self::MinAxleDeflection => "min-axle-deflection",
        }
    }
}

/// One located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Time [s].
    pub time: f64,
    /// What switched.
    pub kind: EventKind,
    /// Stroke [m].
    pub stroke: f64,
    /// Stroke rate [m/s], after the switch.
    pub stroke_rate: f64,
    /// Strut force [N], after the switch.
    pub strut_force: f64,
    /// Tyre force [N].
    pub tyre_force: f64,
}

/// One point of the time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time [s].
    pub time: f64,
    /// x_u [m], positive down.
    pub upper_displacement: f64,
    /// ẋ_u [m/s].
    pub upper_velocity: f64,
    /// x_l [m].
    pub lower_displacement: f64,
    /// ẋ_l [m/s].
    pub lower_velocity: f64,
    /// ẍ_u [m/s²].
    pub upper_acceleration: f64,
    /// ẍ_l [m/s²].
    pub lower_acceleration: f64,
    /// s [m].
    pub stroke: f64,
    /// ṡ [m/s].
    pub stroke_rate: f64,
    /// F_g [N].
    pub gas_force: f64,
    /// F_h [N].
    pub hydraulic_force: f64,
    /// F_s [N].
    pub strut_force: f64,
    /// F_t [N].
    pub tyre_force: f64,
    /// F_L [N].
    pub lift_force: f64,
    /// Applied yield stress [Pa].
    pub yield_stress: f64,
    /// Yield stress the controller commands [Pa]: the held command of a sampled controller
    /// (the actuator's lag brings the applied one to it), the applied one of a continuous one.
    pub commanded_yield_stress: f64,
    /// Strut mode.
    pub mode: Mode,
    /// Whether the tyre carries load.
    pub on_ground: bool,
    /// The wheel's spin and the axle's fore-aft motion, for a gear with spin-up.
    pub drag: Option<Drag>,
    /// What the row is: a sample at the output interval, an event, or the state just
    /// before an impact at a stop.
    pub row: Row,
}

/// What a history row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Row {
    /// A sample at the output interval.
    Sample,
    /// The state at an event, after its transition.
    Event(EventKind),
    /// The state just before an impact at a stop (the next row is the impact's event).
    BeforeImpact,
}

impl Row {
    /// The event kind's name for an event row, else empty.
    pub fn event_name(self) -> &'static str {
        match self {
            Self::Event(kind) => kind.name(),
            _ => "",
        }
    }
}

/// Drop-test metrics, as docs/model.md defines them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Largest stroke over the run [m].
    pub stroke_max: f64,
    /// First time the stroke reaches its maximum [s].
    pub time_of_stroke_max: f64,
    /// Peak strut force over the first compression stroke [N] (over the run if it never
    /// strokes).
    pub strut_force_max: f64,
    /// Peak tyre force over the run [N].
    pub tyre_force_max: f64,
    /// Largest x_u over the run [m].
    pub upper_displacement_max: f64,
    /// Smallest ẋ_u over the run [m/s] (negative: upward, a bounce).
    pub upper_velocity_min: f64,
    /// `∫F_s ds / (F_s,max s_max)` over the first compression stroke; `None` if the strut
    /// never strokes.
    pub efficiency: Option<f64>,
    /// The ground load factor: peak tyre force over the total weight [-]. Not the limit
    /// inertia load factor of the sprung mass, which the strut force sets.
    pub ground_load_factor: f64,
    /// When the first compression stroke ended [s], if it did.
    pub first_stroke_end: Option<f64>,
    /// Largest |energy residual| seen over the run, relative to the energy scale [-].
    pub energy_residual_max: f64,
    /// The largest strut force anywhere in the landing [N], locked phases included (on a
    /// stop, stuck, or at the top before breakout the strut carries the force that keeps the
    /// masses moving together). The impulse of an impact at a rigid stop is not a force and
    /// is reported in [`Simulation::impacts`].
    pub strut_force_peak: f64,
    /// The largest gas pressure over the run [Pa]: at the largest stroke, the gas force
    /// rising with the stroke; `None` for a spring with no pneumatic area.
    pub gas_pressure_max: Option<f64>,
    /// The stroke at static equilibrium [m]: where the gas force carries the sprung weight
    /// `m_u g` with no lift and no friction; 0 if the preload carries it extended, the total
    /// stroke if the gas cannot (the strut then rests on its bottom stop).
    pub static_stroke: f64,
    /// The compression ratio `V_0 / (V_0 - A_a S_tot)` [-] of the gas spring, fully compressed
    /// against fully extended; `None` for a spring with no volume or area.
    pub compression_ratio: Option<f64>,
    /// Whether the strut reached its bottom stop.
    pub bottomed: bool,
    /// Whether the strut extended onto its top stop after breaking out.
    pub topped_out: bool,
    /// Spin-up and springback, for a gear with spin-up.
    pub spin_up: Option<SpinUpMetrics>,
    /// The metrics that hang on a discrete decision taken within the integration's error
    /// (docs/model.md, "Branch-sensitive metrics"): another tolerance may change them by
    /// more than it.
    pub branch_sensitive: BranchSensitive,
}

/// A set of metric names ([`BranchSensitive::NAMES`]): those a branch-sensitive decision
/// decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BranchSensitive(u32);

impl BranchSensitive {
    /// No metric.
    pub const NONE: Self = Self(0);

    /// The metrics a set can hold, in the order of a study's columns.
    pub const NAMES: [&'static str; 27] = [
        "stroke_max",
        "time_of_stroke_max",
        "strut_force_max",
        "strut_force_peak",
        "tyre_force_max",
        "upper_displacement_max",
        "upper_velocity_min",
        "efficiency",
        "ground_load_factor",
        "gas_pressure_max",
        "first_stroke_end",
        "bottomed",
        "topped_out",
        "ground_drag_max",
        "ground_drag_forward_max",
        "vertical_force_at_ground_drag_max",
        "spin_up_time",
        "axle_load_aft_max",
        "axle_load_aft_max_time",
        "vertical_force_at_axle_load_aft_max",
        "stroke_at_axle_load_aft_max",
        "axle_load_forward_max",
        "axle_load_forward_max_time",
        "vertical_force_at_axle_load_forward_max",
        "stroke_at_axle_load_forward_max",
        "axle_deflection_max",
        "axle_deflection_min",
    ];

    /// Add the metric `name` (a name not in [`BranchSensitive::NAMES`] is ignored).
    pub fn insert(&mut self, name: &str) {
        if let Some(i) = Self::NAMES.iter().position(|n| *n == name) {
            self.0 |= 1 << i;
        }
    }

    /// Whether it holds the metric `name`.
    pub fn contains(&self, name: &str) -> bool {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .is_some_and(|i| self.0 & (1 << i) != 0)
    }

    /// Whether it holds no metric.
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }

    /// Its names, in the order of [`BranchSensitive::NAMES`].
    pub fn names(&self) -> Vec<&'static str> {
        Self::NAMES
            .iter()
            .enumerate()
            .filter(|(i, _)| self.0 & (1 << i) != 0)
            .map(|(_, n)| *n)
            .collect()
    }
}

impl Metrics {
    /// The metrics docs/model.md tabulates, by the keys `touchdown run` gives them in
    /// `summary.json`, in the table's order.
    pub const REFERENCE_KEYS: [&'static str; 7] = [
        "stroke_max",
        "time_of_stroke_max",
        "strut_force_max",
        "tyre_force_max",
        "upper_displacement_max",
        "upper_velocity_min",
        "efficiency",
    ];

    /// The values of [`Metrics::REFERENCE_KEYS`], in that order; the efficiency is NaN if the
    /// strut never strokes.
    pub fn reference_values(&self) -> [f64; 7] {
        [
            self.stroke_max,
            self.time_of_stroke_max,
            self.strut_force_max,
            self.tyre_force_max,
            self.upper_displacement_max,
            self.upper_velocity_min,
            self.efficiency.unwrap_or(f64::NAN),
        ]
    }
}

/// Where the touch-down energy went, at the end of the run [J].
///
/// `kinetic + potential + gas + tyre_stored + lift_work + valve_dissipation +
/// tyre_dissipation + impact_loss + stick_loss + friction_work + stop_stored +
/// stop_dissipation = initial_kinetic`, up to `residual`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyAccount {
    /// Kinetic energy at touch-down.
    pub initial_kinetic: f64,
    /// Kinetic energy now.
    pub kinetic: f64,
    /// Gravitational potential relative to first contact (negative below it).
    pub potential: f64,
    /// Energy stored in the gas.
    pub gas: f64,
    /// Elastic energy stored in the tyre.
    pub tyre_stored: f64,
    /// Work done against lift, `∫F_L ẋ_u dt`.
    pub lift_work: f64,
    /// Energy dissipated in the valve, `∫F_h ṡ dt`.
    pub valve_dissipation: f64,
    /// Energy dissipated in the tyre.
    pub tyre_dissipation: f64,
    /// Kinetic energy lost in plastic impacts at the stops (the sum of the impacts').
    pub impact_loss: f64,
    /// Kinetic energy of the relative motion left when the strut sticks: its stroke rate is
    /// zero there to the location's tolerance, so this is a trace.
    pub stick_loss: f64,
    /// Work done against the strut's friction, `∫F_f |ṡ| dt`.
    pub friction_work: f64,
    /// Elastic energy stored in an elastic stop in contact.
    pub stop_stored: f64,
    /// Energy dissipated in elastic stops: their damping, and what their spring held when the
    /// strut left them.
    pub stop_dissipation: f64,
    /// Where the drag's work went, for a gear with spin-up.
    pub fore_aft: Option<ForeAftEnergy>,
    /// Imbalance over the energy scale `max(½ M v0², W S_tot)` [-], plus, with spin-up, the
    /// fore-aft account's over its own scale (the wheel's energy at ground speed, or the
    /// vertical scale if larger).
    pub residual: f64,
}

/// The result of one landing.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Samples at the output interval plus every event point, in time order.
    pub samples: Vec<Sample>,
    /// Located events, in time order.
    pub events: Vec<Event>,
    /// Drop-test metrics.
    pub metrics: Metrics,
    /// Energy account at the end.
    pub energy: EnergyAccount,
    /// Accepted steps, of every solve a re-decision took.
    pub steps: usize,
    /// Rejected steps, of every solve.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations, of every solve.
    pub evaluations: usize,
    /// Where the first solve's branch was decided within its resolution and the landing was
    /// solved again: the relative tolerance of the solve reported (docs/model.md).
    pub redecided_rtol: Option<f64>,
    /// Impacts at the stops, in time order.
    pub impacts: Vec<Impact>,
    /// The simulated time [s] (the time of an energy-residual warning).
    pub duration: f64,
    /// The gas spring's pneumatic area [m²], if it has one: a sample's gas pressure is its gas
    /// force over it.
    pub pneumatic_area: Option<f64>,
}

impl Simulation {
    /// What an engineer must read before signing the result, in time order. Derived from the
    /// metrics, events and impacts when asked for: a study that records metrics alone does
    /// not format sentences it never shows.
    pub fn warnings(&self) -> Vec<Warning> {
        findings::warnings(&self.metrics, &self.events, &self.impacts, self.duration)
    }

    /// The gas pressure [Pa] of a sample, for a spring with a pneumatic area (NaN otherwise).
    pub fn gas_pressure(&self, sample: &Sample) -> f64 {
        self.pneumatic_area
            .map_or(f64::NAN, |area| sample.gas_force / area)
    }
}
