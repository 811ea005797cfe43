"""The mobile base stage (thesis ch. 8): ``base:``, a velocity-controlled
base.

The base's joints get no torque from the controller: the arm's share of τ
goes to the plant as ``arm.actuation``, and the base's share of the
velocity dual δq (Table 8.1) crosses the ``BaseVelocityInterface`` (the
base's 200 Hz clock, the link's delay and lost packets) as
``base.velocity_command`` to the XR4000's own velocity servo, which is the
station's (hardware: ``base.servo``). It logs the command as the servo gets
it, and reports the base's path length and its servo's tracking error, with
the picture of the base's path.
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.primitives import MatrixGain

from opspace.analysis.validation import ConfigError
from opspace.diagrams import plots
from opspace.diagrams.stage import Section, Stage
from opspace.systems.base_velocity_interface import (
    BaseLinkConfig,
    BaseVelocityInterface,
)
from opspace.systems.base_velocity_servo import BaseServoConfig, top_speed_ratio

#: The XR4000's planar joints (models/xr4000.urdf), in the servo's order.
BASE_JOINTS = ("base_x", "base_y", "base_theta")


@dataclass
class BaseConfig:
    """A velocity-controlled mobile base (§8.2–8.3): its joints get no torque
    from the controller; the base part of δq (Table 8.1) goes over the link
    to the base's own velocity servo."""

    link: BaseLinkConfig = field(default_factory=BaseLinkConfig)
    servo: BaseServoConfig = field(default_factory=BaseServoConfig)
    # The base's joints, in the order of the servo's axes (x, y, θ).
    joints: list[str] = field(default_factory=lambda: list(BASE_JOINTS))

    def validate(self, prefix: str) -> None:
        self.link.validate(f"{prefix}.link")
        self.servo.validate(f"{prefix}.servo")
        if len(self.joints) != 3:
            raise ConfigError(f"{prefix}.joints needs the 3 base joints (x, y, θ)")

    def velocity_indices(self, plant) -> tuple[np.ndarray, np.ndarray]:
        """(the base joints' entries of v, the other joints' entries) in
        ``plant`` (the simulated one or the controller's model)."""
        base = np.array([plant.GetJointByName(n).velocity_start() for n in self.joints])
        others = np.array([i for i in range(plant.num_velocities()) if i not in base])
        return base, others


class BaseStage(Stage):
    name = "base"
    # A velocity-controlled mobile base (ch. 8); absent: every joint is
    # torque controlled.
    sections = (Section("base", BaseConfig | None),)
    logs = (("base_command", "base.velocity_command"),)
    reference_logs = ("base_command",)

    def validate(self, scenario, model) -> None:
        for name in scenario.base.joints:
            if not model.HasJointNamed(name):
                raise ConfigError(
                    f"base.joints: robot '{scenario.robot}' has no joint '{name}' "
                    "(a velocity-controlled base needs a mobile robot, e.g. "
                    "puma560_xr4000)"
                )
        fastest = 1.0 / scenario.plant.time_step
        for name, rate in (("base.link.rate", scenario.base.link.rate),
                           ("base.servo.rate", scenario.base.servo.rate)):  # fmt: skip
            if rate > fastest * (1 + 1e-9):
                raise ConfigError(
                    f"{name} must be ≤ {fastest:g} Hz (1 / plant.time_step: "
                    f"nothing ticks faster than the plant steps), got {rate:g}"
                )
        if scenario.velocity_servo is not None:
            raise ConfigError(
                "velocity_servo: a velocity-controlled base (base) and a "
                "velocity servo on every joint exclude each other"
            )

    def after_controller(self, stack) -> None:
        scenario, controller = stack.scenario, stack.controller
        base, arm = scenario.base.velocity_indices(stack.plant)
        nv = stack.plant.num_velocities()
        interface = stack.add(
            "base_interface",
            BaseVelocityInterface(
                nv, base, scenario.base.link, scenario.faults.link_loss
            ),
        )
        stack.builder.Connect(
            controller.GetOutputPort("velocity_command"),
            interface.GetInputPort("velocity_command"),
        )
        S_arm = np.zeros((arm.size, nv))
        S_arm[np.arange(arm.size), arm] = 1.0
        arm_torque = stack.add("arm_torque", MatrixGain(S_arm))
        stack.builder.Connect(
            controller.GetOutputPort("generalized_force"), arm_torque.get_input_port()
        )
        stack.outputs += [
            (arm_torque.get_output_port(), "arm.actuation"),
            (interface.GetOutputPort("base_velocity_command"),
             "base.velocity_command"),
        ]  # fmt: skip
        stack.command_indices = arm

    def _indices(self, run):
        plant, nq = run.plant, run.nq
        joints = [plant.GetJointByName(j) for j in run.scenario.base.joints]
        return ([j.position_start() for j in joints],
                [nq + j.velocity_start() for j in joints])  # fmt: skip

    def series(self, run) -> None:
        iq, iv = self._indices(run)
        run.series["base_q"] = run.x[iq]
        run.series["base_v"] = run.x[iv]
        run.series["base_command"] = run.reference_log("base_command")

    def columns(self, run) -> dict:
        iq, iv = self._indices(run)
        xy = run.x[iq[:2]]
        if run.before is not None:  # the step from the span before's last
            xy = np.hstack([run.before["x"][iq[:2], None], xy])
        command = run.reference_log("base_command")
        error = command[:2] - run.x[iv[:2]]
        # what was asked against the top speeds the servo limits it to
        top = np.abs(run.plant.GetVelocityUpperLimits()[np.asarray(iv) - run.nq])
        ratio = top_speed_ratio(command, top)
        return {"step": np.linalg.norm(np.diff(xy, axis=1), axis=0),
                "velocity_error": np.linalg.norm(error, axis=0),
                "command_ratio": ratio, "limited": ratio > 1.0,
                "samples": np.ones(ratio.size)}  # fmt: skip

    folds = {"step": np.sum, "velocity_error": np.max, "command_ratio": np.max,
             "limited": np.sum, "samples": np.sum}  # fmt: skip

    def figures(self, columns, run) -> dict:
        samples = float(np.sum(columns["samples"]))
        return {
            "base_travel_m": float(np.sum(columns["step"])),
            "base_velocity_error_max": float(columns["velocity_error"].max()),
            "base_command_top_speed_ratio_max": float(columns["command_ratio"].max()),
            "base_command_limited_fraction": float(np.sum(columns["limited"]))
            / max(samples, 1.0),
        }

    def plots(self, out_dir, run, title) -> None:
        s = run.series
        plots.plot_base(out_dir, run.t, s["base_q"], s["base_v"], s["base_command"],
                        title)  # fmt: skip


STAGE = BaseStage()
