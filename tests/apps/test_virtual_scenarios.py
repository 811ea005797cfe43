"""The virtual-joint scenarios (ch. 7) as a user runs them: the acceptance
figures of each, from full runs (a few seconds each)."""

import numpy as np
import pytest

from opspace.apps.compare import compare_logs
from opspace.apps.run import run
from opspace.diagrams.robots import make_robot_plant
from opspace.diagrams.scenario import apply_overrides, load_scenario

PUMA_JOINT_SPEED_LIMIT = float(
    make_robot_plant("puma560").GetVelocityUpperLimits().min()
)


def _run(name: str, overrides: str = ""):
    scenario = load_scenario(name)
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    result = run(scenario, name, None, record=False, progress=False, plots_on=False)
    assert result.metrics["stopped"] is None
    return result


def _log(result) -> dict:
    """What compare reads from a run's folder, from the run itself."""
    return {**result.logs, **{f"derived_{k}": v for k, v in result.series.items()}}


@pytest.mark.parametrize("name", ["rpr_torque", "rpr_kinematic"])
def test_the_planar_arm_moves_as_the_two_link_arm(name):
    virtual = _run(name)
    plain = _run(name, "virtual_joints: null")
    comparison = compare_logs(_log(plain), _log(virtual))
    assert max(comparison["joint_difference_max"]) < 1e-3  # [rad]
    assert virtual.metrics["virtual_displacement_max"] < 1e-3  # [m]


def test_k_0_lets_the_virtual_joint_take_the_motion_in_velocity_control():
    held = _run("rpr_kinematic").metrics
    free = _run("rpr_kinematic", "virtual_joints: {gain: 0}").metrics
    assert free["virtual_displacement_max"] > 20 * held["virtual_displacement_max"]


def test_virtual_wrist_passes_q5_0():
    result = _run("virtual_wrist")
    q5 = result.logs["state"][4]
    assert q5.min() < 0 < q5.max()  # it crossed the wrist lock
    assert result.metrics["joint_speed_max_rad_s"] < PUMA_JOINT_SPEED_LIMIT
    e_z = np.abs(result.series["e_p_W"][2]).max()
    plain = _run("virtual_wrist", "virtual_joints: null")
    e_z_plain = np.abs(plain.series["e_p_W"][2]).max()
    # No worse than the plain OSF's error, which is the 5 % mass error's
    # static sag (0.207 mm); see docs/virtual_joints.md.
    assert e_z < 1.02 * e_z_plain and e_z < 0.25e-3
    # the plain OSF's torque jumps at the lock; the virtual joints' do not
    assert (
        plain.metrics["torque_jump_max_Nm"] > 20 * result.metrics["torque_jump_max_Nm"]
    )


def test_virtual_wrist_error_within_0_2_mm_at_2_percent_mass_error():
    result = _run("virtual_wrist", "controller_model: {mass_scale: 1.02}")
    assert np.abs(result.series["e_p_W"][2]).max() <= 0.2e-3


def test_virtual_combined_passes_det_J_0_and_recovers():
    m = _run("virtual_combined").metrics
    assert m["det_J_min_abs"] < 1e-8  # it reached the combined singularity
    assert m["joint_speed_max_rad_s"] < PUMA_JOINT_SPEED_LIMIT
    assert m["exit_time_s"] is not None
    assert m["position_error_max_after_exit_m"] < 1e-3
    assert m["saturated_fraction"] == 0.0


def test_virtual_nonsingular_changes_nothing():
    virtual = _run("virtual_nonsingular")
    plain = _run("virtual_nonsingular", "virtual_joints: null")
    comparison = compare_logs(_log(plain), _log(virtual))
    for ratio in comparison["error_ratio_b_over_a"]:
        assert ratio <= 1.05
    assert virtual.metrics["virtual_displacement_max"] < 1e-3
