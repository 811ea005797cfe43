"""Where the time of a simulation goes: the cost per simulated millisecond of
each LeafSystem's updates and outputs, and of the plant's step with and
without contact (``opspace bench`` prints it).

* **Python LeafSystems**: every callback of the project's systems (the
  methods named ``_update*``, ``_initialize*`` and ``_calc*``, which the
  systems hand to Drake when they declare their events and ports) is wrapped
  in a timer *before* the diagram is built, so that Drake calls the timed
  version. The time is exclusive: when a callback evaluates an input port
  whose source is another Python system's output (the controller pulling
  the trajectory's sample), the inner callback's time is its own, not the
  outer one's. A C++ output pulled from Python (the plant's sampled ports)
  counts in the callback that pulls it.
* **The rest of the run** (the plant's step, SceneGraph, the C++ loggers and
  the framework's event dispatch) is the wall time minus the Python systems.
* **The plant alone**: the scenario's plant and scene (no Python system at
  all) stepped under a constant actuation, once free (gravity compensation
  of the initial pose) and once in contact: from the state the run ended
  in, under the torques that reached the plant then, reset to that state
  every 10 ms (an open-loop press drifts off a curved surface within a
  second), so that the contact solver's share is visible; the share of
  those chunks that ended in contact is reported with it.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import time

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from opspace.analysis import task_space as ts
from opspace.diagrams.robots import add_robot
from opspace.diagrams.runner import build_run, simulate
from opspace.diagrams.scenario import Scenario
from opspace.diagrams.station import add_canopy, add_surfaces, initial_tool_pose

#: The project's LeafSystem modules whose callbacks the map times.
_SYSTEM_MODULES = tuple(
    importlib.import_module(f"opspace.systems.{name}")
    for name in (
        "base_velocity_interface", "base_velocity_servo", "force_reference",
        "force_torque_sensor", "frame_pose", "operational_space_controller",
        "pose_to_vector", "posture_reference", "singularity_handler",
        "task_trajectory", "true_contact_wrench",
    )
)  # fmt: skip
_CALLBACK_PREFIXES = ("_update", "_initialize", "_calc")


def _leaf_system_classes():
    for module in _SYSTEM_MODULES:
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, LeafSystem) and cls.__module__ == module.__name__:
                yield cls


class _Timers:
    """Patches the callbacks of the project's LeafSystem classes with timers
    while active (``with _Timers() as timers:``)."""

    def __init__(self):
        self.seconds: dict[str, float] = {}
        self.calls: dict[str, int] = {}
        self._inner: list[float] = []
        self._saved = []

    def __enter__(self):
        for cls in _leaf_system_classes():
            for name, function in list(vars(cls).items()):
                if callable(function) and name.startswith(_CALLBACK_PREFIXES):
                    self._saved.append((cls, name, function))
                    setattr(cls, name, self._wrap(cls.__name__, function))
        return self

    def __exit__(self, *exc):
        for cls, name, function in self._saved:
            setattr(cls, name, function)
        self._saved.clear()

    def _wrap(self, system: str, function):
        seconds, calls = self.seconds, self.calls
        seconds.setdefault(system, 0.0)
        calls.setdefault(system, 0)
        inner = self._inner  # time spent in callbacks nested in the current one

        @functools.wraps(function)
        def timed(*args, **kwargs):
            inner.append(0.0)
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - start
                nested = inner.pop()
                seconds[system] += elapsed - nested
                calls[system] += 1
                if inner:
                    inner[-1] += elapsed

        return timed


def _plant_alone(scenario: Scenario):
    """The scenario's plant and scene with a constant actuation source:
    (diagram, plant, source)."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(scenario.plant, builder)
    add_robot(plant, scenario.robot)
    _, X_WT0 = initial_tool_pose(scenario)
    add_surfaces(scenario, plant, X_WT0.translation())
    add_canopy(scenario, plant, X_WT0.translation())
    plant.Finalize()
    source = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    return builder.Build(), plant, source


def _plant_only_us(scenario: Scenario, x0, tau, chunks: int, chunk_s: float):
    """Wall µs per simulated ms of the plant alone from state ``x0`` under
    the constant actuation ``tau``, reset to ``x0`` every ``chunk_s``; and
    the share of the chunks that ended in contact."""
    diagram, plant, source = _plant_alone(scenario)
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    source.get_mutable_source_value(source.GetMyMutableContextFromRoot(root)
                                    ).SetFromVector(tau)  # fmt: skip
    plant_context = plant.GetMyMutableContextFromRoot(root)
    simulator.Initialize()
    wall, touching = 0.0, 0
    for _ in range(chunks):
        plant.SetPositionsAndVelocities(plant_context, x0)
        t0 = root.get_time()
        start = time.perf_counter()
        simulator.AdvanceTo(t0 + chunk_s)
        wall += time.perf_counter() - start
        contacts = plant.get_contact_results_output_port().Eval(plant_context)
        touching += bool(
            contacts.num_hydroelastic_contacts() + contacts.num_point_pair_contacts()
        )
    return 1e6 * wall / (1e3 * chunks * chunk_s), touching / chunks


def cost_map(scenario: Scenario, duration: float) -> dict:
    """The cost map of ``scenario`` over ``duration`` simulated seconds, in
    wall microseconds per simulated millisecond (see the module docstring)."""
    with _Timers() as timers:
        run = build_run(scenario)
        outcome = simulate(run, duration, seed=scenario.seed)
    simulated_ms = 1e3 * outcome.simulator.get_context().get_time()
    per_ms = {
        name: 1e6 * seconds / simulated_ms
        for name, seconds in sorted(timers.seconds.items(), key=lambda kv: -kv[1])
        if timers.calls[name]
    }
    total = 1e6 * outcome.wall_s / simulated_ms
    python = sum(per_ms.values())
    station = run.station
    root = outcome.simulator.get_context()
    plant_context = station.plant.GetMyContextFromRoot(root)
    x_end = station.plant.GetPositionsAndVelocities(plant_context)
    tau_end = station.plant.get_actuation_input_port().Eval(plant_context)
    # free: the initial configuration at rest, holding it against gravity
    probe = station.plant.CreateDefaultContext()
    station.plant.SetPositions(probe, station.q0)
    x_free = station.plant.GetPositionsAndVelocities(probe)
    tau_free = ts.gravity_vector(station.plant, probe)
    free_us, _ = _plant_only_us(scenario, x_free, tau_free, chunks=10, chunk_s=0.01)
    report = {
        "simulated_s": simulated_ms / 1e3,
        "total_us_per_ms": total,
        "leaf_systems_us_per_ms": per_ms,
        "calls_per_ms": {name: timers.calls[name] / simulated_ms for name in per_ms},
        "rest_us_per_ms": total - python,
        "plant_alone_free_us_per_ms": free_us,
    }
    if scenario.environment.surfaces or scenario.environment.canopy:
        contact_us, share = _plant_only_us(scenario, x_end, tau_end, 10, 0.01)
        report["plant_alone_in_contact_us_per_ms"] = contact_us
        report["plant_alone_contact_share"] = share
    return report


def format_cost_map(name: str, report: dict) -> list[str]:
    total = report["total_us_per_ms"]
    lines = [
        f"  {name} ({report['simulated_s']:.1f} s simulated): "
        f"{total:.0f} µs per simulated ms"
    ]
    for system, us in report["leaf_systems_us_per_ms"].items():
        calls = report["calls_per_ms"][system]
        lines.append(
            f"    {system:<28} {us:8.1f} µs/ms {100 * us / total:5.1f} %"
            f"  ({calls:.1f} calls/ms)"
        )
    rest = report["rest_us_per_ms"]
    lines.append(
        f"    {'plant step, scene, loggers':<28} {rest:8.1f} µs/ms "
        f"{100 * rest / total:5.1f} %"
    )
    lines.append(
        f"    plant alone, free            {report['plant_alone_free_us_per_ms']:8.1f}"
        " µs/ms"
    )
    if "plant_alone_in_contact_us_per_ms" in report:
        lines.append(
            "    plant alone, pressed         "
            f"{report['plant_alone_in_contact_us_per_ms']:8.1f} µs/ms "
            f"(from the run's last state, in contact at "
            f"{100 * report['plant_alone_contact_share']:.0f} % of the checks)"
        )
    return lines
