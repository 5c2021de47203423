//! touchdown: the touchdown of an aircraft main landing gear whose hydro-pneumatic shock strut
//! has a magnetorheological (MR) valve, so that a magnetic field sets the fluid's yield stress
//! and the strut becomes a semi-active damper.
//!
//! This facade re-exports the workspace's crates, each one physical part behind a trait of
//! [`core`]: [`rheology`] (Newtonian, Bingham, Herschel-Bulkley), [`valve`] (MR valve,
//! orifice), [`gas`] (polytropic spring), [`tyre`], [`lift`], [`control`], and [`dynamics`],
//! which composes them into the 2-DOF hybrid ODE and integrates it. It adds the scenario file
//! format ([`Scenario`]) and one [`Error`] for the whole pipeline.
//!
//! [`simulate_batch`] runs a design study's scenarios in parallel.
//!
//! # Example
//! ```
//! use touchdown::{Scenario, simulate};
//!
//! let scenario = Scenario::default(); // the reference gear, 25 kPa
//! let run = simulate(&scenario)?;
//! let inactive = simulate(&scenario.inactive())?;
//! // The field shortens the stroke.
//! assert!(run.metrics.stroke_max < inactive.metrics.stroke_max);
//! # Ok::<(), touchdown::Error>(())
//! ```

pub use touchdown_control as control;
pub use touchdown_core as core;
pub use touchdown_dynamics as dynamics;
pub use touchdown_gas as gas;
pub use touchdown_lift as lift;
pub use touchdown_rheology as rheology;
pub use touchdown_tyre as tyre;
pub use touchdown_valve as valve;

pub mod scenario;

pub use scenario::{DEFAULT_SCENARIO, DynGear, Scenario};
pub use touchdown_dynamics::Simulation;

/// Everything that can go wrong between a scenario file and a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The TOML does not parse or does not fit the format (unknown key, wrong type, missing key).
    #[error("{0}")]
    Syntax(String),
    /// A value is not physical.
    #[error("invalid {key}: {source}")]
    Invalid {
        /// The scenario key.
        key: &'static str,
        /// What is wrong with its value.
        source: touchdown_core::ParamError,
    },
    /// A section or key required by another choice is missing.
    #[error("missing {key}: {reason}")]
    Missing {
        /// The scenario key.
        key: &'static str,
        /// Why it is needed.
        reason: String,
    },
    /// A key given that the chosen model does not take.
    #[error("{key} is not a key of model \"{model}\"")]
    NotForModel {
        /// The scenario key.
        key: &'static str,
        /// The model chosen in its section.
        model: &'static str,
    },
    /// A `[simulation]` setting is out of range.
    #[error("invalid simulation.{name}: out of range, got {value}")]
    Setting {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The solve failed.
    #[error("simulation failed: {0}")]
    Solve(#[from] touchdown_dynamics::SolveError),
}

/// Build and simulate a scenario.
pub fn simulate(scenario: &Scenario) -> Result<Simulation, Error> {
    let settings = scenario.settings()?;
    let gear = scenario.gear()?;
    Ok(touchdown_dynamics::simulate(&gear, &settings)?)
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
