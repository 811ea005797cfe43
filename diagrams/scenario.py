"""The scenario schema: one dataclass tree, loaded with ``yaml_load_typed``.

A scenario file (``apps/scenarios/NAME.scenario.yaml``) sets only what
differs from the defaults below; every default lives in exactly one field.
Unknown or misspelled keys are errors that name the key's full path, and
:meth:`Scenario.validate` names the first bad value.

Units: SI, angles in degrees where a field says ``_deg``.
"""

import dataclasses
import math
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig

from opspace.diagrams.scenario_faults import (  # noqa: F401 (re-exported)
    FaultsConfig,
    FaultWindow,
    SensorFault,
)
from opspace.diagrams.scenario_parts import (  # noqa: F401 (re-exported)
    BASE_JOINTS,
    BaseConfig,
    BaseEllipse,
    CanopyConfig,
    Ellipse,
    EnvironmentConfig,
    ForceReferenceConfig,
    ForceStep,
    Hold,
    JointPath,
    Quintic,
    QuinticToPose,
    ReferenceStart,
    ScenarioError,
    SineSweep,
    Sinusoid,
    Square,
    Steps,
    SurfaceConfig,
    TrajectoryConfig,
    VelocityServoConfig,
    Waypoints,
    _finite,
    _length,
    _nonnegative,
    _positive,
)
from opspace.systems.force_torque_sensor import ForceTorqueSensorConfig
from opspace.systems.operational_space_controller import (
    OperationalSpaceControllerConfig,
)
from opspace.systems.singularity_handler import SingularityHandlerConfig
from opspace.systems.virtual_joint_augmenter import VirtualJointsConfig

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "apps" / "scenarios"
SCENARIO_SUFFIX = ".scenario.yaml"


@dataclass
class InitialConfig:
    """Where the robot starts."""

    # A named pose of the robot (see opspace.diagrams.robots).
    pose: str = "home"
    # Explicit joint values [deg revolute, m prismatic]; overrides `pose`.
    q: list[float] = field(default_factory=list)


@dataclass
class ControllerModelConfig:
    """How the controller's own model differs from the simulated robot."""

    # Every body's mass and inertia are multiplied by this (1 = exact).
    mass_scale: float = 1.0
    # Joints whose rows and columns of the inertia matrix the controller
    # keeps diagonal only (§8.3: the XR4000 base's, "only modelled as having
    # diagonal terms").
    diagonal_inertia_joints: list[str] = field(default_factory=list)

    def validate(self, prefix: str) -> None:
        _positive(f"{prefix}.mass_scale", self.mass_scale)


@dataclass
class MetricsConfig:
    # Window after each force-reference change and after first contact that
    # the settled force error ignores [s].
    settle_time: float = 0.3
    # Half-width of the force band for force_in_band_fraction [N].
    force_band: float = 0.5
    # Contact counts as lost when the normal force stays below this [N].
    contact_threshold: float = 0.5

    def validate(self, prefix: str) -> None:
        _nonnegative(f"{prefix}.settle_time", self.settle_time)
        _positive(f"{prefix}.force_band", self.force_band)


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
    # The motion reference (!Hold, !Quintic, !Ellipse, !Sinusoid).
    trajectory: TrajectoryConfig = field(default_factory=Hold)
    # The force reference (!Steps, !Square).
    force: ForceReferenceConfig = field(default_factory=Steps)
    environment: EnvironmentConfig = field(default_factory=EnvironmentConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    # Meshcat replay frame rate [Hz].
    replay_fps: float = 30.0
    # Log period [s]: 0 logs every control tick; a multiple of the control
    # period decimates (long runs: about 1.7 MB per simulated second at
    # 1 kHz, a tenth at 10 ms; docs/reliability.md). The per-tick figures
    # (torque jumps) are then per log sample.
    log_period: float = 0.0
    # The singularity handler of ch. 5–6 between the references and the
    # controller; absent (null) by default: the plain OSF.
    singularity_handler: SingularityHandlerConfig | None = None
    # A velocity-controlled mobile base (ch. 8); absent: every joint is
    # torque controlled.
    base: BaseConfig | None = None
    # A moving target for the controller's null-space posture (§8.5.1).
    posture_reference: BaseEllipse | None = None
    # Virtual joints (ch. 7): extra columns of J that keep it full rank;
    # absent (null) by default.
    virtual_joints: VirtualJointsConfig | None = None
    # Every joint velocity controlled (§7.3.2: the controller's δq drives the
    # robot); absent: torque control.
    velocity_servo: VelocityServoConfig | None = None
    # Injected faults (reliability tests); none by default.
    faults: FaultsConfig = field(default_factory=FaultsConfig)

    def validate(self) -> None:
        """Raises ScenarioError naming the first bad field. Each section
        validates its own fields (``validate(prefix)`` next to them)."""
        from opspace.diagrams.robots import get_robot

        try:
            get_robot(self.robot)
        except KeyError as error:
            raise ScenarioError(f"robot: {error}") from None
        _check_finite(self, "")
        _positive("duration", self.duration)
        if self.duration > MAX_DURATION:
            raise ScenarioError(
                f"duration must be ≤ {MAX_DURATION:g} s, got {self.duration:g}"
            )
        if not 0 <= self.seed < 2**32:
            raise ScenarioError(f"seed must be in [0, 2^32), got {self.seed}")
        if self.log_period != 0.0:
            ratio = self.log_period / self.controller.period
            if not (1.0 <= ratio <= 1000 and abs(ratio - round(ratio)) < 1e-9):
                raise ScenarioError(
                    f"log_period must be 0 or a multiple (1 to 1000) of the "
                    f"control period {self.controller.period:g} s, got "
                    f"{self.log_period:g}"
                )
        _positive("replay_fps", self.replay_fps)
        if self.replay_fps > 1000:
            raise ScenarioError(f"replay_fps must be ≤ 1000, got {self.replay_fps:g}")
        if not 0 < self.plant.time_step <= 0.05:
            raise ScenarioError(
                f"plant.time_step must be in (0, 0.05] s (a discrete plant), got "
                f"{self.plant.time_step}"
            )
        for name, value, allowed in (
            ("plant.discrete_contact_approximation",
             self.plant.discrete_contact_approximation,
             ("", "tamsi", "sap", "similar", "lagged")),
            ("plant.contact_model", self.plant.contact_model,
             ("point", "hydroelastic", "hydroelastic_with_fallback")),
        ):  # fmt: skip
            if value not in allowed:
                raise ScenarioError(
                    f"{name} must be one of {', '.join(repr(a) for a in allowed)}, "
                    f"got {value!r}"
                )
        for name, period in (
            ("controller.period", self.controller.period),
            ("sensor.period", self.sensor.period),
        ):
            if not 0 < period <= 0.1:
                raise ScenarioError(f"{name} must be in (0, 0.1] s, got {period}")
        try:
            self.controller.validate("controller")
            self.sensor.validate("sensor")
            if self.singularity_handler is not None:
                self.singularity_handler.validate("singularity_handler")
            if self.virtual_joints is not None:
                self.virtual_joints.validate("virtual_joints")
        except ValueError as error:
            raise ScenarioError(str(error)) from None
        self.controller_model.validate("controller_model")
        if self.velocity_servo is not None:
            self.velocity_servo.validate("velocity_servo")
            if self.base is not None:
                raise ScenarioError(
                    "velocity_servo: a velocity-controlled base (base) and a "
                    "velocity servo on every joint exclude each other"
                )
        if self.base is not None:
            self.base.validate("base")
        if self.posture_reference is not None:
            self.posture_reference.validate("posture_reference")
        self.trajectory.validate("trajectory")
        self.force.validate("force")
        self.environment.validate("environment")
        self.faults.validate("faults")
        if self.faults.link_loss and self.base is None:
            raise ScenarioError(
                "faults.link_loss needs a velocity-controlled base (base)"
            )
        self.metrics.validate("metrics")

    def force_steps(self) -> list[tuple[float, list[float]]]:
        """The force reference as (time, wrench) steps over the duration."""
        return self.force.schedule(self.duration)


#: The longest run a scenario may ask for [s] (logs stay in memory: about
#: 0.2 MB per simulated second at 1 kHz, docs/reliability.md).
MAX_DURATION = 7200.0


def _check_finite(node, path: str) -> None:
    """Every number anywhere in the scenario is finite (NaN and ±inf name
    their field)."""
    if isinstance(node, bool):
        return
    if isinstance(node, float):
        if not math.isfinite(node):
            raise ScenarioError(f"{path} must be finite, got {node}")
    elif isinstance(node, (list, tuple)):
        for i, item in enumerate(node):
            _check_finite(item, f"{path}[{i}]")
    elif dataclasses.is_dataclass(node):
        for f in dataclasses.fields(node):
            child = f"{path}.{f.name}" if path else f.name
            _check_finite(getattr(node, f.name), child)
    elif type(node).__module__.startswith("pydrake"):
        for name in dir(node):  # a Drake config (MultibodyPlantConfig)
            if not name.startswith("_"):
                value = getattr(node, name)
                if isinstance(value, float):
                    _check_finite(value, f"{path}.{name}")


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
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as error:
        first = str(error).splitlines()[0]
        raise ScenarioError(f"{source}: not valid YAML ({first})") from None
    if node is None:
        raise ScenarioError(f"{source}: empty (a scenario is a mapping of fields)")
    if not isinstance(node, yaml.MappingNode):
        raise ScenarioError(f"{source}: a scenario is a mapping of fields")
    _check_node(Scenario, defaults, node, "", source)
    try:
        return yaml_load_typed(
            schema=Scenario, data=yaml.serialize(node), defaults=defaults
        )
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


def _variants(sub) -> tuple | None:
    """The classes of a tagged-union field type, or None."""
    if typing.get_origin(sub) in (typing.Union, types.UnionType):
        variants = tuple(a for a in typing.get_args(sub) if a is not type(None))
        if len(variants) > 1 and all(dataclasses.is_dataclass(v) for v in variants):
            return variants
    return None


def _check_node(cls, default, node, path: str, source: str) -> None:
    """Names the first key of the YAML ``node`` that ``cls`` does not have.

    A tagged union's mapping is checked against the variant its tag names;
    an untagged one keeps the variant the defaults hold (so that
    ``--scenario_text "trajectory: {duration: 2}"`` changes the duration of
    the scenario's quintic), and the tag is written into the node for
    ``yaml_load_typed``."""
    fields = _field_types(cls)
    if fields is None or not isinstance(node, yaml.MappingNode):
        return
    for key_node, value in node.value:
        key = key_node.value
        full = f"{path}.{key}" if path else str(key)
        if key not in fields:
            known = ", ".join(fields)
            hint = ""
            if key == "kind" and path in ("trajectory", "force"):
                hint = f"; {path} takes a tag, e.g. {path}: !{_TAG_EXAMPLE[path]}"
            raise ScenarioError(
                f"{source}: unknown key '{full}' (known: {known}){hint}"
            )
        sub = fields[key]
        if sub is None:
            continue
        sub_default = getattr(default, key, None) if default is not None else None
        variants = _variants(sub)
        if variants is not None:
            by_tag = {f"!{v.__name__}": v for v in variants}
            if value.tag in by_tag:
                chosen = by_tag[value.tag]
            elif value.tag.startswith("!") and not value.tag.startswith("!!"):
                raise ScenarioError(
                    f"{source}: {full}: unknown variant '{value.tag}' "
                    f"(known: {', '.join(by_tag)})"
                )
            else:
                chosen = type(sub_default) if sub_default is not None else variants[0]
                if isinstance(value, yaml.MappingNode):
                    value.tag = f"!{chosen.__name__}"
            if type(sub_default) is not chosen:
                sub_default = None
            _check_node(chosen, sub_default, value, full, source)
            continue
        origin = typing.get_origin(sub)
        if origin is list and isinstance(value, yaml.SequenceNode):
            (item_type,) = typing.get_args(sub)
            for i, item in enumerate(value.value):
                _check_node(item_type, None, item, f"{full}[{i}]", source)
        elif origin in (typing.Union, types.UnionType):  # Optional[config]
            inner = [a for a in typing.get_args(sub) if a is not type(None)]
            if len(inner) == 1:
                _check_node(inner[0], sub_default, value, full, source)
        else:
            _check_node(sub, sub_default, value, full, source)


_TAG_EXAMPLE = {"trajectory": "Quintic {duration: 3.0}", "force": "Square {}"}
