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


def test_a_base_asked_too_fast_drives_at_its_top_speed_and_the_run_says_so():
    """The fast ellipse run 10× faster asks the base for about 2 m/s: its
    servo takes 1 m/s (the model's top speed) in the same direction, the
    base's planar speed stays there, and the metrics and a warning say how
    much was asked (the figure against the logged command, computed here)."""
    import numpy as np

    scenario = apply_overrides(load_scenario("base_ellipse_fast"),
                               "{duration: 1.5, posture_reference: {period: 1.0}}",
                               "test")  # fmt: skip
    result = run(scenario, "fast", None, record=False, progress=False,
                 plots_on=False)  # fmt: skip
    metrics, logs = result.metrics, result.logs
    command = logs["base_command"][:, :-1]  # (aligned: run_metrics.align)
    asked = np.maximum(np.hypot(command[0], command[1]), np.abs(command[2]) / 2.0)
    assert asked.max() > 1.5
    assert metrics["base_command_top_speed_ratio_max"] == pytest.approx(asked.max())
    assert metrics["base_command_limited_fraction"] == pytest.approx(
        np.mean(asked > 1.0)
    )
    v = logs["state"][9:12]  # base_x, base_y, base_theta speeds
    assert np.hypot(v[0], v[1]).max() < 1.05  # (the velocity loop's overshoot)
    assert any("asked the base for up to" in w for w in metrics["warnings"])
