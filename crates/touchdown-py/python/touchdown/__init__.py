"""touchdown: the touchdown of an aircraft main landing gear whose shock strut has a
magnetorheological valve, simulated by the Rust engine.

    import touchdown
    run = touchdown.run(touchdown.Scenario().set("aircraft.sink_speed", 3.0))
    run.metrics["ground_load_factor"], run.history["stroke"]

A `Scenario` is immutable: `set` returns a new one, as `touchdown run --set` would run it.
`sweep` runs a design study (a file or a dict, as `touchdown sweep` reads it) and `run_many`
scenarios built in Python; both return one row per landing, the columns of `results.csv`.
Bad input raises `ScenarioError` (a `ValueError`), a failed solve `SolveError`; both carry
the command's message and the keys at fault in `keys`. Landings run with the GIL released,
on every core unless `threads` says otherwise; Ctrl-C interrupts them.
"""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping, Optional, Union

from . import _touchdown
from ._touchdown import (
    Run,
    Scenario,
    ScenarioError,
    SolveError,
    Study,
    __version__,
    default_scenario,
)

__all__ = [
    "Run",
    "Scenario",
    "ScenarioError",
    "SolveError",
    "Study",
    "__version__",
    "default_scenario",
    "read_results",
    "run",
    "run_many",
    "study",
    "sweep",
]

StudyLike = Union[str, "os.PathLike[str]", Mapping[str, Any], Study]

# The flag columns of a study's rows: a pandas nullable boolean, NA for a failed landing.
_FLAGS = ("bottomed", "topped_out")


def run(scenario: Optional[Scenario] = None) -> Run:
    """Simulate one landing: `scenario`, or the embedded default."""
    return _touchdown.run(scenario if scenario is not None else Scenario())


def study(spec: StudyLike) -> Study:
    """A `Study` from a study file's path, a dict of its keys, or a `Study`."""
    if isinstance(spec, Study):
        return spec
    if isinstance(spec, Mapping):
        return Study.from_dict(dict(spec))
    if isinstance(spec, (str, os.PathLike)):
        return Study.load(os.fspath(spec))
    raise TypeError(f"a study is a path, a dict or a touchdown.Study, not a {type(spec).__name__}")


def sweep(spec: StudyLike, threads: Optional[int] = None):
    """Every landing of a study, one row each in index order: `index`, each axis under its
    key, every metric of `summary.json`, `bottomed`, `topped_out`, `status` (`ok` or
    `failed`) and `error`, as `touchdown sweep` writes `results.csv`. A pandas DataFrame when
    pandas is importable, else a dict of columns."""
    return _frame(study(spec).run_shard(0, 1, threads))


def run_many(scenarios: Iterable[Scenario], threads: Optional[int] = None):
    """The metrics of each scenario, in parallel: one row each (`index` is the position in
    `scenarios`), the metric columns, `status` and `error`. A failed landing is a row with its
    error, not an exception."""
    return _frame(_touchdown.run_many(list(scenarios), threads))


def read_results(path: Union[str, "os.PathLike[str]"]):
    """A `results.csv` of `touchdown sweep` or `touchdown merge` as the frame `sweep` returns:
    every number read back to the bits the command wrote."""
    import pandas

    # pandas 3 reads floats to the bit by default and deprecates the option that asked it to.
    exact = {} if int(pandas.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    frame = pandas.read_csv(
        path,
        **exact,
        keep_default_na=False,
        na_values={c: [""] for c in _numeric_columns(path)},
        # The flags as the text the file holds: left to itself pandas makes a column with no
        # empty cell booleans, and one with an empty cell strings.
        dtype={"status": str, "error": str, "branch_sensitive": str, **{name: str for name in _FLAGS}},
    )
    for name in _FLAGS:
        frame[name] = pandas.array(
            [{"true": True, "false": False}.get(v) for v in frame[name]], dtype="boolean"
        )
    return frame


def _numeric_columns(path) -> list:
    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split(",")
    return [c for c in header if c not in _FLAGS + ("index", "status", "error", "branch_sensitive")]


def _frame(columns: dict):
    """Columns from the native module as a DataFrame (flags as pandas' nullable boolean), or
    as they are without pandas."""
    try:
        import pandas
    except ImportError:
        return columns
    data = dict(columns)
    for name in _FLAGS:
        data[name] = pandas.array(data[name], dtype="boolean")
    return pandas.DataFrame(data)
