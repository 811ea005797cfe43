"""Virtual joints (thesis ch. 7) as plain functions: their Jacobian columns,
their null-space potential and the integration of their simulated state.

A virtual joint exists only in computation: it adds one column to the task
Jacobian, J_a = [J, J_v] (6 × (n + k)), so that J_a keeps rank 6 where J
loses it (7.14, 7.18). Its column at the operational point T, [v; ω] in W:

* prismatic along the unit axis u (fixed in a frame F of the robot):
  [u_W; 0] (the PUMA's three virtual joints along the base's axes, 7.18,
  Fig. 7.8);
* revolute about the unit axis u through the point p (both fixed in F):
  [u_W × (p_WT − p_W); u_W] (the virtual wrist joint, Fig. 7.7).

The virtual joints' displacement only shapes the potential and never the
geometry: the columns are those of the joints at zero displacement, at the
physical configuration, so the tool pose the controller reads and the J of
the physical joints stay those of the real robot (the potential keeps q_v
near zero, where the two coincide).

The PUMA's virtual wrist joint: eq. 7.14's column (−s5 c6, s6, c5 c6) in {4}
has a zero first row at s5 = 0 like every other column there, so it cannot
restore the rank. The wrist's angular velocities span z4, z5, z6 (7.13); at
s5 = 0 z6 = z4 and the lost direction is z4 × z5 = ∓x4, perpendicular to both.
The virtual joint is therefore a rotation about x4 through the wrist centre
(the common origin of frames 4, 5, 6): J_a has rank 6 at qA whenever the
position part has rank 3 (test in ``tests/test_virtual_joints.py``).

The law that runs on J_a (``opspace.analysis.osf.compute_osf``) models the
virtual joints as massless links of their own inertia A_v, decoupled from
the physical ones: A_a = blockdiag(A, A_v) (§7.3.3, "a virtual model ...
treating the dynamics of the virtual joint as a unit mass"). Their simulated
feedback (§7.3.3) is then the integral of q̈_v = A_v⁻¹ τ_v in torque control,
of δq_v in velocity control (§7.3.2).

The potential that holds them at zero (7.2, 7.19; 7.15 lacks the minus):

    v0 = ½ Σ k (q_v,i − 0)²,

applied as τ0_v = −A_v (k q_v + d q̇_v) in torque control (the −A∇v0 form of
5.3, with a damping d: the null-space acceleration it asks for, −k q_v − d q̇_v,
does not scale with the virtual inertia) and as δq0_v = −k q_v (7.4-7.5,
7.17) in velocity control.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "PRISMATIC",
    "REVOLUTE",
    "integrate_torque",
    "integrate_velocity",
    "potential_torque",
    "potential_velocity",
    "virtual_column",
]

PRISMATIC = "prismatic"
REVOLUTE = "revolute"


def virtual_column(kind: str, R_WF, p_WF, axis_F, point_F, p_WT) -> np.ndarray:
    """The 6-column [v; ω] in W of one virtual joint at the point T.

    Args:
        kind: ``"prismatic"`` or ``"revolute"``.
        R_WF, p_WF: orientation (3×3) and origin (3) of the joint's frame F.
        axis_F: the joint's unit axis in F.
        point_F: a point of a revolute joint's axis in F (ignored for a
            prismatic joint).
        p_WT: the operational point in W.
    """
    u_W = np.asarray(R_WF) @ np.asarray(axis_F, dtype=float)
    column = np.zeros(6)
    if kind == PRISMATIC:
        column[:3] = u_W
    elif kind == REVOLUTE:
        p_W = np.asarray(p_WF) + np.asarray(R_WF) @ np.asarray(point_F, dtype=float)
        column[:3] = np.cross(u_W, np.asarray(p_WT) - p_W)
        column[3:] = u_W
    else:
        raise ValueError(f"virtual joint type must be prismatic or revolute: {kind!r}")
    return column


def potential_torque(A_v, q_v, v_v, gain: float, damping: float) -> np.ndarray:
    """τ0_v = −A_v (k q_v + d q̇_v): the gradient form of 7.19 (minus sign
    included) scaled by the virtual inertia as in 5.3, with damping."""
    return -np.asarray(A_v) @ (gain * np.asarray(q_v) + damping * np.asarray(v_v))


def potential_velocity(q_v, gain: float) -> np.ndarray:
    """δq0_v = −∇v0 = −k q_v (7.4-7.5, 7.17)."""
    return -gain * np.asarray(q_v)


def integrate_torque(q_v, v_v, tau_v, A_v, dt: float):
    """One step of the simulated feedback in torque control (§7.3.3):
    q̈_v = A_v⁻¹ τ_v (massless links of inertia A_v, no gravity, no
    Coriolis), semi-implicit Euler. Returns (q_v, v_v) after ``dt``."""
    a_v = np.linalg.solve(np.asarray(A_v), np.asarray(tau_v))
    v_next = np.asarray(v_v) + dt * a_v
    return np.asarray(q_v) + dt * v_next, v_next


def integrate_velocity(q_v, dq_v, dt: float):
    """One step of the simulated feedback in velocity control (§7.3.2): the
    commanded δq_v is the virtual joints' velocity. Returns (q_v, v_v)."""
    v_next = np.asarray(dq_v, dtype=float)
    return np.asarray(q_v) + dt * v_next, v_next
