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
        (
            "environment: {surfaces: [{relaxation_time: -1}]}",
            "environment.surfaces[0].relaxation_time",
        ),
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


def test_surface_dissipation_reaches_the_geometry():
    """Both dissipation parameters of a surface land in its proximity
    properties (SAP reads the relaxation time, the other approximations
    Hunt & Crossley), and the pad carries its own."""
    from opspace.diagrams.station import build_station

    scenario = load_scenario(
        "force_steps_fixed_base",
        "environment: {surfaces: [{name: plate, size: [0.4, 0.4, 0.05], "
        "relaxation_time: 0.03, hunt_crossley_dissipation: 7.0}]}",
    )
    station = build_station(scenario)
    inspector = station.scene_graph.model_inspector()
    found = {}
    for geometry_id in inspector.GetAllGeometryIds():
        props = inspector.GetProximityProperties(geometry_id)
        if props is not None and props.HasProperty("material", "relaxation_time"):
            found[inspector.GetName(geometry_id)] = (
                props.GetProperty("material", "relaxation_time"),
                props.GetProperty("material", "hunt_crossley_dissipation"),
            )
    assert found.get("plate") == (0.03, 7.0), found
    pads = [v for k, v in found.items() if k != "plate"]
    assert pads == [(0.1, 5.0)], found
