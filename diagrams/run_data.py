"""A run's logs, aligned, with what the figures of every stage share: the
argument of :meth:`opspace.diagrams.stage.Stage.metrics` and ``plots``.

Alignment (see ``run_metrics.compute_metrics``): the loggers publish at t_k
before the discrete updates at t_k, so a state-derived log's sample k + 1
(the plant's, the controller's, the sensor's, a stage's state output) goes
with a reference log's sample k; decimated logs come paired already.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from opspace.analysis import metrics as mx
from opspace.analysis import task_space as ts


@dataclass
class RunData:
    """What the figures of a run are computed from.

    Attributes:
        scenario: the scenario that ran.
        station: its station (the plant's kinematics, the surfaces).
        logs: the loggers' arrays as collected (``NAME``, ``NAME_t``).
        shift: 1 when state-derived logs lead the reference logs by one
            sample (full-rate logs), 0 when decimated logs are paired.
        t: the aligned sample times.
        x: the plant's [q; v], aligned.
        pose: :func:`opspace.analysis.metrics.tool_pose_errors`' dictionary.
        series: the derived series the plots draw, filled by the figures.
        before: for a span of a run (the figures in streaming form), the
            span before's last sample (``t``, ``x``), or None.
        t0: the run's first sample time (a span's ``t[0]`` is not it).
    """

    scenario: Any
    station: Any
    logs: dict
    shift: int
    t: np.ndarray
    x: np.ndarray
    pose: dict
    series: dict = field(default_factory=dict)
    before: dict | None = None
    t0: float | None = None
    _memo: dict = field(default_factory=dict)

    @property
    def plant(self):
        return self.station.plant

    @property
    def nq(self) -> int:
        return self.station.plant.num_positions()

    def state_log(self, name: str) -> np.ndarray:
        """A state-derived log (a system's state output), aligned."""
        return self.logs[name][:, self.shift :]

    def reference_log(self, name: str) -> np.ndarray:
        """A reference log (a function of time), aligned."""
        return self.logs[name][:, : self.t.size]

    def once(self, key: str) -> bool:
        """False the first time ``key`` is asked, True after (a figure or a
        picture two stages share is made once)."""
        done = key in self._memo
        self._memo[key] = True
        return done

    def cached(self, key: str, make):
        """``make()`` the first time ``key`` is asked, the same object after
        (what a stage's figures and its pictures both need)."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]

    def task_det_figures(self) -> dict:
        """``det_J_min_abs`` (the task's rows of the tool's J, square tasks
        only) and the errors after each exit of a singular region
        (``exit_error_jump_m``, ...), computed once per run; the series
        ``det_J`` into :attr:`series`."""
        if "task_det" not in self._memo:
            frame = self.plant.GetFrameByName(self.scenario.task.operational_frame)
            figures = {}
            figures["det_J_min_abs"], self.series["det_J"] = det_J_task(
                self.plant, frame, self.x[: self.nq],
                self.scenario.controller.task_rows,
            )  # fmt: skip
            figures.update(
                mx.after_exit_errors(
                    self.t, self.series["det_J"], self.pose["e_p_T"],
                    self.pose["e_o_T"],
                )
            )  # fmt: skip
            self._memo["task_det"] = figures
        return dict(self._memo["task_det"])


def det_J_task(plant, tool, q, task_rows, every: int = 10):
    """det of the task's rows of the tool's J (square: as many rows as
    joints), every ``every`` samples; (min |det|, the series), or (None,
    NaNs) when the task is not square."""
    rows = np.flatnonzero(task_rows)
    dets = np.full(q.shape[1], np.nan)
    if rows.size != plant.num_velocities():
        return None, dets
    context = plant.CreateDefaultContext()
    for k in range(0, q.shape[1], every):
        plant.SetPositions(context, q[:, k])
        dets[k] = np.linalg.det(ts.jacobian(plant, context, tool)[rows])
    valid = dets[np.isfinite(dets)]
    return (float(np.abs(valid).min()) if valid.size else None), dets


def det_J_arm(plant, tool, q, arm_joints, every: int = 10, start: int = 0):
    """det of the 6 × 6 Jacobian of the arm alone (its columns of the tool's
    J: Fig. 8.8), every ``every`` samples of the run (``q`` a span of it
    from its ``start``-th sample); (min |det|, the series)."""
    context = plant.CreateDefaultContext()
    columns = [plant.GetJointByName(j).velocity_start() for j in arm_joints]
    dets = np.full(q.shape[1], np.nan)
    for k in range(-start % every, q.shape[1], every):
        plant.SetPositions(context, q[:, k])
        dets[k] = np.linalg.det(ts.jacobian(plant, context, tool)[:, columns])
    valid = dets[np.isfinite(dets)]
    return (float(np.abs(valid).min()) if valid.size else None), dets


__all__ = ["RunData", "det_J_arm", "det_J_task"]
