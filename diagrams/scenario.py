"""The scenario schema: one dataclass tree, loaded with ``yaml_load_typed``.

A scenario file (``apps/scenarios/NAME.scenario.yaml``) sets only what
differs from the defaults below; every default lives in exactly one field.
Unknown or misspelled keys are errors that name the key's full path, and
:meth:`Scenario.validate` names the first bad value.

Units: SI, angles in degrees where a field says ``_deg``.
"""

import dataclasses
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig

from opspace.systems.force_torque_sensor import ForceTorqueSensorConfig
from opspace.systems.operational_space_controller import (
    OperationalSpaceControllerConfig,
)

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "apps" / "scenarios"
SCENARIO_SUFFIX = ".scenario.yaml"


class ScenarioError(ValueError):
    """A scenario that cannot be loaded or built; the message names the field."""


@dataclass
class InitialConfig:
    """Where the robot starts."""

    # A named pose of the robot (see opspace.diagrams.robots).
    pose: str = "home"
    # Explicit joint values [deg revolute, m prismatic]; overrides `pose`.
    q: list[float] = field(default_factory=list)


@dataclass
class TrajectoryConfig:
    """The motion reference of the tool frame, relative to its initial pose."""

    # hold | quintic | ellipse | sinusoid
    kind: str = "hold"
    # When the motion starts [s].
    start_time: float = 0.0
    # quintic: duration [s], translation [m] and rotation (roll-pitch-yaw
    # about the world axes [deg]) from the initial pose.
    duration: float = 1.0
    displacement: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rotation_rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    # ellipse: semi-axes [m] along the first two world axes of `plane`
    # ("xy", "xz" or "yz"), lap time [s]; it starts at the initial pose.
    semi_axes: list[float] = field(default_factory=lambda: [0.1, 0.05])
    plane: str = "xy"
    period: float = 10.0
    # sinusoid: amplitude per world axis [m] and frequency [Hz].
    amplitude: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    frequency: float = 0.5


@dataclass
class ForceStepConfig:
    """From `time` on, the desired wrench is `wrench`."""

    time: float = 0.0  # [s]
    # [fx fy fz mx my mz] the tool exerts on the environment, in the tool
    # frame [N, N m].
    wrench: list[float] = field(default_factory=lambda: [0.0] * 6)


@dataclass
class ForceReferenceConfig:
    """The desired contact wrench."""

    # steps: the list below. square: `axis` alternates between `values`
    # every `interval` seconds from `start_time`.
    kind: str = "steps"
    steps: list[ForceStepConfig] = field(default_factory=lambda: [ForceStepConfig()])
    axis: int = 2  # 0..5 in [fx fy fz mx my mz]
    values: list[float] = field(default_factory=lambda: [20.0, 15.0])
    interval: float = 2.0  # [s]
    start_time: float = 0.0  # [s]
    # Blend between values over this time [s] (0 = jump).
    ramp_time: float = 0.0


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


@dataclass
class EnvironmentConfig:
    surfaces: list[SurfaceConfig] = field(default_factory=list)


@dataclass
class ControllerModelConfig:
    """How the controller's own model differs from the simulated robot."""

    # Every body's mass and inertia are multiplied by this (1 = exact).
    mass_scale: float = 1.0


@dataclass
class MetricsConfig:
    # Window after each force-reference change and after first contact that
    # the settled force error ignores [s].
    settle_time: float = 0.3
    # Half-width of the force band for force_in_band_fraction [N].
    force_band: float = 0.5
    # Contact counts as lost when the normal force stays below this [N].
    contact_threshold: float = 0.5


@dataclass
class Scenario:
    """One experiment: robot, references, controller, sensor, environment."""

    description: str = ""
    robot: str = "puma560"
    duration: float = 5.0  # [s]
    seed: int = 0  # for the sensor noise
    initial: InitialConfig = field(default_factory=InitialConfig)
    plant: MultibodyPlantConfig = field(
        default_factory=lambda: MultibodyPlantConfig(
            time_step=0.001, discrete_contact_approximation="sap"
        )
    )
    controller: OperationalSpaceControllerConfig = field(
        default_factory=OperationalSpaceControllerConfig
    )
    controller_model: ControllerModelConfig = field(
        default_factory=ControllerModelConfig
    )
    sensor: ForceTorqueSensorConfig = field(default_factory=ForceTorqueSensorConfig)
    trajectory: TrajectoryConfig = field(default_factory=TrajectoryConfig)
    force: ForceReferenceConfig = field(default_factory=ForceReferenceConfig)
    environment: EnvironmentConfig = field(default_factory=EnvironmentConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    # Meshcat replay frame rate [Hz].
    replay_fps: float = 30.0

    def validate(self) -> None:
        """Raises ScenarioError naming the first bad field."""
        from opspace.diagrams.robots import get_robot

        try:
            get_robot(self.robot)
        except KeyError as error:
            raise ScenarioError(f"robot: {error}") from None
        _positive("duration", self.duration)
        _positive("replay_fps", self.replay_fps)
        if not self.plant.time_step > 0:
            raise ScenarioError(
                f"plant.time_step must be > 0 (a discrete plant), got "
                f"{self.plant.time_step}"
            )
        try:
            self.controller.validate("controller")
            self.sensor.validate("sensor")
        except ValueError as error:
            raise ScenarioError(str(error)) from None
        _positive("controller_model.mass_scale", self.controller_model.mass_scale)
        t = self.trajectory
        kinds = ("hold", "quintic", "ellipse", "sinusoid")
        if t.kind not in kinds:
            raise ScenarioError(
                f"trajectory.kind must be one of {', '.join(kinds)}, got {t.kind!r}"
            )
        _positive("trajectory.duration", t.duration)
        _positive("trajectory.period", t.period)
        _nonnegative("trajectory.frequency", t.frequency)
        _nonnegative("trajectory.start_time", t.start_time)
        for name, size in (
            ("displacement", 3),
            ("rotation_rpy_deg", 3),
            ("semi_axes", 2),
            ("amplitude", 3),
        ):
            if len(getattr(t, name)) != size:
                raise ScenarioError(f"trajectory.{name} needs {size} values")
        if t.plane not in ("xy", "xz", "yz"):
            raise ScenarioError(
                f"trajectory.plane must be xy, xz or yz, got {t.plane!r}"
            )
        f = self.force
        if f.kind not in ("steps", "square"):
            raise ScenarioError(f"force.kind must be steps or square, got {f.kind!r}")
        for i, step in enumerate(f.steps):
            if len(step.wrench) != 6:
                raise ScenarioError(f"force.steps[{i}].wrench needs 6 values")
        if not 0 <= f.axis <= 5:
            raise ScenarioError(f"force.axis must be 0..5, got {f.axis}")
        _positive("force.interval", f.interval)
        _nonnegative("force.ramp_time", f.ramp_time)
        for i, s in enumerate(self.environment.surfaces):
            if len(s.size) != 3 or min(s.size) <= 0:
                raise ScenarioError(
                    f"environment.surfaces[{i}].size needs 3 positive values"
                )
            _positive(
                f"environment.surfaces[{i}].hydroelastic_modulus",
                s.hydroelastic_modulus,
            )
            for name in ("friction", "relaxation_time", "hunt_crossley_dissipation"):
                _nonnegative(f"environment.surfaces[{i}].{name}", getattr(s, name))
        _nonnegative("metrics.settle_time", self.metrics.settle_time)
        _positive("metrics.force_band", self.metrics.force_band)

    def force_steps(self) -> list[tuple[float, list[float]]]:
        """The force reference as (time, wrench) steps over the duration."""
        f = self.force
        if f.kind == "steps":
            return [(s.time, list(s.wrench)) for s in f.steps]
        steps = [(0.0, [0.0] * 6)] if f.start_time > 0 else []
        t, i = f.start_time, 0
        while t < self.duration:
            wrench = [0.0] * 6
            wrench[f.axis] = f.values[i % len(f.values)]
            steps.append((t, wrench))
            t += f.interval
            i += 1
        return steps


def _positive(name: str, value: float) -> None:
    if not value > 0:
        raise ScenarioError(f"{name} must be > 0, got {value}")


def _nonnegative(name: str, value: float) -> None:
    if not value >= 0:
        raise ScenarioError(f"{name} must be ≥ 0, got {value}")


# --------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------


def scenario_names() -> list[str]:
    """The scenarios shipped in apps/scenarios, sorted."""
    return sorted(
        p.name[: -len(SCENARIO_SUFFIX)]
        for p in SCENARIO_DIR.glob("*" + SCENARIO_SUFFIX)
    )


def scenario_path(name_or_file: str) -> Path:
    """A shipped scenario's file, or the given file."""
    candidate = SCENARIO_DIR / f"{name_or_file}{SCENARIO_SUFFIX}"
    if candidate.is_file():
        return candidate
    path = Path(name_or_file)
    if path.is_file():
        return path
    raise ScenarioError(
        f"no scenario '{name_or_file}': not a file and not one of "
        f"{', '.join(scenario_names())}"
    )


def load_scenario(name_or_file: str, scenario_text: str | None = None) -> Scenario:
    """Loads a scenario by name or file, applies ``scenario_text`` on top
    (any field, YAML), and validates it.

    Raises:
        ScenarioError: one line naming the unknown key or bad value.
    """
    path = scenario_path(name_or_file)
    scenario = _load_text(path.read_text(), Scenario(), str(path))
    if scenario_text:
        scenario = _load_text(scenario_text, scenario, "--scenario_text")
    scenario.validate()
    return scenario


def apply_overrides(scenario: Scenario, text: str, source: str) -> Scenario:
    """``scenario`` with the fields of the YAML ``text`` set, validated."""
    scenario = _load_text(text, scenario, source)
    scenario.validate()
    return scenario


def load_scenario_text(text: str) -> Scenario:
    """A scenario from YAML text alone (on top of the defaults), validated."""
    scenario = _load_text(text, Scenario(), "scenario text")
    scenario.validate()
    return scenario


def _load_text(text: str, defaults: Scenario, source: str) -> Scenario:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        first = str(error).splitlines()[0]
        raise ScenarioError(f"{source}: not valid YAML ({first})") from None
    if data is None:
        return defaults
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: a scenario is a mapping of fields")
    _check_keys(Scenario, data, "", source)
    try:
        return yaml_load_typed(schema=Scenario, data=text, defaults=defaults)
    except (RuntimeError, ValueError, TypeError) as error:
        message = " ".join(str(error).split())
        raise ScenarioError(f"{source}: {message}") from None


def _field_types(cls) -> dict[str, object] | None:
    if dataclasses.is_dataclass(cls):
        hints = typing.get_type_hints(cls)
        return {f.name: hints[f.name] for f in dataclasses.fields(cls)}
    fields = getattr(cls, "__fields__", None)  # pydrake's config structs
    if fields is not None:
        return {f.name: None for f in fields}
    return None


def _check_keys(cls, data, path: str, source: str) -> None:
    """Names the first key of ``data`` that ``cls`` does not have."""
    types = _field_types(cls)
    if types is None or not isinstance(data, dict):
        return
    for key, value in data.items():
        full = f"{path}.{key}" if path else str(key)
        if key not in types:
            known = ", ".join(types)
            raise ScenarioError(f"{source}: unknown key '{full}' (known: {known})")
        sub = types[key]
        if sub is None:
            continue
        origin = typing.get_origin(sub)
        if origin is list and isinstance(value, list):
            (item_type,) = typing.get_args(sub)
            for i, item in enumerate(value):
                _check_keys(item_type, item, f"{full}[{i}]", source)
        else:
            _check_keys(sub, value, full, source)
