"""Builds the simulation diagram of a scenario: the plant (the truth), the
environment, the F/T sensor, the references and the controller, with loggers.

``build_station(scenario, meshcat=None)`` returns a :class:`Station` whose
``diagram`` is ready for a ``Simulator``. The controller runs on its own
MultibodyPlant of the robot (``make_robot_plant``), never on the simulated
plant's context.

Exported ports of the diagram are namespaced (``puma.estimated_state`` style
is not needed yet: the diagram is closed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    ProximityProperties,
    Role,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
)
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import RandomSource, VectorLogSink

from opspace.analysis import task_space as ts
from opspace.analysis import trajectories as tr
from opspace.diagrams.robots import add_robot, get_robot, make_robot_plant, pose_to_q
from opspace.diagrams.scenario import Scenario, ScenarioError
from opspace.systems.force_reference import ForceReference
from opspace.systems.force_torque_sensor import ForceTorqueSensor
from opspace.systems.operational_space_controller import (
    OperationalSpaceController,
)
from opspace.systems.task_trajectory import TaskTrajectory


@dataclass
class Station:
    """The built diagram and the handles a runner needs."""

    diagram: object
    plant: object
    scene_graph: object
    controller: OperationalSpaceController
    sensor: ForceTorqueSensor
    trajectory: TaskTrajectory
    force_reference: ForceReference
    q0: np.ndarray
    X_WT0: RigidTransform
    loggers: dict
    visualizer: object | None
    meshcat: Meshcat | None
    surfaces: list  # (name, X_W_top, normal_W) of each surface's top face


class PoseToVector(LeafSystem):
    """RigidTransform → [x y z qw qx qy qz] for logging."""

    def __init__(self):
        super().__init__()
        from pydrake.common.value import AbstractValue

        self._port = self.DeclareAbstractInputPort(
            "X", AbstractValue.Make(RigidTransform())
        )
        self.DeclareVectorOutputPort("pose", 7, self._calc)

    def _calc(self, context, output):
        X = self._port.Eval(context)
        q = X.rotation().ToQuaternion()
        output.SetFromVector(
            np.concatenate([X.translation(), [q.w(), q.x(), q.y(), q.z()]])
        )


class TrueContactWrench(LeafSystem):
    """The contact wrench the environment exerts on the sensor's body, from
    the plant's contact results (no noise, no filter, no inertial effects):
    [f; m] at the origin of the sensor frame S, expressed in S."""

    def __init__(self, plant, scene_graph, body_name: str = "ft_sensor"):
        super().__init__()
        self._plant = plant
        self._scene_graph = scene_graph
        self._body = plant.GetBodyByName(body_name)
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", plant.get_contact_results_output_port().Allocate()
        )
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate()
        )
        self._query = self.DeclareAbstractInputPort(
            "query_object", scene_graph.get_query_output_port().Allocate()
        )
        self.DeclareVectorOutputPort("wrench", 6, self._calc)

    def _body_of(self, inspector, geometry_id):
        return self._plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))

    def _calc(self, context, output):
        results = self._contacts.Eval(context)
        if not (
            results.num_hydroelastic_contacts() or results.num_point_pair_contacts()
        ):
            output.SetFromVector(np.zeros(6))  # free motion: skip the geometry
            return
        X_WS = self._poses.Eval(context)[int(self._body.index())]
        inspector = self._query.Eval(context).inspector()
        f_W = np.zeros(3)
        m_S_W = np.zeros(3)  # moment about S's origin, in W
        p_WS = X_WS.translation()
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            body_M = self._body_of(inspector, surface.id_M())
            body_N = self._body_of(inspector, surface.id_N())
            # F_Ac_W: on body A (of geometry M) at the centroid C, in W.
            sign = 0.0
            if body_M.index() == self._body.index():
                sign = 1.0
            elif body_N.index() == self._body.index():
                sign = -1.0
            if sign == 0.0:
                continue
            F = info.F_Ac_W()
            f = sign * F.translational()
            f_W += f
            m_S_W += sign * F.rotational() + ts.cross(surface.centroid() - p_WS, f)
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            # contact_force(): on body B, applied at the contact point, in W.
            if info.bodyB_index() == self._body.index():
                sign = 1.0
            elif info.bodyA_index() == self._body.index():
                sign = -1.0
            else:
                continue
            f = sign * info.contact_force()
            f_W += f
            m_S_W += ts.cross(info.contact_point() - p_WS, f)
        R_SW = X_WS.rotation().inverse()
        output.SetFromVector(np.concatenate([R_SW @ f_W, R_SW @ m_S_W]))


def initial_q(scenario: Scenario, plant) -> np.ndarray:
    spec = get_robot(scenario.robot)
    if scenario.initial.q:
        if len(scenario.initial.q) != plant.num_positions():
            raise ScenarioError(
                f"initial.q needs {plant.num_positions()} values for robot "
                f"'{scenario.robot}', got {len(scenario.initial.q)}"
            )
        return pose_to_q(plant, scenario.initial.q)
    try:
        return spec.pose(plant, scenario.initial.pose)
    except KeyError as error:
        raise ScenarioError(f"initial.pose: {error}") from None


def make_trajectory(scenario: Scenario, X_WT0: RigidTransform):
    t = scenario.trajectory
    if t.kind == "hold":
        return tr.Hold(X_WT0)
    if t.kind == "quintic":
        R_delta = RollPitchYaw(np.deg2rad(t.rotation_rpy_deg)).ToRotationMatrix()
        X_end = RigidTransform(
            R_delta @ X_WT0.rotation(), X_WT0.translation() + np.array(t.displacement)
        )
        return tr.QuinticPointToPoint(X_WT0, X_end, t.duration, t.start_time)
    axes = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}[t.plane]
    u, w = np.eye(3)[axes[0]], np.eye(3)[axes[1]]
    if t.kind == "ellipse":
        center = RigidTransform(
            X_WT0.rotation(), X_WT0.translation() - t.semi_axes[0] * u
        )
        return tr.Ellipse(center, t.semi_axes, (u, w), t.period, 0.0, t.start_time)
    return tr.Sinusoid(X_WT0, t.amplitude, t.frequency, 0.0, t.start_time)


def _controller_plant(scenario: Scenario):
    """The controller's own model and context, with its mass error applied."""
    from pydrake.multibody.tree import BodyIndex, SpatialInertia

    plant = make_robot_plant(scenario.robot)
    context = plant.CreateDefaultContext()
    scale = scenario.controller_model.mass_scale
    if scale != 1.0:
        for i in range(1, plant.num_bodies()):  # every body but the world
            body = plant.get_body(BodyIndex(i))
            M_BBo_B = body.CalcSpatialInertiaInBodyFrame(context)
            body.SetSpatialInertiaInBodyFrame(
                context,
                SpatialInertia(
                    M_BBo_B.get_mass() * scale,
                    M_BBo_B.get_com(),
                    M_BBo_B.get_unit_inertia(),
                ),
            )
    return plant, context


def add_surfaces(scenario: Scenario, plant, p_WT0: np.ndarray) -> list:
    """Registers the scenario's plates on the world body; their top faces."""
    faces = []
    for s in scenario.environment.surfaces:
        top = np.array(
            [
                p_WT0[0] + s.offset_xy[0],
                p_WT0[1] + s.offset_xy[1],
                p_WT0[2] - s.gap_below_tool,
            ]
        )
        X_WB = RigidTransform(top - np.array([0.0, 0.0, s.size[2] / 2]))
        shape = Box(*s.size)
        props = ProximityProperties()
        if s.compliant:
            AddCompliantHydroelasticProperties(
                resolution_hint=min(s.size) / 2,
                hydroelastic_modulus=s.hydroelastic_modulus,
                properties=props,
            )
        else:
            AddRigidHydroelasticProperties(
                resolution_hint=min(s.size), properties=props
            )
        AddContactMaterial(
            dissipation=s.hunt_crossley_dissipation,
            friction=CoulombFriction(s.friction, s.friction),
            properties=props,
        )
        props.AddProperty("material", "relaxation_time", s.relaxation_time)
        world = plant.world_body()
        plant.RegisterCollisionGeometry(world, X_WB, shape, s.name, props)
        plant.RegisterVisualGeometry(
            world, X_WB, shape, s.name, np.array([0.55, 0.6, 0.65, 1.0])
        )
        faces.append((s.name, RigidTransform(top), np.array([0.0, 0.0, 1.0])))
    return faces


def build_station(scenario: Scenario, meshcat: Meshcat | None = None) -> Station:
    """The diagram of ``scenario`` (see the module docstring).

    Raises:
        ScenarioError: a frame, pose or size that does not fit the robot.
    """
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    add_robot(plant, scenario.robot)
    for name in (
        scenario.controller.operational_frame,
        scenario.controller.sensor_frame,
    ):
        if not plant.HasFrameNamed(name):
            raise ScenarioError(
                f"controller: unknown frame '{name}' for robot '{scenario.robot}'"
            )

    # The tool's initial pose (needed to place the references and surfaces)
    # from a throw-away kinematic copy of the robot.
    kin = make_robot_plant(scenario.robot)
    q0 = initial_q(scenario, kin)
    kin_context = kin.CreateDefaultContext()
    kin.SetPositions(kin_context, q0)
    X_WT0 = kin.GetFrameByName(scenario.controller.operational_frame).CalcPoseInWorld(
        kin_context
    )
    faces = add_surfaces(scenario, plant, X_WT0.translation())
    plant.Finalize()
    B = plant.MakeActuationMatrix()
    if B.shape[0] != B.shape[1] or not np.allclose(B, np.eye(B.shape[0])):
        raise ScenarioError(
            f"robot '{scenario.robot}': this builder needs one actuator per joint "
            "in joint order (fixed-base arms)"
        )

    controller_plant, controller_context = _controller_plant(scenario)
    try:
        controller = builder.AddSystem(
            OperationalSpaceController(
                controller_plant,
                scenario.controller,
                controller_context=controller_context,
            )
        )
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    controller.set_name("controller")
    sensor = builder.AddSystem(ForceTorqueSensor(plant, scenario.sensor))
    sensor.set_name("ft_sensor")
    trajectory = builder.AddSystem(TaskTrajectory(make_trajectory(scenario, X_WT0)))
    trajectory.set_name("task_trajectory")
    force_reference = builder.AddSystem(
        ForceReference(scenario.force_steps(), scenario.force.ramp_time)
    )
    force_reference.set_name("force_reference")

    builder.Connect(
        plant.get_state_output_port(), controller.GetInputPort("estimated_state")
    )
    for name in ("X_WT_desired", "V_WT_desired", "A_WT_desired"):
        builder.Connect(trajectory.GetOutputPort(name), controller.GetInputPort(name))
    builder.Connect(
        force_reference.get_output_port(), controller.GetInputPort("F_desired")
    )
    builder.Connect(
        plant.get_reaction_forces_output_port(), sensor.GetInputPort("reaction_forces")
    )
    builder.Connect(
        plant.get_body_poses_output_port(), sensor.GetInputPort("body_poses")
    )
    builder.Connect(
        sensor.GetOutputPort("wrench_measured"),
        controller.GetInputPort("wrench_measured"),
    )
    if any(s > 0 for s in scenario.sensor.noise_std):
        noise = builder.AddSystem(
            RandomSource(RandomDistribution.kGaussian, 6, scenario.sensor.period)
        )
        noise.set_name("sensor_noise")
        builder.Connect(noise.get_output_port(), sensor.GetInputPort("noise"))
    builder.Connect(
        controller.GetOutputPort("generalized_force"), plant.get_actuation_input_port()
    )

    # Loggers, sampled at the control rate.
    period = scenario.controller.period
    loggers = {}

    def log(name, port):
        sink = builder.AddSystem(VectorLogSink(port.size(), period))
        sink.set_name(f"log_{name}")
        builder.Connect(port, sink.get_input_port())
        loggers[name] = sink

    log("state", plant.get_state_output_port())
    log("tau", controller.GetOutputPort("generalized_force"))
    log("diagnostics", controller.GetOutputPort("diagnostics"))
    log("wrench_measured", sensor.GetOutputPort("wrench_measured"))
    log("F_desired", force_reference.get_output_port())
    log("V_desired", trajectory.GetOutputPort("V_WT_desired"))
    to_vector = builder.AddSystem(PoseToVector())
    builder.Connect(
        trajectory.GetOutputPort("X_WT_desired"), to_vector.get_input_port()
    )
    log("X_desired", to_vector.get_output_port())
    true_wrench = builder.AddSystem(TrueContactWrench(plant, scene_graph))
    true_wrench.set_name("true_contact_wrench")
    builder.Connect(
        plant.get_contact_results_output_port(),
        true_wrench.GetInputPort("contact_results"),
    )
    builder.Connect(
        plant.get_body_poses_output_port(), true_wrench.GetInputPort("body_poses")
    )
    builder.Connect(
        scene_graph.get_query_output_port(), true_wrench.GetInputPort("query_object")
    )
    log("wrench_true", true_wrench.get_output_port())

    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            scene_graph,
            meshcat,
            MeshcatVisualizerParams(
                role=Role.kIllustration, publish_period=1.0 / scenario.replay_fps
            ),
        )
    diagram = builder.Build()
    diagram.set_name(f"opspace_{scenario.robot}")
    return Station(
        diagram=diagram,
        plant=plant,
        scene_graph=scene_graph,
        controller=controller,
        sensor=sensor,
        trajectory=trajectory,
        force_reference=force_reference,
        q0=q0,
        X_WT0=X_WT0,
        loggers=loggers,
        visualizer=visualizer,
        meshcat=meshcat,
        surfaces=faces,
    )
