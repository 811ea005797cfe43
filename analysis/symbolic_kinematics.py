"""A symbolic copy of a model's kinematic chain, read from the Drake plant.

Every joint of the path from the world to a frame is turned into a sympy
transform: the joint's fixed frame offsets (right angles only, which all our
models use) with the lengths written as named parameters where the robot
spec names them, and the joint's motion as RotZ(q_i) with the symbols
c_i = cos q_i, s_i = sin q_i (revolute) or TransZ(q_i) (prismatic). Products
are then polynomials in (c_i, s_i), and ``sympy.factor`` finds the factors of
the thesis's determinants (eq. 4.2) directly; factors c_i² + s_i² (= 1) are
dropped.

The numeric model stays the single source of truth: the symbolic chain is
built from it, and the tests compare both Jacobians at random poses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from pydrake.multibody.tree import JointIndex

__all__ = ["SymbolicChain", "drop_unit_factors"]


@dataclass
class _JointSym:
    name: str
    index: int  # position in q (the plant's ordering)
    kind: str  # "revolute" | "prismatic"
    c: sp.Symbol | None
    s: sp.Symbol | None
    q: sp.Symbol
    axis: sp.Matrix


class SymbolicChain:
    """The serial chain from the world to ``tip_frame`` of ``plant``.

    Args:
        plant: a finalized MultibodyPlant (serial chain to the tip).
        tip_frame: name of the frame the chain ends at (e.g. the wrist).
        parameters: {name: value [m]} lengths to print by name.

    Attributes:
        joints: the movable joints along the chain, base first.
        frames: {body or frame name: 4×4 sympy X_WF} along the chain.
        values: {Symbol: value} of the named parameters.
    """

    def __init__(
        self, plant, tip_frame: str, parameters: dict[str, float] | None = None
    ):
        self._plant = plant
        self._parameters = {
            sp.Symbol(k, real=True): float(v) for k, v in (parameters or {}).items()
        }
        self.values = dict(self._parameters)
        tip = plant.GetFrameByName(tip_frame)
        path = self._path_to(tip.body())
        self.joints: list[_JointSym] = []
        self.frames: dict[str, sp.Matrix] = {plant.world_body().name(): sp.eye(4)}
        self._joint_frames: list[sp.Matrix] = []  # X_W(joint frame after motion)
        X_WB = sp.eye(4)
        for joint in path:
            X_PF = self._transform(joint.frame_on_parent().GetFixedPoseInBodyFrame())
            X_CM = self._transform(joint.frame_on_child().GetFixedPoseInBodyFrame())
            motion = sp.eye(4)
            if joint.num_positions() == 1:
                index = joint.position_start()
                k = index + 1
                q = sp.Symbol(f"q{k}", real=True)
                if joint.type_name() in ("revolute", "continuous"):
                    a = self._axis(joint.revolute_axis(), joint.name())
                    c, s = sp.Symbol(f"c{k}", real=True), sp.Symbol(f"s{k}", real=True)
                    # Rodrigues: R = c I + s [a]x + (1 - c) a aᵀ
                    K = sp.Matrix(
                        [[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]
                    )
                    motion = sp.eye(4)
                    motion[:3, :3] = c * sp.eye(3) + s * K + (1 - c) * (a * a.T)
                    self.joints.append(
                        _JointSym(joint.name(), index, "revolute", c, s, q, a)
                    )
                elif joint.type_name() == "prismatic":
                    a = self._axis(joint.translation_axis(), joint.name())
                    motion = sp.eye(4)
                    motion[:3, 3] = q * a
                    self.joints.append(
                        _JointSym(joint.name(), index, "prismatic", None, None, q, a)
                    )
                else:
                    raise ValueError(
                        f"joint '{joint.name()}': type {joint.type_name()} "
                        "is not supported symbolically"
                    )
            elif joint.num_positions() != 0:
                raise ValueError(
                    f"joint '{joint.name()}' has {joint.num_positions()} "
                    "positions; only 1-DoF joints are supported"
                )
            X_WF = (X_WB * X_PF).expand()
            if joint.num_positions() == 1:
                self._joint_frames.append((X_WF * motion).expand())
            X_WB = (X_WF * motion * _inverse(X_CM)).expand()
            self.frames[joint.child_body().name()] = X_WB
        # Fixed frames on the chain's bodies (e.g. dh4, tool, tip).
        for i in range(plant.num_frames()):
            from pydrake.multibody.tree import FrameIndex

            frame = plant.get_frame(FrameIndex(i))
            body_name = frame.body().name()
            if frame.name() in self.frames or body_name not in self.frames:
                continue
            if frame.name() == body_name:
                continue
            X_BF = self._transform(frame.GetFixedPoseInBodyFrame())
            self.frames[frame.name()] = (self.frames[body_name] * X_BF).expand()
        self.tip = self.frames[tip_frame] if tip_frame in self.frames else X_WB

    # ------------------------------------------------------------------
    def _path_to(self, body):
        plant = self._plant
        path = []
        while body.index() != plant.world_body().index():
            joints = [plant.get_joint(JointIndex(i)) for i in range(plant.num_joints())]
            parent_joint = [j for j in joints if j.child_body().index() == body.index()]
            if len(parent_joint) != 1:
                raise ValueError(f"body '{body.name()}' is not on a serial chain")
            path.append(parent_joint[0])
            body = parent_joint[0].parent_body()
        return path[::-1]

    @staticmethod
    def _axis(axis, name) -> sp.Matrix:
        axis = np.asarray(axis, dtype=float)
        rounded = np.round(axis)
        if not (np.allclose(axis, rounded) and np.abs(rounded).sum() == 1):
            raise ValueError(f"joint '{name}': axis {axis} is not a frame axis")
        return sp.Matrix([int(v) for v in rounded])

    def _number(self, value: float):
        if abs(value) < 1e-12:
            return sp.Integer(0)
        for symbol, v in self._parameters.items():
            if abs(value - v) < 1e-12:
                return symbol
            if abs(value + v) < 1e-12:
                return -symbol
        return sp.Rational(str(round(value, 10)))

    def _transform(self, X) -> sp.Matrix:
        R = X.rotation().matrix()
        if not np.allclose(np.abs(R), np.round(np.abs(R)), atol=1e-12):
            raise ValueError(
                "only right-angle frame offsets are supported symbolically"
            )
        M = sp.eye(4)
        for i in range(3):
            for j in range(3):
                M[i, j] = sp.Integer(int(round(R[i, j])))
            M[i, 3] = self._number(X.translation()[i])
        return M

    # ------------------------------------------------------------------
    def jacobian(self, point_frame: str | None = None, expressed_in: str | None = None):
        """6×n J of the origin of ``point_frame`` (default: the tip), rows
        [v; ω] (eq. 4.13), expressed in the world or in the named chain frame."""
        X = self.tip if point_frame is None else self.frames[point_frame]
        p = X[:3, 3]
        n = len(self.joints)
        J = sp.zeros(6, n)
        # z_i of eq. 4.13 is the joint's axis in W: the joint frame's column
        # for the model's axis (x, y or z of the joint frame).
        for col, (joint, X) in enumerate(
            zip(self.joints, self._joint_frames, strict=True)
        ):
            z, o = X[:3, :3] * joint.axis, X[:3, 3]
            if joint.kind == "revolute":
                J[:3, col] = z.cross(p - o)
                J[3:, col] = z
            else:
                J[:3, col] = z
        if expressed_in is not None:
            R = self.frames[expressed_in][:3, :3]
            J = sp.Matrix(sp.BlockDiagMatrix(R.T, R.T)) * J
        return J.expand()

    def symbols(self) -> list[sp.Symbol]:
        """The joint symbols, in the order :meth:`lambdify` expects them."""
        out = []
        for j in self.joints:
            out += [j.c, j.s] if j.kind == "revolute" else [j.q]
        return out

    def lambdify(self, expr):
        """A numpy function f(q) of a chain expression (parameters substituted)."""
        expr = sp.sympify(expr).subs(self.values)
        f = sp.lambdify(self.symbols(), expr, "numpy")

        def evaluate(q):
            args = []
            for j in self.joints:
                value = q[j.index]
                args += (
                    [np.cos(value), np.sin(value)] if j.kind == "revolute" else [value]
                )
            return f(*args)

        return evaluate

    def lambdify_system(self, exprs):
        """F(q) and its Jacobian dF/dq for a list of chain expressions, as
        numpy functions of q (for a least-squares solve). The expressions are
        polynomials in c_i, s_i (revolute) and q_i (prismatic); the chain rule
        dc_i/dq_i = -s_i, ds_i/dq_i = c_i gives dF/dq exactly."""
        symbols = self.symbols()
        F = sp.Matrix([sp.sympify(e).subs(self.values) for e in exprs])
        f = sp.lambdify(symbols, F, "numpy")
        df = sp.lambdify(symbols, F.jacobian(symbols), "numpy")
        n_q = max(j.index for j in self.joints) + 1
        rev = np.array([j.index for j in self.joints if j.kind == "revolute"], int)
        pri = np.array([j.index for j in self.joints if j.kind != "revolute"], int)
        # Positions of c_i, s_i and q_i in `symbols`.
        c_at, s_at, p_at, k = [], [], [], 0
        for j in self.joints:
            if j.kind == "revolute":
                c_at.append(k)
                s_at.append(k + 1)
                k += 2
            else:
                p_at.append(k)
                k += 1
        c_at, s_at, p_at = np.array(c_at, int), np.array(s_at, int), np.array(p_at, int)
        m = len(exprs)

        def arguments(q):
            a = np.empty(k)
            a[c_at] = np.cos(q[rev])
            a[s_at] = np.sin(q[rev])
            a[p_at] = q[pri]
            return a

        def value(q):
            return np.asarray(f(*arguments(q)), dtype=float).reshape(m)

        def jacobian(q):
            a = arguments(q)
            dF = np.asarray(df(*a), dtype=float).reshape(m, k)
            out = np.zeros((m, n_q))
            out[:, rev] = -dF[:, c_at] * a[s_at] + dF[:, s_at] * a[c_at]
            out[:, pri] = dF[:, p_at]
            return out

        return value, jacobian

    def pretty(self, expr) -> str:
        """An expression in the thesis's notation: c23 for cos(q2 + q3), etc."""
        return pretty_trig(expr, self.joints)


def drop_unit_factors(factors, joints) -> list:
    """Removes the factors c_i² + s_i² (= 1) and the constant ones."""
    units = {sp.expand(j.c**2 + j.s**2) for j in joints if j.kind == "revolute"}
    joint_symbols = set()
    for j in joints:
        joint_symbols |= {j.q} | ({j.c, j.s} if j.kind == "revolute" else set())
    out = []
    for factor, power in factors:
        factor = sp.expand(factor)
        if factor in units or not (factor.free_symbols & joint_symbols):
            continue
        out.append((factor, power))
    return out


def pretty_trig(expr, joints) -> str:
    """Rewrites c_i, s_i polynomials with compound angles where that shortens
    them (c2 c3 - s2 s3 → c23), for reports; falls back to the expanded form."""
    subs = {}
    for j in joints:
        if j.kind == "revolute":
            subs[j.c] = sp.cos(j.q)
            subs[j.s] = sp.sin(j.q)
    trig = sp.expand(sp.sympify(expr).subs(subs))
    try:
        simple = sp.trigsimp(trig)
    except Exception:  # trigsimp may give up on large expressions
        simple = trig
    text = str(simple)
    # back to the thesis's short names: sin(q2 + q3) → s23
    import re

    def short(match):
        fn, inner = match.group(1), match.group(2)
        idx = re.findall(r"q(\d+)", inner)
        signs = re.findall(r"[+-]", inner.strip())
        if not idx or (signs and any(s == "-" for s in signs)):
            return match.group(0)
        return ("s" if fn == "sin" else "c") + "".join(idx)

    text = re.sub(r"(sin|cos)\(([^()]*)\)", short, text)
    return text.replace("**", "^")


def _inverse(X: sp.Matrix) -> sp.Matrix:
    R, p = X[:3, :3], X[:3, 3]
    out = sp.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T * p
    return out
