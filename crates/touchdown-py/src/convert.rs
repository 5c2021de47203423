//! Python values to TOML values and back, for `Scenario.set`, `Scenario.get` and study dicts.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::bad_input;

/// A Python value as TOML: bool, int, float, str, a list or tuple of them, a dict with str keys;
/// NumPy's scalars by their `__index__` or `__float__`. Anything else is a `ScenarioError`
/// under `key`.
pub fn to_toml(key: &str, value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    let py = value.py();
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return value
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| bad_input(py, key, &format!("{value} does not fit a 64-bit integer")));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .enumerate()
            .map(|(i, item)| to_toml(&format!("{key}[{i}]"), &item?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return Ok(toml::Value::Table(to_table(key, dict)?));
    }
    if let Ok(flag) = value.extract::<bool>() {
        return Ok(toml::Value::Boolean(flag));
    }
    if value.hasattr("__index__")?
        && let Ok(n) = value.extract::<i64>()
    {
        return Ok(toml::Value::Integer(n));
    }
    if value.hasattr("__float__")?
        && let Ok(x) = value.extract::<f64>()
    {
        return Ok(toml::Value::Float(x));
    }
    let kind = value.get_type().name()?;
    Err(bad_input(
        py,
        key,
        &format!(
            "a value of type {kind} is not a TOML value (give a bool, int, float, str, list or dict)"
        ),
    ))
}

/// A dict with str keys as a TOML table; `key` is the dict's own key, empty at the top.
pub fn to_table(key: &str, dict: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in dict.iter() {
        let name: String = k
            .extract()
            .map_err(|_| bad_input(dict.py(), key, &format!("the key {k} is not a str")))?;
        let path = if key.is_empty() {
            name.clone()
        } else {
            format!("{key}.{name}")
        };
        table.insert(name, to_toml(&path, &v)?);
    }
    Ok(table)
}

/// A TOML value as Python: a table as a dict, an array as a list, a datetime as its text.
pub fn to_python<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(n) => n.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A JSON document as Python objects, by the standard library's parser: a float reads back
/// to the bits serde_json wrote.
pub fn json_to_python<'py>(
    py: Python<'py>,
    value: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
