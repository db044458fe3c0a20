import pytest

import mecanum_mrac as mm


def test_scenarios_are_the_command_lines(cli):
    listed = cli("scenarios").stdout
    names = mm.scenarios()
    assert "paper-slope" in names and names["paper-slope"].startswith("Paper Fig. 5")
    for name, title in names.items():
        assert f"{name:<14} {title}" in listed


def test_a_bad_setting_raises_the_command_lines_message_and_changes_nothing(cli):
    scenario = mm.Scenario.load("paper-slope")
    before = scenario.to_toml()
    with pytest.raises(mm.ScenarioError) as caught:
        scenario.set("terrain.slop", 0.2)
    assert isinstance(caught.value, ValueError)
    message = str(caught.value)
    assert "did you mean `terrain.slope`?" in message
    stderr = cli("simulate", "-s", "paper-slope", "--set", "terrain.slop=0.2", "-o", "-", check=False).stderr
    assert message in stderr
    assert scenario.to_toml() == before


def test_an_out_of_range_value_names_the_field_and_range(cli):
    with pytest.raises(mm.ScenarioError) as caught:
        mm.Scenario.load("paper-slope").set("robot.mass", -3.0)
    stderr = cli("simulate", "-s", "paper-slope", "--set", "robot.mass=-3.0", "-o", "-", check=False).stderr
    assert "robot.mass" in str(caught.value) and str(caught.value) in stderr


def test_unknown_scenario_lists_the_builtins():
    with pytest.raises(mm.ScenarioError, match="built-in scenarios: paper-flat"):
        mm.Scenario.load("no-such-scenario")


def test_set_chains_takes_a_dict_and_round_trips_through_toml():
    scenario = mm.Scenario.load("paper-slope").set("terrain.slope", 0.2).set({"sim.duration": 5, "controller.k": [60, 60, 70]})
    assert scenario.duration_s == 5.0
    assert scenario.overrides == ["terrain.slope=0.2", "sim.duration=5", "controller.k=[60, 60, 70]"]
    again = mm.Scenario.from_toml(scenario.to_toml())
    assert again == scenario
    assert "slope = 0.2" in scenario.to_toml()


def test_copy_is_independent():
    a = mm.Scenario.load("paper-slope")
    b = a.copy().set("sim.duration", 3)
    assert a.duration_s == 40.0 and b.duration_s == 3.0
