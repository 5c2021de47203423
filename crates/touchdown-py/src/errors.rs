//! The package's exceptions: bad input is a `ScenarioError` (a `ValueError`), a failed solve a
//! `SolveError` (a `RuntimeError`); each carries the message the command prints and the
//! scenario keys at fault in `keys`.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    touchdown,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario or study that does not parse or whose values are out of range. \
     `keys` lists the keys at fault."
);
create_exception!(
    touchdown,
    SolveError,
    PyRuntimeError,
    "A landing whose solve failed (a step bound reached, a state no longer finite)."
);

/// The Python exception of a facade error.
pub fn to_py(py: Python<'_>, e: &touchdown::Error) -> PyErr {
    let err = if e.is_input() {
        ScenarioError::new_err(e.to_string())
    } else {
        SolveError::new_err(e.to_string())
    };
    // Setting an attribute on a fresh exception instance cannot fail in practice; if it did,
    // the exception would still carry its message.
    let _ = err.value(py).setattr("keys", e.keys());
    err
}

/// A `ScenarioError` under `key`, for input the facade never sees (a Python value that is no
/// TOML value).
pub fn bad_input(py: Python<'_>, key: &str, message: &str) -> PyErr {
    to_py(
        py,
        &touchdown::Error::Syntax {
            key: key.to_string(),
            message: message.to_string(),
        },
    )
}
