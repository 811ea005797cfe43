"""Task-space quantities of the operational space formulation (thesis ch. 2).

Two layers, split as a controller uses them:

* *model queries* read a :class:`MultibodyPlant` and its context: the
  Jacobian of an operational point (:func:`jacobian`), its bias acceleration
  J̇q̇ (:func:`jacobian_dot_times_v`), and the joint-space A, b, g;
* *task algebra* takes plain arrays, so that any Jacobian works, the full
  one, one reduced to a singular frame (ch. 5) or one augmented with virtual
  joints (ch. 7): Λ (2.45), J̄ (2.44), N = I - J̄J (2.1, 2.41), μ and p
  (2.5), the orientation error dφ (2.46) and the wrist-to-tool shift J*
  (2.22).

Ordering of 6-vectors. The thesis stacks translation first, ``[v; ω]``
(eq. 2.17); Drake stacks ``[ω; v]``. Everything in this module that is
returned to a caller is in the thesis's ``[v; ω]`` ordering, and the only
place that converts is :func:`drake_to_thesis` / :func:`thesis_to_drake`.

Names follow Drake's monogram notation: ``J_WP_E`` is the Jacobian of the
spatial velocity of point P measured in the world W, expressed in frame E.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.tree import Frame, JacobianWrtVariable
from scipy.linalg.lapack import dsyevd as _dsyevd

__all__ = [
    "SingularTaskError",
    "TaskSpaceDynamics",
    "coriolis_vector",
    "cross",
    "drake_to_thesis",
    "dynamically_consistent_inverse",
    "gravity_vector",
    "inertia_and_spectrum",
    "jacobian",
    "jacobian_dot_times_v",
    "mass_matrix",
    "null_space_projector",
    "operational_space_inertia",
    "orientation_error",
    "pose_to_q",
    "rotation_to_6d",
    "skew",
    "task_coriolis_centrifugal",
    "task_gravity",
    "task_space_dynamics",
    "task_space_dynamics_from_arrays",
    "thesis_to_drake",
    "tool_shift_matrix",
]


class SingularTaskError(np.linalg.LinAlgError):
    """Λ = (J A⁻¹ Jᵀ)⁻¹ does not exist: the task Jacobian has lost rank.

    Attributes:
        rank: the numerical rank of J A⁻¹ Jᵀ.
        size: its size (the number of task rows m).
        eigenvalues: the eigenvalues of J A⁻¹ Jᵀ, ascending.
    """

    def __init__(self, message: str, rank: int, size: int, eigenvalues):
        super().__init__(message)
        self.rank = rank
        self.size = size
        self.eigenvalues = np.asarray(eigenvalues)


# --------------------------------------------------------------------------
# Ordering: the one place that converts between Drake and the thesis.
# --------------------------------------------------------------------------


def drake_to_thesis(x: np.ndarray) -> np.ndarray:
    """Reorders a 6-vector or 6-row matrix from Drake's [ω; v] to [v; ω]."""
    x = np.asarray(x)
    if x.shape[0] != 6:
        raise ValueError(f"expected 6 rows ([ω; v]), got shape {x.shape}")
    return np.concatenate((x[3:6], x[0:3]), axis=0)


def thesis_to_drake(x: np.ndarray) -> np.ndarray:
    """Reorders a 6-vector or 6-row matrix from the thesis's [v; ω] to [ω; v]."""
    x = np.asarray(x)
    if x.shape[0] != 6:
        raise ValueError(f"expected 6 rows ([v; ω]), got shape {x.shape}")
    return np.concatenate((x[3:6], x[0:3]), axis=0)


# --------------------------------------------------------------------------
# Model queries.
# --------------------------------------------------------------------------


def _offset(p_FoP_F) -> np.ndarray:
    if p_FoP_F is None:
        return np.zeros(3)
    p = np.asarray(p_FoP_F, dtype=float).reshape(-1)
    if p.shape != (3,):
        raise ValueError(f"p_FoP_F must be a 3-vector, got shape {p.shape}")
    return p


def jacobian(
    plant,
    context,
    frame_F: Frame,
    p_FoP_F=None,
    expressed_in: Frame | None = None,
) -> np.ndarray:
    """J_WP_E: the 6×nv Jacobian of point P fixed in frame F, ordered [v; ω].

    Columns follow eq. 4.13: a revolute joint i contributes
    [z_i × (p - o_i); z_i], a prismatic one [z_i; 0].

    Args:
        plant: the MultibodyPlant.
        context: its context (the configuration q).
        frame_F: the frame the operational point P is fixed in.
        p_FoP_F: position of P from F's origin, in F [m]; default F's origin.
        expressed_in: frame E the rows are expressed in; default the world.
            The thesis's ⁱJ (eq. 4.21) is ``expressed_in = frame {i}``.

    Returns:
        J_WP_E with rows [vx vy vz ωx ωy ωz] (thesis ordering) and one column
        per generalized velocity (w.r.t. v, which equals q̇ for the revolute
        and prismatic joints of these models).
    """
    world = plant.world_frame()
    frame_E = world if expressed_in is None else expressed_in
    J_drake = plant.CalcJacobianSpatialVelocity(
        context,
        JacobianWrtVariable.kV,
        frame_F,
        _offset(p_FoP_F),
        world,
        frame_E,
    )
    return drake_to_thesis(J_drake)


def jacobian_dot_times_v(
    plant,
    context,
    frame_F: Frame,
    p_FoP_F=None,
    expressed_in: Frame | None = None,
) -> np.ndarray:
    """J̇q̇ of point P fixed in F: its spatial acceleration bias, [v̇; ω̇] order.

    This is the acceleration of P measured in the world at v̇ = 0 (Drake's
    ``CalcBiasSpatialAcceleration``), so that ẍ = J v̇ + J̇q̇ (eq. 2.39) with
    the time derivative taken in the world and the result then expressed in
    ``expressed_in``.
    """
    world = plant.world_frame()
    frame_E = world if expressed_in is None else expressed_in
    A_bias = plant.CalcBiasSpatialAcceleration(
        context,
        JacobianWrtVariable.kV,
        frame_F,
        _offset(p_FoP_F),
        world,
        frame_E,
    )
    return np.concatenate((A_bias.translational(), A_bias.rotational()))


def mass_matrix(plant, context) -> np.ndarray:
    """A(q), the joint-space inertia matrix (eq. 2.4), motor inertia included."""
    return plant.CalcMassMatrix(context)


def coriolis_vector(plant, context) -> np.ndarray:
    """b(q, q̇) = C(q, q̇) q̇, Coriolis and centrifugal torques (eq. 2.4)."""
    return plant.CalcBiasTerm(context)


def gravity_vector(plant, context) -> np.ndarray:
    """g(q), the torque that *holds* the arm against gravity (eq. 2.4).

    Drake's ``CalcGravityGeneralizedForces`` returns the generalized force
    gravity applies, which is -g(q) in the thesis's sign.
    """
    return -plant.CalcGravityGeneralizedForces(context)


# --------------------------------------------------------------------------
# Task algebra on plain arrays.
# --------------------------------------------------------------------------


def _check_J_A(J: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    J = np.atleast_2d(np.asarray(J, dtype=float))
    A = np.atleast_2d(np.asarray(A, dtype=float))
    n = A.shape[0]
    if A.shape != (n, n):
        raise ValueError(f"A must be square, got shape {A.shape}")
    if J.shape[1] != n:
        raise ValueError(
            f"J has {J.shape[1]} columns but A is {n}×{n}: they must agree"
        )
    return J, A


def operational_space_inertia(
    J: np.ndarray,
    A: np.ndarray,
    *,
    rcond: float = 1e-12,
    on_singular: str = "raise",
) -> np.ndarray:
    """Λ = (J A⁻¹ Jᵀ)⁻¹, the operational space inertia (eq. 2.45).

    Λ exists only while J (m×n) has full row rank m. Rank is judged on the
    eigenvalues λ of the symmetric J A⁻¹ Jᵀ: it is rank deficient when
    λ_min ≤ rcond · λ_max.

    Args:
        J: any m×n task Jacobian (full, reduced or augmented).
        A: the n×n joint-space inertia (symmetric positive definite).
        rcond: relative threshold on the eigenvalues of J A⁻¹ Jᵀ.
        on_singular: ``"raise"`` (default) raises :class:`SingularTaskError`
            when Λ does not exist; ``"pinv"`` returns the pseudo-inverse of
            J A⁻¹ Jᵀ instead (eigenvalues below the threshold dropped), which
            is Λ on the directions the arm can still move in and zero on the
            lost ones.

    Raises:
        SingularTaskError: J has lost rank and ``on_singular == "raise"``.
    """
    J, A = _check_J_A(J, A)
    Lambda, _ = inertia_and_spectrum(
        J, np.linalg.solve(A, J.T), rcond=rcond, on_singular=on_singular
    )
    return Lambda


def inertia_and_spectrum(
    J: np.ndarray, A_inv_JT: np.ndarray, *, rcond: float = 1e-12, on_singular="raise"
) -> tuple[np.ndarray, np.ndarray]:
    """Λ (eq. 2.45) from J and a precomputed A⁻¹ Jᵀ, and the eigenvalues of
    J A⁻¹ Jᵀ (ascending); see :func:`operational_space_inertia`."""
    if on_singular not in ("raise", "pinv"):
        raise ValueError(f"on_singular must be 'raise' or 'pinv', not {on_singular!r}")
    # LAPACK's symmetric eigensolver reads one triangle of J A⁻¹ Jᵀ (no
    # symmetrization needed); called directly, it costs a third of eigh.
    eigenvalues, eigenvectors, info = _dsyevd(J @ A_inv_JT, compute_v=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"eigen-decomposition of J A⁻¹ Jᵀ failed ({info})")
    largest = float(eigenvalues[-1])
    threshold = rcond * max(largest, 0.0)
    if float(eigenvalues[0]) > threshold and largest > 0.0:  # ascending order
        return (eigenvectors / eigenvalues) @ eigenvectors.T, eigenvalues
    keep = eigenvalues > threshold
    rank = int(np.count_nonzero(keep))
    if on_singular == "raise":
        raise SingularTaskError(
            f"Λ = (J A⁻¹ Jᵀ)⁻¹ does not exist: the {J.shape[0]}×{J.shape[1]} "
            f"task Jacobian has rank {rank} < {J.shape[0]} (smallest eigenvalue "
            f"of J A⁻¹ Jᵀ {eigenvalues[0]:.3g} ≤ {rcond:g} × largest); remove "
            "the degenerate rows (ch. 5), add joints (ch. 7) or ask for "
            "on_singular='pinv'",
            rank=rank,
            size=J.shape[0],
            eigenvalues=eigenvalues,
        )
    V = eigenvectors[:, keep]
    return (V / eigenvalues[keep]) @ V.T, eigenvalues


def dynamically_consistent_inverse(
    J: np.ndarray, A: np.ndarray, Lambda: np.ndarray | None = None
) -> np.ndarray:
    """J̄ = A⁻¹ Jᵀ Λ, the dynamically consistent inverse (eq. 2.43-2.44).

    It is the generalized inverse (J J̄ J = J, eq. 2.36) that makes the
    null-space torque leave the task acceleration alone, J A⁻¹ Nᵀ = 0 (2.41).
    """
    J, A = _check_J_A(J, A)
    if Lambda is None:
        Lambda = operational_space_inertia(J, A)
    return np.linalg.solve(A, J.T) @ Lambda


def null_space_projector(J: np.ndarray, Jbar: np.ndarray) -> np.ndarray:
    """N = I - J̄ J (eq. 2.1); the torque projector is Nᵀ = I - Jᵀ J̄ᵀ."""
    J = np.atleast_2d(J)
    return np.eye(J.shape[1]) - Jbar @ J


def task_coriolis_centrifugal(
    Jbar: np.ndarray, b: np.ndarray, Lambda: np.ndarray, Jdot_v: np.ndarray
) -> np.ndarray:
    """μ = J̄ᵀ b - Λ J̇q̇ (eq. 2.5, with J⁻ᵀ → J̄ᵀ for redundant arms)."""
    return Jbar.T @ b - Lambda @ Jdot_v


def task_gravity(Jbar: np.ndarray, g: np.ndarray) -> np.ndarray:
    """p = J̄ᵀ g (eq. 2.5, with J⁻ᵀ → J̄ᵀ for redundant arms)."""
    return Jbar.T @ g


def cross(a, b) -> np.ndarray:
    """a × b of two 3-vectors; np.cross costs some 20 µs a call, this 1."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def skew(v) -> np.ndarray:
    """The cross-product matrix v̂ with v̂ w = v × w (eq. 2.20, 2.48)."""
    x, y, z = np.asarray(v, dtype=float).reshape(3)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def orientation_error(R_WE, R_WE_desired) -> np.ndarray:
    """dφ = -½ (ŝ1 s1d + ŝ2 s2d + ŝ3 s3d) (eq. 2.46), in the world frame.

    s_i are the columns of R_WE (the current orientation) and s_id those of
    the desired one. dφ is "current minus desired": it is zero for equal
    orientations, sin θ · k for R_WE = Rot(k, θ) R_WE_desired, hence the
    rotation vector θ k for small rotations; a motion law uses -Kp dφ.

    Args:
        R_WE: current orientation, a RotationMatrix or a 3×3 array.
        R_WE_desired: desired orientation, the same kinds.
    """
    R = _as_matrix(R_WE)
    Rd = _as_matrix(R_WE_desired)
    # Σ a_i × b_i = vee(Σ b_i a_iᵀ - a_i b_iᵀ) = vee(Rd Rᵀ - R Rdᵀ)
    M = Rd @ R.T
    return -0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])


def _as_matrix(R) -> np.ndarray:
    if isinstance(R, RotationMatrix):
        return R.matrix()
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3):
        raise ValueError(f"expected a 3×3 rotation matrix, got shape {R.shape}")
    return R


def rotation_to_6d(R_AB) -> np.ndarray:
    """blockdiag(R_AB, R_AB): re-expresses a [v; ω] Jacobian from B into A."""
    R = _as_matrix(R_AB)
    out = np.zeros((6, 6))
    out[:3, :3] = R
    out[3:, 3:] = R
    return out


def tool_shift_matrix(R_0W, p_WT_W) -> np.ndarray:
    """J* of eq. 2.22: ⁰J_T = J* ⁰J_W moves the operational point W → T.

    J* = [[I, -(⁰R_W ᵂp_T)^], [0, I]], with ᵂp_T the tool point from the
    wrist point expressed in the wrist frame; det J* = 1 (sec. 4.3).

    Args:
        R_0W: orientation of the wrist frame in the base frame.
        p_WT_W: position of the tool point T from W, expressed in W [m].
    """
    p_WT_0 = _as_matrix(R_0W) @ np.asarray(p_WT_W, dtype=float).reshape(3)
    out = np.eye(6)
    out[:3, 3:] = -skew(p_WT_0)
    return out


# --------------------------------------------------------------------------
# Everything at once, as a controller's model update uses it.
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class TaskSpaceDynamics:
    """The chapter-2 quantities of one task at one state, [v; ω] ordering.

    Attributes:
        J: m×n task Jacobian.
        Jdot_v: J̇q̇ (m).
        A: n×n joint-space inertia.
        b: Coriolis/centrifugal joint torques C(q, q̇) q̇ (n).
        g: gravity holding torques (n).
        Lambda: Λ (2.45), m×m.
        Jbar: J̄ (2.44), n×m.
        N: I - J̄ J (2.1), n×n.
        mu: μ (2.5), m.
        p: p (2.5), m.
    """

    J: np.ndarray
    Jdot_v: np.ndarray
    A: np.ndarray
    b: np.ndarray
    g: np.ndarray
    Lambda: np.ndarray
    Jbar: np.ndarray
    N: np.ndarray
    mu: np.ndarray
    p: np.ndarray


def task_space_dynamics_from_arrays(
    J, Jdot_v, A, b, g, *, rcond: float = 1e-12, on_singular: str = "raise"
) -> TaskSpaceDynamics:
    """Λ, J̄, N, μ, p from any J (full, reduced or augmented) and A, b, g."""
    J, A = _check_J_A(J, A)
    Jdot_v = np.asarray(Jdot_v, dtype=float).reshape(-1)
    if Jdot_v.shape[0] != J.shape[0]:
        raise ValueError(f"Jdot_v has {Jdot_v.shape[0]} rows but J has {J.shape[0]}")
    Lambda = operational_space_inertia(J, A, rcond=rcond, on_singular=on_singular)
    Jbar = dynamically_consistent_inverse(J, A, Lambda)
    return TaskSpaceDynamics(
        J=J,
        Jdot_v=Jdot_v,
        A=A,
        b=np.asarray(b, dtype=float),
        g=np.asarray(g, dtype=float),
        Lambda=Lambda,
        Jbar=Jbar,
        N=null_space_projector(J, Jbar),
        mu=task_coriolis_centrifugal(Jbar, b, Lambda, Jdot_v),
        p=task_gravity(Jbar, g),
    )


def task_space_dynamics(
    plant,
    context,
    frame_F: Frame,
    p_FoP_F=None,
    expressed_in: Frame | None = None,
    *,
    rcond: float = 1e-12,
    on_singular: str = "raise",
) -> TaskSpaceDynamics:
    """All chapter-2 quantities of the 6-DoF task at point P fixed in F."""
    return task_space_dynamics_from_arrays(
        jacobian(plant, context, frame_F, p_FoP_F, expressed_in),
        jacobian_dot_times_v(plant, context, frame_F, p_FoP_F, expressed_in),
        mass_matrix(plant, context),
        coriolis_vector(plant, context),
        gravity_vector(plant, context),
        rcond=rcond,
        on_singular=on_singular,
    )


def pose_to_q(plant, values_deg_or_m) -> np.ndarray:
    """Converts a pose in degrees (revolute) / metres (prismatic) to q."""
    values = np.asarray(values_deg_or_m, dtype=float).copy()
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        if joint.num_positions() != 1:
            continue
        if joint.type_name() in ("revolute", "continuous"):
            values[joint.position_start()] = np.deg2rad(values[joint.position_start()])
    return values
