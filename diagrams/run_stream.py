"""A run's figures in streaming form: every control tick's, while the logs
kept for the plots are decimated (``log_period``).

The runner's decimator (``runner._Decimator``) drains the loggers every
simulated second; before it keeps every N-th sample it hands the full-rate
samples to :class:`StreamingFigures`, which pairs them as a whole run's
logs are paired (a state-derived log's sample k + 1 with a reference log's
sample k, :mod:`opspace.diagrams.run_data`), derives each span's
per-sample columns with the batch code (``run_metrics.derive``, the stages'
``columns``) and keeps only those: a few numbers a sample instead of the
logs and every series derived from them, and the canopy's coverage grid.
Every simulated minute (:data:`BLOCK` spans) it folds the columns' final
samples into running accumulators (:class:`~opspace.diagrams.run_fold.
FoldedFigures`, each stage's ``Stage.fold``), so that what the figures keep
does not grow with the run; at the end it folds the rest and reduces the
accumulators: the figures the batch reduction gives of the whole run's
full-rate logs (tests/diagrams/test_run_stream.py and test_run_fold.py hold
the two to 1e-12). A stage whose figures need the whole run at once
(``Stage.streams`` false) keeps the figures batch, from the decimated logs.
"""

from __future__ import annotations

import numpy as np

from opspace.diagrams.run_data import RunData
from opspace.diagrams.run_fold import FoldedFigures
from opspace.diagrams.run_metrics import coverage_grid, derive, finish
from opspace.diagrams.stages import active_stages
from opspace.systems.controller_diagnostics import Diagnostics


def streams(scenario) -> bool:
    """Whether every active stage's figures come in streaming form."""
    return all(stage.streams for stage in active_stages(scenario))


class StreamingFigures:
    """The figures of a run fed its loggers' full-rate samples span by span
    (:meth:`feed`), reduced at the end (:meth:`figures`).

    Args:
        scenario: the scenario that runs.
        station: its station.
        reference_logs: the names of the logs that are functions of time
            (``runner.reference_logs``): the others are state-derived.
    """

    def __init__(self, scenario, station, reference_logs):
        self._scenario, self._station = scenario, station
        self._stages = active_stages(scenario)
        self._reference = set(reference_logs)
        self._pending: dict = {}  # log name -> (data, times) not yet paired
        self._dropped = False  # the state-derived logs' sample 0 (no pair)
        self._columns: list[dict] = []
        self._stage_columns = {stage.name: [] for stage in self._stages}
        self._grid = coverage_grid(station)
        self._fold = FoldedFigures(scenario, station)
        self._count = 0  # the samples paired so far
        self._spans = 0
        self._before = None  # the last paired sample (t, x)
        self._t0 = None
        self._ticks = self._saturated = self._safe = 0

    def feed(self, chunks: dict) -> None:
        """The loggers' samples since the last feed: {name: (data, times)},
        every logger's."""
        diagnostics = chunks.get("diagnostics")
        if diagnostics is not None and diagnostics[1].size:
            d = Diagnostics(diagnostics[0])
            self._ticks += diagnostics[1].size
            self._saturated += int(np.count_nonzero(d.saturated > 0))
            self._safe += int(np.count_nonzero(d.safe_mode > 0))
        for name, (data, times) in chunks.items():
            if name in self._pending:
                old, old_t = self._pending[name]
                data, times = np.hstack([old, data]), np.concatenate([old_t, times])
            self._pending[name] = (data, times)
        if not self._dropped:
            if any(t.size == 0 for _, t in self._pending.values()):
                return
            for name, (data, times) in self._pending.items():
                if name not in self._reference:
                    self._pending[name] = (data[:, 1:], times[1:])
            self._dropped = True
        n = min(times.size for _, times in self._pending.values())
        if n == 0:
            return
        span = {name: data[:, :n] for name, (data, _) in self._pending.items()}
        t = self._pending["X_desired"][1][:n]
        self._pending = {name: (data[:, n:].copy(), times[n:].copy())
                         for name, (data, times) in self._pending.items()}  # fmt: skip
        self._add(span, t)

    def _add(self, logs: dict, t) -> None:
        if self._t0 is None:
            self._t0 = float(t[0])
        run = RunData(self._scenario, self._station, logs, 0, t, logs["state"],
                      pose={}, before=self._before, t0=self._t0)  # fmt: skip
        _, columns, points = derive(run, start=self._count)
        self._columns.append(columns)
        if self._grid is not None:
            self._grid.add(points)
        for stage in self._stages:
            self._stage_columns[stage.name].append(stage.columns(run))
        self._spans += 1
        if self._spans % BLOCK == 0:  # the final samples folded
            self._fold_columns(final=False)
        self._before = {"t": float(t[-1]), "x": run.x[:, -1].copy()}
        self._count += t.size

    @property
    def samples(self) -> int:
        """The samples paired so far."""
        return self._count

    def figures(self, torque: dict, wall: float, partial: bool, stopped) -> dict:
        """The run's figures (metrics.json): ``torque`` the per-tick torque
        figures (``runner._Decimator``'s), ``wall`` the simulation's wall
        seconds, ``partial`` and ``stopped`` how it ended."""
        self._fold_columns(final=True)
        t_end = np.array([self._fold.t_end])
        summary = RunData(self._scenario, self._station, {}, 0, t_end,
                          np.empty((0, 1)), pose={}, t0=self._t0)  # fmt: skip
        ticks = max(self._ticks, 1)
        metrics = self._fold.figures(
            self._grid, torque, (self._saturated / ticks, self._safe / ticks),
            lambda: [stage.figures(self._stage_columns[stage.name][0], summary)
                     for stage in self._stages],
            self._columns[0],
        )  # fmt: skip
        return finish(metrics, t_end[0], wall, partial, stopped)

    def _fold_columns(self, final: bool) -> None:
        """The spans so far joined and folded (:class:`FoldedFigures`): the
        samples not yet final kept; each stage's columns folded
        (``Stage.fold``)."""
        self._columns = [self._fold.fold(_joined(self._columns), final=final)]
        for stage in self._stages:
            spans = self._stage_columns[stage.name]
            self._stage_columns[stage.name] = [stage.fold(_joined(spans))]


#: Spans folded at a time (a minute of simulated time): the columns a
#: fold leaves and the spans since are all a run's figures keep.
BLOCK = 60


def _joined(spans: list[dict]) -> dict:
    """The spans' columns end to end (along their last axis), each column's
    spans let go as it is joined (the peak: the columns once, not twice)."""
    if not spans:
        return {}
    out = {}
    for key in list(spans[0]):
        out[key] = np.concatenate([span.pop(key) for span in spans], axis=-1)
    return out


__all__ = ["StreamingFigures", "streams"]
