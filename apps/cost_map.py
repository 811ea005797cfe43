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
  of the initial pose) and once pressing the pad on the scenario's surface
  (gravity compensation plus Jᵀ of 20 N down), so that the contact solver's
  share is visible; the share of that run spent in contact is reported
  with it (on the canopy the open-loop press does not hold contact all the
  time).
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


_PRESS_CONTACT: dict = {}  # the share of the pressed run spent in contact


def _plant_only_ms(scenario: Scenario, duration: float, press: bool) -> float:
    """Wall milliseconds per simulated millisecond of the scenario's plant
    and scene alone under a constant actuation (see the module docstring)."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(scenario.plant, builder)
    add_robot(plant, scenario.robot)
    q0, X_WT0 = initial_tool_pose(scenario)
    add_surfaces(scenario, plant, X_WT0.translation())
    add_canopy(scenario, plant, X_WT0.translation())
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    tau = ts.gravity_vector(plant, context)
    if press:
        tool = plant.GetFrameByName(scenario.controller.operational_frame)
        J = ts.jacobian(plant, context, tool)
        tau = tau + J.T @ np.array([0.0, 0.0, -20.0, 0.0, 0.0, 0.0])
    source = builder.AddSystem(ConstantVectorSource(tau))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(root), q0)
    simulator.Initialize()
    plant_context = plant.GetMyContextFromRoot(root)
    wall, touching = 0.0, 0
    chunks = 20
    for k in range(1, chunks + 1):
        start = time.perf_counter()
        simulator.AdvanceTo(duration * k / chunks)
        wall += time.perf_counter() - start
        contacts = plant.get_contact_results_output_port().Eval(plant_context)
        touching += bool(
            contacts.num_hydroelastic_contacts() + contacts.num_point_pair_contacts()
        )
    if press:
        _PRESS_CONTACT[scenario.robot] = touching / chunks
    return 1e3 * wall / (1e3 * duration)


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
    report = {
        "simulated_s": simulated_ms / 1e3,
        "total_us_per_ms": total,
        "leaf_systems_us_per_ms": per_ms,
        "calls_per_ms": {name: timers.calls[name] / simulated_ms for name in per_ms},
        "rest_us_per_ms": total - python,
        "plant_alone_free_us_per_ms": 1e3 * _plant_only_ms(scenario, duration, False),
    }
    if scenario.environment.surfaces or scenario.environment.canopy:
        report["plant_alone_in_contact_us_per_ms"] = 1e3 * _plant_only_ms(
            scenario, duration, True
        )
        report["plant_alone_contact_share"] = _PRESS_CONTACT[scenario.robot]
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
            f"(in contact {100 * report['plant_alone_contact_share']:.0f} % "
            "of the time)"
        )
    return lines
