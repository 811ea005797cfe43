"""Injected faults (reliability tests): time windows and a reference that
reads NaN inside them.

A window [start, start + duration) is closed at its start and open at its
end, so that back-to-back windows do not overlap.
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from opspace.analysis.trajectories import TaskSample

__all__ = ["NanReference", "in_window"]


def in_window(t: float, windows) -> int:
    """The index of the first window (objects with ``start``, ``duration``)
    that holds t, or -1."""
    for i, w in enumerate(windows):
        if w.start <= t < w.start + w.duration:
            return i
    return -1


class NanReference:
    """A task reference whose position, velocity and acceleration read NaN
    inside ``windows`` (a fault upstream of the controller); everything else,
    e.g. ``end_time``, is the wrapped reference's."""

    def __init__(self, trajectory, windows):
        self._trajectory = trajectory
        self._windows = list(windows)

    def __getattr__(self, name):
        return getattr(self._trajectory, name)

    def evaluate(self, t: float) -> TaskSample:
        sample = self._trajectory.evaluate(t)
        if in_window(t, self._windows) < 0:
            return sample
        nan = np.full(6, np.nan)
        X = RigidTransform(sample.X_WT.rotation(), np.full(3, np.nan))
        return TaskSample(X, nan, nan)
