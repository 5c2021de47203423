//! Landings off the GIL: many at once on rayon's threads, in blocks between which the
//! interpreter's signals are checked (Ctrl-C raises `KeyboardInterrupt` within a block's
//! time), and their rows as columns for a frame.

use std::time::{Duration, Instant};

use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use touchdown::dynamics::Metrics;
use touchdown::report::{Cell, FLAG_COLUMNS, NAMES_COLUMN, joined_names, metric_cells, one_line};

/// Landings run between two checks for signals: the first block, and the most. A block doubles
/// while one takes less than half of [`BLOCK_TIME`], so blocks stay within about that time and
/// an interrupt is seen within it.
const FIRST_BLOCK: u64 = 16;
const MOST_BLOCK: u64 = 4096;
const BLOCK_TIME: Duration = Duration::from_millis(200);
/// The most threads a call may ask for: more is a typo, not a machine.
const MOST_THREADS: usize = 1024;

/// `f` of every index in `range`, in order, run in parallel on `threads` threads (every core if
/// `None`) with the GIL released.
pub fn in_blocks<T, F>(
    py: Python<'_>,
    range: std::ops::Range<u64>,
    threads: Option<usize>,
    f: F,
) -> PyResult<Vec<T>>
where
    T: Send,
    F: Fn(u64) -> T + Sync,
{
    let pool = match threads {
        Some(n) if n == 0 || n > MOST_THREADS => {
            return Err(PyValueError::new_err(format!(
                "threads: {n} is outside 1..={MOST_THREADS}: give a count of threads, or None"
            )));
        }
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} threads: {e}")))?,
        ),
        None => None,
    };
    let mut out = Vec::with_capacity((range.end - range.start).min(1 << 20) as usize);
    let (mut next, mut block) = (range.start, FIRST_BLOCK);
    while next < range.end {
        let end = (next + block).min(range.end);
        let started = Instant::now();
        let indices: Vec<u64> = (next..end).collect();
        let rows: Vec<T> = py.detach(|| {
            let work = || {
                indices
                    .par_iter()
                    .copied()
                    .with_max_len(1)
                    .map(&f)
                    .collect()
            };
            match &pool {
                Some(pool) => pool.install(work),
                None => work(),
            }
        });
        out.extend(rows);
        py.check_signals()?;
        if started.elapsed() < BLOCK_TIME / 2 {
            block = (2 * block).min(MOST_BLOCK);
        }
        next = end;
    }
    Ok(out)
}

/// One landing's row: its index, its axis values, and its metrics or the error's message.
pub struct Row {
    pub index: u64,
    pub point: Vec<f64>,
    pub outcome: Result<Metrics, String>,
}

impl Row {
    /// The row of a landing's result.
    pub fn of(
        index: u64,
        point: Vec<f64>,
        result: Result<touchdown::Simulation, touchdown::Error>,
    ) -> Self {
        Self {
            index,
            point,
            outcome: result.map(|s| s.metrics).map_err(|e| one_line(&e)),
        }
    }
}

/// The rows as a dict of columns, in the order of `results.csv`: `index`, each of `keys`,
/// every metric, `status`, `error`. Numbers are NumPy arrays (NaN where a landing has none or
/// failed), flags lists of bool (None for a failed landing), text lists of str.
/// `metrics` names the metric columns ([`touchdown::report::metric_columns`]); a landing
/// without a column's metric (no spin-up) holds NaN there.
pub fn columns<'py>(
    py: Python<'py>,
    keys: &[&str],
    metrics: &[&str],
    rows: &[Row],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let index: Vec<i64> = rows.iter().map(|r| r.index as i64).collect();
    out.set_item("index", PyArray1::from_vec(py, index))?;
    for (i, key) in keys.iter().enumerate() {
        let values: Vec<f64> = rows.iter().map(|r| r.point[i]).collect();
        out.set_item(*key, PyArray1::from_vec(py, values))?;
    }
    let cells: Vec<Option<Vec<Cell>>> = rows
        .iter()
        .map(|r| r.outcome.as_ref().ok().map(metric_cells))
        .collect();
    for (i, name) in metrics.iter().enumerate() {
        if FLAG_COLUMNS.contains(name) {
            let list = PyList::empty(py);
            for c in &cells {
                match c.as_ref().and_then(|c| c.get(i)) {
                    Some(Cell::Flag(b)) => list.append(*b)?,
                    _ => list.append(py.None())?,
                }
            }
            out.set_item(*name, list)?;
        } else if *name == NAMES_COLUMN {
            // As results.csv has them: joined by `;`, empty when none or failed.
            let names: Vec<String> = cells
                .iter()
                .map(|c| match c.as_ref().and_then(|c| c.get(i)) {
                    Some(Cell::Names(n)) => joined_names(*n),
                    _ => String::new(),
                })
                .collect();
            out.set_item(*name, names)?;
        } else {
            let values: Vec<f64> = cells
                .iter()
                .map(|c| match c.as_ref().and_then(|c| c.get(i)) {
                    Some(Cell::Number(Some(v))) => *v,
                    _ => f64::NAN,
                })
                .collect();
            out.set_item(*name, PyArray1::from_vec(py, values))?;
        }
    }
    let status: Vec<&str> = rows
        .iter()
        .map(|r| if r.outcome.is_ok() { "ok" } else { "failed" })
        .collect();
    out.set_item("status", status)?;
    let error: Vec<&str> = rows
        .iter()
        .map(|r| r.outcome.as_ref().err().map_or("", String::as_str))
        .collect();
    out.set_item("error", error)?;
    Ok(out)
}
