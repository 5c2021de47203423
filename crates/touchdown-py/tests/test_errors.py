"""Bad input from Python: each exception class, with the command's own message."""

import pytest

import touchdown
from conftest import REPO


def command_message(cli, *args):
    status, _, err = cli(*args)
    assert status == 2, err
    assert err.startswith("touchdown: ")
    return err[len("touchdown: ") :].rstrip("\n")


def test_a_bad_value_is_a_scenario_error_with_the_commands_message(cli, tmp_path):
    message = command_message(cli, "run", "--set", "aircraft.sink_speed=-1", "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario().set("aircraft.sink_speed", -1)
    assert str(caught.value) == message
    assert caught.value.keys == ["aircraft.sink_speed"]
    assert isinstance(caught.value, ValueError)


def test_a_bad_file_says_so_as_the_command_does(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(touchdown.default_scenario().replace("sink_speed = 3.2", "sink_speed = 3.2\nspeed = 1", 1))
    message = command_message(cli, "run", path, "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario.load(str(path))
    assert str(caught.value) == message
    assert caught.value.keys == ["aircraft.speed"]
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario.from_toml("[aircraft\n")
    assert caught.value.keys == [""]


def test_a_set_on_a_file_is_an_error_in_that_file(cli):
    path = REPO / "scenarios" / "reference-50kpa.toml"
    message = command_message(cli, "run", path, "--set", "gas.polytropic_index=0.5", "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario.load(str(path)).set("gas.polytropic_index", 0.5)
    assert str(caught.value) == message
    assert str(path) in message


def test_a_missing_file_and_a_bad_key_are_scenario_errors(cli, tmp_path):
    missing = tmp_path / "missing.toml"
    message = command_message(cli, "run", missing, "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario.load(str(missing))
    assert str(caught.value) == message
    message = command_message(cli, "run", "--set", "aircraft..x=1", "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario().set("aircraft..x", 1)
    assert str(caught.value) == message
    with pytest.raises(touchdown.ScenarioError, match="aircraft.sink_speed: a value of type object"):
        touchdown.Scenario().set("aircraft.sink_speed", object())
    with pytest.raises(touchdown.ScenarioError, match="does not fit a 64-bit integer"):
        touchdown.Scenario().set("aircraft.sink_speed", 10**30)
    with pytest.raises(touchdown.ScenarioError, match="no such key"):
        touchdown.Scenario().get("aircraft.wingspan")


def test_a_solve_that_fails_is_a_solve_error(cli, tmp_path):
    stiff = (
        touchdown.Scenario()
        .set("aircraft.lower_mass", 0.001)
        .set("tyre.stiffness", 1e10)
        .set("simulation.max_steps", 2000)
    )
    (tmp_path / "stiff.toml").write_text(stiff.to_toml())
    status, _, err = cli("run", tmp_path / "stiff.toml", "--out", "o")
    assert status == 1
    with pytest.raises(touchdown.SolveError) as caught:
        touchdown.run(stiff)
    assert "touchdown: " + str(caught.value) + "\n" == err
    assert str(caught.value).startswith("simulation failed: gave up after 2000 steps")
    assert isinstance(caught.value, RuntimeError)
    # In a batch, a failed landing is a row, not an exception.
    frame = touchdown.run_many([touchdown.Scenario(), stiff])
    assert frame["status"].tolist() == ["ok", "failed"]
    assert frame["error"][1] == str(caught.value)
    assert frame["stroke_max"].isna().tolist() == [False, True]
    assert frame["bottomed"].isna().tolist() == [False, True]


def test_bad_studies_are_scenario_errors_with_the_commands_message(cli, tmp_path):
    path = tmp_path / "study.toml"
    path.write_text('sampling = "zip"\n[[axis]]\nkey = "a.b"\nvalues = [1.0]\n[[axis]]\nkey = "a.c"\nvalues = [1.0, 2.0]\n')
    message = command_message(cli, "sweep", path, "--out", "o")
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.sweep(str(path))
    assert str(caught.value) == message
    with pytest.raises(touchdown.ScenarioError, match="latin-hypercube needs count and seed"):
        touchdown.sweep({"sampling": "latin-hypercube", "axis": [{"key": "a.b", "start": 0.0, "stop": 1.0}]})
    with pytest.raises(touchdown.ScenarioError, match="sampling"):
        touchdown.sweep({"sampling": "random", "axis": []})
    with pytest.raises(TypeError):
        touchdown.sweep(42)
    study = touchdown.study({"sampling": "zip", "axis": [{"key": "aircraft.sink_speed", "values": [1.0]}]})
    with pytest.raises(touchdown.ScenarioError, match="shard: 2/2: give K/N with 0 <= K < N"):
        study.run_shard(2, 2)
    with pytest.raises(touchdown.ScenarioError, match="index: 1 is outside 0..1"):
        study.point(1)


def test_bad_arguments_are_python_errors():
    with pytest.raises(TypeError):
        touchdown.run("default.toml")
    with pytest.raises(ValueError, match="threads: 0 is outside 1..=1024"):
        touchdown.run_many([touchdown.Scenario()], threads=0)
    with pytest.raises(ValueError, match="threads: 1000000 is outside 1..=1024"):
        touchdown.sweep({"sampling": "zip", "axis": [{"key": "aircraft.sink_speed", "values": [1.0]}]}, threads=10**6)
    with pytest.raises(OverflowError):
        touchdown.run_many([touchdown.Scenario()], threads=-1)


def test_an_error_after_several_sets_is_the_commands_with_them(cli):
    path = REPO / "scenarios" / "reference-orifice.toml"
    message = command_message(
        cli, "run", path, "--set", "aircraft.sink_speed=2.0", "--set", "tyre.stiffness=-5", "--out", "o"
    )
    with pytest.raises(touchdown.ScenarioError) as caught:
        touchdown.Scenario.load(str(path)).set("aircraft.sink_speed", 2.0).set("tyre.stiffness", -5)
    assert str(caught.value) == message
    assert caught.value.keys == ["tyre.stiffness"]
