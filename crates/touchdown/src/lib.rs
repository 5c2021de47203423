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
pub use touchdown_friction as friction;
pub use touchdown_gas as gas;
pub use touchdown_lift as lift;
pub use touchdown_rheology as rheology;
pub use touchdown_tyre as tyre;
pub use touchdown_valve as valve;

pub mod certify;
pub mod correlate;
pub mod report;
pub mod scenario;
pub mod study;

pub use scenario::{DEFAULT_SCENARIO, DynGear, Scenario};
pub use study::Study;
pub use touchdown_dynamics::Simulation;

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
    Invalid(scenario::Problems),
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
/// ([`scenario::CommonGear`]) runs through its concrete types, the same arithmetic without the
/// dispatch on parts it does not have; any other through the scenario's part enums.
pub fn simulate_gear(
    gear: &DynGear,
    settings: &touchdown_dynamics::Settings,
) -> Result<Simulation, Error> {
    Ok(match scenario::as_common(gear) {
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
