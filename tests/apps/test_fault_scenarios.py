"""Faults as a user injects them (docs/reliability.md): each run goes on to
its end with no NaN and torques within their limits, and the controller
does what the fault calls for."""

import numpy as np
import pytest

from opspace.apps.run import run
from opspace.diagrams.scenario import apply_overrides, load_scenario


def _run(name, overrides=""):
    scenario = load_scenario(name)
    if overrides:
        scenario = apply_overrides(scenario, overrides, "test")
    result = run(scenario, name, None, record=False, progress=False, plots_on=False)
    m = result.metrics
    assert m["stopped"] is None and m["partial"] is False
    assert m["non_finite_state"] is False
    limits = result.run.stack.controller.effort_limits
    tau = result.logs["tau"]
    assert np.isfinite(tau).all()
    if result.logs["tau"].shape[0] == limits.size:
        assert (np.abs(tau) <= limits[:, None] + 1e-9).all()
    else:  # a velocity-controlled base: the arm's torques
        assert (np.abs(tau) <= limits[3:, None] + 1e-9).all()
    return result


def _force_at(result, t0, t1):
    s = result.series
    mask = (s["t"] >= t0) & (s["t"] < t1)
    return s["f_true_T"][2][mask]


@pytest.mark.slow
def test_sensor_dropout_and_spike():
    result = _run("fault_sensor")
    m = result.metrics
    # the 50 ms NaN dropout, and only it, in safe mode
    assert m["safe_mode_fraction"] == pytest.approx(0.05 / 5.5, abs=0.002)
    f_end = _force_at(result, 5.0, 5.5)
    assert np.abs(f_end - 15.0).max() < 1.0  # back on its force
    assert _force_at(result, 3.5, 3.99).min() > 13.0  # the stale sample: no harm


@pytest.mark.slow
def test_base_link_loss_stops_the_base_and_the_force_holds():
    result = _run("fault_base_link")
    t = result.logs["base_command_t"]
    command = result.logs["base_command"]
    stopped = (t > 2.06) & (t < 2.1)
    assert np.abs(command[:, stopped]).max() == 0.0  # the watchdog
    moving = (t > 1.5) & (t < 2.0)
    assert np.abs(command[:2, moving]).max() > 1e-3  # the ellipse before it
    assert np.abs(command[:2, t > 2.2]).max() > 1e-3  # and after it
    assert np.abs(_force_at(result, 1.0, 5.0) - 15.0).max() < 4.0


def test_the_pad_off_the_edge_finds_the_surface_again():
    result = _run("fault_off_edge")
    m = result.metrics
    assert m["saturated_fraction"] == 0.0
    off = _force_at(result, 3.2, 4.4)
    assert off.max() < 0.5  # really off the plate
    # back on the plate: no plunge (the integral did not wind up; the hold
    # kept the pad near the surface's height) and the force regained
    assert _force_at(result, 4.4, 5.5).max() < 60.0
    assert np.abs(_force_at(result, 6.0, 7.0) - 15.0).max() < 1.0


def test_a_reference_that_reads_nan():
    result = _run(
        "free_motion", "faults: {reference_nan: [{start: 1.5, duration: 0.02}]}"
    )
    m = result.metrics
    assert m["safe_mode_fraction"] == pytest.approx(0.02 / 4.0, abs=0.001)
    assert m["position_error_max_m"] < 5e-3  # it caught up after the 20 ms


def test_torque_saturation():
    # free_motion's path in 0.6 s instead of 3 s, on a robot with half the
    # torque: it saturates (the plain run's largest torque is 106 N m)
    result = _run(
        "free_motion",
        "{controller: {effort_limit_scale: 0.5}, trajectory: {duration: 0.6}}",
    )
    m = result.metrics
    assert m["saturated_fraction"] > 0.02
    assert m["joint_speed_max_rad_s"] < 5.0
    e = np.linalg.norm(result.series["e_p_W"][:, -100:], axis=0)
    assert e.max() < 2e-3  # it gets there in the end


def test_a_start_at_the_wrist_lock_under_the_plain_osf():
    result = _run("free_motion", "{initial: {pose: qA}, trajectory: !Hold {}}")
    assert result.metrics["position_error_max_m"] < 1e-3


def test_questionable_runs_warn_on_stderr_and_in_the_metrics(tmp_path, capsys):
    from opspace.apps import cli

    far = "{duration: 1.0, trajectory: {displacement: [1.5, 0, 0], duration: 0.5}}"
    out = tmp_path / "far"
    assert cli.main(["run", "free_motion", "--no-replay", "--out", str(out),
                     "--scenario_text", far]) == 0  # fmt: skip
    err = capsys.readouterr().err
    assert "warning: the reference leaves the robot's reach" in err
    assert "warning: the torques saturated" in err
    import json

    metrics = json.loads((out / "metrics.json").read_text())
    assert len(metrics["warnings"]) == 3
    # the joints' speeds over their limits, from the log and the URDF's
    # limits read here (5 rad/s each): the figure and the joint the warning
    # names
    import xml.etree.ElementTree as ET

    from opspace.models import model_path

    joints = ET.parse(model_path("puma560.urdf")).getroot().iter("joint")
    limits = {j.get("name"): float(j.find("limit").get("velocity"))
              for j in joints if j.get("type") == "revolute"}  # fmt: skip
    v = np.load(out / "log.npz")["state"][6:, 1:]  # (aligned: run_metrics.align)
    ratio = np.abs(v) / np.array(list(limits.values()))[:, None]
    worst = np.unravel_index(np.argmax(ratio), ratio.shape)[0]
    assert ratio.max() > 1.0
    assert metrics["joint_speed_limit_ratio_max"] == pytest.approx(ratio.max())
    assert metrics["joint_speed_over_limit_fraction"] == pytest.approx(
        np.mean((ratio > 1.0).any(axis=0))
    )
    name = list(limits)[worst]
    assert f"warning: {name} reached {ratio.max():.2f}× its velocity limit" in err
    fine = _run("free_motion", "duration: 1.0").metrics
    assert fine["warnings"] == []
    assert 0 < fine["joint_speed_limit_ratio_max"] < 1


def test_long_run_statistics_compare_the_first_and_the_last_minute():
    from opspace.apps.bench import long_run_statistics

    t = np.arange(0.0, 200.0, 0.01)
    F_d = np.full(t.size, 10.0)
    noise = 0.1 * np.sin(37.0 * t)
    f = F_d + noise * np.where(t > 140.0, 2.0, 1.0)  # twice the error at the end

    def wrench(z):
        return np.vstack([np.zeros((2, t.size)), z, np.zeros((3, t.size))])

    log = {
        "derived_t": t,
        "derived_f_true_T": wrench(f),
        "derived_F_desired_T": wrench(F_d),
        "state": np.zeros((2, t.size)),
    }
    stats = long_run_statistics(log, {"first_contact_s": 0.5})
    assert stats["mean_ratio_last_over_first"] == pytest.approx(2.0, rel=0.02)
    assert stats["first_minute"]["samples"] == 6000
    assert stats["any_nan"] is False
    log["state"][0, 5] = np.nan
    assert long_run_statistics(log, {"first_contact_s": 0.5})["any_nan"] is True
