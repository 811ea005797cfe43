"""BaseVelocityServo: a model of the Nomad XR4000's own velocity servo.

.. pydrake_system::

    name: BaseVelocityServo
    input_ports:
    - velocity_command
    - state
    output_ports:
    - generalized_force

The XR4000 takes only high-level velocity commands for its planar motion
(thesis §8.2); underneath, its computer servos eight motors at 500 Hz
(reference/README.md). Modelled here on the three planar joints
(base_x, base_y, base_theta) as a velocity loop with an acceleration and a
force limit, sampled at the servo's rate:

    v_c = limit_speed(v_cmd)
    a = clip(k_v (v_c − v) + k_i ∫(v_c − v) dt, ±a_max)
    F = clip(m̂ a, ±F_max)

with m̂ the servo's own estimate of what it moves (the base with the arm on
it), F_max the model's effort limits (600 N, 600 N, 150 N m; assumed, see
models/xr4000.urdf), and an integrator that holds while F saturates. The
arm's reaction on the base is a disturbance this loop rejects.

**Top speed.** The base's computer takes no command faster than its top
speeds, whatever the controller sends: ``limit_speed`` scales the planar
part (v_x, v_y) down, its direction kept, to the ellipse of the x and y
joints' velocity limits (with equal limits, as in the model: the planar
speed |(v_x, v_y)| to the top speed, whatever the heading), and clips ω
to its own (1.0 m/s and 2.0 rad/s in the model, assumed:
models/xr4000.urdf). A command within them is passed on bit for bit. What
is limited is the command: the velocity loop may still overshoot it. Without
it, a controller that had lost the task sent the base anything: in a
``canopy_strip`` asked for an hour with the drifting sensor, the wrist went
straight at about 840 s and from 960 s the base was sent 20–80 m/s
(docs/reliability.md). The base stage reports what was asked
(``base_command_top_speed_ratio_max``, a warning).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import LeafSystem

from opspace.analysis.validation import ConfigError


@dataclass
class BaseServoConfig:
    """Parameters of the base's velocity servo (assumed: the thesis and the
    public sources give none but the 500 Hz rate)."""

    rate: float = 500.0  # [Hz]
    # Velocity-loop gains [1/s] and [1/s²] per joint (x, y, θ).
    kv: list[float] = field(default_factory=lambda: [40.0, 40.0, 40.0])
    ki: list[float] = field(default_factory=lambda: [400.0, 400.0, 400.0])
    # Acceleration limit [m/s², m/s², rad/s²].
    acceleration_limit: list[float] = field(default_factory=lambda: [1.5, 1.5, 3.0])
    # What the servo thinks it moves [kg, kg, kg m²]: the base (120 kg,
    # Iz 5.8) with the arm and tool on it (about 50 kg, Iz about 5 kg m²).
    mass_estimate: list[float] = field(default_factory=lambda: [170.0, 170.0, 11.0])

    def validate(self, prefix: str = "base.servo") -> None:
        if not (math.isfinite(self.rate) and 0 < self.rate <= 100000):
            raise ConfigError(f"{prefix}.rate must be in (0, 1e5] Hz, got {self.rate}")
        for name in ("kv", "ki", "acceleration_limit", "mass_estimate"):
            values = getattr(self, name)
            if len(values) != 3:
                raise ConfigError(f"{prefix}.{name} needs 3 values (x, y, θ)")
            if not all(math.isfinite(v) and v >= 0 for v in values):
                raise ConfigError(f"{prefix}.{name} must be ≥ 0, got {values}")
        for name in ("acceleration_limit", "mass_estimate"):
            if not all(v > 0 for v in getattr(self, name)):
                raise ConfigError(f"{prefix}.{name} must be > 0")


def limit_speed(command, v_max) -> np.ndarray:
    """The command (v_x, v_y, ω) the base drives at: (v_x, v_y) divided by
    max(1, |(v_x / v_max[0], v_y / v_max[1])|) (its direction kept; within
    the limits, divided by exactly 1), ω clipped to ±v_max[2]. A NaN stays
    NaN; an infinite v_x or v_y points the command along its axes (the
    limit of its direction)."""
    x, y = float(command[0]), float(command[1])
    if math.isinf(x) or math.isinf(y):
        x = math.copysign(v_max[0], x) if math.isinf(x) else 0.0
        y = math.copysign(v_max[1], y) if math.isinf(y) else 0.0
    scale = max(1.0, math.hypot(x / v_max[0], y / v_max[1]))
    return np.array([x / scale, y / scale,
                     min(max(command[2], -v_max[2]), v_max[2])])  # fmt: skip


def top_speed_ratio(command, v_max) -> np.ndarray:
    """How far commands (v_x, v_y, ω) (3 × N) ask beyond the top speeds,
    by :func:`limit_speed`'s measure: the larger of
    |(v_x / v_max[0], v_y / v_max[1])| and |ω| / v_max[2] (above 1: limited)."""
    command = np.asarray(command, float)
    planar = np.hypot(command[0] / v_max[0], command[1] / v_max[1])
    return np.maximum(planar, np.abs(command[2]) / v_max[2])


def _clip(x: float, low: float, high: float) -> float:
    """One entry of ``np.clip`` on arrays, to the bit: NaN stays NaN, and
    on a tie the bound (as numpy's loop over arrays gives it, which tells
    −0.0 from +0.0; its scalar path and Python's min/max give x there)."""
    x = x if (x != x or x > low) else low
    return x if (x != x or x < high) else high


class BaseVelocityServo(LeafSystem):
    """See the module docstring.

    Args:
        num_positions, num_velocities: of the plant whose state feeds ``state``.
        base_velocity_indices: the base joints' entries of v (x, y, θ).
        force_limits: F_max per base joint [N, N, N m].
        config: a :class:`BaseServoConfig`.
        speed_limits: the top speeds (v_x, v_y, ω) [m/s, m/s, rad/s]
            (the plant's velocity limits of the base joints); None: none.
    """

    def __init__(self, num_positions, num_velocities, base_velocity_indices,
                 force_limits, config: BaseServoConfig,
                 speed_limits=None):  # fmt: skip
        super().__init__()
        self._config = config
        self._nq = num_positions
        self._indices = np.asarray(base_velocity_indices, dtype=int)
        self._F_max = np.asarray(force_limits, dtype=float)
        if speed_limits is None:
            speed_limits = np.full(3, np.inf)
        self._v_max = np.asarray(speed_limits, dtype=float)
        if self._v_max.shape != (3,) or not (self._v_max > 0).all():
            raise ValueError(f"speed_limits must be 3 values > 0, got {speed_limits}")
        self._kv = np.asarray(config.kv, float)
        self._ki = np.asarray(config.ki, float)
        self._a_max = np.asarray(config.acceleration_limit, float)
        self._m = np.asarray(config.mass_estimate, float)
        self._period = 1.0 / config.rate
        self._indices_list = [int(i) for i in self._indices]
        #: per axis (k_v, k_i, a_max, m̂, F_max), plain floats for _update
        gains = (self._kv, self._ki, self._a_max, self._m, self._F_max)
        self._axes = list(zip(*(np.broadcast_to(g, (3,)).tolist() for g in gains),
                              strict=True))  # fmt: skip
        self._command = self.DeclareVectorInputPort("velocity_command", 3)
        self._state = self.DeclareVectorInputPort(
            "state", num_positions + num_velocities
        )
        self._force = self.DeclareDiscreteState(3)
        self._integral = self.DeclareDiscreteState(3)
        self.DeclareStateOutputPort("generalized_force", self._force)
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=self._period, offset_sec=0.0, update=self._update
        )

    @property
    def config(self) -> BaseServoConfig:
        return self._config

    @property
    def speed_limits(self) -> np.ndarray:
        """The top speeds (v_x, v_y, ω) the command is limited to."""
        return self._v_max.copy()

    def _update(self, context, discrete_state) -> None:
        # Three axes in plain floats (numpy's per-call overhead on 3-vectors
        # was 50 of this update's 70 µs); the same operations in the same
        # order as the docstring's vector form, so the same doubles.
        v_all = self._state.Eval(context)[self._nq :].tolist()
        v = [v_all[i] for i in self._indices_list]
        command = limit_speed(self._command.Eval(context), self._v_max).tolist()
        integral = context.get_discrete_state(self._integral).value().tolist()
        period = self._period
        F, new_integral = [0.0] * 3, [0.0] * 3
        for j, (kv, ki, a_max, m, F_max) in enumerate(self._axes):
            error = command[j] - v[j]
            a = _clip(kv * error + ki * integral[j], -a_max, a_max)
            F_raw = m * a
            F[j] = _clip(F_raw, -F_max, F_max)
            # Conditional integration: hold the integral on a saturated axis.
            free = abs(F_raw) < F_max and abs(a) < a_max
            new_integral[j] = integral[j] + free * period * error
        discrete_state.get_mutable_value(self._integral)[:] = new_integral
        discrete_state.get_mutable_value(self._force)[:] = F
