"""Singularity handling by removal of degenerate components (thesis ch. 5–6),
as plain functions the ``SingularityHandler`` LeafSystem calls.

* **Singular regions** D = {q : |s(q)| ≤ s0} (5.2), with an optional
  hysteresis: once inside, the region is left only when |s| > (1 + h) s0.
* **Singular frames** (5.4–5.8): a rotation R_SW (6×6) that puts the lost
  direction on one row, which is then dropped: predefined, an axis of a
  model frame (⁰R₄ for the wrist, dropping ω_x4; ⁰R₁ for the head, dropping
  v_y1) or the frame {B} of eq. 4.20 (x_B along the line from the base's
  origin to the wrist point, dropping v_xB); or from the SVD of J, Uᵀ
  (5.8), dropping the rows of the smallest singular values.
* **Null-space potentials** (Table 5.1, τ0 = −A ∇v, 5.3):
  type 1, v = ½ k (s(q) − s_d)² (5.9), whose gradient is
  ∇v = k (s(q) − s_d) ∇s(q). Eq. 5.10 as printed,
  [0, 0, k((−d4 s3 − a3 c3) − 0.03), 0, 0, 0], is not this gradient: it
  subtracts s0 from ∂s/∂q3 instead of multiplying ∂s/∂q3 by (s − s0).
  Type 2, v = ½ k (q_j − q_j,target)² (5.11–5.12) on the joint that shifts
  the singular direction; the thesis's target is q_jS + 90° (5.11), ours by
  default the shift that makes the lost direction orthogonal to the desired
  motion (:func:`orthogonal_shift`), which is what §6.3.3 asks of it.
* **Blend** (past the thesis): in a band s0 < |s| < (1 + b) s0 outside the
  region the torque is w τ_reduced + (1 − w) τ_full with a smooth weight w
  (1 at the boundary, 0 at the band's outer edge), instead of a switch.

Task vectors are [v; ω] in the world W, as everywhere in the controller.
"""

from __future__ import annotations

import math

import numpy as np

from opspace.analysis.osf import TaskReduction
from opspace.analysis.task_space import rotation_to_6d

#: The rows of a task vector [vx vy vz ωx ωy ωz], by name.
ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")

__all__ = [
    "ROWS",
    "blend_weight",
    "frame_of_line",
    "in_region",
    "lost_direction",
    "orthogonal_shift",
    "predefined_reduction",
    "svd_reduction",
    "type1_potential",
    "type2_potential",
]


def in_region(s: float, s0: float, was_inside: bool, hysteresis: float = 0.0) -> bool:
    """Membership of the singular region (5.2): |s| ≤ s0 to enter; once
    inside, |s| ≤ (1 + hysteresis) s0 to stay."""
    limit = s0 * (1.0 + hysteresis) if was_inside else s0
    return abs(s) <= limit


def blend_weight(s: float, s0: float, band: float) -> float:
    """Weight of the reduced law: 1 inside the region (|s| ≤ s0), 0 beyond
    (1 + band) s0, a smoothstep (C¹) in between; a switch when band = 0."""
    if abs(s) <= s0:
        return 1.0
    if band <= 0.0:
        return 0.0
    x = (abs(s) - s0) / (band * s0)
    if x >= 1.0:
        return 0.0
    return 1.0 - x * x * (3.0 - 2.0 * x)


def frame_of_line(p_from_W: np.ndarray, p_to_W: np.ndarray) -> np.ndarray:
    """R_WB of a frame {B} whose x axis runs from ``p_from`` to ``p_to``
    (eq. 4.19–4.20: the elbow's line from the base to the wrist point). Only
    x_B is defined by the thesis; y_B, z_B complete it (any completion
    spans the same kept rows)."""
    x = np.asarray(p_to_W, float) - np.asarray(p_from_W, float)
    x = x / np.linalg.norm(x)
    helper = np.eye(3)[int(np.argmin(np.abs(x)))]
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return np.column_stack([x, y, z])


def predefined_reduction(R_WS_list, lost_rows) -> TaskReduction:
    """The reduction (5.4–5.7) for one or more active singularities, each
    with its singular frame S_i (R_WS, 3×3) and the row it loses there.

    One singularity: R_SW = blockdiag(R_WSᵀ, R_WSᵀ), drop its row. Several
    (e.g. wrist and elbow): the lost directions d_i = R_WS_i e_row (6-vectors
    in W) are orthonormalized and completed to a basis; their rows are
    dropped.
    """
    if len(R_WS_list) == 1:
        R_SW = rotation_to_6d(np.asarray(R_WS_list[0], float)).T
        keep = np.ones(6, dtype=bool)
        keep[ROWS.index(lost_rows[0])] = False
        return TaskReduction(R_SW, keep)
    directions = []
    for R_WS, row in zip(R_WS_list, lost_rows, strict=True):
        directions.append(rotation_to_6d(np.asarray(R_WS, float))[:, ROWS.index(row)])
    return _reduction_dropping(np.column_stack(directions))


def _reduction_dropping(D_W: np.ndarray) -> TaskReduction:
    """A reduction that drops the span of the columns of D_W (6 × k)."""
    k = D_W.shape[1]
    Q, _ = np.linalg.qr(np.hstack([D_W, np.eye(6)]))
    basis = Q[:, :6]  # first k columns span D, the rest complete it
    keep = np.ones(6, dtype=bool)
    keep[:k] = False
    return TaskReduction(basis.T, keep)


def svd_reduction(J: np.ndarray, k: int) -> tuple[TaskReduction, np.ndarray]:
    """The reduction of 5.8: R_SW = Uᵀ of J = U Σ Vᵀ, dropping the k rows of
    the smallest singular values; and Σ."""
    U, sigma, _ = np.linalg.svd(J)
    keep = np.ones(6, dtype=bool)
    keep[6 - k :] = False
    return TaskReduction(U.T, keep), sigma


def lost_direction(J: np.ndarray) -> np.ndarray:
    """The unit 6-vector of task space J loses first: the left singular
    vector of the smallest singular value."""
    U, _, _ = np.linalg.svd(J)
    return U[:, -1]


def type1_potential(s: float, grad_s: np.ndarray, s_d: float, gain: float):
    """v = ½ k (s − s_d)² (5.9) and ∇v = k (s − s_d) ∇s (the gradient that
    eq. 5.10 misprints)."""
    e = s - s_d
    return 0.5 * gain * e * e, gain * e * np.asarray(grad_s, float)


def type2_potential(
    q: np.ndarray, joint_index: int, target: float, gain: float, saturation=np.inf
):
    """v = ½ k (q_j − target)² (5.11) and ∇v = k (q_j − target) e_j (5.12),
    quadratic for |q_j − target| ≤ ``saturation`` and linear beyond (a
    Huber potential: with damping 2√k q̇_j a large shift runs at most at
    √k · saturation / 2, while a small one still settles at ω = √k)."""
    e = float(q[joint_index]) - target
    grad = np.zeros(len(q))
    if abs(e) <= saturation:
        grad[joint_index] = gain * e
        return 0.5 * gain * e * e, grad
    grad[joint_index] = gain * saturation * np.sign(e)
    return gain * saturation * (abs(e) - 0.5 * saturation), grad


def orthogonal_shift(
    jacobian_at, q: np.ndarray, joint_index: int, V_W: np.ndarray, span_deg=90.0
) -> float:
    """The rotation δ [rad] of joint ``joint_index`` (|δ| ≤ span) that turns
    the lost direction u(q + δ e_j) of the task Jacobian orthogonal to the
    desired motion V (§6.3.3, type 2): the zero of |uᵀ V̂| nearest to δ = 0,
    from a grid of 5° refined by golden-section search. Returns 0 when V is
    (numerically) zero.

    Args:
        jacobian_at: q ↦ the 6 × n task Jacobian (the controller's model).
        q: the configuration [rad].
        joint_index: the joint j that shifts the singular direction.
        V_W: the desired motion [v; ω] in W (a twist or a displacement).
    """
    V = np.asarray(V_W, float)
    if np.linalg.norm(V) < 1e-12:
        return 0.0
    V = V / np.linalg.norm(V)

    def misalignment(delta: float) -> float:
        q_shifted = np.array(q, float)
        q_shifted[joint_index] += delta
        return abs(float(lost_direction(jacobian_at(q_shifted)) @ V))

    span = math.radians(span_deg)
    grid = np.radians(np.arange(-span_deg, span_deg + 1e-9, 5.0))
    values = np.array([misalignment(d) for d in grid])
    # the best grid point; among near-ties, the smallest shift
    best = values.min()
    candidates = np.nonzero(values <= best + 1e-3)[0]
    i = int(candidates[np.argmin(np.abs(grid[candidates]))])
    lo = grid[max(i - 1, 0)]
    hi = grid[min(i + 1, grid.size - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = misalignment(c), misalignment(d)
    for _ in range(30):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = misalignment(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = misalignment(d)
    delta = 0.5 * (a + b)
    return float(np.clip(delta, -span, span))
