"""The mobile-manipulator scenarios (ch. 8) as a user runs them: short smoke
runs, and the fast ellipse in full (the slow one and the force steps are the
same system over a longer time; docs/mobile.md has their figures)."""

import pytest

from opspace.apps.run import run
from opspace.diagrams.scenario import apply_overrides, load_scenario


def _metrics(name, overrides=""):
    scenario = load_scenario(name)
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    result = run(scenario, name, None, record=False, progress=False, plots_on=False)
    assert result.metrics["stopped"] is None
    return result.metrics, scenario


@pytest.mark.parametrize(
    "name", ["base_ellipse_slow", "base_ellipse_fast", "force_steps_moving_base"]
)
def test_smoke(name):
    metrics, _ = _metrics(name, "duration: 1.0")
    assert metrics["position_error_max_m"] < 2e-3
    assert metrics["base_velocity_error_max"] < 0.01
    assert metrics["base_travel_m"] > 0.0  # the base did move
    if name == "force_steps_moving_base":
        assert metrics["contact_lost"] is False


@pytest.mark.slow
def test_the_fast_ellipse_keeps_the_tool_still_while_the_base_runs_it():
    from opspace.analysis.trajectories import JointEllipse

    metrics, scenario = _metrics("base_ellipse_fast")
    e = scenario.posture_reference
    perimeter = JointEllipse([0, 0], [0, 1], e.semi_axes, e.period).perimeter
    assert metrics["position_error_max_m"] <= 5e-3
    assert metrics["base_travel_m"] == pytest.approx(perimeter, rel=0.05)
