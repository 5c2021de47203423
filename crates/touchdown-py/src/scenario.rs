//! `touchdown.Scenario`: a scenario document and the scenario it parses to. `set` applies a key
//! as `--set` does, to the same document, so a scenario built in Python runs as the command
//! runs its file with the same `--set`s, and fails with the same message.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use touchdown::Scenario;
use touchdown::scenario::Override;

use crate::convert::{to_python, to_toml};
use crate::errors::{bad_input, to_py};

/// Where a scenario came from: a document as given, shared by every scenario `set` makes of it.
struct Source {
    /// The file's or the caller's text.
    text: String,
    /// The text parsed, for `set`'s fast path.
    table: toml::Table,
    /// The file it was read from: its errors and its name in `summary` say so.
    path: Option<PathBuf>,
    /// What `summary["scenario"]` says: the file as given, `default`, or the caller's name.
    name: String,
}

/// A landing scenario: immutable; `set` returns a new one.
#[pyclass(name = "Scenario", module = "touchdown", frozen, eq)]
#[derive(Clone)]
pub struct PyScenario {
    source: Arc<Source>,
    /// The keys set on the source, in order, as `--set` would give them.
    overrides: Vec<Override>,
    /// The parsed, checked scenario.
    pub scenario: Scenario,
}

impl PartialEq for PyScenario {
    fn eq(&self, other: &Self) -> bool {
        self.scenario == other.scenario
    }
}

impl PyScenario {
    /// Parse `text` (from `path`, if it came from a file).
    fn parse(py: Python<'_>, text: String, path: Option<PathBuf>, name: String) -> PyResult<Self> {
        let scenario = Scenario::from_toml(&text).map_err(|e| in_file(py, e, path.as_ref()))?;
        // The text parsed as a scenario, so it parses as a table.
        let table = touchdown::scenario::from_toml(&text).map_err(|e| to_py(py, &e))?;
        Ok(Self {
            source: Arc::new(Source {
                text,
                table,
                path,
                name,
            }),
            overrides: Vec::new(),
            scenario,
        })
    }

    /// The source with `overrides` applied: parsed from its table, or, if that fails, from
    /// its text as the command does, for the command's message.
    fn with_overrides(&self, py: Python<'_>, overrides: Vec<Override>) -> PyResult<Self> {
        let source = &self.source;
        let scenario = match Scenario::from_table_with(&source.table, &overrides) {
            Ok(scenario) => scenario,
            Err(_) => Scenario::from_toml_with(&source.text, &overrides)
                .map_err(|e| in_file(py, e, source.path.as_ref()))?,
        };
        Ok(Self {
            source: Arc::clone(source),
            overrides,
            scenario,
        })
    }

    /// The name `summary["scenario"]` gives.
    pub fn name(&self) -> &str {
        &self.source.name
    }
}

/// A facade error as the command reports it: in its file, if there is one.
fn in_file(py: Python<'_>, e: touchdown::Error, path: Option<&PathBuf>) -> PyErr {
    let e = match path {
        Some(p) => e.in_file(p),
        None => e,
    };
    to_py(py, &e)
}

#[pymethods]
impl PyScenario {
    /// The embedded default scenario (the reference gear, 25 kPa), or the scenario of `text`.
    #[new]
    #[pyo3(signature = (text = None))]
    fn new(py: Python<'_>, text: Option<String>) -> PyResult<Self> {
        match text {
            None => Self::parse(
                py,
                touchdown::DEFAULT_SCENARIO.to_string(),
                None,
                "default".into(),
            ),
            Some(text) => Self::parse(py, text, None, "scenario".into()),
        }
    }

    /// Read a scenario file (TOML).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let text = touchdown::scenario::read(&path).map_err(|e| to_py(py, &e))?;
        let name = path.display().to_string();
        Self::parse(py, text, Some(path), name)
    }

    /// Parse a scenario from TOML text.
    #[staticmethod]
    #[pyo3(signature = (text, name = "scenario"))]
    fn from_toml(py: Python<'_>, text: String, name: &str) -> PyResult<Self> {
        Self::parse(py, text, None, name.to_string())
    }

    /// A new scenario with the dotted `key` set to `value` (a bool, int, float, str, list or
    /// dict), as `--set key=value` sets it.
    fn set(&self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let value = to_toml(key, value)?;
        let o = Override::new(key, &value).map_err(|e| to_py(py, &e))?;
        // A key set again replaces its earlier value whole, so the earlier set can go.
        let mut overrides: Vec<Override> = self
            .overrides
            .iter()
            .filter(|earlier| earlier.key != o.key)
            .cloned()
            .collect();
        overrides.push(o);
        self.with_overrides(py, overrides)
    }

    /// The value of the dotted `key`, every default filled in (as `summary["parameters"]`).
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let mut here = toml::Value::try_from(&self.scenario)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        for part in key.split('.') {
            here = match here {
                toml::Value::Table(mut t) => t.remove(part),
                _ => None,
            }
            .ok_or_else(|| bad_input(py, key, "no such key in this scenario"))?;
        }
        to_python(py, &here)
    }

    /// The scenario's document: the text given, with every `set` applied as the command
    /// applies `--set`. It runs the same under `touchdown run`.
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        touchdown::scenario::overrides_applied(&self.source.text, &self.overrides)
            .map_err(|e| to_py(py, &e))
    }

    /// The same landing with the field off: the inactive strut.
    fn inactive(&self, py: Python<'_>) -> PyResult<Self> {
        Self::parse(
            py,
            self.scenario.inactive().to_toml(),
            None,
            self.source.name.clone(),
        )
    }

    /// The file it was read from, if any.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.source.path.clone()
    }

    fn __repr__(&self) -> String {
        format!("<touchdown.Scenario {}>", self.source.name)
    }

    /// Pickled as its source and its keys set, so a scenario travels to another process or
    /// machine.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        (String, Option<PathBuf>, String, Vec<(String, String)>),
    )> {
        let rebuild = py.get_type::<Self>().getattr("_rebuild")?;
        let source = &self.source;
        let sets = self
            .overrides
            .iter()
            .map(|o| (o.key.clone(), o.value.clone()))
            .collect();
        Ok((
            rebuild,
            (
                source.text.clone(),
                source.path.clone(),
                source.name.clone(),
                sets,
            ),
        ))
    }

    #[staticmethod]
    fn _rebuild(
        py: Python<'_>,
        text: String,
        path: Option<PathBuf>,
        name: String,
        sets: Vec<(String, String)>,
    ) -> PyResult<Self> {
        let overrides = sets
            .into_iter()
            .map(|(key, value)| Override { key, value })
            .collect();
        Self::parse(py, text, path, name)?.with_overrides(py, overrides)
    }
}

impl PyScenario {
    /// A scenario built by the facade (a study's point): its document is its TOML.
    pub fn from_parsed(py: Python<'_>, scenario: Scenario) -> PyResult<Self> {
        Self::parse(py, scenario.to_toml(), None, "scenario".into())
    }
}
