"""The canopy scenarios (§8.5.3) as a user runs them: short runs that must
make contact, hold 10 N and keep the pad on the surface."""

import numpy as np
import pytest

from opspace.apps.run import run
from opspace.diagrams.scenario import apply_overrides, load_scenario

SECOND_SHAPE = (
    "environment: {canopy: {semi_axes: [1.2, 0.55, 0.45], tool_over: [-0.9, -0.25]}}"
)


@pytest.mark.parametrize(
    "name, overrides",
    [
        # the whole-canopy job's first seconds (landing, the base to its line)
        ("canopy_polishing", ""),
        ("canopy_strip", ""),
        ("canopy_polishing_fixed_base", ""),
        # a second canopy shape, the controller unchanged
        ("canopy_polishing", SECOND_SHAPE),
        # the third: the bubble canopy's triangle mesh (OBJ)
        ("canopy_bubble_mesh", ""),
    ],
)  # fmt: skip
def test_short_polishing_holds_the_force_in_its_band(name, overrides):
    scenario = apply_overrides(load_scenario(name), "duration: 7.0", "test")
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    metrics = run(scenario, name, None, record=False, progress=False,
                  plots_on=False).metrics  # fmt: skip
    assert metrics["stopped"] is None
    # tared in free air until 0.6 s, then the soft landing at 1 N
    assert 1.0 < metrics["first_contact_s"] < 3.0
    assert metrics["contact_lost"] is False
    assert metrics["normal_force_in_band_fraction"] >= 0.95
    assert metrics["tool_normal_angle_settled_max_deg"] < 5.0
    assert metrics["tangential_error_max_m"] < 0.01
    # what a ruler on the part measures: the pad over the planned x-y
    assert metrics["path_deviation_max_m"] < 0.005
    assert 0.0 < metrics["canopy_coverage_fraction"] < 0.2
    # a smooth arm: no tick changes any joint's torque by more than 15 N m
    assert metrics["torque_jump_max_Nm"] < 15.0
    assert metrics["torque_jump_p99_Nm"] < 5.0


@pytest.mark.slow
def test_wrist_crossing_holds_the_canopy_with_the_handler_better_than_without():
    """Fig. 8.8 (canopy_wrist_crossing, its first 13 s: two straight-wrist
    crossings): with the handler on the 9-joint robot det J of the arm
    changes sign twice with bounded joint speeds and the force in its band;
    the plain law on the same path loses the canopy or spikes the force."""
    results = {}
    for label, text in (("handler", ""), ("plain", ", singularity_handler: null")):
        scenario = apply_overrides(
            load_scenario("canopy_wrist_crossing"), f"{{duration: 13.0{text}}}", "test"
        )
        results[label] = run(scenario, label, None, record=False, progress=False,
                             plots_on=False)  # fmt: skip
    m, det = results["handler"].metrics, results["handler"].series["det_J_arm"]
    det = det[np.isfinite(det)]
    assert np.count_nonzero(np.diff(np.sign(det))) >= 2  # across and back
    assert m["contact_lost"] is False
    assert m["joint_speed_max_rad_s"] < 5.0
    assert m["normal_force_in_band_fraction"] >= 0.95
    assert m["tool_normal_angle_settled_max_deg"] < 5.0
    # the plain law on the same path crosses only just (docs/canopy.md: its
    # contact kept for 2 seeds of 3): its force spikes several times higher
    plain = results["plain"].metrics
    assert (plain["contact_lost"] is True
            or plain["normal_force_error_settled_max_N"]
            > 4 * m["normal_force_error_settled_max_N"])  # fmt: skip


def test_the_first_command_is_the_torque_that_holds_the_arm():
    """The arm at rest in free air, nothing asked of the force loop, the
    sensor without noise or offset: the first torque (at t = 0, before the
    plant's first step) is the gravity torque g(q0) of the robot with its
    tool, computed here from the station's own plant, and the next tick does
    not jump (it did by 85 N m on the fixed base when the sensor read a
    discrete plant's zero reaction before its first step as a pull of -m g)."""
    scenario = apply_overrides(
        load_scenario("canopy_polishing_fixed_base"),
        "{duration: 0.7, sensor: {noise_std: [0, 0, 0, 0, 0, 0], bias: [0, 0, 0, 0, "
        "0, 0], drift_rate: [0, 0, 0, 0, 0, 0], drift_std: [0, 0, 0, 0, 0, 0]}}",
        "test",
    )
    result = run(scenario, "first", None, record=False, progress=False,
                 plots_on=False)  # fmt: skip
    tau = result.logs["tau"]
    plant = result.run.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, result.run.station.q0)
    g = -plant.CalcGravityGeneralizedForces(context)
    np.testing.assert_allclose(tau[:, 0], g, atol=1e-6)
    assert np.abs(np.diff(tau[:, :50], axis=1)).max() < 0.05
