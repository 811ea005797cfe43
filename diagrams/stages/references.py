"""The references stage: the motion reference (``trajectory:``, a tagged
union: ``!Quintic {...}``, ``!SineSweep {...}``, ...) and the force reference
(``force:``, ``!Steps`` or ``!Square``), as the ``TaskTrajectory`` and
``ForceReference`` systems at the head of the controller stack. Every
scenario has it; the trajectory starts at the tool's initial pose.
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw

from opspace.analysis import trajectories as tr
from opspace.analysis.steered import SteeredPose, SteeredWrench
from opspace.analysis.validation import ConfigError
from opspace.analysis.validation import finite as _finite
from opspace.analysis.validation import length as _length
from opspace.analysis.validation import nonnegative as _nonnegative
from opspace.analysis.validation import positive as _positive
from opspace.diagrams.robots import make_robot_plant
from opspace.diagrams.stage import Section, Stage
from opspace.systems.force_reference import ForceReference
from opspace.systems.task_trajectory import TaskTrajectory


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
            raise ConfigError(f"{field_name} needs {n} values, got {len(values)}")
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

    def make(self, start: ReferenceStart) -> tr.HoldPose:
        """The reference, from the robot's initial state."""
        return tr.HoldPose(start.X_WT0)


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

    def make(self, start: ReferenceStart) -> tr.EllipsePath:
        """The reference, from the robot's initial state."""
        X_WT0 = start.X_WT0
        u, w = _plane_axes(self.plane)
        center = RigidTransform(
            X_WT0.rotation(), X_WT0.translation() - self.semi_axes[0] * u
        )
        return tr.EllipsePath(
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

    def make(self, start: ReferenceStart) -> tr.SinusoidPath:
        """The reference, from the robot's initial state."""
        return tr.SinusoidPath(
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
            raise ConfigError(f"{prefix}.q_end needs the end configuration")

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
            raise ConfigError(f"{prefix}.q_goal needs the goal configuration")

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
            raise ConfigError(
                f"{prefix}: give the waypoints as q_goals or as displacements "
                "(one of the two)"
            )
        count = len(self.q_goals or self.displacements)
        if len(self.durations) != count:
            raise ConfigError(
                f"{prefix}.durations needs one value per waypoint ({count}), "
                f"got {len(self.durations)}"
            )
        for value in self.durations:
            _positive(f"{prefix}.durations", value)
        for i, d in enumerate(self.displacements):
            _length(f"{prefix}.displacements[{i}]", d, 3)
            for value in d:
                _finite(f"{prefix}.displacements[{i}]", value)

    def make(self, start: ReferenceStart) -> tr.WaypointPath:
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
        return tr.WaypointPath(poses, self.durations, self.start_time, self.dwell)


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
    # The sweep starts, and its drift stops, over this long [s] with a
    # quintic smooth step (0: at full speed at once, a velocity step).
    ramp_time: float = 0.0

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.start_time", self.start_time)
        _length(f"{prefix}.velocity", self.velocity, 3)
        _length(f"{prefix}.amplitude", self.amplitude, 3)
        _frequency(f"{prefix}.frequency", self.frequency)
        _positive(f"{prefix}.drift_time", self.drift_time)
        _nonnegative(f"{prefix}.ramp_time", self.ramp_time)
        if self.ramp_time > self.drift_time:
            raise ConfigError(
                f"{prefix}.ramp_time ({self.ramp_time} s) must not exceed "
                f"{prefix}.drift_time ({self.drift_time} s)"
            )

    def make(self, start: ReferenceStart) -> tr.SineSweepPath:
        """The reference, from the robot's initial state."""
        return tr.SineSweepPath(
            start.X_WT0, self.velocity, self.amplitude, self.frequency,
            self.start_time, self.drift_time, self.ramp_time,
        )  # fmt: skip


@dataclass
class Steered:
    """A reference steered from outside (``opspace live``): it holds the
    initial pose until the app sets a target, then moves there within these
    speeds (``opspace.analysis.steered.SteeredPose``)."""

    max_speed: float = 0.25  # [m/s], mean over a move
    max_angular_speed: float = 1.0  # [rad/s]
    min_time: float = 0.3  # [s], the shortest move

    def validate(self, prefix: str) -> None:
        _positive(f"{prefix}.max_speed", self.max_speed)
        _positive(f"{prefix}.max_angular_speed", self.max_angular_speed)
        _positive(f"{prefix}.min_time", self.min_time)

    def make(self, start: ReferenceStart) -> SteeredPose:
        """The reference, from the robot's initial state."""
        return SteeredPose(start.X_WT0, self.max_speed, self.max_angular_speed,
                              self.min_time)  # fmt: skip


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
    | Steered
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
            raise ConfigError(f"{prefix}.steps needs at least one step")
        for i, step in enumerate(self.steps):
            _length(f"{prefix}.steps[{i}].wrench", step.wrench, 6)
            _finite(f"{prefix}.steps[{i}].time", step.time)
            if i and not step.time > self.steps[i - 1].time:
                raise ConfigError(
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
            raise ConfigError(f"{prefix}.axis must be 0..5, got {self.axis}")
        if not self.values:
            raise ConfigError(f"{prefix}.values needs at least one value")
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


@dataclass
class Held:
    """A desired wrench held until the app changes it (``opspace live``'s
    force slider), ramping to each new value
    (``opspace.analysis.steered.SteeredWrench``)."""

    # [fx fy fz mx my mz] on the environment, in the tool frame [N, N m].
    wrench: list[float] = field(default_factory=lambda: [0.0] * 6)
    ramp_time: float = 0.5  # [s]

    def validate(self, prefix: str) -> None:
        _length(f"{prefix}.wrench", self.wrench, 6)
        _nonnegative(f"{prefix}.ramp_time", self.ramp_time)

    def schedule(self, duration: float) -> list[tuple[float, list[float]]]:
        del duration
        return [(0.0, list(self.wrench))]


#: The force-reference variants; YAML selects one by its tag.
ForceReferenceConfig = Steps | Square | Held


def _plane_axes(plane: str) -> tuple[np.ndarray, np.ndarray]:
    axes = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}[plane]
    return np.eye(3)[axes[0]], np.eye(3)[axes[1]]


def _plane(name: str, plane: str) -> None:
    if plane not in ("xy", "xz", "yz"):
        raise ConfigError(f"{name} must be xy, xz or yz, got {plane!r}")


def _frequency(name: str, value: float) -> None:
    """A reference's frequency: ≥ 0 and at most 100 Hz (the references are
    sampled by a 1 kHz controller)."""
    if not 0 <= value <= 100.0:
        raise ConfigError(f"{name} must be in [0, 100] Hz, got {value}")


class ReferencesStage(Stage):
    """The references: always there (the trajectory and the force)."""

    name = "references"
    sections = (
        # The motion reference (!Hold, !Quintic, !Ellipse, !Sinusoid, ...).
        Section("trajectory", TrajectoryConfig, Hold),
        # The force reference (!Steps, !Square).
        Section("force", ForceReferenceConfig, Steps),
    )

    def active(self, scenario) -> bool:
        return True

    def validate(self, scenario, model) -> None:
        """Times the control rate can follow: a motion no shorter than one
        control period, a force that changes no faster than it, a lap that
        takes at least two ticks."""
        period, traj, force = scenario.task.period, scenario.trajectory, scenario.force
        durations = {
            "trajectory.duration": getattr(traj, "duration", None),
            "trajectory.period": getattr(traj, "period", None),
            "force.interval": getattr(force, "interval", None),
        }
        for i, value in enumerate(getattr(traj, "durations", [])):
            durations[f"trajectory.durations[{i}]"] = value
        ramp = getattr(traj, "ramp_time", None) if isinstance(traj, SineSweep) else None
        if ramp:
            durations["trajectory.ramp_time"] = ramp
        for name, value in durations.items():
            factor = 2 if name == "trajectory.period" else 1
            if value is not None and value < factor * period * (1 - 1e-9):
                raise ConfigError(
                    f"{name} must be ≥ {factor * period:g} s ("
                    f"{'two control periods' if factor == 2 else 'task.period'}:"
                    f" the control rate), got {value:g}"
                )

    def plan(self, stack) -> None:
        start = ReferenceStart(
            stack.X_WT0, stack.q0, make_robot_plant(stack.scenario.robot),
            stack.task.operational_frame,
        )  # fmt: skip
        stack.reference = stack.scenario.trajectory.make(start)

    def before_controller(self, stack) -> None:
        scenario = stack.scenario
        stack.reference_source = stack.add(
            "task_trajectory", TaskTrajectory(stack.reference)
        )
        steered = None
        if isinstance(scenario.force, Held):
            steered = SteeredWrench(scenario.force.wrench, scenario.force.ramp_time)
        stack.force_reference = stack.add(
            "force_reference",
            ForceReference(
                stack.force_steps or scenario.force.schedule(scenario.duration),
                scenario.force.ramp_time,
                schedule=steered,
            ),
        )


STAGE = ReferencesStage()
