"""The cost map of ``opspace bench`` (where the time of a run goes): its
parts add up, and its plant-alone contact figure is measured in contact."""

import math

import pytest

from opspace.apps.cost_map import cost_map, format_cost_map
from opspace.diagrams.scenario import load_scenario


def test_cost_map_of_a_contact_run_measures_the_plant_in_contact():
    report = cost_map(load_scenario("force_steps_fixed_base"), 0.6)
    python = sum(report["leaf_systems_us_per_ms"].values())
    assert math.isclose(python + report["rest_us_per_ms"],
                        report["total_us_per_ms"], rel_tol=1e-9)  # fmt: skip
    assert "OperationalSpaceController" in report["leaf_systems_us_per_ms"]
    # the plant alone restarted from the run's last state (pressing the
    # plate) stays in contact at every check
    assert report["plant_alone_contact_share"] == 1.0
    for key in ("plant_alone_free_us_per_ms", "plant_alone_in_contact_us_per_ms"):
        assert math.isfinite(report[key]) and report[key] > 0.0
    # the plant alone's real-time factor bounds the run's, and the share is
    # the ratio of the two
    limit = report["plant_alone_limit_real_time_factor"]
    run_rtf = 1e3 / report["total_us_per_ms"]
    assert run_rtf < limit
    assert math.isclose(report["share_of_plant_limit"], run_rtf / limit, rel_tol=1e-9)
    lines = format_cost_map("force_steps_fixed_base", report)
    assert any("plant alone, pressed" in line for line in lines)
    assert any("the plant alone allows" in line for line in lines)


def test_the_cost_map_times_every_python_leaf_system_of_every_shipped_scenario():
    """By construction: every callback a Python LeafSystem declares while
    the run is built is wrapped, whatever its name, so every Python system
    of every shipped scenario's diagram is timed; the map walks the diagram
    and lists the C++ ones too."""
    from opspace.apps.cost_map import _Timers, is_python, leaf_systems
    from opspace.diagrams.runner import build_run
    from opspace.diagrams.scenario import scenario_names

    for name in scenario_names():
        with _Timers() as timers:
            run = build_run(load_scenario(name))
        systems = leaf_systems(run.diagram)
        python = [(path, s) for path, s in systems if is_python(s)]
        assert len(python) >= 4, name
        for path, system in python:
            assert id(system) in timers.seconds, (name, path)
        classes = {type(s).__name__ for _, s in systems}
        assert {"OperationalSpaceController", "MultibodyPlant"} <= classes, name


def test_the_cost_map_reports_every_leaf_system_and_its_calls():
    """A run's map names each LeafSystem of its diagram; the stage systems
    that run are timed (with calls)."""
    for name in ("fault_sensor", "virtual_wrist", "base_ellipse_fast"):
        scenario = load_scenario(name)
        report = cost_map(scenario, 3 * scenario.task.period, plant_alone=False)
        from opspace.apps.cost_map import leaf_systems
        from opspace.diagrams.runner import build_run

        expected = {path for path, _ in leaf_systems(build_run(scenario).diagram)}
        assert set(report["leaf_systems"]) == expected, name
        timed = {
            e["class"]
            for e in report["leaf_systems"].values()
            if e["python"] and e["calls"] > 0
        }
        assert {"OperationalSpaceController", "TaskTrajectory"} <= timed, name
        stage_system = {
            "fault_sensor": "SensorFaults",
            "virtual_wrist": "VirtualJointAugmenter",
            "base_ellipse_fast": "BaseVelocityInterface",
        }[name]
        assert stage_system in timed, name


def test_bench_maps_the_scenario_it_is_asked_for_over_at_most_its_duration():
    """--cost-map NAME[=SECONDS]: the scenario loaded once, the span 10 s
    by default and never past the scenario's end; the report prints it."""
    from opspace.apps.bench import bench_cost_map, format_report, parse_cost_maps

    asked = parse_cost_maps(["free_motion", "wrist_escape=1e3", "free_motion=0.05"])
    assert list(asked) == ["free_motion", "wrist_escape"]
    assert asked["wrist_escape"][1] == asked["wrist_escape"][0].duration < 1e3
    assert asked["free_motion"][1] == 0.05  # (the last item of a name wins)
    default = parse_cost_maps(["canopy_strip"])["canopy_strip"]
    assert default[1] == 10.0 < default[0].duration
    assert parse_cost_maps(["free_motion"])["free_motion"][1] == 4.0  # its whole
    maps = bench_cost_map({"free_motion": asked["free_motion"]})
    assert maps["free_motion"]["simulated_s"] == pytest.approx(0.05, abs=1e-3)
    report = {"controller_update": {}, "target": "-", "law_compile_s": 0.0,
              "identify_puma560_s": 0.0, "cost_map": maps}  # fmt: skip
    text = format_report(report)
    assert "free_motion (0.1 s simulated)" in text
    assert "OperationalSpaceController" in text
