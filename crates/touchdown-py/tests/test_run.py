"""One landing from Python against `touchdown run`: the same summary, metrics and history to
the bit, on the default and the reference scenarios, and `set` as `--set`."""

import csv

import numpy as np
import pytest

import touchdown
from conftest import REPO, read_json, same_bits

SCENARIOS = sorted(
    p for p in (REPO / "scenarios").glob("reference-*.toml") if p.stem != "reference-results"
) + [REPO / "scenarios" / "spin-up.toml"]


def command_run(cli, tmp_path, *args):
    status, _, err = cli("run", *args, "--out", tmp_path / "out", "--no-plots")
    assert status == 0, err
    return read_json(tmp_path / "out" / "summary.json"), tmp_path / "out" / "history.csv"


def test_the_default_scenario_is_the_commands(cli):
    status, out, _ = cli("scenario")
    assert status == 0
    assert touchdown.default_scenario() == out
    assert touchdown.Scenario() == touchdown.Scenario.from_toml(out)


@pytest.mark.parametrize("path", [None, *SCENARIOS], ids=lambda p: p.stem if p else "default")
def test_summary_and_metrics_equal_summary_json_to_the_bit(cli, tmp_path, path):
    if path is None:
        summary, history = command_run(cli, tmp_path)
        run = touchdown.run()
    else:
        summary, history = command_run(cli, tmp_path, path)
        run = touchdown.run(touchdown.Scenario.load(str(path)))
    same_bits(run.summary, summary)
    metrics = run.metrics
    assert set(metrics) < set(summary)
    for key, value in metrics.items():
        same_bits(value, summary[key], key)
    same_bits(run.events, summary["events"])
    same_bits(run.warnings, summary["warnings"])
    check_history(run.history, history)


def check_history(frame, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    assert list(frame.columns) == header
    assert len(frame) == len(rows)
    text = {"mode", "on_ground", "grip", "event"}
    for j, name in enumerate(header):
        if name in text:
            continue
        column = frame[name].to_numpy()
        assert column.dtype == np.float64, name
        expected = np.array([float(r[j]) for r in rows])
        assert column.tobytes() == expected.tobytes(), name
    at = {name: header.index(name) for name in text if name in header}
    assert frame["mode"].tolist() == [r[at["mode"]] for r in rows]
    assert frame["on_ground"].tolist() == [r[at["on_ground"]] == "true" for r in rows]
    assert frame["event"].tolist() == [r[at["event"]] for r in rows]
    if "grip" in at:
        assert frame["grip"].tolist() == [r[at["grip"]] for r in rows]


def test_set_equals_the_commands_set(cli, tmp_path):
    path = REPO / "scenarios" / "reference-50kpa.toml"
    summary, history = command_run(
        cli,
        tmp_path,
        path,
        "--set",
        "aircraft.sink_speed=2.5",
        "--set",
        "aircraft.upper_mass=900",
        "--set",
        "friction={ model = \"coulomb\", force = 800.0 }",
        "--set",
        "simulation.output_interval=2e-3",
    )
    scenario = (
        touchdown.Scenario.load(str(path))
        .set("aircraft.sink_speed", 2.5)
        .set("aircraft.upper_mass", 900)
        .set("friction", {"model": "coulomb", "force": 800.0})
        .set("simulation.output_interval", np.float64(2e-3))
    )
    run = touchdown.run(scenario)
    same_bits(run.summary, summary)
    check_history(run.history, history)
    # The document runs the same under the command.
    (tmp_path / "set.toml").write_text(scenario.to_toml())
    again, _ = command_run(cli, tmp_path, tmp_path / "set.toml")
    same_bits(run.metrics, {k: again[k] for k in run.metrics})


def test_a_scenario_is_immutable_and_reads_its_keys():
    base = touchdown.Scenario()
    faster = base.set("aircraft.sink_speed", 3.0)
    assert base.get("aircraft.sink_speed") == 3.2
    assert faster.get("aircraft.sink_speed") == 3.0
    assert base != faster
    assert faster.set("aircraft.sink_speed", 3.2) == base
    assert base.get("valve")["model"] == "mr"
    off = base.inactive()
    assert off.get("control.model") == "off"
    assert touchdown.run(off).metrics["stroke_max"] > touchdown.run(base).metrics["stroke_max"]


def test_a_scenario_pickles_as_its_document():
    import pickle

    path = REPO / "scenarios" / "reference-orifice.toml"
    scenario = touchdown.Scenario.load(str(path)).set("aircraft.sink_speed", 2.0)
    back = pickle.loads(pickle.dumps(scenario))
    assert back == scenario and back.path == scenario.path
    assert back.to_toml() == scenario.to_toml()


def test_history_without_pandas_is_a_dict_of_arrays():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['pandas'] = None\n"
        "import touchdown\n"
        "h = touchdown.run().history\n"
        "assert isinstance(h, dict), type(h)\n"
        "assert h['stroke'].dtype.name == 'float64' and h['on_ground'].dtype.name == 'bool'\n"
        "assert isinstance(h['mode'], list) and len(h['mode']) == len(h['time'])\n"
        "f = touchdown.sweep({'sampling': 'zip', 'axis': [{'key': 'aircraft.sink_speed', 'values': [1.0, 2.0]}]})\n"
        "assert isinstance(f, dict) and f['bottomed'] == [False, False], f\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_landings_release_the_gil():
    """A thread counts while a study runs in another: with the GIL held through the study, it
    would stall for the study's whole length."""
    import threading
    import time

    spec = {
        "sampling": "grid",
        "axis": [
            {"key": "aircraft.sink_speed", "start": 1.0, "stop": 4.0, "count": 60},
            {"key": "control.yield_stress", "start": 0.0, "stop": 5e4, "count": 60},
        ],
    }
    worker = threading.Thread(target=touchdown.sweep, args=(spec,))
    started = time.perf_counter()
    worker.start()
    ticks = [started]
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    length = ticks[-1] - started
    longest = max(b - a for a, b in zip(ticks, ticks[1:]))
    assert length > 0.2, "the study is too short to tell"
    assert longest < length / 2, (longest, length)


def test_a_key_set_again_takes_its_last_value():
    base = touchdown.Scenario()
    twice = base.set("aircraft.sink_speed", 1.0).set("aircraft.sink_speed", 2.0)
    once = base.set("aircraft.sink_speed", 2.0)
    assert twice == once and twice.to_toml() == once.to_toml()
    # A section set whole, then one of its keys.
    friction = base.set("friction", {"model": "coulomb", "force": 800.0}).set("friction.force", 500.0)
    assert friction.get("friction") == {"model": "coulomb", "force": 500.0, "gas_coefficient": 0.0}
