"""Task-space reference trajectories: pose, twist and acceleration of T in W.

Each trajectory is a plain object with ``evaluate(t) -> TaskSample`` giving
X_WT_d (a RigidTransform), V_WT_d and A_WT_d, both 6-vectors in the thesis's
[v; ω] ordering, expressed in the world. The ``TaskTrajectory`` LeafSystem
(``opspace.systems.task_trajectory``) only samples one of these.

* :class:`QuinticPointToPoint`: rest-to-rest from X0 to X1 in time T, the
  position along the straight line and the orientation about the fixed axis
  k of R1 R0ᵀ (angle θ), both with the quintic time scaling
  s(τ) = 10τ³ - 15τ⁴ + 6τ⁵, so that velocity and acceleration are zero at
  both ends.
* :class:`Ellipse`: the position runs around an ellipse (semi-axes a, b in a
  plane given by two unit vectors) at constant angular rate; fixed
  orientation.
* :class:`Sinusoid`: p(t) = p0 + A sin(2π f t + φ) per axis; fixed
  orientation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix

__all__ = [
    "Ellipse",
    "Hold",
    "QuinticPointToPoint",
    "Sinusoid",
    "TaskSample",
    "quintic_scaling",
]


@dataclass(frozen=True)
class TaskSample:
    """One sample of a task reference.

    Attributes:
        X_WT: desired pose of the tool frame T in the world W.
        V_WT_W: desired spatial velocity [v; ω] of T in W, expressed in W.
        A_WT_W: desired spatial acceleration [v̇; ω̇] of T in W, expressed in W.
    """

    X_WT: RigidTransform
    V_WT_W: np.ndarray
    A_WT_W: np.ndarray


def quintic_scaling(tau: float) -> tuple[float, float, float]:
    """s, ds/dτ, d²s/dτ² of s(τ) = 10τ³ - 15τ⁴ + 6τ⁵, clamped to τ ∈ [0, 1]."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    ds = 30.0 * tau**2 * (1.0 - tau) ** 2
    dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
    return s, ds, dds


@dataclass(frozen=True)
class Hold:
    """A constant pose."""

    X_WT: RigidTransform

    def evaluate(self, t: float) -> TaskSample:
        return TaskSample(self.X_WT, np.zeros(6), np.zeros(6))


class QuinticPointToPoint:
    """Rest-to-rest motion X0 → X1 in ``duration`` seconds, from ``start_time``.

    Args:
        X_WT_start: the pose at and before ``start_time``.
        X_WT_end: the pose at and after ``start_time + duration``.
        duration: the motion's length [s], > 0.
        start_time: when it starts [s].
    """

    def __init__(
        self,
        X_WT_start: RigidTransform,
        X_WT_end: RigidTransform,
        duration: float,
        start_time: float = 0.0,
    ):
        if not duration > 0.0:
            raise ValueError(f"duration must be > 0, got {duration}")
        self.X_start = X_WT_start
        self.X_end = X_WT_end
        self.duration = float(duration)
        self.start_time = float(start_time)
        self._dp = X_WT_end.translation() - X_WT_start.translation()
        R_rel = X_WT_end.rotation() @ X_WT_start.rotation().inverse()
        angle_axis = R_rel.ToAngleAxis()
        self._theta = angle_axis.angle()
        self._k_W = angle_axis.axis()  # axis in the world

    def evaluate(self, t: float) -> TaskSample:
        tau = (t - self.start_time) / self.duration
        s, ds, dds = quintic_scaling(tau)
        sdot = ds / self.duration
        sddot = dds / self.duration**2
        p = self.X_start.translation() + s * self._dp
        R = (
            RotationMatrix(AngleAxis(s * self._theta, self._k_W))
            @ self.X_start.rotation()
        )
        V = np.concatenate([sdot * self._dp, sdot * self._theta * self._k_W])
        A = np.concatenate([sddot * self._dp, sddot * self._theta * self._k_W])
        return TaskSample(RigidTransform(R, p), V, A)


class Ellipse:
    """p(t) = c + a cos(φ) u + b sin(φ) w, φ = φ0 + 2π (t - t0) / period.

    Args:
        X_WT_center: the ellipse's centre and the (fixed) orientation.
        semi_axes: (a, b) [m].
        plane_axes_W: two orthonormal vectors (u, w) spanning the plane, in W.
        period: time of one lap [s], > 0.
        phase: φ0 [rad]; φ0 = 0 starts at c + a u.
        start_time: t0 [s]; the reference holds still before it.
    """

    def __init__(
        self,
        X_WT_center: RigidTransform,
        semi_axes,
        plane_axes_W=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
        period: float = 10.0,
        phase: float = 0.0,
        start_time: float = 0.0,
    ):
        if not period > 0.0:
            raise ValueError(f"period must be > 0, got {period}")
        self.X_center = X_WT_center
        self.a, self.b = (float(v) for v in semi_axes)
        self.u = np.asarray(plane_axes_W[0], dtype=float)
        self.w = np.asarray(plane_axes_W[1], dtype=float)
        if (
            abs(np.linalg.norm(self.u) - 1) > 1e-9
            or abs(np.linalg.norm(self.w) - 1) > 1e-9
        ):
            raise ValueError("plane_axes_W must be unit vectors")
        if abs(self.u @ self.w) > 1e-9:
            raise ValueError("plane_axes_W must be orthogonal")
        self.omega = 2.0 * np.pi / period
        self.phase = float(phase)
        self.start_time = float(start_time)

    def evaluate(self, t: float) -> TaskSample:
        moving = t > self.start_time
        phi = self.phase + self.omega * max(t - self.start_time, 0.0)
        c, s = np.cos(phi), np.sin(phi)
        p = self.X_center.translation() + self.a * c * self.u + self.b * s * self.w
        v = np.zeros(3)
        a = np.zeros(3)
        if moving:
            v = self.omega * (-self.a * s * self.u + self.b * c * self.w)
            a = -(self.omega**2) * (self.a * c * self.u + self.b * s * self.w)
        return TaskSample(
            RigidTransform(self.X_center.rotation(), p),
            np.concatenate([v, np.zeros(3)]),
            np.concatenate([a, np.zeros(3)]),
        )


class Sinusoid:
    """p(t) = p0 + A ∘ sin(2π f (t - t0) + φ), per axis; fixed orientation.

    Args:
        X_WT_center: p0 and the orientation.
        amplitude_W: A [m], per world axis.
        frequency: f [Hz], ≥ 0.
        phase: φ [rad], per axis or one for all.
        start_time: t0 [s]; the reference holds p0 + A sin φ before it.
    """

    def __init__(
        self,
        X_WT_center: RigidTransform,
        amplitude_W,
        frequency: float,
        phase=0.0,
        start_time: float = 0.0,
    ):
        if frequency < 0.0:
            raise ValueError(f"frequency must be ≥ 0, got {frequency}")
        self.X_center = X_WT_center
        self.A = np.asarray(amplitude_W, dtype=float).reshape(3)
        self.omega = 2.0 * np.pi * frequency
        self.phase = np.broadcast_to(np.asarray(phase, dtype=float), (3,))
        self.start_time = float(start_time)

    def evaluate(self, t: float) -> TaskSample:
        tt = max(t - self.start_time, 0.0)
        moving = t > self.start_time
        arg = self.omega * tt + self.phase
        p = self.X_center.translation() + self.A * np.sin(arg)
        v = self.A * self.omega * np.cos(arg) if moving else np.zeros(3)
        a = -self.A * self.omega**2 * np.sin(arg) if moving else np.zeros(3)
        return TaskSample(
            RigidTransform(self.X_center.rotation(), p),
            np.concatenate([v, np.zeros(3)]),
            np.concatenate([a, np.zeros(3)]),
        )
