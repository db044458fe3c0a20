import json

import numpy as np
import pytest

import mecanum_mrac as mm
from conftest import read_csv

SHORT = {"sim.duration": 5}


def test_columns_and_metrics_equal_the_command_lines_bit_for_bit(cli, tmp_path):
    cli("simulate", "-s", "paper-slope", "--set", "sim.duration=5", "--sample-hz", "50",
        "-o", tmp_path / "a.csv", "--metrics", tmp_path / "a.json")
    run = mm.simulate("paper-slope", sample_hz=50, overrides=SHORT)
    expected = read_csv(tmp_path / "a.csv")
    assert list(run) == list(expected) == mm.columns()
    for name, values in expected.items():
        got = run[name]
        assert got.dtype == np.float64 and got.shape == (251,)
        # Equal bits, NaN included.
        assert np.array_equal(got.view(np.uint64), np.array(values).view(np.uint64)), name
    assert run.metrics == json.loads((tmp_path / "a.json").read_text())
    assert run.completed and run.divergence is None
    assert run.t[-1] == 5.0 and np.array_equal(run.t, run["t"])


def test_the_second_robot_equals_compare_out(cli, tmp_path):
    cli("simulate", "-s", "paper-slope", "--set", "sim.duration=3", "--compare-set", "controller.adapt=false",
        "-o", tmp_path / "a.csv", "--compare-out", tmp_path / "b.csv", "--metrics", tmp_path / "m.json")
    run = mm.simulate(mm.Scenario.load("paper-slope").set("sim.duration", 3), compare={"controller.adapt": False})
    assert run.compare is not None and run.compare.label
    second = read_csv(tmp_path / "b.csv")
    for name, values in second.items():
        assert np.array_equal(run.compare[name], np.array(values), equal_nan=True), name
    metrics = json.loads((tmp_path / "m.json").read_text())
    assert run.metrics == metrics and run.compare.metrics == metrics["compare"]
    # Adaptation off: the second robot's estimate never moves.
    assert np.all(run.compare["theta_hat1"] == run.compare["theta_hat1"][0])


def test_arrays_are_handed_over_not_copied_and_read_only():
    run = mm.simulate("paper-flat", overrides={"sim.duration": 1})
    array = run["x"]
    assert not array.flags.owndata and array.base is not None
    with pytest.raises(ValueError):
        array[0] = 1.0


def test_a_bad_sample_rate_is_the_command_lines_message(cli):
    with pytest.raises(mm.ParamError) as caught:
        mm.simulate("paper-slope", sample_hz=7)
    stderr = cli("simulate", "-s", "paper-slope", "--sample-hz", "7", "-o", "-", check=False).stderr
    assert "--sample-hz" in str(caught.value) and str(caught.value) in stderr


def test_a_diverging_run_keeps_its_samples_up_to_the_last_finite_state(cli, tmp_path):
    sets = {"sim.duration": 10, "controller.lambda": [1e4, 1e4, 1e4]}
    run = mm.simulate("paper-slope", overrides=sets)
    assert not run.completed and "theta_hat4" in run.divergence and "diverged" in repr(run)
    assert run.metrics["completed"] is False
    done = cli("simulate", "-s", "paper-slope", "--set", "sim.duration=10", "--set", "controller.lambda=[1e4,1e4,1e4]",
               "-o", tmp_path / "d.csv", check=False)
    assert done.returncode == 3 and run.divergence in done.stderr
    assert np.array_equal(run["theta_hat4"], read_csv(tmp_path / "d.csv")["theta_hat4"])


def test_to_pandas():
    frame = mm.simulate("paper-flat", sample_hz=10, overrides={"sim.duration": 1}).to_pandas()
    assert list(frame.columns) == mm.columns() and len(frame) == 11
