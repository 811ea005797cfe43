"""The station alone (no controller), the controller stack alone, and the
two connected by the runner."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator

from opspace.analysis import task_space as ts
from opspace.diagrams.controller_stack import (
    STACK_INPUTS,
    STACK_OUTPUTS,
    make_controller_stack,
)
from opspace.diagrams.runner import build_run, collect_logs, simulate
from opspace.diagrams.scenario import load_scenario
from opspace.diagrams.station import STATION_INPUTS, STATION_OUTPUTS, make_station


def _port_names(diagram, kind):
    count = getattr(diagram, f"num_{kind}_ports")()
    get = getattr(diagram, f"get_{kind}_port")
    return tuple(get(i).get_name() for i in range(count))


def test_station_runs_without_a_controller_under_constant_actuation():
    """Gravity torques of q0 held constant: the arm stays near q0, resting
    the pad 1 mm above the plate; the exported ports say what they promise."""
    scenario = load_scenario("force_steps_fixed_base")
    station = make_station(scenario)
    diagram = station.diagram
    assert _port_names(diagram, "input") == STATION_INPUTS
    assert _port_names(diagram, "output") == STATION_OUTPUTS
    plant = station.plant
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, station.q0)
    tau_g = -plant.CalcGravityGeneralizedForces(plant_context)

    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    station.set_initial_state(context)
    diagram.GetInputPort("robot.actuation").FixValue(context, tau_g)
    simulator.AdvanceTo(0.2)

    x = diagram.GetOutputPort("robot.state").Eval(context)
    assert x.shape == (12,)
    # held by its own gravity torques the arm barely moves (the plant is the
    # truth: no controller model in between)
    np.testing.assert_allclose(x[:6], station.q0, atol=2e-3)
    X_WT = diagram.GetOutputPort("tool.pose").Eval(context)
    plant.SetPositions(plant_context, x[:6])
    expected = plant.GetFrameByName("tool").CalcPoseInWorld(plant_context)
    np.testing.assert_allclose(X_WT.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-9)
    np.testing.assert_allclose(
        X_WT.translation(), station.X_WT0.translation(), atol=2e-3
    )
    # out of contact: no true contact wrench, and the sensor reads ~0 N
    # (its noise, σ 0.1 N, filtered)
    np.testing.assert_array_equal(
        diagram.GetOutputPort("contact.wrench_true").Eval(context), np.zeros(6)
    )
    measured = diagram.GetOutputPort("ft_sensor.wrench_measured").Eval(context)
    assert np.abs(measured[:3]).max() < 0.5
    assert [s.name for s in station.surfaces] == ["plate"]
    top = station.surfaces[0].X_W_top.translation()
    assert top[2] == pytest.approx(station.X_WT0.translation()[2] - 0.001)


def test_controller_stack_alone_holds_the_initial_pose():
    """The stack built from free_motion, fed the initial state and a zero
    wrench: its desired pose is the initial pose before the motion starts,
    and its torque is the gravity compensation of the controller's model."""
    scenario = load_scenario("free_motion")
    station = make_station(scenario)
    stack = make_controller_stack(scenario, station.X_WT0, station.q0)
    diagram = stack.diagram
    assert _port_names(diagram, "input") == STACK_INPUTS
    assert _port_names(diagram, "output") == STACK_OUTPUTS
    context = diagram.CreateDefaultContext()
    x0 = np.concatenate([station.q0, np.zeros(6)])
    diagram.GetInputPort("robot.state").FixValue(context, x0)
    diagram.GetInputPort("ft_sensor.wrench_measured").FixValue(context, np.zeros(6))
    diagram.ExecuteInitializationEvents(context)
    X_d = diagram.GetOutputPort("reference.X_WT_desired").Eval(context)
    assert isinstance(X_d, RigidTransform)
    np.testing.assert_allclose(
        X_d.GetAsMatrix4(), station.X_WT0.GetAsMatrix4(), atol=1e-12
    )
    tau = diagram.GetOutputPort("robot.actuation").Eval(context)
    plant = stack.controller.controller_plant
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, station.q0)
    np.testing.assert_allclose(tau, ts.gravity_vector(plant, plant_context), atol=1e-9)


def test_the_full_run_diagram_tracks():
    """Station + stack + loggers: a short free_motion run tracks its quintic
    and every logger has one sample per control tick."""
    scenario = load_scenario("free_motion", "duration: 0.5")
    run = build_run(scenario)
    names = {run.diagram.GetSystems()[i].get_name() for i in range(3)}
    assert {"station", "controller_stack"} <= names
    times = []
    outcome = simulate(run, scenario.duration, progress=times.append)
    assert not outcome.partial and outcome.stopped is None
    assert times and times[-1] == pytest.approx(0.5)
    logs = collect_logs(run, outcome.simulator)
    counts = {k: v.shape[1] for k, v in logs.items() if not k.endswith("_t")}
    assert set(counts.values()) == {501}, counts
    diagnostics = logs["diagnostics"]
    assert np.abs(diagnostics[:3]).max() < 1e-4  # position error [m]


def test_velocity_servo_station_tracks_a_velocity_command():
    """velocity_servo: every joint follows robot.velocity_command through the
    plant's own PD actuators (no position gain), and robot.actuation is gone."""
    scenario = load_scenario("rpr_kinematic")
    station = make_station(scenario)
    names = _port_names(station.diagram, "input")
    assert names == ("robot.velocity_command",)
    simulator = Simulator(station.diagram)
    context = simulator.get_mutable_context()
    station.set_initial_state(context)
    command = np.array([0.3, -0.2])
    station.diagram.GetInputPort("robot.velocity_command").FixValue(context, command)
    simulator.AdvanceTo(0.5)
    v = station.diagram.GetOutputPort("robot.state").Eval(context)[2:]
    np.testing.assert_allclose(v, command, rtol=0.05)


class _Forbidden:
    """A scenario section the station must not read."""

    def __init__(self, name):
        self._name = name

    def __getattr__(self, attribute):
        raise AssertionError(f"the station read {self._name}.{attribute}")


@pytest.mark.parametrize(
    "name", ["canopy_polishing", "force_steps_fixed_base", "virtual_wrist"]
)
def test_the_station_reads_no_controller_setting(name):
    """STYLE.md 17: the world is built from the world's sections and the
    task section; the controller's sections (and the stack's stages that
    are the controller's) are poisoned and the station still builds."""
    import dataclasses

    scenario = load_scenario(name)
    poisoned = dataclasses.replace(
        scenario,
        **{
            key: _Forbidden(key)
            for key in (
                "controller",
                "controller_model",
                "singularity_handler",
                "virtual_joints",
                "posture_reference",
                "trajectory",
                "force",
                "metrics",
            )
        },  # fmt: skip
    )
    station = make_station(poisoned)
    assert station.plant.num_positions() == make_station(scenario).plant.num_positions()


@pytest.mark.parametrize(
    "name", ["wrist_feasible_svd", "virtual_wrist", "fault_sensor"]
)
def test_two_simulators_of_one_diagram_run_interleaved_as_alone(name):
    """No LeafSystem keeps per-run state on self: two simulations of one
    diagram, advanced in turns, log what one simulation alone logs."""
    from pydrake.common import RandomGenerator

    scenario = load_scenario(name)
    run = build_run(scenario)

    def start(seed):
        simulator = Simulator(run.diagram)
        context = simulator.get_mutable_context()
        run.diagram.SetRandomContext(context, RandomGenerator(seed))
        run.station.set_initial_state(context)
        simulator.Initialize()
        return simulator

    alone = start(0)
    alone.AdvanceTo(0.4)
    expected = collect_logs(run, alone)
    first, second = start(0), start(7)
    for k in range(1, 9):
        first.AdvanceTo(0.05 * k)
        second.AdvanceTo(0.05 * k + 0.013)
    got = collect_logs(run, first)
    assert set(got) == set(expected)
    for key in expected:
        np.testing.assert_array_equal(got[key], expected[key], err_msg=key)


def test_the_chassis_passes_under_the_canopy_and_the_arm_does_not():
    # the canopy's collision shape below its rim stands in for the jig: no
    # contact with the base's chassis there; the arm's pedestal and links
    # do touch it, and the robot's clearance figure sees them (it goes
    # below zero where the base stands under the canopy's middle)
    from opspace.diagrams.stages.coverage import robot_canopy_clearance

    scenario = load_scenario("canopy_polishing")
    station = make_station(scenario)
    plant, inspector = station.plant, station.scene_graph.model_inspector()
    canopy = [g for g in plant.GetCollisionGeometriesForBody(plant.world_body())
              if inspector.GetName(g) == "canopy"]  # fmt: skip
    assert len(canopy) == 1

    def geometries(body):
        return plant.GetCollisionGeometriesForBody(plant.GetBodyByName(body))

    assert all(inspector.CollisionFiltered(canopy[0], g) for g in geometries("chassis"))
    for body in ("link0", "link1", "link2", "link3"):
        assert not any(inspector.CollisionFiltered(canopy[0], g)
                       for g in geometries(body))  # fmt: skip
    q0 = station.q0
    under = q0.copy()
    under[:2] = station.canopy.center_W[:2]  # the base under the canopy's middle
    x = np.zeros((2 * plant.num_positions(), 2))
    x[: plant.num_positions(), 0], x[: plant.num_positions(), 1] = q0, under
    clearance = robot_canopy_clearance(station, "canopy", [0.0, 0.1], x)
    assert clearance[0] > 0.05 and clearance[1] < 0.0


def _proximity(inspector, geometry_id) -> dict:
    """(group, name) -> the property's value (or its type, where pydrake
    cannot read it) of a geometry's proximity properties."""
    props = inspector.GetProximityProperties(geometry_id)
    out = {}
    for group in props.GetGroupNames():
        for name, value in props.GetPropertiesInGroup(group).items():
            try:
                value = value.get_value()
            except RuntimeError:  # (a C++ enum without a Python binding)
                value = type(value).__name__
            if hasattr(value, "static_friction"):  # CoulombFriction
                value = (value.static_friction(), value.dynamic_friction())
            out[group, name] = value
    return out


@pytest.mark.parametrize("name", ["canopy_strip", "canopy_bubble_mesh",
                                  "force_steps_fixed_base"])  # fmt: skip
def test_a_context_adds_no_contact_property_to_the_canopy_or_the_surfaces(name):
    """The canopy's and the surfaces' contact properties are complete at
    registration: a context of the diagram (SceneGraph filling in its
    defaults) leaves them as they are, so that it does not rebuild their
    hydroelastic meshes (3–4 s a context for the canopy), and the values it
    would have given them are the ones they have (the same contact)."""
    station = make_station(load_scenario(name))
    scene_graph = station.scene_graph
    model = scene_graph.model_inspector()
    context = station.diagram.CreateDefaultContext()
    query = scene_graph.get_query_output_port().Eval(
        scene_graph.GetMyContextFromRoot(context)
    )
    robot_names = ("puma::", "xr4000::")  # (no hydroelastic role: nothing built)
    checked = 0
    for geometry_id in model.GetAllGeometryIds():
        if model.GetProximityProperties(geometry_id) is None:
            continue
        if model.GetName(geometry_id).startswith(robot_names):
            continue
        before = _proximity(model, geometry_id)
        after = _proximity(query.inspector(), geometry_id)
        assert after == before, model.GetName(geometry_id)
        assert ("material", "point_contact_stiffness") in before
        checked += 1
    assert checked >= 1
