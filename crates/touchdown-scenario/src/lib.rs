//! The scenario file: a gear and a landing in TOML, SI units. The embedded default
//! ([`DEFAULT_SCENARIO`]) is the one source of the default scenario; every key is documented
//! there and in the README.
//!
//! Reading a scenario takes three steps, each with its own errors: the text is parsed into
//! typed sections ([`sections`]: a key the chosen model does not take is a parse error that
//! quotes its line), every value is checked against its range ([`Scenario::validate`]: all
//! bad values of a file at once, each under its key), and the parts are built.
//!
//! This crate also holds what every application of a scenario shares: the one [`Error`] of
//! the pipeline and [`simulate`] (with [`simulate_metrics`] and [`simulate_batch`]), which
//! build a scenario's gear and run it. The facade `touchdown` re-exports them as
//! `touchdown::Error` and `touchdown::simulate`, and this crate as `touchdown::scenario`.

mod build;
mod check;
mod damper;
mod overrides;
mod parse;
mod parts;
pub mod sections;
mod units;
mod validate;

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};
use touchdown_core::Control;
use touchdown_dynamics::{Gear, Settings, Simulation};
use touchdown_friction::Coulomb;
use touchdown_gas::Polytropic;

pub use check::{Bound, Checker, between, positive};
pub use check::{Problem, Problems, Value};
pub use damper::{BoucWenKeys, DamperSection, HystereticSpec, SpencerKeys, VoltageKeys};
pub use overrides::Override;
pub use overrides::applied as overrides_applied;
pub use overrides::{with_numbers, with_numbers_from};
pub use parse::{MAX_FILE_BYTES, from_toml, read, read_bounded};
pub use parts::{CommonGear, ScenarioLift, ScenarioTyre, ScenarioValve, as_common};
pub use sections::*;
pub use units::{FOOT, INCH, POUND, POUND_FORCE, SQUARE_FOOT, axis_label, unit_of};
pub use validate::{MAX_ATOL_PER_STROKE, MAX_EVENTS, MAX_SAMPLES, MAX_STEPS, MAX_TABLE_LEN};

/// The embedded default scenario: the reference gear with a constant 25 kPa yield stress.
pub const DEFAULT_SCENARIO: &str = include_str!("default.toml");

/// A gear whose parts were chosen at run time. The gas spring and the friction have one model
/// each, so they stay concrete; the valve (with its fluid), the tyre and the lift are closed
/// enums ([`ScenarioValve`], [`ScenarioTyre`], [`ScenarioLift`]), so all of them inline into
/// the right-hand side; the control law is a trait object (a constant one is not called while
/// integrating, see `Control::constant`). A built gear is `Send + Sync`: design studies may
/// share or move gears across threads.
pub type DynGear = Gear<
    Polytropic,
    ScenarioValve,
    ScenarioTyre,
    ScenarioLift,
    Box<dyn Control + Send + Sync>,
    Coulomb,
>;

/// A landing scenario, as read from TOML.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `title`: what the plots and tables of its runs are headed with; absent: the file's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// `[aircraft]`.
    pub aircraft: AircraftSpec,
    /// `[lift]`.
    pub lift: LiftSpec,
    /// `[gas]`.
    pub gas: GasSpec,
    /// `[valve]`.
    pub valve: ValveSpec,
    /// `[fluid]`, the MR valve's fluid (an orifice takes none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fluid: Option<FluidSpec>,
    /// `[damper]`: a damper with internal state in place of the valve's force (the valve
    /// stays the force-target law's model of the strut).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper: Option<DamperSection>,
    /// `[control]`; absent: the field off.
    #[serde(default)]
    pub control: ControlSpec,
    /// `[actuator]`; absent: a constant yield stress applied exactly, the default
    /// actuator for the other laws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator: Option<ActuatorSpec>,
    /// `[stops]`; absent: rigid.
    #[serde(default, skip_serializing_if = "is_rigid")]
    pub stops: StopsSpec,
    /// `[friction]`; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<FrictionSpec>,
    /// `[tyre]`.
    pub tyre: TyreSpec,
    /// `[spin_up]`; absent: vertical loads only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spin_up: Option<SpinUpSpec>,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

impl Scenario {
    /// What the plots and tables of its runs are headed with: its `title`, or else `name` (the
    /// file's).
    pub fn heading(&self, name: &str) -> String {
        self.title.clone().unwrap_or_else(|| name.to_string())
    }
}

fn is_rigid(stops: &StopsSpec) -> bool {
    *stops == StopsSpec::Rigid {}
}

static DEFAULT: LazyLock<Result<Scenario, Error>> =
    LazyLock::new(|| Scenario::from_toml(DEFAULT_SCENARIO));

impl Scenario {
    /// The embedded default scenario ([`DEFAULT_SCENARIO`]), parsed once.
    pub fn embedded() -> Result<Self, Error> {
        DEFAULT.clone()
    }

    /// Parse a scenario from TOML text and check every value: unknown, missing and
    /// misplaced keys quote their line; every value out of range is reported under its key.
    pub fn from_toml(text: &str) -> Result<Self, Error> {
        let mut scenario = parse::scenario(text)?;
        scenario.fill_defaults();
        scenario.validate()?;
        Ok(scenario)
    }

    /// Fill in the defaults that other keys give: `spin_up.static_friction` (the sliding
    /// friction) and `spin_up.fore_aft_mass` (the lower mass), so that the scenario states
    /// every value the run uses.
    fn fill_defaults(&mut self) {
        if let Some(w) = &mut self.spin_up {
            w.static_friction.get_or_insert(w.friction);
            w.fore_aft_mass.get_or_insert(self.aircraft.lower_mass);
        }
    }

    /// Read and parse a scenario file (a regular file of at most [`MAX_FILE_BYTES`]).
    pub fn load(path: &std::path::Path) -> Result<Self, Error> {
        Self::from_toml(&read(path)?).map_err(|e| e.in_file(path))
    }

    /// [`Scenario::from_toml`] with `overrides` of its keys applied first. An error after
    /// overrides quotes the overridden document.
    pub fn from_toml_with(text: &str, overrides: &[Override]) -> Result<Self, Error> {
        Self::from_toml(&overrides::applied(text, overrides)?)
            .map_err(|e| parse::relocated(e, text, overrides))
    }

    /// The scenario of a parsed document `table` with `overrides` applied, checked: what
    /// [`Scenario::from_toml_with`] gives on the document's text, without writing and reading
    /// the text again. Its errors are verdicts without a line to quote; for the message the
    /// command prints, call [`Scenario::from_toml_with`] on the text.
    pub fn from_table_with(table: &toml::Table, overrides: &[Override]) -> Result<Self, Error> {
        let mut table = table.clone();
        for o in overrides {
            o.apply(&mut table)?;
        }
        let mut scenario = parse::scenario_of_table(table)?;
        scenario.fill_defaults();
        scenario.validate()?;
        Ok(scenario)
    }

    /// [`Scenario::load`] with `overrides` applied.
    pub fn load_with(path: &std::path::Path, overrides: &[Override]) -> Result<Self, Error> {
        Self::from_toml_with(&read(path)?, overrides).map_err(|e| e.in_file(path))
    }

    /// Check every value against its range and the rules between sections, reporting all
    /// problems at once. [`Scenario::gear`] and [`Scenario::settings`] check too; call this
    /// after changing a parsed scenario to learn every problem before building.
    pub fn validate(&self) -> Result<(), Error> {
        validate::validate(self).map_err(Error::Invalid)
    }

    /// The scenario as TOML, every default filled in.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The same landing with the field off: the inactive strut.
    pub fn inactive(&self) -> Self {
        Self {
            control: ControlSpec::off(),
            actuator: None,
            ..self.clone()
        }
    }

    /// The same landing under another law and actuator.
    pub fn with_control(&self, control: ControlSpec, actuator: Option<ActuatorSpec>) -> Self {
        Self {
            control,
            actuator,
            ..self.clone()
        }
    }

    /// A short description of the law for tables: the law, its main parameter, and the
    /// actuator's lag, sample rate and fail time where they are set.
    pub fn control_label(&self) -> String {
        let actuator = self.actuator.unwrap_or_default();
        format!("{}{}", self.control.label(), actuator.label(&self.control))
    }

    /// The sample rate [Hz] the law runs at, if it is sampled.
    pub fn control_sample_rate(&self) -> Option<f64> {
        self.actuator
            .unwrap_or_default()
            .effective_sample_rate(&self.control)
    }

    /// Integration settings.
    pub fn settings(&self) -> Result<Settings, Error> {
        self.validate()?;
        build::settings(self)
    }

    /// Build the gear, validating every value; errors name the key.
    pub fn gear(&self) -> Result<DynGear, Error> {
        self.validate()?;
        build::gear(self)
    }

    /// The integration settings and the gear, validating every value once.
    pub fn build(&self) -> Result<(Settings, DynGear), Error> {
        self.validate()?;
        Ok((build::settings(self)?, build::gear(self)?))
    }
}

impl Default for Scenario {
    /// The embedded default scenario. It is a constant of this crate that a test parses, so
    /// the `expect` below cannot fire on any input.
    fn default() -> Self {
        #[allow(clippy::expect_used)]
        Self::embedded().expect("the embedded default scenario parses")
    }
}

impl ControlSpec {
    /// Parse one `[control]` table written inline, as `model = "skyhook", gain = 2e3`, with
    /// an optional inline `actuator = { ... }` of its own.
    pub fn from_inline(text: &str) -> Result<(Self, Option<ActuatorSpec>), Error> {
        parse::inline_control(text)
    }
}

#[cfg(test)]
mod tests;

/// Everything that can go wrong between a scenario file and a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read (missing, not a regular file, too large, not UTF-8).
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The TOML does not parse or does not fit the format (unknown, missing or misplaced
    /// key, wrong type).
    #[error("{}{message}", if key.is_empty() { String::new() } else { format!("{key}: ") })]
    Syntax {
        /// The key at fault (a section alone when the section is), empty if unknown.
        key: String,
        /// What is wrong, with the line it is on.
        message: String,
    },
    /// Values out of their ranges: every one of the scenario.
    #[error("{0}")]
    Invalid(Problems),
    /// The solve failed.
    #[error("simulation failed: {0}")]
    Solve(#[from] touchdown_dynamics::SolveError),
    /// An error in a named file.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: String,
        /// The error.
        source: Box<Error>,
    },
}

impl Error {
    /// The error as one in file `path`.
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            Self::Read { .. } | Self::InFile { .. } => self,
            other => Self::InFile {
                path: path.display().to_string(),
                source: Box::new(other),
            },
        }
    }

    /// Whether the input is at fault (exit status 2), not the solve (1).
    pub fn is_input(&self) -> bool {
        match self {
            Self::Solve(_) => false,
            Self::InFile { source, .. } => source.is_input(),
            _ => true,
        }
    }

    /// The scenario keys at fault, if the input is: each problem's key, then the other keys
    /// of a relation it broke.
    pub fn keys(&self) -> Vec<String> {
        match self {
            Self::Syntax { key, .. } => vec![key.clone()],
            Self::Invalid(p) => {
                p.0.iter()
                    .flat_map(|p| std::iter::once(&p.key).chain(&p.related).cloned())
                    .collect()
            }
            Self::InFile { source, .. } => source.keys(),
            _ => Vec::new(),
        }
    }
}

/// Build and simulate a scenario.
pub fn simulate(scenario: &Scenario) -> Result<Simulation, Error> {
    let (settings, gear) = scenario.build()?;
    simulate_gear(&gear, &settings)
}

/// Simulate a built gear as [`simulate`] does: a gear of the common composition
/// ([`CommonGear`]) runs through its concrete types, the same arithmetic without the
/// dispatch on parts it does not have; any other through the scenario's part enums.
pub fn simulate_gear(
    gear: &DynGear,
    settings: &touchdown_dynamics::Settings,
) -> Result<Simulation, Error> {
    Ok(match as_common(gear) {
        Some(common) => touchdown_dynamics::simulate(&common, settings)?,
        None => touchdown_dynamics::simulate(gear, settings)?,
    })
}

/// Simulate a scenario for its metrics, recording no history (one sample at the end): the
/// metrics are located, not read off samples, so they are the ones a run with any history
/// gives. What a study's landings run.
pub fn simulate_metrics(mut scenario: Scenario) -> Result<Simulation, Error> {
    scenario.simulation.output_interval = scenario.simulation.duration;
    simulate(&scenario)
}

/// Simulate many scenarios in parallel on rayon's current thread pool (every core, unless
/// called inside `rayon::ThreadPool::install`), and return what `keep` takes from each result,
/// in the order of `scenarios`. A design study keeps the metrics and lets each history go as
/// soon as its landing ends: `simulate_batch(&grid, |r| r.map(|s| s.metrics))`.
///
/// Each landing is its own task. Landings differ in cost several-fold (a harder landing takes
/// more steps and events), and rayon's default splitting of a slice leaves pieces of about a
/// quarter of it on two threads, so one thread could finish a costly quarter alone.
pub fn simulate_batch<T, F>(scenarios: &[Scenario], keep: F) -> Vec<T>
where
    T: Send,
    F: Fn(Result<Simulation, Error>) -> T + Sync,
{
    use rayon::prelude::*;
    scenarios
        .par_iter()
        .with_max_len(1)
        .map(|s| keep(simulate(s)))
        .collect()
}
