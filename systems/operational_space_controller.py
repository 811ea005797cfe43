"""OperationalSpaceController: unified force and motion control (thesis ch. 2).

.. pydrake_system::

    name: OperationalSpaceController
    input_ports:
    - estimated_state
    - X_WT_desired
    - V_WT_desired
    - A_WT_desired
    - F_desired
    - wrench_measured
    - tau0 (optional)
    - dq0 (optional)
    - posture_desired (optional)
    - task_reduction (optional)
    - virtual_joints (optional)
    output_ports:
    - generalized_force
    - velocity_command
    - diagnostics
    - virtual_generalized_force (with virtual joints)
    - virtual_velocity_command (with virtual joints)

At each tick (default 1 kHz) the controller reads the state, evaluates its
*own* model of the robot (``controller_plant``: never the simulated plant's
context; it may carry parameter error) and computes

* the motion law (2.2) on the pose error e = [p - p_d; dφ] (2.46) in W:
  f*_motion = A_d - Kv (V - V_d) - Kp e, Kp = ω_n², Kv = 2 ζ ω_n;
* the force law (2.8), PI with anti-windup (clamped, and integrating only in
  contact and while τ is not saturated), in the tool frame T on the axes
  under force control, plus a velocity damping on those axes (Khatib 1987
  damps the force-controlled directions; the thesis's 2.8 leaves it out):
  f*_force = Kp_f e_f + Ki_f ∫ e_f dt - Kv_f V, e_f = F_d - f_contact,
  f_contact = -f_sensor (2.9);
* f = Λ Ω f*_motion + μ + p + Λ Ω̄ f*_force + Ω̄ f_contact (2.11-2.13; the
  measured contact wrench is fed forward on the force axes only, so that
  contact friction and sensor noise do not enter the motion axes; the
  ``force_feedforward`` option selects measured / desired / none);
* τ = Jᵀ f + Nᵀ τ0 (2.1) with the dynamically consistent J̄ (2.44), τ0 from
  the ``tau0`` port plus the built-in posture potential τ0 = -A ∇v0 (5.3),
  v0 = ½ k_p |q - q_d|², with joint damping -A k_d q̇;
* the velocity dual δq = J̄ δx + N δq0 (Table 8.1), δx = Ω (V_d - K_x e),
  δq0 = -k_p (q - q_d) + the ``dq0`` port, for velocity-controlled joints;
* effort limits from the controller model's actuators, with saturation
  reported.

The optional ``task_reduction`` port (a :class:`~opspace.analysis.osf.TaskReduction`,
ch. 5) and ``virtual_joints`` port (a :class:`~opspace.analysis.osf.VirtualJoints`,
ch. 7) change the task Jacobian without changing this law; the virtual
joints' share of τ and δq leaves on ``virtual_generalized_force`` and
``virtual_velocity_command``. ``task_rows`` keeps only some rows of the task
in W (a planar arm's [vx vy]), a constant reduction when the port carries
none.

``diagnostics`` holds, in order (:data:`DIAGNOSTICS_NAMES`): the pose error
[v; ω] (6) in W, the force error e_f (6) in T on the force axes, σ_min of J,
the condition number of Λ, a saturation flag, a flag that Λ had to be
pseudo-inverted (exact singularity) and a flag for the safe mode.

**Safe mode.** A NaN or an infinity in the state, the F/T reading or a
reference, or a law that returns one, puts the tick in safe mode: gravity
compensation and joint damping, τ = g(q) − A k_s q̇ (k_s =
``safe_mode_damping``; τ = 0 if the state itself is not finite), within the
effort limits, δq = 0, the force integral held; ``safe_mode`` = 1 in the
diagnostics. The next tick with finite inputs runs the law again.
"""

import math

import numpy as np
from pydrake.common.containers import namedview
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem
from scipy.linalg.lapack import dsyevd as _dsyevd

from opspace.analysis import task_space as ts
from opspace.analysis.osf import (
    TaskReduction,
    VirtualJoints,
    compute_osf,
    motion_selection,
)
from opspace.systems.operational_space_controller_config import (  # noqa: F401
    OperationalSpaceControllerConfig,  # re-exported: the controller's config
)

DIAGNOSTICS_NAMES = (
    "e_vx",
    "e_vy",
    "e_vz",
    "e_wx",
    "e_wy",
    "e_wz",
    "ef_fx",
    "ef_fy",
    "ef_fz",
    "ef_mx",
    "ef_my",
    "ef_mz",
    "sigma_min_J",
    "cond_Lambda",
    "saturated",
    "singular",
    "safe_mode",
)

#: A named view of a diagnostics vector (or of a logged 16 × N array):
#: ``Diagnostics(log).saturated`` is the saturation flag's row.
Diagnostics = namedview("Diagnostics", DIAGNOSTICS_NAMES)


class OperationalSpaceController(LeafSystem):
    """See the module docstring.

    Args:
        controller_plant: the controller's own finalized MultibodyPlant of the
            robot (with the tool), possibly with parameter error.
        config: an :class:`OperationalSpaceControllerConfig`.
        num_virtual_joints: k > 0 declares the ``virtual_generalized_force``
            output; the ``virtual_joints`` input must then carry k columns.
        controller_context: optional context of ``controller_plant`` carrying
            modified parameters (e.g. scaled masses); default its default one.
        diagonal_inertia_indices: generalized velocities whose rows and
            columns of A keep only their diagonal (§8.3: "the inertia matrix
            A used for the NOMAD base is only modelled as having diagonal
            terms"), couplings to the other joints included.
    """

    def __init__(
        self,
        controller_plant,
        config: OperationalSpaceControllerConfig | None = None,
        num_virtual_joints: int = 0,
        controller_context=None,
        diagonal_inertia_indices=(),
    ):
        super().__init__()
        self._config = config = config or OperationalSpaceControllerConfig()
        config.validate()
        self._plant = controller_plant
        self._plant_context = (
            controller_plant.CreateDefaultContext()
            if controller_context is None
            else controller_context
        )
        for name in (config.operational_frame, config.sensor_frame):
            if not controller_plant.HasFrameNamed(name):
                raise ValueError(
                    f"controller: frame '{name}' is not in the controller's model"
                )
        self._frame_T = controller_plant.GetFrameByName(config.operational_frame)
        self._frame_S = controller_plant.GetFrameByName(config.sensor_frame)
        nq, nv = controller_plant.num_positions(), controller_plant.num_velocities()
        self._nq, self._nv = nq, nv
        self._k = int(num_virtual_joints)
        # X_TS is fixed (tool and sensor on one body chain): the wrench map
        # from S to T, [f; m]_T = Φ_TS [f; m]_S, f_T = R_TS f_S,
        # m_T = R_TS m_S + p_TS × f_T, is computed once.
        X_TS = self._frame_S.CalcPose(self._plant_context, self._frame_T)
        R_TS = X_TS.rotation().matrix()
        Phi_TS = np.zeros((6, 6))
        Phi_TS[:3, :3] = Phi_TS[3:, 3:] = R_TS
        Phi_TS[3:, :3] = ts.skew(X_TS.translation()) @ R_TS
        self._minus_Phi_TS = -Phi_TS  # f_contact = -f_sensor (2.9)
        # Effort limits in generalized-velocity order.
        B = controller_plant.MakeActuationMatrix()
        limits = np.full(controller_plant.num_actuators(), np.inf)
        for i, index in enumerate(controller_plant.GetJointActuatorIndices()):
            limits[i] = controller_plant.get_joint_actuator(index).effort_limit()
        self._effort_limit = np.full(nv, np.inf)
        rows, cols = np.nonzero(B)
        self._effort_limit[rows] = config.effort_limit_scale * limits[cols]
        self._sigma = np.asarray(config.motion_axes, dtype=float)
        self._force_axes = 1.0 - self._sigma
        translational = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])

        def per_axis(force_gain, moment_gain):
            gains = force_gain * translational + moment_gain * (1.0 - translational)
            return gains * self._force_axes

        self._force_kp = per_axis(config.force_kp, config.moment_kp)
        self._force_ki = per_axis(config.force_ki, config.moment_ki)
        self._force_kv = per_axis(config.force_kv, config.moment_kv)

        self._integral_limit = (
            config.force_integral_limit * translational
            + config.moment_integral_limit * (1.0 - translational)
        )
        self._posture = config.posture_kp != 0.0 or config.posture_kd != 0.0
        self._saturated_index = DIAGNOSTICS_NAMES.index("saturated")
        wn, zeta = config.natural_frequency, config.damping_ratio
        self._kp, self._kv = wn**2, 2.0 * zeta * wn
        self._posture_q = (
            np.asarray(config.posture_q, dtype=float) if config.posture_q else None
        )
        if self._posture_q is not None and self._posture_q.shape != (nq,):
            raise ValueError(
                f"controller.posture_q needs {nq} values, got {self._posture_q.size}"
            )
        self._posture_w = np.ones(nv)
        if config.posture_weights:
            if len(config.posture_weights) != nv:
                raise ValueError(
                    f"controller.posture_weights needs {nv} values, got "
                    f"{len(config.posture_weights)}"
                )
            self._posture_w = np.asarray(config.posture_weights, dtype=float)
        # A constant reduction to the task's rows in W (none: all six).
        self._task_rows = None
        if not all(config.task_rows):
            self._task_rows = TaskReduction(np.eye(6), np.asarray(config.task_rows))
        # Rows and columns of A that the controller's model keeps diagonal
        # only (§8.3: the XR4000's inertia).
        self._diagonal = np.asarray(diagonal_inertia_indices, dtype=int)

        # Inputs.
        self._state_port = self.DeclareVectorInputPort("estimated_state", nq + nv)
        self._X_port = self.DeclareAbstractInputPort(
            "X_WT_desired", AbstractValue.Make(RigidTransform())
        )
        self._V_port = self.DeclareVectorInputPort("V_WT_desired", 6)
        self._A_port = self.DeclareVectorInputPort("A_WT_desired", 6)
        self._Fd_port = self.DeclareVectorInputPort("F_desired", 6)
        self._F_port = self.DeclareVectorInputPort("wrench_measured", 6)
        self._tau0_port = self.DeclareVectorInputPort("tau0", nv)
        self._dq0_port = self.DeclareVectorInputPort("dq0", nv)
        self._posture_port = self.DeclareVectorInputPort("posture_desired", nq + nv)
        self._reduction_port = self.DeclareAbstractInputPort(
            "task_reduction", AbstractValue.Make(_NoReduction())
        )
        self._virtual_port = self.DeclareAbstractInputPort(
            "virtual_joints", AbstractValue.Make(_NoVirtualJoints())
        )

        # State: one group per output, plus the force integral.
        self._tau_index = self.DeclareDiscreteState(nv)
        self._dq_index = self.DeclareDiscreteState(nv)
        self._diag_index = self.DeclareDiscreteState(len(DIAGNOSTICS_NAMES))
        self._integral_index = self.DeclareDiscreteState(6)
        # [the held contact point p_WT; time in solid contact, to 1 s]
        self._last_contact_index = self.DeclareDiscreteState(4)

        self._q_initial_index = self.DeclareDiscreteState(nq + 1)  # [q0, set?]
        self.DeclareStateOutputPort("generalized_force", self._tau_index)
        self.DeclareStateOutputPort("velocity_command", self._dq_index)
        self.DeclareStateOutputPort("diagnostics", self._diag_index)
        if self._k > 0:
            self._tau_v_index = self.DeclareDiscreteState(self._k)
            self.DeclareStateOutputPort("virtual_generalized_force", self._tau_v_index)
            self._dq_v_index = self.DeclareDiscreteState(self._k)
            self.DeclareStateOutputPort("virtual_velocity_command", self._dq_v_index)
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=config.period, offset_sec=0.0, update=self._update
        )
        # Compute the first command at initialization, so that the plant's
        # first step is not taken with zero torque.
        self.DeclareInitializationDiscreteUpdateEvent(self._update)

    @property
    def config(self) -> OperationalSpaceControllerConfig:
        return self._config

    @property
    def controller_plant(self):
        return self._plant

    @property
    def effort_limits(self) -> np.ndarray:
        """|τ| limits per generalized velocity [N m, N] (inf: unlimited)."""
        return self._effort_limit.copy()

    def _inputs_finite(self, context) -> bool:
        """Every input the law reads is finite (the safe mode's test)."""
        vectors = [
            self._state_port.Eval(context),
            self._F_port.Eval(context),
            self._V_port.Eval(context),
            self._A_port.Eval(context),
            self._Fd_port.Eval(context),
            self._X_port.Eval(context).GetAsMatrix34(),
        ]
        for port in (self._tau0_port, self._dq0_port, self._posture_port):
            if port.HasValue(context):
                vectors.append(port.Eval(context))
        return all(np.isfinite(v).all() for v in vectors)

    def _update(self, context, discrete_state) -> None:
        if not self._inputs_finite(context):
            self._safe_mode(context, discrete_state)
            return
        self._control(context, discrete_state)
        tau = discrete_state.get_value(self._tau_index)
        dq = discrete_state.get_value(self._dq_index)
        if not (np.isfinite(tau).all() and np.isfinite(dq).all()):
            self._safe_mode(context, discrete_state)

    def _safe_mode(self, context, discrete_state) -> None:
        """Gravity compensation and joint damping (see the module docstring)."""
        x = self._state_port.Eval(context)
        tau = np.zeros(self._nv)
        if np.isfinite(x).all():
            plant, pc = self._plant, self._plant_context
            plant.SetPositionsAndVelocities(pc, x)
            A = ts.mass_matrix(plant, pc)
            tau = ts.gravity_vector(plant, pc) - A @ (
                self._config.safe_mode_damping * x[self._nq :]
            )
        saturated = 0.0
        if (
            self._config.apply_effort_limits
            and (np.abs(tau) > self._effort_limit).any()
        ):
            saturated = 1.0
        tau = np.minimum(np.maximum(tau, -self._effort_limit), self._effort_limit)
        discrete_state.set_value(self._tau_index, tau)
        discrete_state.set_value(self._dq_index, np.zeros(self._nv))
        if self._k > 0:
            discrete_state.set_value(self._tau_v_index, np.zeros(self._k))
            discrete_state.set_value(self._dq_v_index, np.zeros(self._k))
        diagnostics = discrete_state.get_mutable_value(self._diag_index)
        diagnostics[:] = 0.0
        d = Diagnostics(diagnostics)
        d.saturated = saturated
        d.safe_mode = 1.0

    def _control(self, context, discrete_state) -> None:
        cfg = self._config
        plant, pc = self._plant, self._plant_context
        sigma, force_axes = self._sigma, self._force_axes
        x = self._state_port.Eval(context)
        q, v = x[: self._nq], x[self._nq :]
        plant.SetPositionsAndVelocities(pc, x)

        # The q the posture potential holds (first tick's q unless given).
        if self._posture_q is not None:
            q_d = self._posture_q
        else:
            q_init = discrete_state.get_mutable_value(self._q_initial_index)
            if q_init[self._nq] == 0.0:
                q_init[: self._nq] = q
                q_init[self._nq] = 1.0
            q_d = q_init[: self._nq]

        # Model update (own model).
        X_WT = self._frame_T.CalcPoseInWorld(pc)
        R_WT = X_WT.rotation().matrix()
        J = ts.jacobian(plant, pc, self._frame_T)
        Jdot_v = ts.jacobian_dot_times_v(plant, pc, self._frame_T)
        A = ts.mass_matrix(plant, pc)
        if self._diagonal.size:
            d = A[self._diagonal, self._diagonal].copy()
            A[self._diagonal, :] = 0.0
            A[:, self._diagonal] = 0.0
            A[self._diagonal, self._diagonal] = d
        b = ts.coriolis_vector(plant, pc)
        g = ts.gravity_vector(plant, pc)
        V_WT = J @ v

        virtual = None
        if self._virtual_port.HasValue(context):
            value = self._virtual_port.Eval(context)
            virtual = value if isinstance(value, VirtualJoints) else None
        if self._k > 0 and virtual is None:
            raise RuntimeError(
                "controller: declared with virtual joints but 'virtual_joints' "
                "carries none"
            )

        # Motion law (2.2) in W.
        X_d = self._X_port.Eval(context)
        e = np.empty(6)
        e[:3] = X_WT.translation() - X_d.translation()
        e[3:] = ts.orientation_error(R_WT, X_d.rotation().matrix())
        if virtual is not None and virtual.q_v is not None:
            # The augmented robot's tool (ch. 7): displaced by the virtual
            # joints, to first order J_v q_v (see VirtualJointAugmenter).
            e += virtual.J_v @ virtual.q_v
            V_WT = V_WT + virtual.J_v @ virtual.v_v
        V_d = self._V_port.Eval(context)
        f_star_motion = self._A_port.Eval(context) - self._kv * (V_WT - V_d)
        f_star_motion -= self._kp * e

        # The task specification (2.14-2.16) is made in T:
        # Ω = R diag(σ) Rᵀ, Ω̄ = R diag(1 - σ) Rᵀ, R = blockdiag(R_WT, R_WT).
        R6 = ts.rotation_to_6d(R_WT)
        Omega = motion_selection(R6, sigma)

        # Force law (2.8) in T. The sensor's wrench [f; m] at S in S is moved
        # to T by a constant 6×6 (one body), and f_contact = -f_sensor (2.9).
        f_contact_T = self._minus_Phi_TS @ self._F_port.Eval(context)
        F_d_T = self._Fd_port.Eval(context)
        e_f_T = force_axes * (F_d_T - f_contact_T)
        I_f = discrete_state.get_mutable_value(self._integral_index)
        saturated_before = context.get_discrete_state(self._diag_index).GetAtIndex(
            self._saturated_index
        )
        f_c = f_contact_T[:3]
        in_contact = f_c @ f_c > cfg.force_integral_threshold**2
        reduction = self._task_rows
        if self._reduction_port.HasValue(context):
            value = self._reduction_port.Eval(context)
            if isinstance(value, TaskReduction):
                reduction = value
        if in_contact and not saturated_before:  # conditional integration
            e_int = e_f_T
            if reduction is not None and reduction is not self._task_rows:
                # No integration along a direction the law has dropped (a
                # singular region, ch. 5): its error is not controlled there,
                # and an integral wound up meanwhile would kick the exit.
                D_T = reduction.R_SW[~reduction.keep] @ R6  # dropped rows, in T
                e_int = e_f_T - reduction.weight * (D_T.T @ (D_T @ e_f_T))
                e_int = force_axes * e_int
            I_f += cfg.period * e_int
            np.minimum(I_f, self._integral_limit, out=I_f)
            np.maximum(I_f, -self._integral_limit, out=I_f)
        # f*_force = kp e_f + ki ∫e_f - kv V on the force axes (gains masked).
        f_star_force_T = self._force_kp * e_f_T + self._force_ki * I_f
        f_star_force_T -= self._force_kv * (R6.T @ V_WT)
        # Contact lost after it was made (e.g. the pad ran off the edge): the
        # translational force axes hold the last contact point, moved
        # `contact_search_depth` along the desired force (towards where the
        # surface was), instead of pushing into nothing.
        # The contact point is taken while the force along the desired one
        # is at least half of it (solid contact); the hold starts when it
        # falls below the integral's threshold.
        last = discrete_state.get_mutable_value(self._last_contact_index)
        F = F_d_T[:3] * force_axes[:3]
        norm = math.sqrt(F @ F)
        n_d = F / norm if norm > 0.0 else np.zeros(3)
        f_along = float(f_contact_T[:3] @ n_d)
        if norm > 0.0 and f_along > 0.5 * norm:
            # A slow average (0.5 s): the pad sinking over an edge in the
            # tenths of a second before it loses contact does not drag the
            # held point down with it.
            if last[3] == 0.0:
                last[:3] = X_WT.translation()
            last[:3] += min(cfg.period / 0.5, 1.0) * (X_WT.translation() - last[:3])
            last[3] = min(last[3] + cfg.period, 1.0)  # time in solid contact
        elif (
            cfg.contact_loss_hold
            and last[3] >= 0.2  # established (not a landing's first bounce)
            and f_along < cfg.force_integral_threshold
        ):
            target = last[:3] + cfg.contact_search_depth * (R_WT @ n_d)
            e_hold_T = R_WT.T @ (X_WT.translation() - target)
            V_T = R_WT.T @ V_WT[:3]
            # A soft spring (20 rad/s, ζ = 1): an edge the pad meets on its
            # way back lifts it onto the surface instead of stopping it.
            hold = -400.0 * e_hold_T - 40.0 * V_T
            f_star_force_T[:3] = np.where(force_axes[:3] > 0, hold, f_star_force_T[:3])

        f_star = Omega @ f_star_motion + R6 @ f_star_force_T
        if cfg.force_feedforward == "measured":
            f_ff = R6 @ (force_axes * f_contact_T)
        elif cfg.force_feedforward == "measured_all_axes":
            f_ff = R6 @ f_contact_T
        elif cfg.force_feedforward == "desired":
            f_ff = R6 @ (force_axes * F_d_T)
        else:
            f_ff = np.zeros(6)

        # Null space (5.3) and the velocity dual's inputs. The posture's
        # target moves when ``posture_desired`` = [q_d; v_d] is connected.
        v_d = None
        if self._posture_port.HasValue(context):
            reference = self._posture_port.Eval(context)
            q_d, v_d = reference[: self._nq], reference[self._nq :]
        if self._posture:
            w = self._posture_w
            q_err = w * (q - q_d)
            v_err = w * (v if v_d is None else v - v_d)
            tau0 = A @ (cfg.posture_kp * q_err + cfg.posture_kd * v_err)
            tau0 *= -1.0
            dq0 = -cfg.posture_kp * q_err
            if v_d is not None:
                dq0 += w * v_d
        else:
            tau0, dq0 = np.zeros(self._nv), np.zeros(self._nv)
        if self._tau0_port.HasValue(context):
            tau0 += self._tau0_port.Eval(context)
        if self._dq0_port.HasValue(context):
            dq0 += self._dq0_port.Eval(context)
        dx = Omega @ (V_d - cfg.velocity_gain * e)

        args = (J, Jdot_v, A, b, g, f_star, f_ff, tau0, dx, dq0)
        options = dict(reduction=reduction, virtual=virtual, rcond=cfg.rcond)
        singular = 0.0
        try:
            result = compute_osf(*args, **options)
        except ts.SingularTaskError:  # exactly singular: Λ by pseudo-inverse
            singular = 1.0
            result = compute_osf(*args, **options, on_singular="pinv")

        tau = result.tau
        saturated = 0.0
        if cfg.apply_effort_limits and (np.abs(tau) > self._effort_limit).any():
            saturated = 1.0
            tau = np.minimum(np.maximum(tau, -self._effort_limit), self._effort_limit)
        discrete_state.set_value(self._tau_index, tau)
        discrete_state.set_value(self._dq_index, result.dq)
        if self._k > 0:
            discrete_state.set_value(self._tau_v_index, result.tau_virtual)
            discrete_state.set_value(self._dq_v_index, result.dq_virtual)
        J_eff = result.J
        sigma_min_sq = float(_dsyevd(J_eff @ J_eff.T, compute_v=0)[0][0])
        low, high = float(result.spectrum[0]), float(result.spectrum[-1])  # of Λ⁻¹
        diagnostics = discrete_state.get_mutable_value(self._diag_index)
        diagnostics[:6] = e
        diagnostics[6:12] = e_f_T
        d = Diagnostics(diagnostics)
        d.sigma_min_J = math.sqrt(max(sigma_min_sq, 0.0))
        d.cond_Lambda = high / low if low > 0.0 else math.inf
        d.saturated = saturated
        d.singular = singular
        d.safe_mode = 0.0


class _NoReduction:
    """Default value of the ``task_reduction`` port: the full task."""


class _NoVirtualJoints:
    """Default value of the ``virtual_joints`` port: no virtual joints."""


__all__ = [
    "DIAGNOSTICS_NAMES",
    "Diagnostics",
    "OperationalSpaceController",
    "OperationalSpaceControllerConfig",
]
