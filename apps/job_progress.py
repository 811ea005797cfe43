"""What a canopy run's progress line adds (``opspace run`` on a scenario
with a canopy): the share of the coverage job's path behind the pad (a
scenario with ``coverage:``), the share of the canopy polished so far and
the share of the settled contact time in the force band so far, from the station's
ports at every control tick (the monitor's glue over
``opspace.analysis.canopy.RunningCoverage``)."""

from __future__ import annotations

import numpy as np

from opspace.analysis.canopy import RunningCoverage


class CanopyProgress:
    """Counts, tick by tick, what the figures will say at the end
    (``canopy_coverage_fraction``, ``normal_force_in_band_fraction``): the
    same contact threshold, band and settle window (first contact +
    ``metrics.settle_time``)."""

    def __init__(self, run):
        scenario, station = run.scenario, run.station
        self._m = scenario.metrics
        self._coverage = RunningCoverage(station.canopy, pad_radius=0.045)
        plant = station.plant
        context = plant.CreateDefaultContext()
        tool = plant.GetFrameByName(scenario.task.operational_frame)
        sensor = plant.GetFrameByName(scenario.task.sensor_frame)
        self._R_TS = sensor.CalcPose(context, tool).rotation().matrix()
        self._wrench = run.diagram.GetSubsystemByName("station").GetOutputPort(
            "contact.wrench_true"
        )
        self._pose = run.diagram.GetSubsystemByName("station").GetOutputPort(
            "tool.pose"
        )
        self._F_d = run.diagram.GetSubsystemByName("controller_stack").GetOutputPort(
            "reference.F_desired"
        )
        self._period, self._next = scenario.task.period, 0.0
        self._first = None
        self._settled = self._in_band = 0
        # the coverage job the stack planned (None without one)
        self._job, self._t = run.stack.systems.get("coverage_job"), 0.0

    def observe(self, root_context) -> None:
        """Once per control tick: the contact, the pad's point, the force."""
        t = self._t = root_context.get_time()
        if t < self._next - 1e-9:
            return
        self._next = (round(t / self._period) + 1) * self._period
        station = self._wrench.get_system().GetMyContextFromRoot(root_context)
        f_S = self._wrench.Eval(station)[:3]
        if np.linalg.norm(f_S) <= self._m.contact_threshold:
            in_contact = False
        else:
            in_contact = True
            if self._first is None:
                self._first = t
            self._coverage.add(self._pose.Eval(station).translation())
        if self._first is not None and t >= self._first + self._m.settle_time:
            stack = self._F_d.get_system().GetMyContextFromRoot(root_context)
            f_n = -(self._R_TS @ f_S)[2]  # on the environment, along the tool z
            error = abs(f_n - self._F_d.Eval(stack)[2])
            if in_contact:
                self._settled += 1
                self._in_band += error <= self._m.force_band

    def text(self) -> str:
        """', path 40 %, coverage 12.3 %, in band 99.9 %' (the path with a
        coverage job; the band's share once settled)."""
        text = ""
        if self._job is not None:
            text += f", path {100 * self._job.path_done(self._t):.0f} %"
        text += f", coverage {100 * self._coverage.fraction:.1f} %"
        if self._settled:
            share = 100 * self._in_band / self._settled
            text += f", force in ±{self._m.force_band:g} N {share:.1f} %"
        return text
