"""SensorTare and the tare stage: a known offset is removed, the new zero is
blended in, a window that is not in free air is refused, a sensor with an
offset and no tare is warned about."""

import numpy as np
import pytest

from opspace.analysis.validation import ConfigError
from opspace.diagrams.scenario import apply_overrides, load_scenario
from opspace.diagrams.stages.sensor_tare import tare_warning
from opspace.systems.sensor_tare import SensorTare

PERIOD = 0.002


def _drive(tare, readings, t0=0.0):
    """Steps ``tare`` through one reading per tick from t0; returns the
    tared outputs and the offsets it held at each tick (before its update)."""
    context = tare.CreateDefaultContext()
    port = tare.GetInputPort("wrench_raw")
    tared, offsets = [], []
    for k, y in enumerate(readings):
        context.SetTime(t0 + k * PERIOD)
        port.FixValue(context, y)
        tared.append(tare.GetOutputPort("wrench_tared").Eval(context).copy())
        offsets.append(tare.GetOutputPort("offset").Eval(context).copy())
        context.SetDiscreteState(tare.EvalUniquePeriodicDiscreteUpdate(context))
    return np.array(tared), np.array(offsets)


def test_a_known_offset_is_removed_after_the_window():
    rng = np.random.default_rng(3)
    offset = np.array([0.3, -0.4, 0.5, 0.015, -0.02, 0.01])
    noise = rng.normal(size=(600, 6)) * [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
    readings = offset + noise
    tare = SensorTare([(0.1, 0.5)], PERIOD, blend_time=0.2)
    tared, offsets = _drive(tare, readings)
    t = np.arange(len(readings)) * PERIOD
    window = (t >= 0.1 - 1e-9) & (t < 0.6 - 1e-9)
    assert window.sum() == 250
    mean = readings[window].mean(axis=0)
    # before the first window the force loops read nothing
    np.testing.assert_array_equal(tared[t < 0.1 - 1e-9], 0.0)
    # inside it, the reading less the mean of the window so far
    k = np.flatnonzero(window)
    for j in (5, 100, 249):
        expected = readings[k[j]] - readings[k[:j]].mean(axis=0)
        np.testing.assert_allclose(tared[k[j]], expected, atol=1e-12)
    # after it, the offset is the window's mean, exactly, at once (no blend:
    # the output was already the reading less the running mean)
    after = t > 0.6 + 1e-9
    np.testing.assert_allclose(offsets[after], np.tile(mean, (after.sum(), 1)),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(tared[after], readings[after] - mean, atol=1e-12)
    # and that mean is the offset to the noise's standard error (250 samples)
    se = np.array([0.1, 0.1, 0.1, 0.005, 0.005, 0.005]) / np.sqrt(250)
    assert np.all(np.abs(mean - offset) < 4 * se)


def test_a_later_window_blends_its_zero_in():
    """A second window (after a lift-off) replaces the zero linearly over
    the blend time: equal steps, none a jump of the reading."""
    readings = np.vstack([np.full((300, 6), 1.0), np.full((400, 6), 3.0)])
    tare = SensorTare([(0.0, 0.2), (0.7, 0.3)], PERIOD, blend_time=0.2)
    tared, offsets = _drive(tare, readings)
    np.testing.assert_allclose(offsets[150], 1.0)  # after the first window
    steps = np.diff(offsets, axis=0)
    blending = steps[np.any(np.abs(steps) > 1e-15, axis=1)]
    assert len(blending) == 1 + 100  # the first zero at once, then 100 ticks
    np.testing.assert_allclose(blending[1:], 2.0 / 100, atol=1e-12)
    np.testing.assert_allclose(offsets[-1], 3.0)
    np.testing.assert_allclose(tared[-1], 0.0, atol=1e-12)


def test_a_second_window_replaces_the_zero():
    readings = np.vstack([np.full((300, 6), 1.0), np.full((300, 6), 3.0)])
    tare = SensorTare([(0.0, 0.2), (0.7, 0.3)], PERIOD, blend_time=PERIOD)
    tared, offsets = _drive(tare, readings)
    np.testing.assert_allclose(offsets[150], 1.0)  # after the first window
    np.testing.assert_allclose(offsets[-1], 3.0)  # after the second
    np.testing.assert_allclose(tared[-1], 0.0, atol=1e-12)


def test_a_later_window_still_in_contact_is_not_taken():
    """A later window whose mean force is farther than max_change from the
    zero (the pad did not leave the surface) keeps the old zero; one within
    it (the drift) is taken; the first window is always taken."""
    zero, drift, contact = 0.5, 0.3, 1.4
    readings = np.vstack([np.full((300, 6), zero), np.full((300, 6), zero + contact),
                          np.full((300, 6), zero + drift)])  # fmt: skip
    windows = [(0.0, 0.2), (0.7, 0.3), (1.3, 0.3)]
    tare = SensorTare(windows, PERIOD, blend_time=PERIOD, max_change=1.0)
    _, offsets = _drive(tare, readings)
    np.testing.assert_allclose(offsets[590], zero)  # the contact's not taken
    np.testing.assert_allclose(offsets[-1], zero + drift)  # the drift's taken
    # without the guard the contact would have been the zero
    _, unguarded = _drive(SensorTare(windows, PERIOD, blend_time=PERIOD), readings)
    np.testing.assert_allclose(unguarded[590], zero + contact)


def _scenario(text):
    return apply_overrides(load_scenario("canopy_polishing_fixed_base"), text, "test")


def test_a_window_with_a_force_asked_is_refused():
    with pytest.raises(ConfigError, match=r"tare.windows\[0\].*not in free air"):
        _scenario("tare: {windows: [{start: 0.1, duration: 1.0}]}")
    # nor before the first window: the force loops read nothing until then
    with pytest.raises(ConfigError, match=r"at t = 0.000 s"):
        _scenario("force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 1, 0, 0, 0]}]}")


def test_overlapping_or_late_windows_are_refused():
    with pytest.raises(ConfigError, match=r"tare.windows\[1\] starts"):
        _scenario("tare: {windows: [{start: 0.0, duration: 0.3}, "
                  "{start: 0.2, duration: 0.1}]}")  # fmt: skip
    with pytest.raises(ConfigError, match=r"tare.windows\[0\] ends at 0.6 s"):
        _scenario("{duration: 0.5}")


def test_an_offset_without_a_tare_is_warned_about():
    assert tare_warning(load_scenario("canopy_polishing_fixed_base")) is None
    untared = _scenario("tare: null")
    assert "not tared" in tare_warning(untared)
    assert tare_warning(_scenario(
        "{tare: null, sensor: {bias: [0, 0, 0, 0, 0, 0], "
        "drift_rate: [0, 0, 0, 0, 0, 0], drift_std: [0, 0, 0, 0, 0, 0]}}"
    )) is None  # fmt: skip
