"""SensorTare: zeroes the F/T reading in free air, as a cell does before it
lands.

.. pydrake_system::

    name: SensorTare
    input_ports:
    - wrench_raw
    output_ports:
    - wrench_tared
    - offset

A strain-gauge sensor's zero is off by tenths of a newton and moves with its
temperature; the tool's weight is compensated by the sensor's model
(``compensate_tool_weight``), not its offset. So before each landing, with
the tool in free air and no force asked of it, the cell averages the
reading over a window and subtracts that mean from then on:

    offset ← (1/K) Σ_{k in window} y_k,    wrench_tared = y − offset.

Until the first tare, the force loops get no reading to act on: the output
is zero before the first window and, inside it, the reading less the mean
of the window so far (so the output is continuous when the first offset is
taken). Acting on the untared reading instead, the moment loop (kp 200)
turned a 0.06 N m offset into 12 rad/s² of the tool in free air and the
pad hit the canopy at 0.2 s. Each later window [start, start + duration)
(a job that lifts off tares again in free air) replaces the offset at its
end, blended in linearly over ``blend_time`` (a step of the offset is a
step of the reading the force and moment loops act on: 0.5 N and 0.02 N m
at once kicked the shoulder by 16.5 N m). A later window whose mean force
differs from the current zero by more than ``max_change`` (N, the force's
norm) is not taken: the pad did not leave the surface (the whole-canopy
job's lift-off with the wrist at its limit stayed on at 1.4 N, and that
zero made the controller press 1.4 N too hard for the next 100 s); the old
zero stays (the ``offset`` output shows it). The windows are checked where they
are configured (``tare:`` in the scenario: the force reference must be zero
in them, ``diagrams/stages/sensor_tare.py``).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem


class SensorTare(LeafSystem):
    """See the module docstring.

    Args:
        windows: [(start, duration), ...] [s], in time order, not
            overlapping.
        period: the control period [s]: one sample per tick.
        blend_time: how long a new offset takes to replace the old [s].
        max_change: a later window is not taken where its mean force is
            farther than this from the current zero [N] (inf: always).
    """

    def __init__(self, windows, period: float, blend_time: float = 0.2,
                 max_change: float = float("inf")):  # fmt: skip
        super().__init__()
        self._windows = [(float(a), float(a) + float(d)) for a, d in windows]
        self._period = float(period)
        self._blend_ticks = max(1, int(round(blend_time / self._period)))
        self._max_change = float(max_change)
        self._raw_port = self.DeclareVectorInputPort("wrench_raw", 6)
        # [offset (6); running sum (6); samples in the window so far (1);
        #  the window's mean, the offset being blended to (6); ticks left (1);
        #  tared yet (1)]
        self._state_index = self.DeclareDiscreteState(21)
        self.DeclareVectorOutputPort(
            "wrench_tared", 6, self._calc_tared, {self.all_sources_ticket()}
        )
        self.DeclareVectorOutputPort("offset", 6, self._calc_offset, {self.xd_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=self._period, offset_sec=0.0, update=self._update
        )

    @property
    def windows(self) -> list[tuple[float, float]]:
        """The windows as (start, end) [s]."""
        return list(self._windows)

    def _in_window(self, t: float) -> bool:
        # Half a period of slack: tick times are sums of the period.
        eps = 0.5 * self._period
        return any(a - eps <= t < b - eps for a, b in self._windows)

    def _calc_offset(self, context, output) -> None:
        output.SetFromVector(context.get_discrete_state(self._state_index).value()[:6])

    def _calc_tared(self, context, output) -> None:
        x = context.get_discrete_state(self._state_index).value()
        if x[20] > 0:  # tared: the reading less its zero
            output.SetFromVector(self._raw_port.Eval(context) - x[:6])
        elif x[12] > 0:  # in the first window: less its mean so far
            output.SetFromVector(self._raw_port.Eval(context) - x[6:12] / x[12])
        else:  # before it: nothing to act on
            output.SetZero()

    def _update(self, context, discrete_state) -> None:
        x = context.get_discrete_state(self._state_index).value().copy()
        if self._in_window(context.get_time()):
            x[6:12] += self._raw_port.Eval(context)
            x[12] += 1.0
        elif x[12] > 0:  # the first tick after a window: its mean
            if x[20] > 0:  # a new zero: blended in, unless still in contact
                mean = x[6:12] / x[12]
                if np.linalg.norm(mean[:3] - x[:3]) <= self._max_change:
                    x[13:19] = mean
                    x[19] = self._blend_ticks
            else:  # the first: the output is already the reading less it
                x[:6] = x[6:12] / x[12]
                x[20] = 1.0
            x[6:13] = 0.0
        if x[19] > 0:  # blend the offset to the window's mean
            x[:6] += (x[13:19] - x[:6]) / x[19]
            x[19] -= 1.0
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(x)
