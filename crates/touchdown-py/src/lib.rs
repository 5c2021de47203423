//! The native module `touchdown._touchdown` of the Python package `touchdown`: scenarios, runs
//! and studies as Python objects over the facade, with no physics of its own. The package's
//! Python half (`python/touchdown/`) builds the frames and the Dask recipe on top.
//!
//! Landings run with the GIL released, on rayon's threads, in blocks between which the
//! interpreter's signals are checked, so Ctrl-C interrupts a long study.

mod convert;
mod errors;
mod landings;
mod run;
mod scenario;
mod study;

use pyo3::prelude::*;

/// The embedded default scenario, as a commented TOML file to start from.
#[pyfunction]
fn default_scenario() -> &'static str {
    touchdown::DEFAULT_SCENARIO
}

#[pymodule]
fn _touchdown(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<run::PyRun>()?;
    m.add_class::<study::PyStudy>()?;
    m.add_function(wrap_pyfunction!(default_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_many, m)?)?;
    m.add_function(wrap_pyfunction!(run::time_rust_run, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
