"""The parts of the scenario schema: the trajectory and force variants
(tagged unions), the environment (plates, the canopy), the mobile base and
its posture target, and the validators they share. ``scenario.py`` composes
them into the ``Scenario`` and re-exports every name."""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw

from opspace.analysis import trajectories as tr
from opspace.systems.base_velocity_interface import BaseLinkConfig
from opspace.systems.base_velocity_servo import BaseServoConfig

#: The XR4000's planar joints (models/xr4000.urdf), in the servo's order.
BASE_JOINTS = ("base_x", "base_y", "base_theta")


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or built; the message names the field."""


# --------------------------------------------------------------------------
# The motion reference: a tagged union (``trajectory: !Quintic {...}``)
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class ReferenceStart:
    """What a trajectory variant is made from: the robot's initial
    configuration q0, the tool's pose there, and a plant of the robot."""

    X_WT0: RigidTransform
    q0: np.ndarray
    plant: object
    operational_frame: str

    def configuration(self, values, field_name: str) -> np.ndarray:
        """A configuration given in degrees / metres, one value a joint,
        as the plant's q; a wrong count names ``field_name``."""
        from opspace.analysis.task_space import pose_to_q

        n = self.plant.num_positions()
        if len(values) != n:
            raise ScenarioError(f"{field_name} needs {n} values, got {len(values)}")
        return pose_to_q(self.plant, values)

    def tool_pose_at(self, values, field_name: str) -> RigidTransform:
        """The operational frame's pose at the configuration ``values``
        (as :meth:`configuration` reads them)."""
        q = self.configuration(values, field_name)
        context = self.plant.CreateDefaultContext()
        self.plant.SetPositions(context, q)
        return self.plant.GetFrameByName(self.operational_frame).CalcPoseInWorld(
            context
        )


@dataclass
class Hold:
    """The tool holds its initial pose."""

    def validate(self, prefix: str) -> None:
        del prefix

    def make(self, start: ReferenceStart) -> tr.Hold:
        """The reference, from the robot's initial state."""
        return tr.Hold(start.X_WT0)


@dataclass
class Quintic:
    """Rest-to-rest point-to-point motion from the initial pose (quintic
    time scaling)."""

    start_time: float = 0.0  # [s]
    duration: float = 1.0  # [s]
    # Translation [m] and rotation (roll-pitch-yaw about the world axes
    # [deg]) of the end pose relative to the initial pose.
    displacement: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rotation_rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _positive(f"{prefix}.duration", self.duration)
        _length(f"{prefix}.displacement", self.displacement, 3)
        _length(f"{prefix}.rotation_rpy_deg", self.rotation_rpy_deg, 3)

    def make(self, start: ReferenceStart) -> tr.QuinticPointToPoint:
        """The reference, from the robot's initial state."""
        X_WT0 = start.X_WT0
        R_delta = RollPitchYaw(np.deg2rad(self.rotation_rpy_deg)).ToRotationMatrix()
        X_end = RigidTransform(
            R_delta @ X_WT0.rotation(),
            X_WT0.translation() + np.array(self.displacement),
        )
        return tr.QuinticPointToPoint(X_WT0, X_end, self.duration, self.start_time)


@dataclass
class Ellipse:
    """The position runs an ellipse that starts at the initial pose; fixed
    orientation."""

    start_time: float = 0.0  # [s]
    # Semi-axes [m] along the first and second world axis of `plane`.
    semi_axes: list[float] = field(default_factory=lambda: [0.1, 0.05])
    plane: str = "xy"  # "xy", "xz" or "yz"
    period: float = 10.0  # lap time [s]

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _length(f"{prefix}.semi_axes", self.semi_axes, 2)
        _plane(f"{prefix}.plane", self.plane)
        _positive(f"{prefix}.period", self.period)

    def make(self, start: ReferenceStart) -> tr.Ellipse:
        """The reference, from the robot's initial state."""
        X_WT0 = start.X_WT0
        u, w = _plane_axes(self.plane)
        center = RigidTransform(
            X_WT0.rotation(), X_WT0.translation() - self.semi_axes[0] * u
        )
        return tr.Ellipse(
            center, self.semi_axes, (u, w), self.period, 0.0, self.start_time
        )


@dataclass
class Sinusoid:
    """p(t) = p0 + A sin(2π f (t - t0)) per world axis; fixed orientation."""

    start_time: float = 0.0  # [s]
    amplitude: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m]
    frequency: float = 0.5  # [Hz]

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _length(f"{prefix}.amplitude", self.amplitude, 3)
        _frequency(f"{prefix}.frequency", self.frequency)

    def make(self, start: ReferenceStart) -> tr.Sinusoid:
        """The reference, from the robot's initial state."""
        return tr.Sinusoid(
            start.X_WT0, self.amplitude, self.frequency, 0.0, self.start_time
        )


@dataclass
class JointPath:
    """The tool path that a joint-space quintic from the initial
    configuration to `q_end` traces (feasible through singularities by
    construction: the thesis's "feasible path", §5.4.3)."""

    start_time: float = 0.0  # [s]
    duration: float = 1.0  # [s]
    # The end configuration [deg revolute, m prismatic], one value a joint.
    q_end: list[float] = field(default_factory=list)

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _positive(f"{prefix}.duration", self.duration)
        if not self.q_end:
            raise ScenarioError(f"{prefix}.q_end needs the end configuration")

    def make(self, start: ReferenceStart) -> tr.JointSpacePath:
        """The reference, from the robot's initial state."""
        q_end = start.configuration(self.q_end, "trajectory.q_end")
        return tr.JointSpacePath(
            start.plant, start.operational_frame, start.q0, q_end,
            self.duration, self.start_time,
        )  # fmt: skip


@dataclass
class QuinticToPose:
    """A task-space rest-to-rest quintic (straight line, fixed-axis
    rotation) from the initial pose to the tool's pose at the configuration
    `q_goal`: a goal given by where the arm should be, whatever the path
    the straight line makes the arm take."""

    start_time: float = 0.0  # [s]
    duration: float = 1.0  # [s]
    # The configuration whose tool pose is the goal [deg revolute, m
    # prismatic], one value a joint.
    q_goal: list[float] = field(default_factory=list)

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _positive(f"{prefix}.duration", self.duration)
        if not self.q_goal:
            raise ScenarioError(f"{prefix}.q_goal needs the goal configuration")

    def make(self, start: ReferenceStart) -> tr.QuinticPointToPoint:
        """The reference, from the robot's initial state."""
        X_goal = start.tool_pose_at(self.q_goal, "trajectory.q_goal")
        return tr.QuinticPointToPoint(
            start.X_WT0, X_goal, self.duration, self.start_time
        )


@dataclass
class Waypoints:
    """Rest-to-rest task-space quintics (straight lines, fixed-axis
    rotations) from the initial pose through waypoints, one segment each,
    with a rest before each: the tool's poses at the configurations
    `q_goals`, or the initial pose moved by `displacements` (world-frame
    translations from the initial position, orientation kept)."""

    start_time: float = 0.0  # [s]
    # The configurations whose tool poses are the waypoints [deg revolute,
    # m prismatic], one list a waypoint ...
    q_goals: list[list[float]] = field(default_factory=list)
    # ... or translations [m] of the initial pose, one list a waypoint.
    displacements: list[list[float]] = field(default_factory=list)
    durations: list[float] = field(default_factory=list)  # one a segment [s]
    dwell: float = 0.0  # rest before each segment [s]

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _nonnegative(f"{prefix}.dwell", self.dwell)
        if bool(self.q_goals) == bool(self.displacements):
            raise ScenarioError(
                f"{prefix}: give the waypoints as q_goals or as displacements "
                "(one of the two)"
            )
        count = len(self.q_goals or self.displacements)
        if len(self.durations) != count:
            raise ScenarioError(
                f"{prefix}.durations needs one value per waypoint ({count}), "
                f"got {len(self.durations)}"
            )
        for value in self.durations:
            _positive(f"{prefix}.durations", value)
        for i, d in enumerate(self.displacements):
            _length(f"{prefix}.displacements[{i}]", d, 3)
            for value in d:
                _finite(f"{prefix}.displacements[{i}]", value)

    def make(self, start: ReferenceStart) -> tr.Waypoints:
        """The reference, from the robot's initial state."""
        poses = [start.X_WT0]
        if self.displacements:
            p0, R0 = start.X_WT0.translation(), start.X_WT0.rotation()
            poses += [
                RigidTransform(R0, p0 + np.asarray(d)) for d in self.displacements
            ]
        else:
            poses += [
                start.tool_pose_at(values, f"trajectory.q_goals[{i}]")
                for i, values in enumerate(self.q_goals)
            ]
        return tr.Waypoints(poses, self.durations, self.start_time, self.dwell)


@dataclass
class SineSweep:
    """A polishing sweep: p(t) = p0 + v (t - t0) + A sin(2π f (t - t0)) per
    world axis, from the initial pose, at a fixed orientation."""

    start_time: float = 0.0  # [s]
    velocity: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m/s]
    amplitude: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m]
    frequency: float = 0.1  # [Hz]
    # The drift stops after this long [s] (the sweep goes on in place).
    drift_time: float = 1.0e9

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _length(f"{prefix}.velocity", self.velocity, 3)
        _length(f"{prefix}.amplitude", self.amplitude, 3)
        _frequency(f"{prefix}.frequency", self.frequency)
        _positive(f"{prefix}.drift_time", self.drift_time)

    def make(self, start: ReferenceStart) -> tr.SineSweep:
        """The reference, from the robot's initial state."""
        return tr.SineSweep(
            start.X_WT0, self.velocity, self.amplitude, self.frequency,
            self.start_time, self.drift_time,
        )  # fmt: skip


#: The trajectory variants; YAML selects one by its tag.
TrajectoryConfig = (
    Hold
    | Quintic
    | Ellipse
    | Sinusoid
    | JointPath
    | QuinticToPose
    | SineSweep
    | Waypoints
)


# --------------------------------------------------------------------------
# The force reference: a tagged union (``force: !Square {...}``)
# --------------------------------------------------------------------------


@dataclass
class ForceStep:
    """From `time` on, the desired wrench is `wrench`."""

    time: float = 0.0  # [s]
    # [fx fy fz mx my mz] the tool exerts on the environment, in the tool
    # frame [N, N m].
    wrench: list[float] = field(default_factory=lambda: [0.0] * 6)


@dataclass
class Steps:
    """A list of steps (the first one's wrench also holds before its time)."""

    steps: list[ForceStep] = field(default_factory=lambda: [ForceStep()])
    # Blend between values over this time [s] (0 = jump).
    ramp_time: float = 0.0

    def validate(self, prefix: str) -> None:
        if not self.steps:
            raise ScenarioError(f"{prefix}.steps needs at least one step")
        for i, step in enumerate(self.steps):
            _length(f"{prefix}.steps[{i}].wrench", step.wrench, 6)
            _finite(f"{prefix}.steps[{i}].time", step.time)
            if i and not step.time > self.steps[i - 1].time:
                raise ScenarioError(
                    f"{prefix}.steps[{i}].time must be later than the step "
                    f"before, got {step.time}"
                )
        _nonnegative(f"{prefix}.ramp_time", self.ramp_time)

    def schedule(self, duration: float) -> list[tuple[float, list[float]]]:
        """(time, wrench) steps."""
        del duration
        return [(s.time, list(s.wrench)) for s in self.steps]


@dataclass
class Square:
    """One axis alternates between `values` every `interval` seconds from
    `start_time` (zero wrench before it)."""

    axis: int = 2  # 0..5 in [fx fy fz mx my mz]
    values: list[float] = field(default_factory=lambda: [20.0, 15.0])  # [N, N m]
    interval: float = 2.0  # [s]
    start_time: float = 0.0  # [s]
    # Blend between values over this time [s] (0 = jump).
    ramp_time: float = 0.0

    def validate(self, prefix: str) -> None:
        if not 0 <= self.axis <= 5:
            raise ScenarioError(f"{prefix}.axis must be 0..5, got {self.axis}")
        if not self.values:
            raise ScenarioError(f"{prefix}.values needs at least one value")
        _positive(f"{prefix}.interval", self.interval)
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _nonnegative(f"{prefix}.ramp_time", self.ramp_time)

    def schedule(self, duration: float) -> list[tuple[float, list[float]]]:
        """(time, wrench) steps over ``duration``."""
        steps = [(0.0, [0.0] * 6)] if self.start_time > 0 else []
        t, i = self.start_time, 0
        while t < duration:
            wrench = [0.0] * 6
            wrench[self.axis] = self.values[i % len(self.values)]
            steps.append((t, wrench))
            t += self.interval
            i += 1
        return steps


#: The force-reference variants; YAML selects one by its tag.
ForceReferenceConfig = Steps | Square


@dataclass
class SurfaceConfig:
    """A flat plate welded to the world, its top face horizontal."""

    name: str = "plate"
    # Size [m]: x, y and thickness.
    size: list[float] = field(default_factory=lambda: [0.4, 0.4, 0.05])
    # The top face's centre is this far below the tool point's initial
    # position [m] (positive: a gap) and offset in x, y from it [m].
    gap_below_tool: float = 0.005
    offset_xy: list[float] = field(default_factory=lambda: [0.0, 0.0])
    # Contact: rigid hydroelastic by default (the pad is the compliant side).
    compliant: bool = False
    hydroelastic_modulus: float = 1.0e7  # [Pa], when compliant
    friction: float = 0.3  # [-] Coulomb coefficient (static = dynamic)
    # Contact dissipation. Which one acts depends on the plant's
    # discrete_contact_approximation: "sap" (the default) uses the linear
    # model's relaxation time, "lagged", "similar" and "tamsi" Hunt & Crossley
    # (Drake issue #17087, PR #21294). 0.1 s is Drake's own default for
    # hydroelastic contact under SAP.
    relaxation_time: float = 0.1  # [s], sap
    hunt_crossley_dissipation: float = 5.0  # [s/m], lagged / similar / tamsi

    def validate(self, prefix: str) -> None:
        if len(self.size) != 3 or min(self.size) <= 0:
            raise ScenarioError(f"{prefix}.size needs 3 positive values")
        _positive(f"{prefix}.hydroelastic_modulus", self.hydroelastic_modulus)
        for name in ("friction", "relaxation_time", "hunt_crossley_dissipation"):
            _nonnegative(f"{prefix}.{name}", getattr(self, name))


@dataclass
class CanopyConfig:
    """An aircraft canopy on its jig: the upper half of an ellipsoid welded
    to the world, its axes along the world's (a doubly curved shell; the
    controller knows nothing of it). Placed so that the point of its surface
    at `tool_over` (x, y from its centre) lies `gap_below_tool` under the
    tool's initial position."""

    name: str = "canopy"
    # Semi-axes [m] along world x (length), y (width), z (height): 2.4 m x
    # 0.9 m x 0.35 m, about a fighter's canopy, longer than the PUMA reaches.
    semi_axes: list[float] = field(default_factory=lambda: [1.2, 0.45, 0.35])
    tool_over: list[float] = field(default_factory=lambda: [0.0, 0.0])  # [m]
    gap_below_tool: float = 0.003  # [m]
    # Contact, as a surface's: rigid hydroelastic (the pad is compliant).
    compliant: bool = False
    hydroelastic_modulus: float = 1.0e7  # [Pa], when compliant
    friction: float = 0.3
    relaxation_time: float = 0.1  # [s], sap
    hunt_crossley_dissipation: float = 5.0  # [s/m]

    def validate(self, prefix: str) -> None:
        _length(f"{prefix}.semi_axes", self.semi_axes, 3)
        if not all(math.isfinite(v) and 0.05 <= v <= 10 for v in self.semi_axes):
            raise ScenarioError(
                f"{prefix}.semi_axes must be in [0.05, 10] m, got {self.semi_axes}"
            )
        _length(f"{prefix}.tool_over", self.tool_over, 2)
        a, b, _ = self.semi_axes
        x, y = self.tool_over
        if not (x / a) ** 2 + (y / b) ** 2 < 0.95:
            raise ScenarioError(
                f"{prefix}.tool_over {self.tool_over} is not over the canopy"
            )
        _finite(f"{prefix}.gap_below_tool", self.gap_below_tool)
        _positive(f"{prefix}.hydroelastic_modulus", self.hydroelastic_modulus)
        for name in ("friction", "relaxation_time", "hunt_crossley_dissipation"):
            _nonnegative(f"{prefix}.{name}", getattr(self, name))


@dataclass
class EnvironmentConfig:
    surfaces: list[SurfaceConfig] = field(default_factory=list)
    canopy: CanopyConfig | None = None

    def validate(self, prefix: str) -> None:
        for i, surface in enumerate(self.surfaces):
            surface.validate(f"{prefix}.surfaces[{i}]")
        if self.canopy is not None:
            self.canopy.validate(f"{prefix}.canopy")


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
        try:
            self.link.validate(f"{prefix}.link")
            self.servo.validate(f"{prefix}.servo")
        except ValueError as error:
            raise ScenarioError(str(error)) from None
        if len(self.joints) != 3:
            raise ScenarioError(f"{prefix}.joints needs the 3 base joints (x, y, θ)")

    def velocity_indices(self, plant, robot: str) -> tuple[np.ndarray, np.ndarray]:
        """(the base joints' entries of v, the other joints' entries) in
        ``plant`` (the simulated one or the controller's model)."""
        for name in self.joints:
            if not plant.HasJointNamed(name):
                raise ScenarioError(
                    f"base.joints: robot '{robot}' has no joint '{name}' (a "
                    "velocity-controlled base needs a mobile robot, e.g. "
                    "puma560_xr4000)"
                )
        base = np.array([plant.GetJointByName(n).velocity_start() for n in self.joints])
        others = np.array([i for i in range(plant.num_velocities()) if i not in base])
        return base, others


@dataclass
class VelocityServoConfig:
    """Every joint of the robot velocity controlled (the §7.3.2 kinematic
    control), by the plant's own implicit PD on each actuator with no
    position gain: τ = damping (δq - q̇) (Drake's PD-controlled actuators)."""

    # [N m s/rad or N s/m], one value for every joint.
    damping: float = 500.0

    def validate(self, prefix: str) -> None:
        if not (math.isfinite(self.damping) and 0 < self.damping <= 1e7):
            raise ScenarioError(
                f"{prefix}.damping must be in (0, 1e7], got {self.damping}"
            )


@dataclass
class BaseEllipse:
    """A null-space posture target in which the base runs an ellipse from
    its initial position (§8.5.1), one lap (or `laps`) at rest at both ends."""

    # Semi-axes [m] along the two joints; the base starts at the vertex of
    # the first: a > 0 puts the ellipse on the -x side of the start, a < 0
    # on the +x side (towards a tool ahead of the base).
    semi_axes: list[float] = field(default_factory=lambda: [-0.2, 0.07])
    period: float = 30.0  # lap time [s]
    start_time: float = 0.5  # [s]
    laps: int = 1
    joints: list[str] = field(default_factory=lambda: ["base_x", "base_y"])

    def validate(self, prefix: str) -> None:
        _length(f"{prefix}.semi_axes", self.semi_axes, 2)
        for value in self.semi_axes:
            _finite(f"{prefix}.semi_axes", value)
        _positive(f"{prefix}.period", self.period)
        _nonnegative(f"{prefix}.start_time", self.start_time)
        if not 1 <= self.laps <= 1000:
            raise ScenarioError(f"{prefix}.laps must be 1..1000, got {self.laps}")
        _length(f"{prefix}.joints", self.joints, 2)


def _positive(name: str, value: float) -> None:
    if not value > 0:
        raise ScenarioError(f"{name} must be > 0, got {value}")


def _nonnegative(name: str, value: float) -> None:
    if not value >= 0:
        raise ScenarioError(f"{name} must be ≥ 0, got {value}")


def _frequency(name: str, value: float) -> None:
    """A reference's frequency: ≥ 0 and at most 100 Hz (the references are
    sampled by a 1 kHz controller)."""
    if not 0 <= value <= 100.0:
        raise ScenarioError(f"{name} must be in [0, 100] Hz, got {value}")


def _finite(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise ScenarioError(f"{name} must be finite, got {value}")


def _length(name: str, values: list, size: int) -> None:
    if len(values) != size:
        raise ScenarioError(f"{name} needs {size} values, got {len(values)}")


def _plane_axes(plane: str) -> tuple[np.ndarray, np.ndarray]:
    axes = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}[plane]
    return np.eye(3)[axes[0]], np.eye(3)[axes[1]]


def _plane(name: str, plane: str) -> None:
    if plane not in ("xy", "xz", "yz"):
        raise ScenarioError(f"{name} must be xy, xz or yz, got {plane!r}")
