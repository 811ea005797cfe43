"""An independent PUMA 560 kinematics, written from the thesis's Table A.1.

Nothing here reads the project's models: it is a plain numpy product of
Craig's modified-DH transforms X_{i-1,i} = RotX(α) TransX(a) RotZ(θ) TransZ(d)
and the geometric Jacobian of eq. 4.13, so that the tests can hold the URDF
and Drake's kinematics against it.
"""

import numpy as np

# Table A.1 (thesis appendix A): alpha_{i-1} [rad], a_{i-1} [m], d_i [m].
A2, A3 = 0.4318, -0.0203
D2, D3, D4 = 0.2435, -0.0934, 0.4331
MDH_TABLE = (
    (0.0, 0.0, 0.0),
    (-np.pi / 2, 0.0, D2),
    (0.0, A2, D3),
    (np.pi / 2, A3, D4),
    (-np.pi / 2, 0.0, 0.0),
    (np.pi / 2, 0.0, 0.0),
)


def mdh_transform(alpha, a, theta, d):
    """4×4 homogeneous transform of one modified-DH row."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    ct, st = np.cos(theta), np.sin(theta)
    return np.array(
        [
            [ct, -st, 0.0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def frames(q):
    """[T_01, T_02, ..., T_06]: each frame {i} in the base frame {0}."""
    T = np.eye(4)
    out = []
    for (alpha, a, d), theta in zip(MDH_TABLE, q, strict=True):
        T = T @ mdh_transform(alpha, a, theta, d)
        out.append(T.copy())
    return out


def jacobian(q, p_6P=None):
    """6×6 Jacobian [v; ω] in {0} of the point P fixed in {6} (eq. 4.13)."""
    p_6P = np.zeros(3) if p_6P is None else np.asarray(p_6P, dtype=float)
    Ts = frames(q)
    p = Ts[-1][:3, :3] @ p_6P + Ts[-1][:3, 3]
    J = np.zeros((6, 6))
    for i, T in enumerate(Ts):
        z, o = T[:3, 2], T[:3, 3]
        J[:3, i] = np.cross(z, p - o)
        J[3:, i] = z
    return J


def det_closed_form(q):
    """det J (6×6, wrist point, base frame), reference/README.md."""
    c2, c3 = np.cos(q[1]), np.cos(q[2])
    s3, s5 = np.sin(q[2]), np.sin(q[4])
    c23, s23 = np.cos(q[1] + q[2]), np.sin(q[1] + q[2])
    return A2 * (D4 * c3 - A3 * s3) * (A2 * c2 + A3 * c23 + D4 * s23) * s5
