"""The singularity-handler scenarios (ch. 5-6) as a user runs them: short
smoke runs of each, and the acceptance figures that decide whether the
handler works (full runs, a few seconds each)."""

import pytest

from opspace.apps.run import run
from opspace.diagrams.robots import make_robot_plant
from opspace.diagrams.scenario import apply_overrides, load_scenario

HANDLER_SCENARIOS = (
    "wrist_nonsingular",
    "wrist_feasible_rotation",
    "wrist_feasible_svd",
    "wrist_plain_osf",
    "wrist_escape",
    "elbow_escape",
    "elbow_exit",
    "wrist_boundary",
)
# [rad/s]: the model's velocity limits (5 rad/s, reference/README.md)
PUMA_JOINT_SPEED_LIMIT = float(
    make_robot_plant("puma560").GetVelocityUpperLimits().min()
)


def _metrics(name: str, overrides: str = "") -> dict:
    scenario = load_scenario(name)
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    result = run(scenario, name, None, record=False, progress=False, plots_on=False)
    assert result.metrics["stopped"] is None
    return result.metrics


@pytest.mark.parametrize("name", HANDLER_SCENARIOS)
def test_smoke(name):
    metrics = _metrics(name, "duration: 0.8")
    assert metrics["joint_speed_max_rad_s"] < PUMA_JOINT_SPEED_LIMIT
    assert metrics["position_error_max_m"] < 2e-3
    if name != "wrist_plain_osf":
        assert metrics["final_position_error_m"] is not None


def test_the_plain_osf_fails_where_the_handler_passes():
    plain = _metrics("wrist_plain_osf")
    handled = _metrics("wrist_feasible_rotation")
    assert plain["torque_jump_max_Nm"] >= 10 * handled["torque_jump_max_Nm"]
    assert handled["singular_region_time_s"] > 0.1  # it did pass the region


@pytest.mark.parametrize(
    "name, overrides",
    [
        ("wrist_escape", ""),
        # the path varied: the goal's wrist bent 25° instead of 20°
        ("wrist_escape",
         "trajectory: {q_goal: [10, -40, 140, 110, 25, -100]}"),
        ("elbow_escape", ""),
        # the path varied: the retraction 2 cm longer
        ("elbow_escape",
         "trajectory: {displacement: [-0.0855, -0.0171, -0.0494]}"),
    ],
)  # fmt: skip
def test_escapes_reach_their_goal(name, overrides):
    metrics = _metrics(name, overrides)
    assert metrics["singular_region_time_s"] > 0.1
    assert metrics["final_position_error_m"] < 1e-3
    assert metrics["final_orientation_error_rad"] < 1e-2
    assert metrics["joint_speed_max_rad_s"] < PUMA_JOINT_SPEED_LIMIT


@pytest.mark.parametrize("overrides", [
    "", pytest.param("trajectory: {displacement: [-0.0342, -0.0068, -0.0198]}",
                     marks=pytest.mark.slow),
])  # fmt: skip
def test_elbow_exit_rattles_without_replanning_and_crosses_once_with(overrides):
    prefix = f"{overrides}\n" if overrides else ""
    replanned = _metrics("elbow_exit", overrides)
    rattling = _metrics(
        "elbow_exit", prefix + "singularity_handler: {replan_on_exit: false}"
    )
    assert replanned["region_boundary_crossings"] == 1
    assert rattling["region_boundary_crossings"] > 1


@pytest.mark.slow
def test_feasible_wrist_paths_track_as_well_as_a_nonsingular_one():
    import numpy as np

    reference = _metrics("wrist_nonsingular")
    errors = {}
    for name in ("wrist_feasible_rotation", "wrist_feasible_svd"):
        scenario = load_scenario(name)
        result = run(scenario, name, None, record=False, progress=False,
                     plots_on=False)  # fmt: skip
        m = result.metrics
        assert m["singular_region_time_s"] > 0.1
        assert m["position_error_max_m"] <= 1.5 * reference["position_error_max_m"]
        errors[name] = np.linalg.norm(result.series["e_p_T"], axis=0)
    a, b = errors.values()
    peak = max(a.max(), b.max())
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.1 * peak


def test_the_type2_exit_handling_removes_the_snap_back():
    handled = _metrics("wrist_boundary")
    plain = _metrics(
        "wrist_boundary",
        "singularity_handler: {null_space_potentials: false, blend: 0.0}",
    )
    assert plain["exit_error_jump_m"] > 5e-4  # the snap back of Fig. 6.5
    assert handled["exit_error_jump_m"] <= plain["exit_error_jump_m"] / 5
