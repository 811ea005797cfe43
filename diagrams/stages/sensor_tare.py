"""The sensor tare stage (``tare:``): the F/T reading zeroed in free air
before each landing (``opspace.systems.sensor_tare.SensorTare``, between the
station's reading and the controller).

A window must be one where the tool is in free air and asked for nothing:
the force reference is zero on every axis throughout it, and from the
run's start to the first window's end, when the controller reads no
wrench yet (checked at load, one sample per control tick), so that the
mean it takes is the sensor's offset and not a contact. A scenario whose
sensor has an offset (``bias``, ``drift_rate``, ``drift_std``) and no tare
lands on a reading that is off by that much: the run warns
(``tare_warning``).
"""

from dataclasses import dataclass, field

import numpy as np

from opspace.analysis.validation import ConfigError
from opspace.diagrams.stage import Section, Stage
from opspace.diagrams.stages.faults import FaultWindow
from opspace.systems.force_reference import ForceReference
from opspace.systems.sensor_tare import SensorTare


@dataclass
class TareConfig:
    """Windows in which the F/T reading is averaged and, at each window's
    end, taken as its zero (``start``, ``duration`` [s]; in time order)."""

    windows: list[FaultWindow] = field(
        default_factory=lambda: [FaultWindow(start=0.1, duration=0.4)]
    )

    def validate(self, prefix: str) -> None:
        if not self.windows:
            raise ConfigError(f"{prefix}.windows needs at least one window")
        for i, window in enumerate(self.windows):
            window.validate(f"{prefix}.windows[{i}]")
            if i:
                before = self.windows[i - 1]
                end = before.start + before.duration
                if window.start < end - 1e-9:
                    raise ConfigError(
                        f"{prefix}.windows[{i}] starts at {window.start:g} s, "
                        f"before windows[{i - 1}] ends ({end:g} s)"
                    )


def _force_axes(scenario) -> bool:
    return 0 in scenario.controller.motion_axes


def tare_warning(scenario) -> str | None:
    """The warning of a sensor with an offset and no tare, or None (no
    offset, or no force axis to act on it)."""
    if scenario.tare is not None or scenario.sensor.offset_free:
        return None
    if not _force_axes(scenario):
        return None
    text = (
        "the F/T sensor has an offset (sensor.bias, drift_rate or drift_std) "
        "and the reading is not tared: the force loops act on the offset too"
    )
    F0 = scenario.force.schedule(scenario.duration)[0][1]
    if any(F0):
        return text + (
            "; to tare, start the force reference at zero and add tare: "
            "{windows: [{start, duration}]} while it is"
        )
    return text + "; add tare: {windows: [{start, duration}]} in free air"


class SensorTareStage(Stage):
    name = "tare"
    # The F/T reading zeroed in free air (windows), before each landing;
    # absent: the reading as the sensor gives it.
    sections = (Section("tare", TareConfig | None),)
    logs = (("tare_state", "tare.offset"),)

    def validate(self, scenario, model) -> None:
        del model
        if not _force_axes(scenario):
            raise ConfigError(
                "tare: the controller has no force axes (controller.motion_axes "
                "all 1): nothing acts on the reading it would zero"
            )
        schedule = scenario.force.schedule(scenario.duration)
        force = ForceReference(schedule, scenario.force.ramp_time)
        period = scenario.task.period
        for i, window in enumerate(scenario.tare.windows):
            end = window.start + window.duration
            if window.duration < period * (1 - 1e-9):
                raise ConfigError(
                    f"tare.windows[{i}].duration must be ≥ {period:g} s (task."
                    f"period: a window averages the control ticks in it), got "
                    f"{window.duration:g}"
                )
            if i:
                before = scenario.tare.windows[i - 1]
                if window.start < before.start + before.duration + period * (1 - 1e-9):
                    raise ConfigError(
                        f"tare.windows[{i}] must start at least one control period "
                        f"({period:g} s) after windows[{i - 1}] ends (its zero is "
                        f"taken at the first tick after it), got {window.start:g} s"
                    )
            if end > scenario.duration:
                raise ConfigError(
                    f"tare.windows[{i}] ends at {end:g} s, after the run "
                    f"({scenario.duration:g} s)"
                )
            # before the first tare the force loops read nothing: no force
            # may be asked from the start either
            start = 0.0 if i == 0 else window.start
            # the ticks k T the window averages: [start - T/2, end - T/2)
            first = int(np.ceil((start - 0.5 * period) / period - 1e-9))
            ticks = np.arange(max(first, 0), int(np.ceil(end / period - 0.5 - 1e-9)))
            for t in ticks * period:
                F = force.value_at(float(t))
                if np.any(F != 0):
                    when = "before or in" if i == 0 else "in"
                    raise ConfigError(
                        f"tare.windows[{i}] ({window.start:g}–{end:g} s) is not "
                        f"in free air: the force reference asks {np.round(F, 3)} "
                        f"at t = {t:.3f} s, {when} the window (the force loops "
                        f"read nothing until the first tare); tare while "
                        f"F_desired is zero"
                    )

    def before_controller(self, stack) -> None:
        windows = [(w.start, w.duration) for w in stack.scenario.tare.windows]
        windows = sorted(windows + list(stack.tare_windows))  # a stage's re-tares
        # a later window still under load (the pad did not leave the
        # surface: more than 1 N off the current zero) is not taken
        tare = stack.add("sensor_tare", SensorTare(windows, stack.task.period,
                                                   max_change=1.0))  # fmt: skip
        stack.controller_inputs.append(
            (tare.GetOutputPort("wrench_tared"), "wrench_measured")
        )
        stack.wrench_input = tare.GetInputPort("wrench_raw")
        stack.outputs.append((tare.GetOutputPort("offset"), "tare.offset"))


STAGE = SensorTareStage()
