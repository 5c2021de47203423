"""Studies from Python against `touchdown sweep`: the same rows to the bit, failed landings
included; `run_many` as the study's rows; the results file read back."""

import csv
import struct

import numpy as np
import pandas

import touchdown
from conftest import REPO, read_json

GRID = """scenario = "gear.toml"
sampling = "grid"
[[axis]]
key = "aircraft.sink_speed"
values = [1.0, 2.5, 25.0]     # 25 m/s is out of range: a failed row
[[axis]]
key = "control.yield_stress"
start = 0.0
stop = 50e3
count = 5
"""

LHS = """sampling = "latin-hypercube"
count = 24
seed = 11
[[axis]]
key = "aircraft.upper_mass"
start = 500.0
stop = 2000.0
scale = "log"
[[axis]]
key = "aircraft.sink_speed"
start = 1.0
stop = 4.0
"""


def write_study(tmp_path, name, text):
    (tmp_path / "gear.toml").write_text((REPO / "scenarios" / "reference-50kpa.toml").read_text())
    path = tmp_path / name
    path.write_text(text)
    return path


def command_rows(cli, tmp_path, path, expect_status):
    status, _, err = cli("sweep", path, "--out", tmp_path / "out", "--quiet", "--no-plots")
    assert status == expect_status, err
    with open(tmp_path / "out" / "results.csv", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def bits(v: float) -> bytes:
    return struct.pack("<d", v)


def assert_frame_is_the_file(frame, header, rows):
    assert list(frame.columns) == header
    assert len(frame) == len(rows)
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        column = frame[name]
        if name == "index":
            assert column.tolist() == [int(c) for c in cells]
        elif name in ("bottomed", "topped_out"):
            assert column.dtype == "boolean"
            expected = [{"true": True, "false": False, "": None}[c] for c in cells]
            assert [None if pandas.isna(v) else bool(v) for v in column] == expected, name
        elif name in ("status", "error", "branch_sensitive"):
            assert column.tolist() == cells, name
        else:
            assert column.dtype == np.float64, name
            for v, c in zip(column, cells):
                assert (np.isnan(v) and c == "") or bits(v) == bits(float(c)), (name, v, c)


def test_a_grid_study_equals_the_commands_file(cli, tmp_path):
    path = write_study(tmp_path, "grid.toml", GRID)
    header, rows = command_rows(cli, tmp_path, path, 1)
    frame = touchdown.sweep(str(path))
    assert_frame_is_the_file(frame, header, rows)
    assert (frame["status"] == "failed").sum() == 5
    assert frame.loc[frame["status"] == "failed", "error"].str.contains("aircraft.sink_speed").all()
    # A dict of the same keys, its scenario relative to the working directory.
    import os

    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        spec = {
            "scenario": "gear.toml",
            "sampling": "grid",
            "axis": [
                {"key": "aircraft.sink_speed", "values": [1.0, 2.5, 25.0]},
                {"key": "control.yield_stress", "start": 0.0, "stop": 50e3, "count": 5},
            ],
        }
        pandas.testing.assert_frame_equal(touchdown.sweep(spec, threads=1), frame)
    finally:
        os.chdir(here)
    # The file read back is the same frame.
    pandas.testing.assert_frame_equal(touchdown.read_results(tmp_path / "out" / "results.csv"), frame)


def test_a_latin_hypercube_study_equals_the_commands_file(cli, tmp_path):
    path = write_study(tmp_path, "lhs.toml", LHS)
    header, rows = command_rows(cli, tmp_path, path, 0)
    study = touchdown.Study.load(str(path))
    assert len(study) == 24 and study.keys == ["aircraft.upper_mass", "aircraft.sink_speed"]
    assert study.hash == read_json(tmp_path / "out" / "study.json")["hash"]
    assert_frame_is_the_file(touchdown.sweep(study), header, rows)
    # A file with no failed row reads its flags as it holds them, not as missing.
    assert_frame_is_the_file(touchdown.read_results(tmp_path / "out" / "results.csv"), header, rows)
    assert any(r[header.index("bottomed")] == "true" for r in rows)
    # Shards of any count put together are the study.
    parts = [touchdown._frame(study.run_shard(k, 5)) for k in range(5)]
    pandas.testing.assert_frame_equal(pandas.concat(parts, ignore_index=True), touchdown.sweep(study))


def test_run_many_gives_a_studys_rows(tmp_path):
    path = write_study(tmp_path, "lhs.toml", LHS)
    study = touchdown.Study.load(str(path))
    frame = touchdown.sweep(study)
    many = touchdown.run_many([study.scenario(i) for i in range(len(study))], threads=2)
    assert list(many.columns) == ["index"] + list(frame.columns[3:])
    pandas.testing.assert_frame_equal(many, frame.drop(columns=study.keys))


def test_a_study_pickles_as_its_spec_and_base_text(tmp_path):
    import pickle

    path = write_study(tmp_path, "grid.toml", GRID)
    study = touchdown.Study.load(str(path))
    (tmp_path / "gear.toml").unlink()  # a worker has no file
    back = pickle.loads(pickle.dumps(study))
    assert back.hash == study.hash and len(back) == len(study)
    pandas.testing.assert_frame_equal(touchdown.sweep(back), touchdown.sweep(study))
