"""ForceTorqueSensor: a six-axis F/T sensor between the arm and the tool.

.. pydrake_system::

    name: ForceTorqueSensor
    input_ports:
    - reaction_forces
    - body_poses
    - noise (optional)
    output_ports:
    - wrench_measured

Reads the plant's reaction wrench at the weld between ``link6`` and the tool
body ``ft_sensor`` (the arm's pull on the tool, F_CJc_Jc), and turns it into
what the thesis's controller consumes: the wrench the *environment* exerts on
the end-effector, at the origin of the sensor frame S, expressed in S,
ordered [f; m] (2.9: f_contact = -f_sensor). For the tool body, quasi-static
balance gives F_env = -F_joint - F_gravity; the tool's own weight F_gravity
(mass and centre of mass of the tool body, gravity from the plant) is
subtracted when ``compensate_tool_weight`` is on, as a JR3 is zeroed with its
tool attached. The tool's inertial forces (m a) are not compensated: at the
pad's accelerations they stay below a few tenths of a newton.

Then bias and seeded Gaussian noise (from the ``noise`` port: unit-variance
samples, scaled by ``noise_std``) are added, and the reading passes a
first-order low-pass filter sampled at ``period``:

    y_k = y_{k-1} + α (x_k - y_{k-1}),  α = 1 - exp(-2π f_c T),

whose unit-step response is 1 - (1 - α)^k after k samples (time constant
1 / (2π f_c)). The thesis says only that its JR3 was read "with a low pass
filter" (§8.3); we take f_c = 125 Hz by default, a cutoff that leaves ~4° of
phase lag at the 7 Hz (45 rad/s) closed-loop bandwidth of §8.3.
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import LeafSystem

from opspace.analysis import task_space as ts


@dataclass
class ForceTorqueSensorConfig:
    """Parameters of the ForceTorqueSensor."""

    # Sample period [s].
    period: float = 0.001
    # First-order low-pass cutoff [Hz]; 0 turns the filter off.
    cutoff_frequency: float = 125.0
    # Constant bias added to the reading, [fx fy fz mx my mz] in S [N, N m].
    bias: list[float] = field(default_factory=lambda: [0.0] * 6)
    # Standard deviation of the Gaussian noise per axis [N, N m]; needs the
    # noise port connected (the scenario builder wires a seeded RandomSource).
    noise_std: list[float] = field(default_factory=lambda: [0.0] * 6)
    # Subtract the tool's own weight (the sensor is zeroed with the tool on).
    compensate_tool_weight: bool = True

    def validate(self, prefix: str = "sensor") -> None:
        if not self.period > 0:
            raise ValueError(f"{prefix}.period must be > 0, got {self.period}")
        if self.cutoff_frequency < 0:
            raise ValueError(
                f"{prefix}.cutoff_frequency must be ≥ 0, got {self.cutoff_frequency}"
            )
        for name in ("bias", "noise_std"):
            if len(getattr(self, name)) != 6:
                raise ValueError(f"{prefix}.{name} needs 6 values")
        if any(s < 0 for s in self.noise_std):
            raise ValueError(f"{prefix}.noise_std must be ≥ 0, got {self.noise_std}")

    @property
    def alpha(self) -> float:
        """The filter's gain α (1 when the filter is off)."""
        if self.cutoff_frequency == 0:
            return 1.0
        return 1.0 - np.exp(-2.0 * np.pi * self.cutoff_frequency * self.period)


class ForceTorqueSensor(LeafSystem):
    """See the module docstring.

    Args:
        plant: the simulated MultibodyPlant (finalized).
        config: a :class:`ForceTorqueSensorConfig`.
        sensor_body: the tool body whose weld to its parent is measured.
    """

    def __init__(self, plant, config=None, sensor_body: str = "ft_sensor"):
        super().__init__()
        self._config = config = config or ForceTorqueSensorConfig()
        config.validate()
        if not plant.HasBodyNamed(sensor_body):
            raise ValueError(f"sensor: body '{sensor_body}' is not in the plant")
        body = plant.GetBodyByName(sensor_body)
        joints = [
            plant.get_joint(i)
            for i in plant.GetJointIndices()
            if plant.get_joint(i).child_body().index() == body.index()
        ]
        if len(joints) != 1 or joints[0].type_name() != "weld":
            raise ValueError(f"sensor: body '{sensor_body}' must hang on one weld")
        self._joint_index = int(joints[0].index())
        self._body_index = int(body.index())
        # X_SJc: the joint's child frame in the sensor (body) frame.
        context = plant.CreateDefaultContext()
        self._X_SJc = joints[0].frame_on_child().CalcPose(context, body.body_frame())
        self._R_SJc = self._X_SJc.rotation().matrix()
        self._p_SJc_S = self._X_SJc.translation()
        self._mass = body.default_mass()
        self._p_SScm = body.default_com()
        self._g_W = plant.gravity_field().gravity_vector()
        self._alpha = config.alpha
        self._bias = np.asarray(config.bias, dtype=float)
        self._noise_std = np.asarray(config.noise_std, dtype=float)

        self._reaction_port = self.DeclareAbstractInputPort(
            "reaction_forces",
            plant.get_reaction_forces_output_port().Allocate(),
        )
        self._poses_port = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate()
        )
        self._noise_port = self.DeclareVectorInputPort("noise", 6)
        self._state_index = self.DeclareDiscreteState(6)
        self.DeclareStateOutputPort("wrench_measured", self._state_index)
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=config.period, offset_sec=0.0, update=self._update
        )
        # At initialization the filter starts at the current reading (a
        # sensor that has been on for a while), not at zero; see _initialize
        # for a discrete plant, whose reaction port reads zero at t = 0.
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)

    @property
    def config(self) -> ForceTorqueSensorConfig:
        return self._config

    def contact_wrench(self, context) -> np.ndarray:
        """The noiseless, unfiltered F_env at S in S, [f; m] (weight compensated
        when configured), from this system's input ports."""
        return self.contact_wrench_from(
            self._reaction_port.Eval(context), self._poses_port.Eval(context)
        )

    def contact_wrench_from(self, reaction_forces, body_poses) -> np.ndarray:
        """:meth:`contact_wrench` from the plant's reaction forces and body
        poses (for loggers that want the truth the sensor sees)."""
        F_CJc_Jc = reaction_forces[self._joint_index]
        # Re-express in S and shift from Jc's origin to S's origin.
        R_SJc = self._R_SJc
        f_S = R_SJc @ F_CJc_Jc.translational()
        m_Jc_S = R_SJc @ F_CJc_Jc.rotational()
        m_S = m_Jc_S + ts.cross(self._p_SJc_S, f_S)  # moment about S's origin
        F_env = -np.concatenate([f_S, m_S])  # quasi-static balance, see above
        if self._config.compensate_tool_weight:
            F_env -= self._weight_S(body_poses)
        return F_env

    def _weight_S(self, body_poses) -> np.ndarray:
        """The tool's weight as a wrench [f; m] at S in S."""
        R_WS = body_poses[self._body_index].rotation().matrix()
        f_g_S = R_WS.T @ (self._mass * self._g_W)
        return np.concatenate([f_g_S, ts.cross(self._p_SScm, f_g_S)])

    def _unloaded_reading(self, body_poses) -> np.ndarray:
        """F_env of the tool at rest and out of contact: zero when the weight
        is compensated, the weight otherwise."""
        if self._config.compensate_tool_weight:
            return np.zeros(6)
        return self._weight_S(body_poses)

    def _reading(self, context) -> np.ndarray:
        x = self.contact_wrench(context) + self._bias
        if self._noise_port.HasValue(context):
            x = x + self._noise_std * self._noise_port.Eval(context)
        return x

    def _initialize(self, context, discrete_state) -> None:
        reaction = self._reaction_port.Eval(context)[self._joint_index]
        if not (reaction.translational().any() or reaction.rotational().any()):
            # A discrete plant's sampled reaction port reads exactly zero
            # until its first step: start from the unloaded reading instead
            # of a tool that weighs nothing.
            reading = self._unloaded_reading(self._poses_port.Eval(context))
        else:
            reading = self.contact_wrench(context)
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            reading + self._bias
        )

    def _update(self, context, discrete_state) -> None:
        x = self._reading(context)
        y = context.get_discrete_state(self._state_index).value()
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            y + self._alpha * (x - y)
        )
