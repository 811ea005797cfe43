"""The controller stack: references → (handler) → (augmenter) → OSF →
(base interface), one diagram built from the scenario's controller section.

``make_controller_stack(scenario, X_WT0)`` returns a :class:`ControllerStack`
whose ``diagram`` (named ``controller_stack``) reads the robot's state and the
F/T reading and writes the actuation. The stages it chains:

1. **references**: ``TaskTrajectory`` (the scenario's ``trajectory``, placed
   at the tool's initial pose X_WT0) and ``ForceReference`` (``force``);
2. **singularity handler** (ch. 5–6; ``task_reduction``, ``tau0``),
   **virtual-joint augmenter** (ch. 7; ``virtual_joints`` in, the
   controller's virtual share of τ and δq back): absent by default;
3. **OperationalSpaceController** on its own model of the robot
   (``controller_model``: a MultibodyPlant without the scene, optionally
   with mass error), never on the simulated plant;
4. **base velocity interface** (ch. 8; ``velocity_command``): absent.

A stage joins by connecting its ports to those of the stages around it (see
``_add_references`` and ``_add_controller``), not by editing one long
function.

Exported ports (:data:`STACK_INPUTS`, :data:`STACK_OUTPUTS`):

================================ =============================================
``robot.state``                  in: [q; v] (from the station)
``ft_sensor.wrench_measured``    in: [f; m] at S in S (from the station)
``robot.actuation``              out: τ for every joint (torque control)
``robot.velocity_command``       out (velocity_servo): δq for every joint
``controller.diagnostics``       out: see ``DIAGNOSTICS_NAMES``
``controller.velocity_command``  out: δq (Table 8.1)
``reference.X_WT_desired``       out: RigidTransform
``reference.V_WT_desired``       out: [v; ω] in W
``reference.A_WT_desired``       out: [v̇; ω̇] in W
``reference.F_desired``          out: [f; m] in T, on the environment
``handler.diagnostics``          out (with a handler): s_i, membership, ...
``virtual.state``                out (with virtual joints): [q_v; q̇_v]
``arm.actuation``                out (velocity-controlled base): the arm's τ
``base.velocity_command``        out (velocity-controlled base): the base's
                                 δq as the link delivers it
================================ =============================================

The ``reference.*`` outputs are what the controller tracks: the handler's
re-planned reference where it has one.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import BodyIndex, SpatialInertia
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from opspace.analysis.faults import NanReference
from opspace.analysis.trajectories import JointEllipse
from opspace.diagrams.robots import get_robot, make_robot_plant
from opspace.diagrams.scenario import ReferenceStart, Scenario, ScenarioError
from opspace.systems.base_velocity_interface import BaseVelocityInterface
from opspace.systems.force_reference import ForceReference
from opspace.systems.operational_space_controller import (
    OperationalSpaceController,
)
from opspace.systems.posture_reference import PostureReference
from opspace.systems.singularity_handler import SingularityHandler
from opspace.systems.task_trajectory import TaskTrajectory
from opspace.systems.virtual_joint_augmenter import VirtualJointAugmenter

STACK_INPUTS = ("robot.state", "ft_sensor.wrench_measured")
STACK_OUTPUTS = (
    "robot.actuation",
    "controller.diagnostics",
    "controller.velocity_command",
    "reference.X_WT_desired",
    "reference.V_WT_desired",
    "reference.A_WT_desired",
    "reference.F_desired",
)


@dataclass
class ControllerStack:
    """The stack's diagram and handles to its systems."""

    diagram: object  # the Diagram named "controller_stack"
    controller: OperationalSpaceController
    trajectory: TaskTrajectory
    force_reference: ForceReference
    handler: SingularityHandler | None = None
    augmenter: VirtualJointAugmenter | None = None


def controller_model(scenario: Scenario):
    """The controller's own model of the robot and its context, with the
    scenario's mass error applied (every body's mass × ``mass_scale``)."""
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


def _add_references(builder, scenario: Scenario, X_WT0: RigidTransform, q0):
    start = ReferenceStart(
        X_WT0, q0, make_robot_plant(scenario.robot),
        scenario.controller.operational_frame,
    )  # fmt: skip
    reference = scenario.trajectory.make(start)
    if scenario.faults.reference_nan:
        reference = NanReference(reference, scenario.faults.reference_nan)
    trajectory = builder.AddNamedSystem("task_trajectory", TaskTrajectory(reference))
    force_reference = builder.AddNamedSystem(
        "force_reference",
        ForceReference(scenario.force_steps(), scenario.force.ramp_time),
    )
    return trajectory, force_reference


@functools.cache
def robot_factors(robot: str):
    """The factors of det J that ``opspace identify`` finds for ``robot``:
    their texts and two functions of q, all values and their gradients."""
    from opspace.analysis.identification import Identifier, find_conditions

    ident = Identifier(get_robot(robot), make_robot_plant(robot))
    conditions, _ = find_conditions(ident)
    value, jacobian = ident.chain.lambdify_system([c.expr for c in conditions])
    return [c.text for c in conditions], value, jacobian


def _add_handler(builder, scenario: Scenario, trajectory, model):
    """The singularity handler (ch. 5–6) between the references and the
    controller, when the scenario configures one."""
    plant, context = model
    spec = get_robot(scenario.robot)
    try:
        handler = SingularityHandler(
            plant,
            scenario.singularity_handler,
            robot_factors(scenario.robot),
            trajectory.trajectory,
            operational_frame=scenario.controller.operational_frame,
            wrist_frame=spec.wrist_frame,
            period=scenario.controller.period,
            controller_context=context,
        )
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    builder.AddNamedSystem("singularity_handler", handler)
    for name in ("X_WT_desired", "V_WT_desired", "A_WT_desired"):
        builder.Connect(trajectory.GetOutputPort(name), handler.GetInputPort(name))
    return handler


def _add_controller(builder, scenario: Scenario, reference, force_reference, model):
    plant, context = model
    diagonal = []
    for name in scenario.controller_model.diagonal_inertia_joints:
        if not plant.HasJointNamed(name):
            raise ScenarioError(
                f"controller_model.diagonal_inertia_joints: robot "
                f"'{scenario.robot}' has no joint '{name}'"
            )
        diagonal.append(plant.GetJointByName(name).velocity_start())
    try:
        k = (
            0
            if scenario.virtual_joints is None
            else len(scenario.virtual_joints.joints)
        )
        controller = OperationalSpaceController(
            plant, scenario.controller, controller_context=context,
            diagonal_inertia_indices=diagonal, num_virtual_joints=k,
        )  # fmt: skip
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    builder.AddNamedSystem("controller", controller)
    for name in ("X_WT_desired", "V_WT_desired", "A_WT_desired"):
        builder.Connect(reference.GetOutputPort(name), controller.GetInputPort(name))
    builder.Connect(
        force_reference.GetOutputPort("F_desired"),
        controller.GetInputPort("F_desired"),
    )
    return controller


def _add_augmenter(builder, scenario: Scenario, controller, plant):
    """The virtual-joint augmenter (ch. 7) around the controller: columns
    and potential in, the virtual joints' share of the command back."""
    control = "velocity" if scenario.velocity_servo is not None else "torque"
    try:
        augmenter = VirtualJointAugmenter(
            plant, scenario.virtual_joints, scenario.controller.operational_frame,
            scenario.controller.period, control,
        )  # fmt: skip
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    builder.AddNamedSystem("virtual_joint_augmenter", augmenter)
    builder.Connect(
        augmenter.GetOutputPort("virtual_joints"),
        controller.GetInputPort("virtual_joints"),
    )
    for name in ("virtual_generalized_force", "virtual_velocity_command"):
        builder.Connect(controller.GetOutputPort(name), augmenter.GetInputPort(name))
    return augmenter


def _add_posture_reference(builder, scenario: Scenario, controller, plant, q0):
    """The moving null-space posture target of §8.5.1 (the base's ellipse)."""
    ellipse = scenario.posture_reference
    indices = []
    for name in ellipse.joints:
        if not plant.HasJointNamed(name):
            raise ScenarioError(
                f"posture_reference.joints: robot '{scenario.robot}' has no "
                f"joint '{name}'"
            )
        indices.append(plant.GetJointByName(name).position_start())
    reference = JointEllipse(
        q0, indices, ellipse.semi_axes, ellipse.period, ellipse.start_time,
        ellipse.laps,
    )  # fmt: skip
    system = builder.AddNamedSystem(
        "posture_reference",
        PostureReference(reference, plant.num_positions(), plant.num_velocities()),
    )
    builder.Connect(
        system.GetOutputPort("posture_desired"),
        controller.GetInputPort("posture_desired"),
    )
    return system


def _add_base_interface(builder, scenario: Scenario, controller, plant):
    """With a velocity-controlled base: the arm's share of τ, and the base's
    share of δq over the link (``BaseVelocityInterface``)."""
    base, arm = scenario.base.velocity_indices(plant, scenario.robot)
    nv = plant.num_velocities()
    interface = builder.AddNamedSystem(
        "base_interface",
        BaseVelocityInterface(nv, base, scenario.base.link, scenario.faults.link_loss),
    )
    builder.Connect(
        controller.GetOutputPort("velocity_command"),
        interface.GetInputPort("velocity_command"),
    )
    S_arm = np.zeros((arm.size, nv))
    S_arm[np.arange(arm.size), arm] = 1.0
    arm_torque = builder.AddNamedSystem("arm_torque", MatrixGain(S_arm))
    builder.Connect(
        controller.GetOutputPort("generalized_force"), arm_torque.get_input_port()
    )
    return [
        (arm_torque.get_output_port(), "arm.actuation"),
        (interface.GetOutputPort("base_velocity_command"), "base.velocity_command"),
    ]


def make_controller_stack(
    scenario: Scenario, X_WT0: RigidTransform, q0
) -> ControllerStack:
    """The controller stack of ``scenario`` (see the module docstring); q0
    and X_WT0 are the robot's initial configuration and the tool's pose
    there, where the references start.

    Raises:
        ScenarioError: a controller setting that does not fit the robot.
    """
    builder = DiagramBuilder()
    trajectory, force_reference = _add_references(builder, scenario, X_WT0, q0)
    model = controller_model(scenario)
    reference, handler = trajectory, None
    if scenario.singularity_handler is not None:
        handler = reference = _add_handler(builder, scenario, trajectory, model)
    controller = _add_controller(builder, scenario, reference, force_reference, model)
    if handler is not None:
        for name in ("task_reduction", "tau0"):
            builder.Connect(handler.GetOutputPort(name), controller.GetInputPort(name))
    augmenter = None
    if scenario.virtual_joints is not None:
        augmenter = _add_augmenter(builder, scenario, controller, model[0])
    if scenario.posture_reference is not None:
        _add_posture_reference(builder, scenario, controller, model[0], q0)
    mobile = []
    if scenario.base is not None:
        mobile = _add_base_interface(builder, scenario, controller, model[0])

    builder.ExportInput(controller.GetInputPort("estimated_state"), "robot.state")
    if handler is not None:
        builder.ConnectInput("robot.state", handler.GetInputPort("estimated_state"))
    if augmenter is not None:
        builder.ConnectInput("robot.state", augmenter.GetInputPort("estimated_state"))
    builder.ExportInput(
        controller.GetInputPort("wrench_measured"), "ft_sensor.wrench_measured"
    )
    outputs = [
        (reference.GetOutputPort("X_WT_desired"), "reference.X_WT_desired"),
        (reference.GetOutputPort("V_WT_desired"), "reference.V_WT_desired"),
        (reference.GetOutputPort("A_WT_desired"), "reference.A_WT_desired"),
    ]
    if handler is not None:
        outputs.append((handler.GetOutputPort("diagnostics"), "handler.diagnostics"))
    if augmenter is not None:
        outputs.append((augmenter.GetOutputPort("virtual_state"), "virtual.state"))
    outputs += mobile
    if scenario.velocity_servo is not None:
        command = (
            controller.GetOutputPort("velocity_command"),
            "robot.velocity_command",
        )
    else:
        command = (controller.GetOutputPort("generalized_force"), "robot.actuation")
    for port, name in (
        command,
        (controller.GetOutputPort("diagnostics"), "controller.diagnostics"),
        (controller.GetOutputPort("velocity_command"), "controller.velocity_command"),
        *outputs,
        (force_reference.GetOutputPort("F_desired"), "reference.F_desired"),
    ):
        builder.ExportOutput(port, name)
    diagram = builder.Build()
    diagram.set_name("controller_stack")
    return ControllerStack(
        diagram=diagram,
        controller=controller,
        trajectory=trajectory,
        force_reference=force_reference,
        handler=handler,
        augmenter=augmenter,
    )
