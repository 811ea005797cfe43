"""The diagram of a run, and running it.

``build_run(scenario, meshcat=None)`` connects the station
(``station.py``) and the controller stack (``controller_stack.py``) by their
exported ports, adds the loggers (Drake's ``LogVectorOutput``, sampled at
the control rate) and, given a Meshcat, a ``MeshcatVisualizer`` on the
station's query object: one diagram, whose picture (``GetGraphvizString``)
shows the whole system (docs/architecture.md).

``simulate(run, duration, progress)`` advances it with one ``Simulator``
monitor reporting the simulated time; a Ctrl-C or a run that Drake stops
(NaN in an input port, a failed contact solve) keeps what ran.
``collect_logs`` reads the loggers back.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput

from opspace.analysis.metrics import Largest, per_tick_jumps
from opspace.diagrams.controller_stack import ControllerStack, make_controller_stack
from opspace.diagrams.run_stream import StreamingFigures, streams
from opspace.diagrams.scenario import Scenario
from opspace.diagrams.stages import active_stages
from opspace.diagrams.station import Station, make_station
from opspace.systems.pose_to_vector import PoseToVector

#: What each logger records: (log name, subsystem, exported port); each
#: active stage adds its own (``Stage.logs``, ports of the stack).
LOGGED_PORTS = (
    ("state", "station", "robot.state"),
    # the torques that reach the plant: the arm's with a velocity-controlled
    # base (the first of these the stack has is logged)
    ("tau", "controller_stack", "arm.actuation"),
    ("tau", "controller_stack", "robot.actuation"),
    ("tau", "station", "robot.net_actuation"),  # velocity servo on every joint
    ("diagnostics", "controller_stack", "controller.diagnostics"),
    ("wrench_measured", "station", "ft_sensor.wrench_logged"),
    ("F_desired", "controller_stack", "reference.F_desired"),
    ("V_desired", "controller_stack", "reference.V_WT_desired"),
    ("wrench_true", "station", "contact.wrench_true"),
)


def logged_ports(scenario) -> list[tuple[str, str, str]]:
    """:data:`LOGGED_PORTS` and the active stages' logs."""
    ports = list(LOGGED_PORTS)
    for stage in active_stages(scenario):
        ports += [(name, "controller_stack", port) for name, port in stage.logs]
    return ports


@dataclass
class RunDiagram:
    """The diagram of a run and its parts."""

    diagram: object
    station: Station
    stack: ControllerStack
    loggers: dict  # log name -> VectorLogSink
    visualizer: object | None
    meshcat: Meshcat | None
    scenario: Scenario
    decimation: int = 1  # keep every N-th control tick's samples (log_period)

    @property
    def plant(self):
        return self.station.plant


@dataclass
class Outcome:
    """How a simulation ended."""

    simulator: Simulator  # its context holds the logs
    wall_s: float
    partial: bool  # interrupted or stopped early
    stopped: str | None  # when and why Drake stopped the run, or None
    decimator: object | None = None  # the logs kept, with a log_period


def build_run(scenario: Scenario, meshcat=None) -> RunDiagram:
    """Station + controller stack + loggers (+ Meshcat) of ``scenario``;
    ``meshcat``: a Meshcat, or a function that makes one, called once the
    station and the stack are built (so that an error in them starts no
    server).

    Raises:
        ConfigError: a handler factor that the robot does not have.
    """
    station = make_station(scenario)
    stack = make_controller_stack(scenario, station.X_WT0, station.q0)
    builder = DiagramBuilder()
    builder.AddSystem(station.diagram)
    builder.AddSystem(stack.diagram)
    _connect_by_name(builder, station.diagram, stack.diagram)
    _connect_by_name(builder, stack.diagram, station.diagram)

    period = scenario.task.period
    parts = {"station": station.diagram, "controller_stack": stack.diagram}
    loggers = {}
    for log_name, part, port in logged_ports(scenario):
        if log_name in loggers or not parts[part].HasOutputPort(port):
            continue
        sink = LogVectorOutput(parts[part].GetOutputPort(port), builder, period)
        sink.set_name(f"log_{log_name}")
        loggers[log_name] = sink
    to_vector = builder.AddNamedSystem("desired_pose_vector", PoseToVector())
    builder.Connect(
        stack.diagram.GetOutputPort("reference.X_WT_desired"),
        to_vector.GetInputPort("X"),
    )
    sink = LogVectorOutput(to_vector.GetOutputPort("pose"), builder, period)
    sink.set_name("log_X_desired")
    loggers["X_desired"] = sink

    visualizer = None
    if callable(meshcat):
        meshcat = meshcat()
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            station.diagram.GetOutputPort("scene.query_object"),
            meshcat,
            MeshcatVisualizerParams(
                role=Role.kIllustration, publish_period=1.0 / scenario.replay_fps
            ),
        )
    diagram = builder.Build()
    diagram.set_name(f"opspace_{scenario.robot}")
    return RunDiagram(diagram, station, stack, loggers, visualizer, meshcat,
                      scenario, asked_decimation(scenario))  # fmt: skip


def asked_decimation(scenario) -> int:
    """The control ticks between two logged samples ``log_period`` asks
    for (1: every tick's)."""
    if not scenario.log_period:
        return 1
    return int(round(scenario.log_period / scenario.task.period))


def _connect_by_name(builder, source, sink) -> None:
    """Connects every output of ``source`` to the input of ``sink`` that has
    its name: the station and the stack join by their exported ports."""
    for i in range(sink.num_input_ports()):
        name = sink.get_input_port(i).get_name()
        if source.HasOutputPort(name):
            builder.Connect(source.GetOutputPort(name), sink.get_input_port(i))


def simulate(
    run: RunDiagram,
    duration: float,
    progress: Callable[[float], None] | None = None,
    seed: int = 0,
    realtime: bool = False,
    observe: Callable | None = None,
) -> Outcome:
    """Runs ``run``'s diagram to ``duration``.

    ``seed`` seeds every random source of the diagram (the sensor noise);
    ``progress`` is called with the simulated time from the simulator's
    monitor (after every step: it should rate-limit itself); ``realtime``
    holds the simulation to real time at most (Drake's target real-time
    rate 1); ``observe`` is called with the root context after every step
    (before ``progress``)."""
    simulator = Simulator(run.diagram)
    if realtime:
        simulator.set_target_realtime_rate(1.0)
    context = simulator.get_mutable_context()
    run.diagram.SetRandomContext(context, RandomGenerator(seed))
    run.station.set_initial_state(context)
    run.stack.set_initial_state(context)
    decimator = _Decimator(run, duration) if run.decimation > 1 else None
    if progress is not None or decimator is not None or observe is not None:

        def monitor(root_context):
            if observe is not None:
                observe(root_context)
            if progress is not None:
                progress(root_context.get_time())
            if decimator is not None:
                decimator.maybe_drain(root_context)
            return EventStatus.Succeeded()

        simulator.set_monitor(monitor)
    if run.visualizer is not None:
        run.visualizer.StartRecording(False)
    simulator.Initialize()
    start = time.perf_counter()
    partial, stopped = False, None
    try:
        simulator.AdvanceTo(duration)
    except KeyboardInterrupt:
        partial = True
    except RuntimeError as error:
        # Drake stops a diverging run itself (NaN in an input port, a contact
        # solver that fails): keep what ran and say why.
        partial = True
        lines = str(error).strip().splitlines()
        message = lines[0].rstrip(".") if lines else type(error).__name__
        stopped = f"at t = {context.get_time():.4f} s: {message}"
    wall = time.perf_counter() - start
    if run.visualizer is not None:
        run.visualizer.StopRecording()
        run.visualizer.PublishRecording()
    return Outcome(simulator, wall, partial, stopped, decimator)


#: Logs of outputs that are functions of time (the references), not of
#: the state computed at the previous tick: their sample k goes with the
#: state-derived logs' sample k + 1 (see ``run_metrics.compute_metrics``).
REFERENCE_LOGS = ("X_desired", "F_desired", "V_desired")


def reference_logs(scenario) -> tuple[str, ...]:
    """:data:`REFERENCE_LOGS` and the active stages' reference-like logs."""
    names = list(REFERENCE_LOGS)
    for stage in active_stages(scenario):
        names += stage.reference_logs
    return tuple(names)


#: The most samples a decimated run's logs keep (for its plots and log.npz):
#: a longer run's ``log_period`` is multiplied as needed (its figures are
#: every tick's regardless, streamed), so that its logs do not grow with it.
LOG_SAMPLES_MAX = 50_000


def log_decimation(decimation: int, period: float, duration: float) -> int:
    """The control ticks between two kept samples of a run logged every
    ``decimation`` ticks (``log_period``) for ``duration`` s: ``decimation``,
    times the least whole factor that keeps the samples to
    :data:`LOG_SAMPLES_MAX` (1: the logs are every tick's, kept whole)."""
    if decimation <= 1:
        return 1
    samples = duration / (decimation * period)
    return decimation * max(1, math.ceil(samples / LOG_SAMPLES_MAX - 1e-9))


def kept_log_period(scenario, duration: float) -> float:
    """The period of the samples a run of ``scenario`` for ``duration`` s
    keeps in its logs (0: every tick's)."""
    period = scenario.task.period
    n = log_decimation(asked_decimation(scenario), period, duration)
    return 0.0 if n <= 1 else n * period


class _Decimator:
    """Keeps every N-th pair of samples of the loggers (``log_period`` = N
    control periods), draining the loggers every second of simulated time so
    that the full-rate samples never pile up: state-derived sample jN + 1
    with reference sample jN, the pairing compute_metrics expects. The
    per-tick torque figures are taken from every tick before it decimates
    (``tau_jump_figures``: the max and p99 over the ticks of a tick's
    largest change of τ, any joint, from the ticks' largest changes;
    ``tau_abs_max``), so that they stay per tick. A run longer than
    :data:`LOG_SAMPLES_MAX` samples keeps fewer (:func:`log_decimation`)."""

    def __init__(self, run, duration: float):
        self._run = run
        self._n = log_decimation(run.decimation, run.scenario.task.period, duration)
        self._kept = {name: [] for name in run.loggers}
        self._seen = dict.fromkeys(run.loggers, 0)  # samples drained so far
        self._next_drain = 1.0
        self._reference_logs = reference_logs(run.scenario)
        self._tau_last = None  # the last tick's τ of the previous drain
        # (each tick's largest change of τ: the ticks' largest, enough for
        # the p99 of the run's at most duration / period + 2 ticks)
        ticks = duration / run.scenario.task.period + 2
        self._tau_jumps = Largest(math.ceil(0.01 * ticks) + 3)
        self._tau_abs_max = 0.0
        #: the figures at every tick (None: a stage's need the whole run)
        self.stream = None
        self.stream_error = None  # why the stream stopped, if it failed
        if streams(run.scenario):
            self.stream = StreamingFigures(run.scenario, run.station,
                                           self._reference_logs)  # fmt: skip

    def maybe_drain(self, context) -> None:
        if context.get_time() >= self._next_drain:
            with _signals_held():
                self.drain(context)
            self._next_drain = context.get_time() + 1.0

    def _select(self, name, data, times):
        shift = 0 if name in self._reference_logs else 1
        index = self._seen[name] + np.arange(times.size)
        keep = (index - shift) % self._n == 0
        if shift:
            keep &= index >= 1
        return data[:, keep].copy(), times[keep].copy()

    def drain(self, context) -> None:
        chunks = {}
        for name, sink in self._run.loggers.items():
            log = sink.GetMutableLog(sink.GetMyMutableContextFromRoot(context))
            data, times = log.data(), log.sample_times()
            if name == "tau" and times.size:
                self._per_tick_torque(data)
            self._kept[name].append(self._select(name, data, times))
            self._seen[name] += times.size
            if self.stream is not None:
                chunks[name] = (data.copy(), times.copy())
            log.Clear()
        if self.stream is not None:
            try:
                self.stream.feed(chunks)
            except Exception as error:  # (the figures then the decimated logs')
                self.stream_error = f"{type(error).__name__}: {error}"
                self.stream = None

    def _per_tick_torque(self, tau) -> None:
        full = tau if self._tau_last is None else np.hstack([self._tau_last, tau])
        if full.shape[1] > 1:
            self._tau_jumps.add(per_tick_jumps(full))
        # (np.maximum: a NaN torque stays NaN, as in the full-rate figure)
        self._tau_abs_max = float(np.maximum(self._tau_abs_max, np.abs(tau).max()))
        self._tau_last = tau[:, -1:].copy()

    def logs(self, context) -> dict:
        with _signals_held():
            self.drain(context)
        out = {}
        for name, chunks in self._kept.items():  # (the chunks let go, joined)
            out[name] = np.concatenate([c[0] for c in chunks], axis=1)
            out[f"{name}_t"] = np.concatenate([c[1] for c in chunks])
            chunks[:] = [(out[name], out[f"{name}_t"])]
        if "tau" in self._kept:
            jumps = self._tau_jumps
            if jumps.n == 0:
                jumps.add(np.zeros(1))
            out["tau_jump_figures"] = np.array([jumps.max(), jumps.percentile(99)])
            out["tau_abs_max"] = np.array(self._tau_abs_max)
        return out


@contextlib.contextmanager
def _signals_held():
    """SIGINT and SIGTERM held back while the block runs and handled when it
    ends, by the handlers they had (in the main thread; elsewhere nothing
    is held): a Ctrl-C never cuts a drain between two loggers, which would
    pair the streamed samples wrongly from then on. (Python's handlers, not
    the thread's signal mask: the process's other threads would take a
    masked signal.)"""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    held = (signal.SIGINT, signal.SIGTERM)
    previous = {s: signal.signal(s, lambda n, f: caught.append((n, f))) for s in held}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if caught:
            signum, frame = caught[0]
            handler = previous[signum]
            if callable(handler):
                handler(signum, frame)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), signum)


def collect_logs(run: RunDiagram, simulator: Simulator, decimator=None) -> dict:
    """Every logger's data and sample times (``NAME`` and ``NAME_t``); with
    a decimator, the samples it kept (already paired: state-derived sample
    k with reference sample k)."""
    context = simulator.get_context()
    if decimator is not None:
        logs = decimator.logs(simulator.get_mutable_context())
        names = list(run.loggers)
        n = min(logs[name].shape[1] for name in names)
        logged = set(names) | {f"{name}_t" for name in names}
        return {k: (v[..., :n] if k in logged else v) for k, v in logs.items()}
    found = {name: sink.FindLog(context) for name, sink in run.loggers.items()}
    # An interrupted run can stop between two loggers' publishes: keep the
    # samples every logger has.
    n = min(log.num_samples() for log in found.values())
    logs = {}
    for name, log in found.items():
        logs[name] = log.data()[:, :n].copy()
        logs[f"{name}_t"] = log.sample_times()[:n].copy()
    return logs
