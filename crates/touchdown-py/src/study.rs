//! `touchdown.Study`: a design study (a file, its text or a dict, as `touchdown sweep` reads
//! them) and its landings as columns, whole or one shard at a time. A study pickles as its
//! spec and its base scenario's text, so a shard runs on a machine that has neither file.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use touchdown::Study;

use crate::convert::to_table;
use crate::errors::to_py;
use crate::landings::{Row, columns, in_blocks};
use crate::scenario::PyScenario;

/// A design study: a base scenario and axes of its keys.
#[pyclass(name = "Study", module = "touchdown", frozen)]
pub struct PyStudy {
    study: Arc<Study>,
}

impl PyStudy {
    fn of(py: Python<'_>, result: Result<Study, touchdown::Error>) -> PyResult<Self> {
        result
            .map(|study| Self {
                study: Arc::new(study),
            })
            .map_err(|e| to_py(py, &e))
    }
}

#[pymethods]
impl PyStudy {
    /// Read a study file (its `scenario` relative to it).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::of(py, Study::load(&path, &[]))
    }

    /// A study from the text of a study file; a relative `scenario` is read from `dir` (the
    /// working directory if None).
    #[staticmethod]
    #[pyo3(signature = (text, dir = None))]
    fn from_toml(py: Python<'_>, text: &str, dir: Option<PathBuf>) -> PyResult<Self> {
        Self::of(py, Study::from_toml(text, dir.as_deref(), &[]))
    }

    /// A study from a dict with the keys of a study file (`axis` a list of dicts).
    #[staticmethod]
    #[pyo3(signature = (spec, dir = None))]
    fn from_dict(py: Python<'_>, spec: &Bound<'_, PyDict>, dir: Option<PathBuf>) -> PyResult<Self> {
        let text = toml::to_string(&to_table("", spec)?).unwrap_or_default();
        Self::from_toml(py, &text, dir)
    }

    /// The number of landings.
    fn __len__(&self) -> usize {
        usize::try_from(self.study.len()).unwrap_or(usize::MAX)
    }

    /// SHA-256 of the study and its base scenario, in hex (`study.json`'s `hash`).
    #[getter]
    fn hash(&self) -> &str {
        self.study.hash()
    }

    /// The axes' keys, in order.
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.study.keys().into_iter().map(String::from).collect()
    }

    /// The study as parsed, as TOML.
    fn to_toml(&self) -> String {
        self.study.spec_toml()
    }

    /// The axis values of landing `index`.
    fn point(&self, py: Python<'_>, index: u64) -> PyResult<Vec<f64>> {
        self.check(py, index)?;
        Ok(self.study.point(index))
    }

    /// The scenario of landing `index`.
    fn scenario(&self, py: Python<'_>, index: u64) -> PyResult<PyScenario> {
        self.check(py, index)?;
        let scenario = self.study.scenario(index).map_err(|e| to_py(py, &e))?;
        PyScenario::from_parsed(py, scenario)
    }

    /// Shard `k` of `n` as columns (`index`, the axes, the metrics, `status`, `error`): a pure
    /// function of the study, `k` and `n`.
    #[pyo3(signature = (k = 0, n = 1, threads = None))]
    fn run_shard<'py>(
        &self,
        py: Python<'py>,
        k: u64,
        n: u64,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let range = self.study.shard(k, n).map_err(|e| to_py(py, &e))?;
        let study = &self.study;
        let rows = in_blocks(py, range, threads, |i| {
            Row::of(i, study.point(i), study.run(i))
        })?;
        columns(py, &study.keys(), &study.metric_columns(), &rows)
    }

    fn __repr__(&self) -> String {
        format!(
            "<touchdown.Study {} landings over {}>",
            self.study.len(),
            self.study.keys().join(", ")
        )
    }

    /// Pickled as its spec and its base scenario's text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let rebuild = py.get_type::<Self>().getattr("_from_parts")?;
        Ok((
            rebuild,
            (self.study.spec_toml(), self.study.base_text().to_string()),
        ))
    }

    /// The study of [`Study::from_parts`]: what a pickled study is rebuilt from.
    #[staticmethod]
    fn _from_parts(py: Python<'_>, spec: &str, base: String) -> PyResult<Self> {
        let spec = touchdown::scenario::from_toml(spec).map_err(|e| to_py(py, &e))?;
        Self::of(py, Study::from_parts(spec, base))
    }
}

impl PyStudy {
    fn check(&self, py: Python<'_>, index: u64) -> PyResult<()> {
        if index < self.study.len() {
            return Ok(());
        }
        let message = format!("{index} is outside 0..{}", self.study.len());
        Err(crate::errors::bad_input(py, "index", &message))
    }
}
