"""The scenario schema: loading, overriding and naming what is wrong."""

import pytest

from opspace.diagrams.scenario import (
    ScenarioError,
    apply_overrides,
    load_scenario,
    load_scenario_text,
    scenario_names,
)
from opspace.diagrams.station import build_station


def test_shipped_scenarios_load_and_build():
    assert {"free_motion", "force_steps_fixed_base"} <= set(scenario_names())
    for name in scenario_names():
        scenario = load_scenario(name)
        assert scenario.description
        build_station(scenario)


def test_overrides_change_only_what_they_name():
    base = load_scenario("force_steps_fixed_base")
    changed = load_scenario("force_steps_fixed_base", "controller: {force_kp: 0.2}")
    assert changed.controller.force_kp == 0.2
    assert changed.controller.motion_axes == base.controller.motion_axes
    assert changed.environment.surfaces[0].gap_below_tool == pytest.approx(0.001)
    again = apply_overrides(changed, "duration: 1.5", "test")
    assert again.duration == 1.5 and again.controller.force_kp == 0.2


@pytest.mark.parametrize(
    "text, words",
    [
        ("controler: {force_kp: 1}", "unknown key 'controler'"),
        ("controller: {force_kpp: 1}", "unknown key 'controller.force_kpp'"),
        (
            "environment: {surfaces: [{sise: [1, 1, 1]}]}",
            "unknown key 'environment.surfaces[0].sise'",
        ),
        ("plant: {time_stepp: 0.001}", "unknown key 'plant.time_stepp'"),
        ("controller: {force_kp: -0.1}", "controller.force_kp must be ≥ 0"),
        ("controller: {natural_frequency: -45}", "controller.natural_frequency"),
        ("trajectory: {kind: spiral}", "trajectory.kind"),
        ("robot: puma999", "unknown robot 'puma999'"),
        ("duration: 0", "duration must be > 0"),
        ("sensor: {cutoff_frequency: -5}", "sensor.cutoff_frequency"),
    ],
)
def test_bad_scenarios_are_one_line_errors_naming_the_field(text, words):
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text)
    message = str(info.value)
    assert words in message and "\n" not in message


def test_unknown_frame_fails_at_build_time_naming_it():
    scenario = load_scenario_text("controller: {operational_frame: tool_tip}")
    with pytest.raises(ScenarioError, match="unknown frame 'tool_tip'"):
        build_station(scenario)


def test_unknown_scenario_name():
    with pytest.raises(ScenarioError, match="no scenario 'free_motoin'"):
        load_scenario("free_motoin")
