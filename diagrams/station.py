"""The station: the simulated world of a scenario, with no controller in it.

``make_station(scenario)`` returns a :class:`Station` whose ``diagram`` (named
``station``) holds the MultibodyPlant of the robot (the truth), the scene
(the scenario's plates or canopy), the F/T sensor with its seeded noise,
the true contact wrench and the tool's pose, in the manner of
manipulation's ``MakeHardwareStation``: an open diagram whose ports are
exported by name, so that a controller stack (``controller_stack.py``), a
logger or a visualizer joins it by connecting ports.

Exported ports (:data:`STATION_INPUTS`, :data:`STATION_OUTPUTS`):

=========================== ==================================================
``robot.actuation``         in: generalized force on every joint [N m, N]
                            (or, with a velocity-controlled base:)
``arm.actuation``           in: the arm's joint torques [N m]
``base.velocity_command``   in: the base's velocity command [m/s, m/s, rad/s]
                            into its servo (``BaseVelocityServo``)
                            (or, with every joint velocity controlled:)
``robot.velocity_command``  in: δq of every joint, tracked by the plant's
                            own PD-controlled actuators (no position gain)
``robot.state``             out: [q; v] of the plant
``ft_sensor.wrench_measured`` out: the F/T reading, [f; m] at S in S (the
                            environment on the tool, filtered, with noise;
                            with the scenario's injected sensor faults)
``ft_sensor.wrench_logged`` out: the reading the sensor latched at this tick
                            (what the controller read at it, with
                            ``sensor.sample_latency: false``); the loggers'
``contact.wrench_true``     out: the contact solver's wrench on the tool body,
                            [f; m] at S in S
``tool.pose``               out: X_WT of the operational frame (RigidTransform)
``plant.body_poses``        out: the plant's body poses
``plant.contact_results``   out: the plant's contact results
``scene.query_object``      out: SceneGraph's query object (visualizers)
``robot.net_actuation``     out: the generalized force the actuators apply
                            (PD terms included)
=========================== ==================================================

It builds and simulates with only ``robot.actuation`` fixed (a test does).
It reads the world's sections of the scenario (robot, plant, environment,
sensor, the hardware of the base's and the joints' velocity servos, the
sensor's faults) and the task section (the operational frame), never the
controller's (STYLE.md 17; a test builds it with the controller's sections
removed).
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
    CollisionFilterDeclaration,
    Ellipsoid,
    GeometrySet,
    Mesh,
    ProximityProperties,
    SceneGraphConfig,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, RandomSource

from opspace.analysis.canopy import Canopy
from opspace.analysis.canopy_mesh import MeshCanopy
from opspace.diagrams.canopy_files import load_mesh_canopy, resolve_mesh_path
from opspace.diagrams.robots import add_robot, get_robot, make_robot_plant, pose_to_q
from opspace.diagrams.scenario import Scenario
from opspace.systems.base_velocity_servo import BaseVelocityServo
from opspace.systems.force_torque_sensor import ForceTorqueSensor, connect_to_plant
from opspace.systems.frame_pose import FramePose
from opspace.systems.sensor_faults import SensorFaults
from opspace.systems.true_contact_wrench import TrueContactWrench

STATION_INPUTS = ("robot.actuation",)
STATION_OUTPUTS = (
    "robot.state",
    "ft_sensor.wrench_measured",
    "ft_sensor.wrench_logged",
    "contact.wrench_true",
    "tool.pose",
    "plant.body_poses",
    "plant.contact_results",
    "scene.query_object",
    "robot.net_actuation",
)


@dataclass(frozen=True)
class Surface:
    """A surface of the scene: its name, the pose of its top face's centre
    and its outward normal, both in the world."""

    name: str
    X_W_top: RigidTransform
    normal_W: np.ndarray


@dataclass
class Station:
    """The station's diagram and what a runner needs to start it."""

    diagram: object  # the Diagram named "station"
    plant: object  # its MultibodyPlant (the truth)
    scene_graph: object
    sensor: ForceTorqueSensor
    q0: np.ndarray  # the robot's initial configuration
    X_WT0: RigidTransform  # the operational frame's initial pose
    surfaces: list[Surface]
    canopy: Canopy | None = None  # its geometry, for the metrics

    def set_initial_state(self, root_context) -> None:
        """Puts the robot at ``q0`` (at rest) in a context of the root
        diagram that contains the station."""
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(plant_context, self.q0)
        # The sensor's filter at its reading of that state now, so that the
        # controller's first command (computed at initialization, when the
        # sensor's own initialization has not yet run) reads what the next
        # tick will: not a filter that starts at zero.
        self.sensor.set_initial_reading(
            self.sensor.GetMyMutableContextFromRoot(root_context)
        )


def initial_q(scenario: Scenario, plant) -> np.ndarray:
    """The scenario's initial configuration as the plant's q."""
    if scenario.initial.q:
        return pose_to_q(plant, scenario.initial.q)
    return get_robot(scenario.robot).pose(plant, scenario.initial.pose)


def initial_tool_pose(scenario: Scenario) -> tuple[np.ndarray, RigidTransform]:
    """q0 and X_WT0, from a throw-away kinematic copy of the robot."""
    kin = make_robot_plant(scenario.robot)
    q0 = initial_q(scenario, kin)
    context = kin.CreateDefaultContext()
    kin.SetPositions(context, q0)
    frame = kin.GetFrameByName(scenario.task.operational_frame)
    return q0, frame.CalcPoseInWorld(context)


def add_surfaces(scenario: Scenario, plant, p_WT0: np.ndarray) -> list[Surface]:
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
        hints = (min(s.size) / 2, min(s.size))  # (compliant, rigid)
        world = plant.world_body()
        plant.RegisterCollisionGeometry(
            world, X_WB, shape, s.name, _properties(s, *hints)
        )
        plant.RegisterVisualGeometry(
            world, X_WB, shape, s.name, np.array([0.55, 0.6, 0.65, 1.0])
        )
        faces.append(Surface(s.name, RigidTransform(top), np.array([0.0, 0.0, 1.0])))
    return faces


def _add_actuation(builder, scenario: Scenario, plant) -> list:
    """The station's actuation inputs: ``robot.actuation`` on every joint,
    or, with a velocity-controlled base, ``arm.actuation`` on the arm's
    joints and ``base.velocity_command`` into the base's servo (whose forces
    move the base's joints)."""
    if scenario.velocity_servo is not None:
        return [_add_velocity_servo(builder, scenario, plant)]
    if scenario.base is None:
        return [(plant.get_actuation_input_port(), "robot.actuation")]
    base, arm = scenario.base.velocity_indices(plant)
    nv = plant.num_velocities()
    limits = np.array(
        [
            plant.get_joint_actuator(i).effort_limit()
            for i in plant.GetJointActuatorIndices()
        ]
    )
    servo = builder.AddNamedSystem(
        "base_servo",
        BaseVelocityServo(plant.num_positions(), nv, base, limits[base],
                          scenario.base.servo,
                          plant.GetVelocityUpperLimits()[base]),
    )  # fmt: skip
    builder.Connect(plant.get_state_output_port(), servo.GetInputPort("state"))
    # u = S_base F_servo + S_arm τ_arm (B = I: actuators in joint order).
    to_u = builder.AddNamedSystem("actuation_mux", Adder(2, nv))
    S_base = np.zeros((nv, base.size))
    S_base[base, np.arange(base.size)] = 1.0
    S_arm = np.zeros((nv, arm.size))
    S_arm[arm, np.arange(arm.size)] = 1.0
    place_base = builder.AddNamedSystem("place_base_forces", MatrixGain(S_base))
    place_arm = builder.AddNamedSystem("place_arm_torques", MatrixGain(S_arm))
    builder.Connect(
        servo.GetOutputPort("generalized_force"), place_base.get_input_port()
    )
    builder.Connect(place_base.get_output_port(), to_u.get_input_port(0))
    builder.Connect(place_arm.get_output_port(), to_u.get_input_port(1))
    builder.Connect(to_u.get_output_port(), plant.get_actuation_input_port())
    return [
        (place_arm.get_input_port(), "arm.actuation"),
        (servo.GetInputPort("velocity_command"), "base.velocity_command"),
    ]


def _add_velocity_servo(builder, scenario: Scenario, plant):
    """``robot.velocity_command`` into the desired state [q_d; v_d] = [0; δq]
    of the PD-controlled actuators (the position gain is zero, so q_d does
    not matter)."""
    (instance,) = {
        plant.get_joint_actuator(i).joint().model_instance()
        for i in plant.GetJointActuatorIndices()
    }
    n = plant.num_actuated_dofs(instance)
    to_state = builder.AddNamedSystem(
        "velocity_to_desired_state",
        MatrixGain(np.vstack([np.zeros((n, n)), np.eye(n)])),
    )
    builder.Connect(
        to_state.get_output_port(), plant.get_desired_state_input_port(instance)
    )
    return (to_state.get_input_port(), "robot.velocity_command")


def _properties(c, compliant_hint=0.02, rigid_hint=0.02) -> ProximityProperties:
    """Hydroelastic contact properties of a surface or canopy config, its
    mesh's resolution hint [m] by its compliance (the canopy's 2 cm)."""
    props = ProximityProperties()
    if c.compliant:
        AddCompliantHydroelasticProperties(
            resolution_hint=compliant_hint,
            hydroelastic_modulus=c.hydroelastic_modulus, properties=props,
        )  # fmt: skip
    else:
        AddRigidHydroelasticProperties(resolution_hint=rigid_hint, properties=props)
    AddContactMaterial(
        dissipation=c.hunt_crossley_dissipation,
        friction=CoulombFriction(c.friction, c.friction),
        properties=props,
    )
    props.AddProperty("material", "relaxation_time", c.relaxation_time)
    return _with_scene_defaults(props)


#: (group, name) of each proximity property SceneGraph fills in from its
#: config's defaults where a geometry has none, and the default's field.
_DEFAULTED = (("hydroelastic", "hydroelastic_modulus", "hydroelastic_modulus"),
              ("hydroelastic", "resolution_hint", "resolution_hint"),
              ("hydroelastic", "slab_thickness", "slab_thickness"),
              ("material", "hunt_crossley_dissipation", "hunt_crossley_dissipation"),
              ("material", "relaxation_time", "relaxation_time"),
              ("material", "point_contact_stiffness", "point_stiffness"))  # fmt: skip


def _with_scene_defaults(props: ProximityProperties) -> ProximityProperties:
    """``props`` with the values SceneGraph's defaults would give the
    properties it lacks (``SceneGraphConfig().default_proximity_properties``:
    for a rigid geometry the modulus and the point-contact stiffness), set
    at registration. Otherwise every context made of the diagram fills them
    in and rebuilds that geometry's hydroelastic mesh and its bounding-volume
    tree: for the canopy 3–4 s a context (profiled: 27 % of a 3 s
    canopy_strip run), the same contact either way."""
    defaults = SceneGraphConfig().default_proximity_properties
    for group, name, field in _DEFAULTED:
        value = getattr(defaults, field)
        if value is not None and not props.HasProperty(group, name):
            props.AddProperty(group, name, value)
    return props


def place_canopy(scenario: Scenario, p_WT0: np.ndarray) -> Canopy | None:
    """The scenario's canopy placed in the world (its surface over
    ``tool_over`` lies ``gap_below_tool`` under the tool's start p_WT0), or
    None: what :func:`add_canopy` registers, as geometry only (the coverage
    job's planner reads its outline)."""
    c = scenario.environment.canopy
    if c is None:
        return None
    x, y = c.tool_over
    if c.mesh:
        canopy_C = load_mesh_canopy(c.mesh, "environment.canopy.mesh")
        z_surface = float(canopy_C.height(x, y))
        origin = np.array([p_WT0[0] - x, p_WT0[1] - y,
                           p_WT0[2] - c.gap_below_tool - z_surface])  # fmt: skip
        return canopy_C.placed(origin)
    a, b, h = c.semi_axes
    z_surface = h * np.sqrt(1.0 - (x / a) ** 2 - (y / b) ** 2)
    center = np.array(
        [p_WT0[0] - x, p_WT0[1] - y, p_WT0[2] - c.gap_below_tool - z_surface]
    )
    return Canopy(center, np.array([a, b, h]))


def jig_box(canopy) -> tuple[np.ndarray, np.ndarray, float]:
    """The jig under a placed canopy: (centre x–y, full size x–y, top z)."""
    if isinstance(canopy, MeshCanopy):
        return (canopy.center_W[:2], 2.1 * np.asarray(canopy.semi_axes[:2]),
                canopy.origin_W[2] + canopy.bottom_z_C - 0.002)  # fmt: skip
    a, b, _ = canopy.semi_axes
    return canopy.center_W[:2], np.array([1.2 * a, 1.2 * b]), canopy.center_W[2]


def add_canopy(scenario: Scenario, plant, p_WT0: np.ndarray) -> Canopy | None:
    """Registers the scenario's canopy (an ellipsoid's upper half shows; the
    lower half is inside the jig) on the world body, and the jig under it
    (for the picture only: no collision; the metrics check the base's
    clearance to it)."""
    c = scenario.environment.canopy
    canopy = place_canopy(scenario, p_WT0)
    if canopy is None:
        return None
    if c.mesh:
        shape = Mesh(str(resolve_mesh_path(c.mesh, "environment.canopy.mesh")))
        X_WC = RigidTransform(canopy.origin_W)
    else:
        shape = Ellipsoid(*canopy.semi_axes)
        X_WC = RigidTransform(canopy.center_W)
    plant.RegisterCollisionGeometry(
        plant.world_body(), X_WC, shape, c.name, _properties(c)
    )
    plant.RegisterVisualGeometry(
        plant.world_body(), X_WC, shape, c.name, np.array([0.75, 0.85, 0.95, 0.55])
    )
    center_xy, size_xy, top_z = jig_box(canopy)
    _add_jig(scenario, plant, c, center_xy, size_xy, top_z)
    return canopy


def canopy_geometries(plant, scene_graph, name: str) -> list:
    """The canopy's collision geometry ids (registered on the world body
    under the scenario's ``environment.canopy.name``)."""
    inspector = scene_graph.model_inspector()
    return [g for g in plant.GetCollisionGeometriesForBody(plant.world_body())
            if inspector.GetName(g) == name]  # fmt: skip


def _chassis_passes_under(scenario, plant, scene_graph) -> None:
    """No contact between the mobile base's chassis and the canopy: the
    canopy's collision shape is a whole ellipsoid (or a closed mesh), whose
    part under the rim stands in for the jig's support and is not there on
    a real canopy (a shell on a jig narrower than it); the chassis, below
    the rim, may drive under the overhang. Its clearance to the jig's box
    is what the metrics check (``coverage``)."""
    if not plant.HasBodyNamed("chassis"):
        return
    canopy_ids = canopy_geometries(plant, scene_graph, scenario.environment.canopy.name)
    chassis = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("chassis"))
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(
            GeometrySet(canopy_ids), GeometrySet(chassis)
        )
    )


def _add_jig(scenario, plant, c, center_xy, size_xy, top_z) -> None:
    """The jig under a canopy, to the floor: for the picture only."""
    floor = get_robot(scenario.robot).floor_z
    if top_z - floor > 0.05:
        jig = Box(size_xy[0], size_xy[1], top_z - floor)
        X_WJ = RigidTransform([center_xy[0], center_xy[1], (top_z + floor) / 2])
        grey = np.array([0.35, 0.36, 0.4, 1.0])
        plant.RegisterVisualGeometry(
            plant.world_body(), X_WJ, jig, f"{c.name}_jig", grey
        )


def make_station(scenario: Scenario) -> Station:
    """The station of ``scenario`` (see the module docstring).

    The scenario is validated (``Scenario.validate``): nothing is checked
    again here.
    """
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    add_robot(plant, scenario.robot)
    q0, X_WT0 = initial_tool_pose(scenario)
    if scenario.velocity_servo is not None:
        gains = PdControllerGains(p=0.0, d=scenario.velocity_servo.damping)
        for index in plant.GetJointActuatorIndices():
            plant.get_joint_actuator(index).set_controller_gains(gains)
    surfaces = add_surfaces(scenario, plant, X_WT0.translation())
    canopy = add_canopy(scenario, plant, X_WT0.translation())
    plant.Finalize()
    if canopy is not None:
        _chassis_passes_under(scenario, plant, scene_graph)

    actuation = _add_actuation(builder, scenario, plant)

    sensor = builder.AddNamedSystem(
        "ft_sensor", ForceTorqueSensor(plant, scenario.sensor)
    )
    connect_to_plant(builder, plant, sensor)
    if any(s > 0 for s in scenario.sensor.noise_std):
        noise = builder.AddNamedSystem(
            "sensor_noise",
            RandomSource(RandomDistribution.kGaussian, 6, scenario.sensor.period),
        )
        builder.Connect(noise.get_output_port(), sensor.GetInputPort("noise"))
    if any(s > 0 for s in scenario.sensor.drift_std):
        drift = builder.AddNamedSystem(
            "sensor_drift_noise",
            RandomSource(RandomDistribution.kGaussian, 6, scenario.sensor.period),
        )
        builder.Connect(drift.get_output_port(), sensor.GetInputPort("drift_noise"))
    reading = sensor.GetOutputPort("wrench_measured")
    logged = sensor.GetOutputPort("wrench_latched")
    if scenario.faults.sensor:
        faults = builder.AddNamedSystem(
            "sensor_faults",
            SensorFaults(scenario.faults.sensor, scenario.sensor.period),
        )
        builder.Connect(reading, faults.GetInputPort("wrench_in"))
        reading = logged = faults.GetOutputPort("wrench_out")
    true_wrench = builder.AddNamedSystem(
        "true_contact_wrench", TrueContactWrench(plant, scene_graph)
    )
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
    tool_pose = builder.AddNamedSystem(
        "tool_pose", FramePose(plant, scenario.task.operational_frame)
    )
    builder.Connect(
        plant.get_body_poses_output_port(), tool_pose.GetInputPort("body_poses")
    )

    for port, name in actuation:
        builder.ExportInput(port, name)
    for port, name in (
        (plant.get_state_output_port(), "robot.state"),
        (reading, "ft_sensor.wrench_measured"),
        (logged, "ft_sensor.wrench_logged"),
        (true_wrench.GetOutputPort("wrench"), "contact.wrench_true"),
        (tool_pose.GetOutputPort("X_WF"), "tool.pose"),
        (plant.get_body_poses_output_port(), "plant.body_poses"),
        (plant.get_contact_results_output_port(), "plant.contact_results"),
        (scene_graph.get_query_output_port(), "scene.query_object"),
        (plant.get_net_actuation_output_port(), "robot.net_actuation"),
    ):
        builder.ExportOutput(port, name)
    diagram = builder.Build()
    diagram.set_name("station")
    return Station(
        diagram=diagram,
        plant=plant,
        scene_graph=scene_graph,
        sensor=sensor,
        q0=q0,
        X_WT0=X_WT0,
        surfaces=surfaces,
        canopy=canopy,
    )
