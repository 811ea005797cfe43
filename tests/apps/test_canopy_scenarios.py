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
        ("canopy_polishing", ""),
        ("canopy_polishing_fixed_base", ""),
        # a second canopy shape, the controller unchanged
        ("canopy_polishing", SECOND_SHAPE),
    ],
)  # fmt: skip
def test_short_polishing_holds_the_force_in_its_band(name, overrides):
    scenario = apply_overrides(load_scenario(name), "duration: 5.0", "test")
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    metrics = run(scenario, name, None, record=False, progress=False,
                  plots_on=False).metrics  # fmt: skip
    assert metrics["stopped"] is None
    assert metrics["first_contact_s"] < 1.0  # the soft landing at 2 N
    assert metrics["contact_lost"] is False
    assert metrics["normal_force_in_band_fraction"] >= 0.95
    assert metrics["tool_normal_angle_settled_max_deg"] < 5.0
    assert metrics["tangential_error_max_m"] < 0.01
    assert 0.0 < metrics["canopy_coverage_fraction"] < 0.2


def test_wrist_crossing_holds_the_canopy_with_the_handler_and_not_without():
    """Fig. 8.8 (canopy_wrist_crossing, its first 11 s: two straight-wrist
    crossings): with the handler on the 9-joint robot det J of the arm
    changes sign twice with bounded joint speeds and the force in its band;
    the plain law on the same path loses the canopy."""
    results = {}
    for label, text in (("handler", ""), ("plain", ", singularity_handler: null")):
        scenario = apply_overrides(
            load_scenario("canopy_wrist_crossing"), f"{{duration: 11.0{text}}}", "test"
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
    plain = results["plain"].metrics
    assert plain["contact_lost"] is True or plain["joint_speed_max_rad_s"] > 10.0
