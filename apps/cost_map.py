"""Where the time of a simulation goes: the cost per simulated millisecond of
each LeafSystem's updates and outputs, and of the plant's step with and
without contact (``opspace bench`` prints it).

* **Every LeafSystem, by construction.** While the run's diagram is built,
  the framework's declarations (``DeclareVectorOutputPort``,
  ``DeclarePeriodicDiscreteUpdateEvent``, ... on ``LeafSystem``) are wrapped
  so that every callback a Python LeafSystem hands to Drake is timed, under
  that system, whatever the callback's name. The map then walks the built
  diagram: every LeafSystem in it is listed (:func:`leaf_systems`), a Python
  one with its time, a C++ one (the plant, SceneGraph, the loggers, Drake's
  primitives) as part of the rest. A cache entry's computation counts in
  the callback of its own system that evaluates it.
* **Exclusive time.** When a callback evaluates an input port whose source
  is another Python system's output (the controller pulling the
  trajectory's sample), the inner callback's time is its own, not the outer
  one's. A C++ output pulled from Python (the plant's sampled ports) counts
  in the callback that pulls it.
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
import time

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from opspace.analysis import task_space as ts
from opspace.diagrams.robots import add_robot
from opspace.diagrams.runner import build_run, simulate
from opspace.diagrams.scenario import Scenario
from opspace.diagrams.station import add_canopy, add_surfaces, initial_tool_pose

#: LeafSystem declarations that take a callback: (name, the callback's
#: position among the arguments, its keyword).
_DECLARATIONS = (
    ("DeclareVectorOutputPort", 2, "calc"),
    ("DeclareAbstractOutputPort", 2, "calc"),
    ("DeclarePeriodicDiscreteUpdateEvent", 2, "update"),
    ("DeclarePeriodicUnrestrictedUpdateEvent", 2, "update"),
    ("DeclarePeriodicPublishEvent", 2, "publish"),
    ("DeclareInitializationDiscreteUpdateEvent", 0, "update"),
    ("DeclareInitializationUnrestrictedUpdateEvent", 0, "update"),
    ("DeclareInitializationPublishEvent", 0, "publish"),
    ("DeclarePerStepDiscreteUpdateEvent", 0, "update"),
    ("DeclarePerStepUnrestrictedUpdateEvent", 0, "update"),
    ("DeclarePerStepPublishEvent", 0, "publish"),
    ("DeclareForcedDiscreteUpdateEvent", 0, "update"),
    ("DeclareForcedUnrestrictedUpdateEvent", 0, "update"),
    ("DeclareForcedPublishEvent", 0, "publish"),
)


def leaf_systems(diagram, prefix: str = "") -> list[tuple[str, LeafSystem]]:
    """Every LeafSystem of ``diagram`` and its sub-diagrams, with its path
    name (``station/ft_sensor``)."""
    found = []
    for system in diagram.GetSystems():
        path = f"{prefix}{system.get_name()}"
        if isinstance(system, Diagram):
            found += leaf_systems(system, path + "/")
        else:
            found.append((path, system))
    return found


def is_python(system) -> bool:
    """A LeafSystem written in Python (its class defined outside pydrake)."""
    return not type(system).__module__.startswith("pydrake")


class _Timers:
    """Wraps the callbacks every LeafSystem declares while active (``with
    _Timers() as timers:`` around the diagram's construction), timing each
    under its system (see the module docstring)."""

    def __init__(self, record_calls: bool = False):
        self.seconds: dict[int, float] = {}  # id(system) -> seconds
        self.calls: dict[int, int] = {}
        # with record_calls: id(system) -> [(context time, exclusive s), ...]
        self.calls_log: dict[int, list] = {}
        self._record = record_calls
        self._inner: list[float] = []
        self._saved = []

    def __enter__(self):
        for name, position, keyword in _DECLARATIONS:
            original = getattr(LeafSystem, name)
            self._saved.append((name, original))
            setattr(LeafSystem, name, self._declaration(original, position, keyword))
        return self

    def __exit__(self, *exc):
        for name, original in self._saved:
            setattr(LeafSystem, name, original)
        self._saved.clear()

    def _declaration(self, original, position: int, keyword: str):
        timers = self

        @functools.wraps(original)
        def declare(system, *args, **kwargs):
            if keyword in kwargs:
                kwargs[keyword] = timers._wrap(system, kwargs[keyword])
            elif len(args) > position:
                args = list(args)
                args[position] = timers._wrap(system, args[position])
            return original(system, *args, **kwargs)

        return declare

    def _wrap(self, system, function):
        key = id(system)
        seconds, calls = self.seconds, self.calls
        seconds.setdefault(key, 0.0)
        calls.setdefault(key, 0)
        log = self.calls_log.setdefault(key, []) if self._record else None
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
                seconds[key] += elapsed - nested
                calls[key] += 1
                if log is not None and args:
                    log.append((args[0].get_time(), elapsed - nested))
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


def cost_map(scenario: Scenario, duration: float, plant_alone: bool = True,
             progress=None) -> dict:  # fmt: skip
    """The cost map of ``scenario`` over ``duration`` simulated seconds, in
    wall microseconds per simulated millisecond (see the module docstring);
    ``plant_alone``: also time the plant alone, free and in contact;
    ``progress``: called with the simulated time (``simulate``'s)."""
    with _Timers() as timers:
        run = build_run(scenario)
    outcome = simulate(run, duration, progress, seed=scenario.seed)
    simulated_ms = 1e3 * outcome.simulator.get_context().get_time()
    systems = {}
    by_class: dict[str, float] = {}
    calls: dict[str, float] = {}
    for path, system in leaf_systems(run.diagram):
        cls = type(system).__name__
        entry = {"class": cls, "python": is_python(system)}
        if entry["python"]:
            us = 1e6 * timers.seconds.get(id(system), 0.0) / simulated_ms
            entry["us_per_ms"] = us
            entry["calls"] = timers.calls.get(id(system), 0)
            by_class[cls] = by_class.get(cls, 0.0) + us
            calls[cls] = calls.get(cls, 0.0) + (
                timers.calls.get(id(system), 0) / simulated_ms
            )
        systems[path] = entry
    per_ms = dict(sorted(by_class.items(), key=lambda kv: -kv[1]))
    total = 1e6 * outcome.wall_s / simulated_ms
    python = sum(per_ms.values())
    report = {
        "simulated_s": simulated_ms / 1e3,
        "total_us_per_ms": total,
        "leaf_systems_us_per_ms": per_ms,
        "calls_per_ms": {name: calls[name] for name in per_ms},
        "leaf_systems": systems,
        "rest_us_per_ms": total - python,
    }
    if plant_alone:
        report.update(_plant_alone_figures(scenario, run, outcome))
        # the real-time factor the plant alone would allow (in contact when
        # the run has a surface), and the share of it the run reaches
        plant_us = report.get("plant_alone_in_contact_us_per_ms",
                              report["plant_alone_free_us_per_ms"])  # fmt: skip
        report["plant_alone_limit_real_time_factor"] = 1e3 / plant_us
        report["share_of_plant_limit"] = plant_us / total
    return report


def _plant_alone_figures(scenario, run, outcome) -> dict:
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
    report = {"plant_alone_free_us_per_ms": free_us}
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
    native = sorted(
        {e["class"] for e in report["leaf_systems"].values() if not e["python"]}
    )
    lines.append(
        f"    {'the rest (C++ systems, dispatch)':<28} {rest:8.1f} µs/ms "
        f"{100 * rest / total:5.1f} %"
    )
    lines.append(f"      C++: {', '.join(native)}")
    if "plant_alone_free_us_per_ms" in report:
        lines.append(
            "    plant alone, free            "
            f"{report['plant_alone_free_us_per_ms']:8.1f} µs/ms"
        )
    if "plant_alone_in_contact_us_per_ms" in report:
        lines.append(
            "    plant alone, pressed         "
            f"{report['plant_alone_in_contact_us_per_ms']:8.1f} µs/ms "
            f"(from the run's last state, in contact at "
            f"{100 * report['plant_alone_contact_share']:.0f} % of the checks)"
        )
    if "share_of_plant_limit" in report:
        lines.append(
            f"    real-time factor {1e3 / total:.2f}: the plant alone allows "
            f"{report['plant_alone_limit_real_time_factor']:.2f}, the run reaches "
            f"{100 * report['share_of_plant_limit']:.0f} % of it"
        )
    return lines
