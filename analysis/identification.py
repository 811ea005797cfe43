"""Singularity identification (thesis ch. 4): factors, families, singular
directions, types, and the completeness check of §4.7.

The pipeline, for a robot of ``opspace.diagrams.robots``:

1. **Symbolic J at the wrist point** (§2.3, §4.3) from the model
   (:class:`~opspace.analysis.symbolic_kinematics.SymbolicChain`), split into
   J11 (position rows, the joints that move the wrist point), J21 and J22
   (the wrist).
2. **Factors** s_i(q): of det J11 · det J22 for a 6-DoF arm (eq. 4.2), of the
   3×3 minors of J11 and of J_ω = [J21 | J22] for redundant ones (the
   Binet–Cauchy identity, eq. 4.6, §4.4.2), of det J for planar arms.
3. **Families**: condition sets {s_i = 0} of up to four factors whose
   generic rank drop of the full J exceeds that of every proper subset,
   checked numerically on solutions within the joint limits; sub-families
   (extra factors of the same block, Table 4.2) with their rank drops.
4. **Singular directions** of each family: the zero-row search of eq. 4.21
   (J in every DH frame), the left singular vectors of J_v, J_ω and J for
   σ = 0 (§3.2.2, §4.6.4, §4.6.6), their description in the DH frames, and
   lines through the wrist point (the elbow's frame {B}, eq. 4.19-4.20).
5. **Type** (§4.2, Table 5.1): type 1 if a null-space motion of J at the
   singularity changes some s_i to first order (it can leave), type 2 if
   every null motion keeps s = 0 (it only shifts the singular direction).
6. **Completeness check** (§4.7) for redundant arms with a spherical wrist:
   the dot products of the wrist's singular direction with the axes in J21
   give candidate factors; every combination with the wrist factor is
   substituted into the full J, and those that make J singular while J_ω
   keeps full rank are reported as coupled singularities the J_ω condition
   misses.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from opspace.analysis import task_space as ts
from opspace.analysis.symbolic_kinematics import SymbolicChain, drop_unit_factors

AXIS = ("x", "y", "z")


@dataclass
class Condition:
    """One factor s(q) of the determinant (or of a minor) set to zero."""

    expr: sp.Expr
    text: str
    block: str  # "position" | "orientation" | "wrist" | "task"
    joints: tuple[int, ...]  # 1-based joint numbers it depends on
    function: object = field(repr=False, default=None)

    def key(self) -> str:
        return str(sp.expand(self.expr))


@dataclass
class Direction:
    kind: str  # "translation" | "rotation" | "coupled"
    vector_W: list[float]
    description: str
    # Geometric meaning, when found: the axis `axis` (0, 1, 2) of `frame`, or
    # the line from the origin of `frame` to the wrist point (axis = -1).
    frame: str | None = None
    axis: int | None = None


@dataclass
class Family:
    conditions: list[str]
    rank_drop: int
    sample_q_deg: list[float]
    directions: list[Direction]
    zero_rows: list[str]
    singularity_type: str | None = None
    escape_fraction: float | None = None  # the median over the samples
    escape_range: tuple[float, float] | None = None  # (min, max) over them
    type_samples: int = 0
    exit_share_range: tuple[float, float] | None = None  # see exit_share
    parent: str | None = None
    solutions: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return " ∧ ".join(f"{c} = 0" for c in self.conditions)


@dataclass
class CompletenessCheck:
    wrist_factor: str
    wrist_direction: str
    candidate_factors: list[str]
    results: list[dict]


@dataclass
class IdentificationReport:
    robot: str
    joints: list[str]
    factors: list[dict]
    families: list[Family]
    subfamilies: list[Family]
    completeness: CompletenessCheck | None
    svd_examples: list[dict]
    notes: list[str]
    poses: list[dict] = field(default_factory=list)
    thesis_checks: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        def fam(f: Family) -> dict:
            return {
                "name": f.name,
                "conditions": f.conditions,
                "rank_drop": f.rank_drop,
                "type": f.singularity_type,
                "escape_fraction": f.escape_fraction,
                "escape_fraction_range": f.escape_range,
                "type_samples": f.type_samples,
                "exit_share_range": f.exit_share_range,
                "solutions": f.solutions,
                "sample_q_deg": [round(v, 4) for v in f.sample_q_deg],
                "zero_rows": f.zero_rows,
                "directions": [d.__dict__ for d in f.directions],
                **({"parent": f.parent} if f.parent else {}),
            }

        return {
            "robot": self.robot,
            "joints": self.joints,
            "factors": self.factors,
            "families": [fam(f) for f in self.families],
            "subfamilies": [fam(f) for f in self.subfamilies],
            "completeness_check": None
            if self.completeness is None
            else {
                "wrist_factor": self.completeness.wrist_factor,
                "wrist_direction": self.completeness.wrist_direction,
                "candidate_factors": self.completeness.candidate_factors,
                "results": self.completeness.results,
            },
            "svd_examples": self.svd_examples,
            "singular_named_poses": self.poses,
            "thesis_checks": self.thesis_checks,
            "notes": self.notes,
        }


# --------------------------------------------------------------------------
# The analysis object
# --------------------------------------------------------------------------


class Identifier:
    """Holds the robot's plant, its symbolic chain and numeric helpers."""

    def __init__(self, robot: str, *, seed: int = 0):
        from opspace.diagrams.robots import get_robot, make_robot_plant

        self.spec = get_robot(robot)
        self.plant = make_robot_plant(robot)
        self.context = self.plant.CreateDefaultContext()
        self.chain = SymbolicChain(
            self.plant, self.spec.operational_frame, self.spec.dh_parameters
        )
        self.rows = list(self.spec.task_rows)
        self.rng = np.random.default_rng(seed)
        lower = self.plant.GetPositionLowerLimits()
        upper = self.plant.GetPositionUpperLimits()
        self.lower = np.where(np.isfinite(lower), lower, -np.pi)
        self.upper = np.where(np.isfinite(upper), upper, np.pi)
        # prismatic base joints: a finite box for sampling
        for j in self.chain.joints:
            if j.kind == "prismatic" and not np.isfinite(lower[j.index]):
                self.lower[j.index], self.upper[j.index] = -1.0, 1.0
        tool = self.plant.GetFrameByName(self.spec.operational_frame)
        wrist = self.plant.GetFrameByName(self.spec.wrist_frame)
        self.tool = tool
        self.wrist = wrist
        # The wrist point is fixed in the last body: its offset in `tool`.
        self.p_TW = wrist.CalcPose(self.context, tool).translation()
        self.J_sym = self.chain.jacobian(self.spec.wrist_frame)
        self._systems: dict = {}  # compiled condition sets for solve()

    # numeric helpers ---------------------------------------------------
    def J(self, q: np.ndarray, expressed_in=None) -> np.ndarray:
        """6×n J of the wrist point (on the last body), [v; ω]."""
        self.plant.SetPositions(self.context, q)
        frame = (
            None if expressed_in is None else self.plant.GetFrameByName(expressed_in)
        )
        return ts.jacobian(self.plant, self.context, self.tool, self.p_TW, frame)

    def task_J(self, q, expressed_in=None) -> np.ndarray:
        return self.J(q, expressed_in)[self.rows]

    def rank_drop(self, q, tol: float = 1e-7) -> int:
        J = self.task_J(q)
        sigma = np.linalg.svd(J, compute_uv=False)
        rank = int(np.sum(sigma > tol * max(sigma[0], 1.0)))
        return min(J.shape) - rank

    def singular_spaces(self, q, tol: float = 1e-7) -> tuple[np.ndarray, np.ndarray]:
        """(lost, null) of the task J at q: the left singular vectors for
        σ = 0 (columns, the lost task directions) and a basis of its null
        space (rows, J v = 0)."""
        U, S, Vt = np.linalg.svd(self.task_J(q))
        rank = int(np.sum(S > tol * max(S[0], 1.0)))
        return U[:, rank:], Vt[rank:]

    def system(self, conditions: list[Condition]):
        """(F, dF/dq) of a condition set (cached per set)."""
        key = tuple(c.key() for c in conditions)
        if key not in self._systems:
            self._systems[key] = self.chain.lambdify_system(
                [c.expr for c in conditions]
            )
        return self._systems[key]

    def random_q(self) -> np.ndarray:
        return self.rng.uniform(self.lower, self.upper)

    def solve(self, conditions: list[Condition], tries: int = 4) -> list[np.ndarray]:
        """Configurations within the limits where every condition is zero,
        from random starts (up to ``tries`` distinct ones)."""
        out = []
        if not conditions:
            return [self.random_q() for _ in range(tries)]
        margin = 1e-6
        residual, jacobian = self.system(conditions)
        lower, upper = self.lower + margin, self.upper - margin
        for _ in range(max(tries * 3, 24)):
            q, error = _newton(residual, jacobian, self.random_q(), lower, upper)
            if error < 1e-10:
                out.append(q)
                if len(out) >= tries:
                    break
        return out

    def generic_drop(
        self, conditions: list[Condition]
    ) -> tuple[int | None, np.ndarray | None]:
        """The generic rank drop on {conditions = 0} (the smallest over samples),
        and a sample configuration; (None, None) if no solution in limits."""
        samples = self.solve(conditions)
        if not samples:
            return None, None
        drops = [self.rank_drop(q) for q in samples]
        k = int(np.argmin(drops))
        return drops[k], samples[k]


def _newton(residual, jacobian, q, lower, upper, iterations: int = 60):
    """A zero of the (usually underdetermined) system F(q) = 0 within the
    box [lower, upper], from q: minimum-norm Gauss-Newton steps
    q ← q - J⁺ F, at most 0.5 long, projected on the box. Returns the last
    q and max |F| there (≤ 1e-10 is a solution). A thirtieth of the cost of
    scipy's bounded least squares, which spent most of its time on the
    many condition sets that have no solution within the limits."""
    error = np.inf
    history = []
    for k in range(iterations):
        F = residual(q)
        error = float(np.max(np.abs(F)))
        if error < 1e-13:
            break
        history.append(error)
        # Stalled (a local minimum of |F|, no zero near): give up. Measured
        # on pa10's ~10 000 starts: 5× fewer iterations, 4 of 1673
        # successful starts lost (their sets are solved from other starts).
        if k >= 10 and error > 1e-8 and error > 0.9 * history[k - 10]:
            break
        step = np.linalg.lstsq(jacobian(q), F, rcond=None)[0]
        length = float(np.linalg.norm(step))
        if length > 0.5:
            step *= 0.5 / length
        q = np.clip(q - step, lower, upper)
    else:
        error = float(np.max(np.abs(residual(q))))
    return q, error


# --------------------------------------------------------------------------
# Factors
# --------------------------------------------------------------------------


def _joint_numbers(expr, chain) -> tuple[int, ...]:
    free = expr.free_symbols
    out = []
    for j in chain.joints:
        syms = {j.q} | ({j.c, j.s} if j.kind == "revolute" else set())
        if free & syms:
            out.append(j.index + 1)
    return tuple(out)


def _factors_of(expr, chain) -> list[sp.Expr]:
    if expr == 0:
        return []
    _, factors = sp.factor_list(sp.expand(expr))
    return [f for f, _ in drop_unit_factors(factors, chain.joints)]


def _single_angle(text: str) -> bool:
    """True if the pretty form uses one angle only (s4, c4, s56, c234...)."""
    import re

    angles = set(re.findall(r"\b[sc](\d+)\b", text))
    return len(angles) <= 1


def _normalize(expr) -> sp.Expr:
    """A canonical sign for a factor (leading coefficient positive)."""
    expr = sp.expand(expr)
    poly = sp.Poly(expr, *sorted(expr.free_symbols, key=str))
    return -expr if poly.LC() < 0 else expr


def find_conditions(ident: Identifier) -> tuple[list[Condition], list[dict]]:
    """The candidate conditions (distinct factors) and a table of where each
    factor comes from (det J11, det J22, minors, det J)."""
    chain, spec = ident.chain, ident.spec
    J = ident.J_sym
    n = len(chain.joints)
    found: dict[str, Condition] = {}
    table = []

    def add(expr, block, source, single_angle_only=False):
        for factor in _factors_of(expr, chain):
            factor = _normalize(factor)
            if single_angle_only and not _single_angle(chain.pretty(factor)):
                continue
            key = str(factor)
            if key not in found:
                found[key] = Condition(
                    expr=factor,
                    text=chain.pretty(factor),
                    block=block,
                    joints=_joint_numbers(factor, chain),
                )
            table.append({"factor": found[key].text, "block": block, "source": source})

    k = spec.position_joints
    if k == 0:  # no decoupling: the task's own rows
        Jt = J.extract(ident.rows, list(range(n)))
        if Jt.shape[0] == Jt.shape[1]:
            add(Jt.det(method="berkowitz"), "task", "det J")
        else:
            for cols in itertools.combinations(range(n), Jt.shape[0]):
                add(
                    Jt.extract(list(range(Jt.shape[0])), list(cols)).det(),
                    "task",
                    f"minor {cols}",
                )
    else:
        J11 = J[:3, :k]
        J22 = J[3:, k:]
        Jw = J[3:, :]
        if J11.shape == (3, 3):
            add(J11.det(method="berkowitz"), "position", "det J11")
        else:
            for cols in itertools.combinations(range(k), 3):
                add(
                    J11.extract([0, 1, 2], list(cols)).det(method="berkowitz"),
                    "position",
                    "minor of J11, joints " + ",".join(str(c + 1) for c in cols),
                )
        add(J22.det(method="berkowitz"), "wrist", "det J22")
        if n > 6:
            for cols in itertools.combinations(range(n), 3):
                # A single minor's factors are not necessary conditions: keep
                # the ones in one angle (s5, c4, s56, ...), the candidates of
                # the J_ω conditions of eq. 4.5 / 4.12.
                add(
                    Jw.extract([0, 1, 2], list(cols)).det(method="berkowitz"),
                    "orientation",
                    "minor of J_ω",
                    single_angle_only=True,
                )
    conditions = list(found.values())
    for c in conditions:
        c.function = chain.lambdify(c.expr)
    # merge the source table per factor
    merged: dict[str, dict] = {}
    for row in table:
        entry = merged.setdefault(
            row["factor"], {"factor": row["factor"], "blocks": set(), "sources": set()}
        )
        entry["blocks"].add(row["block"])
        entry["sources"].add(row["source"])
    factors = [
        {
            "factor": e["factor"],
            "blocks": sorted(e["blocks"]),
            "sources": sorted(e["sources"])[:4],
            "n_sources": len(e["sources"]),
        }
        for e in merged.values()
    ]
    return conditions, factors


# --------------------------------------------------------------------------
# Directions
# --------------------------------------------------------------------------


def _describe_vector(u_W, frames_R, kind, tol=1e-6):
    """('along y of {1} (= z of {2})', frame, axis) if u is (±) an axis of one
    or more of the frames."""
    matches = []
    for name, R in frames_R:
        local = R.T @ u_W
        k = int(np.argmax(np.abs(local)))
        if abs(abs(local[k]) - 1.0) < tol:
            matches.append((name, k))
    if not matches:
        return None
    verb = "translation along" if kind == "translation" else "rotation about"
    (name, k), rest = matches[0], matches[1:]
    text = f"{verb} {AXIS[k]} of {{{_short(name)}}}"
    if rest:
        text += (
            " (= " + ", ".join(f"{AXIS[j]} of {{{_short(n)}}}" for n, j in rest) + ")"
        )
    return text, name, k


def _short(frame_name: str) -> str:
    for prefix in ("link", "dh"):
        if frame_name.startswith(prefix) and frame_name[len(prefix) :].isdigit():
            return frame_name[len(prefix) :]
    return frame_name


def singular_directions(
    ident: Identifier, q: np.ndarray, tol=1e-7
) -> tuple[list[Direction], list[str]]:
    """The lost directions at q: zero rows of ⁱJ (4.21) and the left singular
    vectors for σ = 0 of J_v, J_ω and J, described in the DH frames."""
    spec, plant = ident.spec, ident.plant
    plant.SetPositions(ident.context, q)
    frames = [f for f in spec.dh_frames if plant.HasFrameNamed(f)] or [
        plant.world_frame().name()
    ]
    frames_R = [
        (f, plant.GetFrameByName(f).CalcPoseInWorld(ident.context).rotation().matrix())
        for f in frames
    ]
    J = ident.J(q)
    names = ("vx", "vy", "vz", "ωx", "ωy", "ωz")
    zero_rows = []
    for name, R in frames_R:
        Ji = ts.rotation_to_6d(R.T) @ J
        for r in ident.rows:
            if np.linalg.norm(Ji[r]) < max(1e-9, tol):
                kind = "translation along" if r < 3 else "rotation about"
                zero_rows.append(
                    f"row {names[r]} of ⁱJ, i = {_short(name)}: "
                    f"{kind} {AXIS[r % 3]} of {{{_short(name)}}}"
                )
    directions: list[Direction] = []
    p_W = (
        plant.GetFrameByName(spec.wrist_frame)
        .CalcPoseInWorld(ident.context)
        .translation()
    )
    rows_v = [r for r in ident.rows if r < 3]
    rows_w = [r for r in ident.rows if r >= 3]
    for rows, kind in ((rows_v, "translation"), (rows_w, "rotation")):
        if not rows:
            continue
        sub = J[rows]
        U, S, _ = np.linalg.svd(sub)
        S_full = np.zeros(len(rows))
        S_full[: len(S)] = S
        lost = [k for k in range(len(rows)) if S_full[k] < tol * max(S_full[0], 1.0)]
        if not lost:
            continue
        B = np.zeros((3, len(lost)))
        B[[r % 3 for r in rows]] = U[:, lost]
        directions += _describe_subspace(B, frames_R, kind, p_W, plant, ident, frames)
    # Left null vectors of the whole task J: coupled directions.
    Jt = J[ident.rows]
    U, S, _ = np.linalg.svd(Jt)
    S_full = np.zeros(len(ident.rows))
    S_full[: len(S)] = S
    for k in range(len(ident.rows)):
        if S_full[k] < tol * max(S_full[0], 1.0):
            u6 = np.zeros(6)
            u6[ident.rows] = U[:, k]
            found = _describe_coupled(u6, frames_R)
            if found:
                text, frame, axis = found
                directions.append(
                    Direction("coupled", [float(x) for x in u6], text, frame, axis)
                )
    return directions, zero_rows


def _describe_subspace(B, frames_R, kind, p_W, plant, ident, frames) -> list[Direction]:
    """Directions for a lost subspace with orthonormal basis B (3×d): frame
    axes that lie in it (all d from one frame if possible), else B's columns."""
    d = B.shape[1]
    if d == 1:
        u = B[:, 0]
        found = _describe_vector(u, frames_R, kind)
        if found is None and kind == "translation":
            found = _describe_line(u, p_W, plant, ident, frames)
        text, frame, axis = found or (
            f"{kind} along {np.round(u, 4).tolist()} (world)",
            None,
            None,
        )
        return [Direction(kind, [float(x) for x in u], text, frame, axis)]
    verb = "translation along" if kind == "translation" else "rotation about"
    spans = []
    for name, R in frames_R:
        inside = [k for k in range(3) if np.linalg.norm(B.T @ R[:, k]) > 1 - 1e-6]
        if len(inside) >= d:
            spans.append((name, R, inside[:d]))
    if spans:
        name, R, axes = spans[0]
        also = "; ".join(
            " and ".join(f"{AXIS[k]} of {{{_short(n)}}}" for k in ax)
            for n, _, ax in spans[1:]
        )
        suffix = f" (the lost {kind}s are also {also})" if also else ""
        return [
            Direction(
                kind,
                [float(x) for x in R[:, k]],
                f"{verb} {AXIS[k]} of {{{_short(name)}}}" + suffix,
                name,
                k,
            )
            for k in axes
        ]
    return [
        Direction(
            kind,
            [float(x) for x in B[:, k]],
            f"{kind} along {np.round(B[:, k], 4).tolist()} (world)",
        )
        for k in range(d)
    ]


def _describe_line(u, p_W, plant, ident, frames) -> str | None:
    """'along the line from the origin of {i} to the wrist point' (§4.6.2)."""
    for name in frames:
        o = plant.GetFrameByName(name).CalcPoseInWorld(ident.context).translation()
        d = p_W - o
        if np.linalg.norm(d) > 1e-6 and abs(abs(u @ d) / np.linalg.norm(d) - 1) < 1e-6:
            return (
                f"translation along the line from the origin of {{{_short(name)}}} "
                "to the wrist point: x of the thesis's frame {B} (eq. 4.19-4.20)",
                name,
                -1,
            )
    return None


def _describe_coupled(u6, frames_R) -> tuple | None:
    """A left-null vector of J that mixes translation and rotation (§4.5,
    eq. 4.14), written in the frames where its rotational part lies along one
    axis (the simplest first: where the translational part does too)."""
    if np.linalg.norm(u6[:3]) < 1e-6 or np.linalg.norm(u6[3:]) < 1e-6:
        return None
    found = []
    for name, R in frames_R:
        local = ts.rotation_to_6d(R.T) @ u6
        w = local[3:] / np.linalg.norm(local[3:])
        k = int(np.argmax(np.abs(w)))
        if abs(abs(w[k]) - 1) > 1e-6:
            continue
        v = local[:3]
        axes = [i for i in range(3) if abs(v[i]) > 1e-6 * np.linalg.norm(u6)]
        if len(axes) == 1:
            second = f"translation along {AXIS[axes[0]]} of {{{_short(name)}}}"
        else:
            unit = np.round(v / np.linalg.norm(v), 4).tolist()
            second = f"translation along {unit} in {{{_short(name)}}}"
        found.append(
            (
                len(axes) == 1,
                name,
                k,
                f"rotation about {AXIS[k]} of {{{_short(name)}}} with {second}",
            )
        )
    if not found:
        return None
    found.sort(key=lambda item: not item[0])  # single-axis translations first
    simple = [f for f in found if f[0]]
    best = found[0]
    text = "coupled: " + best[3]
    others = [f[3] for f in (simple[1:] if simple else [])]
    if others:
        text += " (= " + "; ".join(others) + ")"
    return text, best[1], best[2]


def escape_fraction(ident: Identifier, q) -> float:
    """How much of the end-effector's second-order motion along the null
    motions of J at q lies along the lost direction u: max over null
    vectors v of |uᵀ ẍ₂| / |ẍ₂|, ẍ₂ = d²x/dε² along q + ε v (J v = 0, so the
    first-order motion is zero)."""
    lost, null = ident.singular_spaces(q)
    candidates = list(null) + [
        v / np.linalg.norm(v)
        for v in (ident.rng.normal(size=len(null)) @ null for _ in range(4))
    ]
    h = 1e-3

    def x(qq):
        ident.plant.SetPositions(ident.context, qq)
        X = ident.tool.CalcPoseInWorld(ident.context)
        return X.multiply(ident.p_TW), X.rotation()

    p0, R0 = x(q)
    best = 0.0
    for v in candidates:
        (pp, Rp), (pm, Rm) = x(q + h * v), x(q - h * v)
        a_p = (pp - 2 * p0 + pm) / h**2
        a_w = (_rotvec(Rp @ R0.inverse()) + _rotvec(Rm @ R0.inverse())) / h**2
        acc = np.concatenate([a_p, a_w])[ident.rows]
        norm = np.linalg.norm(acc)
        if norm < 1e-6:  # an exact self-motion: nothing moves
            continue
        best = max(best, float(np.linalg.norm(lost.T @ acc) / norm))
    return best


def _rotvec(R) -> np.ndarray:
    aa = R.ToAngleAxis()
    return aa.angle() * aa.axis()


def singularity_type(ident: Identifier, q) -> tuple[str, float]:
    """Type 1 or type 2 (§4.2, §5.3.4, Table 5.1), decided numerically.

    A null motion of J at the singularity does not move the end-effector to
    first order; to second order it moves it by ẍ₂. Type 1: the null motion
    moves the end-effector mostly *along the lost direction*, out of the
    singularity (the elbow: retracting the straight arm; the planar arm of
    Fig. 5.1): escape fraction ≥ 0.5. Type 2: it mostly reconfigures the arm
    (the motion it causes lies in the task directions, which the controller
    holds) or does not move the end-effector at all (an exact self-motion,
    the wrist's joint 4 against joint 6), shifting the singular direction:
    escape fraction < 0.5. Returns the type and the escape fraction.
    """
    fraction = escape_fraction(ident, q)
    return ("type 1" if fraction >= 0.5 else "type 2"), fraction


def exit_share(ident: Identifier, conditions: list[Condition], q) -> float:
    """How much a null motion can change the family's factors to first
    order: max over the conditions s_i of |P ∇s_i| / |∇s_i|, P the projector
    on the null space of the task J at q (J v = 0). Zero: every null motion
    keeps s = 0 (the arm stays singular, only the lost direction moves: the
    thesis's type 2, e.g. the PUMA wrist's q4/q6 self-motion); clearly
    positive: some null motion leaves the singular set (type 1). Unit-free
    (the s_i are functions of q alone), unlike :func:`escape_fraction`;
    reported next to it, not used for the type."""
    _, null = ident.singular_spaces(q)
    gradients = ident.system(conditions)[1](q)
    shares = [
        float(np.linalg.norm(null @ g) / np.linalg.norm(g))
        for g in gradients
        if np.linalg.norm(g) > 1e-12
    ]
    return max(shares, default=0.0)


def family_type(
    ident: Identifier, conditions: list[Condition], q, samples: int = 6
) -> tuple[str, float, tuple[float, float], int, tuple[float, float]]:
    """:func:`singularity_type` over a family: the escape fraction at ``q``
    and at up to ``samples`` - 1 more solutions of the family within the
    limits (one point can be unrepresentative: on a redundant arm the
    fraction changes along a family). The type is the median's; also
    returns the median, the (min, max) range, the number of points and the
    (min, max) of :func:`exit_share` at the same points."""
    points = [q] + [
        x for x in ident.solve(conditions, tries=samples - 1) if ident.rank_drop(x) > 0
    ]
    fractions = np.array([escape_fraction(ident, x) for x in points])
    shares = np.array([exit_share(ident, conditions, x) for x in points])
    median = float(np.median(fractions))
    kind = "type 1" if median >= 0.5 else "type 2"
    return (
        kind,
        median,
        (float(fractions.min()), float(fractions.max())),
        len(points),
        (float(shares.min()), float(shares.max())),
    )


# --------------------------------------------------------------------------
# Families
# --------------------------------------------------------------------------


def _family(ident, conds, drop, q, parent=None) -> Family:
    directions, zero_rows = singular_directions(ident, q)
    return Family(
        conditions=[c.text for c in conds],
        rank_drop=int(drop),
        sample_q_deg=[float(v) for v in _to_display(ident, q)],
        directions=directions,
        zero_rows=zero_rows,
        parent=parent,
    )


def _to_display(ident, q):
    out = np.array(q, dtype=float).copy()
    for j in ident.chain.joints:
        if j.kind == "revolute":
            out[j.index] = np.degrees(out[j.index])
    return out


def _block(c: Condition) -> str:
    return "orientation" if c.block in ("orientation", "wrist") else c.block


def find_families(
    ident: Identifier,
    conditions: list[Condition],
    max_size: int = 5,
    progress=None,
):
    """Condition sets whose generic rank drop exceeds that of every proper
    subset: the families (minimal singular sets, and the sets where a family
    loses more rank, Table 4.2). Sets of three or more conditions are tried
    when they extend a family already found or stay within one block."""
    cache: dict[frozenset, tuple] = {}

    def drop_of(subset):
        key = frozenset(c.key() for c in subset)
        if key not in cache:
            cache[key] = ident.generic_drop(list(subset))
        return cache[key]

    families: list[tuple[list[Condition], int, np.ndarray]] = []
    for size in range(1, max_size + 1):
        for subset in itertools.combinations(conditions, size):
            keys = {c.key() for c in subset}
            if size >= 3:
                extends = any({c.key() for c in f} < keys for f, _, _ in families)
                one_block = len({_block(c) for c in subset}) == 1 and size <= 4
                if not (extends or one_block):
                    continue
            if progress is not None:
                progress(f"families: {len(cache)} condition sets solved")
            drop, q = drop_of(subset)
            if not drop:
                continue
            best_sub = 0
            for r in range(1, size):
                for sub in itertools.combinations(subset, r):
                    d, _ = drop_of(sub)
                    best_sub = max(best_sub, d or 0)
            if drop > best_sub:
                families.append((list(subset), drop, q))
    return _prune(ident, families), drop_of


def _length(conds) -> int:
    return sum(len(c.text) for c in conds)


def _prune(ident, families):
    """Drops the families whose solutions all lie in other, simpler families
    with at least their rank drop: a set with fewer conditions, or one with
    as many that is a part of it (e.g. f ∧ s2 = 0, where f reduces to s4 c3 on
    s2 = 0, is the union of s2 ∧ s4 (inside s4 = 0) and s2 ∧ c3: it goes, and
    s2 ∧ c3 stays). Of two equivalent sets the more simply written is kept.

    A set's solutions can have branches of different rank drop (puma7: the
    arm straight up, drop 2, and a drop-1 branch of the same conditions);
    a solution is covered by a simpler family of at least *its own* drop
    (never more than the set's), so a set whose drop-2 points lie in a
    simpler drop-2 family and whose drop-1 points lie in a drop-1 family
    goes, whichever branch its first samples happened to fall on."""
    samples = [ident.solve(conds, tries=4) for conds, _, _ in families]
    drops = [[ident.rank_drop(x) for x in points] for points in samples]

    def inside(points, conds):
        return all(max(abs(float(c.function(x))) for c in conds) < 1e-8 for x in points)

    kept = []
    for i, (conds, drop, q) in enumerate(families):

        def covers(j, i=i, conds=conds):
            other = families[j][0]
            if j == i or len(other) > len(conds):
                return False
            if len(other) < len(conds):
                return True
            part = inside(samples[j], conds)  # the other set lies inside this one
            equivalent = part and inside(samples[i], other)
            # of two equivalent sets keep the one written more simply
            simpler = (_length(other), j) < (_length(conds), i)
            return (part and not equivalent) or (equivalent and simpler)

        coverers = [j for j in range(len(families)) if covers(j)]
        covered = bool(samples[i]) and all(
            any(
                families[j][1] >= min(x_drop, drop) and inside([x], families[j][0])
                for j in coverers
            )
            for x, x_drop in zip(samples[i], drops[i], strict=True)
        )
        if not covered:
            kept.append((conds, drop, q))
    return kept


def find_subfamilies(ident, conditions, families, drop_of, all_families, max_extra=2):
    """Table 4.2: each minimal family with one or two more factors of the same
    block, where they have solutions within the limits (rank drop reported)."""
    out = []
    seen = {frozenset(c.key() for c in f) for f, _, _ in all_families}
    for fam, _, _ in families:
        block = _block(fam[0])
        others = [
            c
            for c in conditions
            if _block(c) == block and c.key() not in {x.key() for x in fam}
        ]
        for extra in range(1, max_extra + 1):
            for add in itertools.combinations(others, extra):
                subset = list(fam) + list(add)
                key = frozenset(c.key() for c in subset)
                if key in seen:
                    continue
                seen.add(key)
                d, q = drop_of(subset)
                if d is None:
                    continue
                out.append((subset, d, q, fam))
    return out


def _solutions_text(ident, cond: Condition) -> list[str]:
    """For a factor of one joint: its roots within the limits, in degrees."""
    if len(cond.joints) != 1:
        return []
    j = cond.joints[0] - 1
    joint = next(x for x in ident.chain.joints if x.index == j)
    if joint.kind != "revolute":
        return []
    grid = np.linspace(ident.lower[j], ident.upper[j], 20001)
    q = np.tile(ident.random_q(), (grid.size, 1))
    q[:, j] = grid
    values = np.array([float(cond.function(row)) for row in q])
    roots = []
    for k in np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0)[0]:
        lo, hi = grid[k], grid[k + 1]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            qq = q[k].copy()
            qq[j] = lo
            f_lo = float(cond.function(qq))
            qq[j] = mid
            if np.sign(float(cond.function(qq))) == np.sign(f_lo):
                lo = mid
            else:
                hi = mid
        root = np.degrees(0.5 * (lo + hi))
        if not roots or abs(root - roots[-1]) > 1e-6:
            roots.append(root)
    return [f"q{j + 1} = {r:.4f}°" for r in roots]


def _fixed_joints(ident, conds) -> list[str]:
    """Joints that take one value on every sampled solution of ``conds``, and
    the sum of two such neighbours (q5 + q6 of §8.4.1)."""
    samples = ident.solve(conds, tries=8)
    if len(samples) < 2:
        return []
    Q = np.array(samples)
    fixed = [
        j
        for j in ident.chain.joints
        if j.kind == "revolute" and np.ptp(Q[:, j.index]) < 1e-5
    ]
    out = [f"q{j.index + 1} = {np.degrees(Q[0, j.index]):.4f}°" for j in fixed]
    for a, b in zip(fixed, fixed[1:], strict=False):
        if b.index == a.index + 1:
            total = np.degrees(Q[0, a.index] + Q[0, b.index])
            out.append(f"q{a.index + 1} + q{b.index + 1} = {total:.4f}°")
    return out


# --------------------------------------------------------------------------
# Completeness check (§4.7)
# --------------------------------------------------------------------------


def completeness_check(ident: Identifier, conditions: list[Condition]):
    """§4.7 for a redundant arm with a spherical wrist (see the module doc)."""
    spec, chain = ident.spec, ident.chain
    n, k = len(chain.joints), spec.position_joints
    if n <= 6 or k == 0:
        return None
    wrist = [c for c in conditions if c.block == "wrist"]
    if not wrist:
        return None
    w = wrist[0]
    # The wrist's singular direction: the zero row of J22 in a chain frame.
    q = ident.solve([w], tries=1)[0]
    frames = [f for f in spec.dh_frames if ident.plant.HasFrameNamed(f)]
    # Look first in the frame of the first wrist joint (the thesis's {5} of
    # the 7-DoF arm, {7} of the PUMA on the XR4000), then in the others.
    first_wrist = ident.plant.GetJointByName(chain.joints[k].name).child_body().name()
    if first_wrist in frames:
        frames = [first_wrist] + [f for f in frames if f != first_wrist]
    found = None
    for name in frames:
        J = ident.J(q, expressed_in=name)
        J22 = J[3:, k:]
        for r in range(3):
            if np.linalg.norm(J22[r]) < 1e-9:
                found = (name, r)
                break
        if found:
            break
    if found is None:
        return None
    name, r = found
    J_sym = chain.jacobian(spec.wrist_frame, expressed_in=name)
    dots = J_sym[3 + r, :k]  # z_i · (singular direction), the J21 part of the row
    # On the wrist singularity itself (eq. 4.17): s_k = 0, c_k = 1.
    wrist_joint = next(
        (
            j
            for j in chain.joints
            if j.kind == "revolute" and sp.expand(w.expr - j.s) == 0
        ),
        None,
    )
    if wrist_joint is not None:
        dots = dots.subs({wrist_joint.s: 0, wrist_joint.c: 1})
    pool: dict[str, Condition] = {}
    for expr in dots:
        for factor in _factors_of(expr, chain):
            factor = _normalize(factor)
            if str(factor) not in pool:
                c = Condition(
                    factor,
                    chain.pretty(factor),
                    "candidate",
                    _joint_numbers(factor, chain),
                )
                c.function = chain.lambdify(factor)
                pool[str(factor)] = c
    candidates = list(pool.values())
    results = []
    for size in range(1, len(candidates) + 1):
        for subset in itertools.combinations(candidates, size):
            conds = [w] + list(subset)
            samples = ident.solve(conds, tries=6)
            if not samples:
                continue
            drops = [ident.rank_drop(x) for x in samples]
            drop = min(drops)
            qs = samples[int(np.argmin(drops))]
            Jw = ident.J(qs)[3:]
            sw = np.linalg.svd(Jw, compute_uv=False)
            jw_deficient = bool(sw[-1] < 1e-7 * sw[0])
            results.append(
                {
                    "conditions": [c.text for c in conds],
                    "J_singular": drop > 0,
                    "rank_drop": int(drop),
                    "J_omega_rank_deficient": jw_deficient,
                    "missed_by_J_omega": bool(drop > 0 and not jw_deficient),
                    "sample_q_deg": [round(v, 4) for v in _to_display(ident, qs)],
                }
            )
    return CompletenessCheck(
        wrist_factor=w.text,
        wrist_direction=f"rotation about {AXIS[r]} of {{{_short(name)}}}",
        candidate_factors=[c.text for c in candidates],
        results=results,
    )


# --------------------------------------------------------------------------
# The thesis's own statements, checked on the model
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class ThesisStatement:
    """A singular configuration as the thesis states it, with the number of
    DoF it says are lost. Joints are numbered as in the thesis (1-based, in
    the model's joint order; on the XR4000 q1, q2, q3 are the base).

    Attributes:
        text: the statement, in the thesis's terms.
        source: where the thesis makes it.
        fixed_deg: joint number → value [deg] that the statement fixes.
        rank_drop: the number of lost DoF the thesis states.
        tie: (i, j, offset_deg) for q_i = offset - q_j (e.g. s56 = 0).
        directions: the lost directions it names, each (kind, axis, frame):
            kind "translation" or "rotation" (that axis of that model frame
            is a lost direction), "rotation part" (a lost direction turns
            about that axis, coupled with some translation: the PUMA wrist,
            §4.5) or "line" (translation along the line from the frame's
            origin to the wrist point, axis None: the elbow's {B}).
    """

    text: str
    source: str
    fixed_deg: dict
    rank_drop: int
    tie: tuple | None = None
    directions: tuple = ()


def _direction_lost(ident: Identifier, q, direction, lost: np.ndarray) -> bool:
    """Whether ``direction`` (see :class:`ThesisStatement`) lies in the span
    of the lost task directions ``lost`` (columns of U for σ = 0, task rows)
    at q, to 1e-6."""
    kind, axis, frame = direction
    ident.plant.SetPositions(ident.context, q)
    X_WF = ident.plant.GetFrameByName(frame).CalcPoseInWorld(ident.context)
    if kind == "line":
        p_W = ident.tool.CalcPoseInWorld(ident.context).multiply(ident.p_TW)
        a = p_W - X_WF.translation()
        a = a / np.linalg.norm(a)
    else:
        a = X_WF.rotation().matrix()[:, AXIS.index(axis)]
    u = np.zeros(6)
    if kind in ("translation", "line"):
        u[:3] = a
    elif kind == "rotation":
        u[3:] = a
    elif kind == "rotation part":
        rot = _rows_to_6(ident, lost)[3:]  # rotational parts of the lost space
        Q, sigma, _ = np.linalg.svd(rot, full_matrices=False)
        Q = Q[:, sigma > 1e-9]
        return bool(Q.size and np.linalg.norm(Q.T @ a) > 1 - 1e-6)
    else:
        raise ValueError(f"unknown direction kind {kind!r}")
    u_task = u[ident.rows]
    if np.linalg.norm(u_task) < 1e-9:
        return False
    u_task = u_task / np.linalg.norm(u_task)
    return bool(np.linalg.norm(lost.T @ u_task) > 1 - 1e-6)


def _direction_text(direction) -> str:
    kind, axis, frame = direction
    if kind == "line":
        return f"translation along the line from {{{frame}}} to the wrist point"
    if kind == "rotation part":
        return f"rotation about {axis} of {{{frame}}}, coupled"
    return f"{kind} along {axis} of {{{frame}}}".replace(
        "rotation along", "rotation about"
    )


def _rows_to_6(ident: Identifier, vectors: np.ndarray) -> np.ndarray:
    """Task-row vectors (m × k) back into [v; ω] (6 × k), zeros elsewhere."""
    out = np.zeros((6, vectors.shape[1]))
    out[ident.rows] = vectors
    return out


THESIS_STATEMENTS = {
    "puma560": [
        ThesisStatement("elbow lock d4 c3 - a3 s3 = 0 at q3 = 92.68°: translation "
                        "along x of {B}, the line from the base to the wrist point",
                        "eq. 4.2, 4.19-4.20", {3: 92.6836}, 1,
                        directions=(("line", None, "link0"),)),
        ThesisStatement("wrist s5 = 0: rotation about x of {4} (coupled with a "
                        "translation)", "eq. 4.2, §4.5, §4.6.3", {5: 0.0}, 1,
                        directions=(("rotation part", "x", "link4"),)),
    ],
    "pa10": [
        ThesisStatement("elbow s4 = 0: translation along Z4", "Table 4.2",
                        {4: 0.0}, 1, directions=(("translation", "z", "dh4"),)),
        ThesisStatement("s2 = s3 = s4 = 0: translation along Z4 and Y4",
                        "Table 4.2", {2: 0.0, 3: 0.0, 4: 0.0}, 2,
                        directions=(("translation", "z", "dh4"),
                                    ("translation", "y", "dh4"))),
        ThesisStatement("internal s2 = 0 ∧ c3 = 0: translation along Z4",
                        "§4.4.4, §4.6.7", {2: 0.0, 3: 90.0}, 1,
                        directions=(("translation", "z", "dh4"),)),
        ThesisStatement("q2 … q5 = 0: translation along Z4, Y4 and rotation "
                        "about X4, 3 DoF", "Table 4.2, §4.4.4, §4.6.7",
                        {2: 0.0, 3: 0.0, 4: 0.0, 5: 0.0}, 3,
                        directions=(("translation", "z", "dh4"),
                                    ("translation", "y", "dh4"),
                                    ("rotation", "x", "dh4"))),
        ThesisStatement("the arm and the wrist straightened (q2 … q6 = 0): 3 DoF, "
                        "Table 4.2's Z4, Y4 and rotation about X4", "Fig. 4.8",
                        {2: 0.0, 3: 0.0, 4: 0.0, 5: 0.0, 6: 0.0}, 3,
                        directions=(("translation", "z", "dh4"),
                                    ("translation", "y", "dh4"),
                                    ("rotation", "x", "dh4"))),
    ],
    "puma7": [
        ThesisStatement("s5 = 0 ∧ s6 = 0: coupled, missed by J_ω alone",
                        "§4.5, §4.7", {5: 0.0, 6: 0.0}, 1),
    ],
    "puma560_xr4000": [
        ThesisStatement("position q5 = -90° ∧ q5 + q6 = +2.68° (the sign the "
                        "model's limits allow): translation along Z0", "§8.4.1",
                        {5: -90.0, 6: 92.6836}, 1,
                        directions=(("translation", "z", "link0"),)),
        ThesisStatement("orientation s7 = s8 = s56 = 0: rotation about X7 (the "
                        "arm's {4})", "§8.4.2", {7: 0.0, 8: 0.0}, 1,
                        tie=(6, 5, 0.0), directions=(("rotation", "x", "link4"),)),
    ],
    "planar2r": [
        ThesisStatement("outstretched q2 = 0: translation along x of {1}",
                        "§4.6.6, Fig. 5.1", {2: 0.0}, 1,
                        directions=(("translation", "x", "link1"),)),
    ],
}  # fmt: skip


def check_statements(
    ident: Identifier,
    statements: list[ThesisStatement],
    *,
    samples: int = 50,
    tol: float = 1e-5,
) -> list[dict]:
    """The rank drop of the task J where each statement puts the arm, at
    ``samples`` random values of the joints it leaves free (within the
    limits): the generic drop (the smallest) and the largest seen.

    ``tol`` is loose enough for the rounded 92.6836° of the elbow lock."""
    rng = np.random.default_rng(11)
    out = []
    for st in statements:
        drops = []
        direction_hits = np.zeros(len(st.directions), dtype=int)
        for _ in range(samples * 20):
            q = rng.uniform(ident.lower, ident.upper)
            for joint, deg in st.fixed_deg.items():
                q[joint - 1] = np.radians(deg)
            if st.tie is not None:
                i, j, offset = st.tie
                q[i - 1] = np.radians(offset) - q[j - 1]
            if np.any(q < ident.lower) or np.any(q > ident.upper):
                continue
            drops.append(ident.rank_drop(q, tol=tol))
            if st.directions:
                lost = ident.singular_spaces(q, tol=tol)[0]
                direction_hits += [
                    _direction_lost(ident, q, d, lost) for d in st.directions
                ]
            if len(drops) == samples:
                break
        if not drops:
            found = None
        else:
            found = {"generic": min(drops), "max": max(drops), "samples": len(drops)}
        directions = [
            {"direction": _direction_text(d), "lost_at": int(hits)}
            for d, hits in zip(st.directions, direction_hits, strict=True)
        ]
        agrees = (
            found is not None
            and found["generic"] == st.rank_drop
            and all(d["lost_at"] == found["samples"] for d in directions)
        )
        out.append(
            {
                "statement": st.text,
                "source": st.source,
                "stated_rank_drop": st.rank_drop,
                "found_rank_drop": found,
                "directions": directions,
                "agrees": agrees,
            }
        )
    return out


# --------------------------------------------------------------------------
# SVD examples (§4.6.6) and the whole report
# --------------------------------------------------------------------------


def svd_at(ident: Identifier, q_deg, rows=None) -> dict:
    """U, Σ, V of the task J (or of its ``rows``) at a pose in degrees."""
    from opspace.diagrams.robots import pose_to_q

    q = pose_to_q(ident.plant, q_deg)
    J = ident.J(q)[ident.rows if rows is None else list(rows)]
    U, S, Vt = np.linalg.svd(J)
    return {
        "q_deg": [float(v) for v in q_deg],
        "rows": list(ident.rows if rows is None else rows),
        "sigma": [float(v) for v in S],
        "U": np.round(U, 4).tolist(),
        "V": np.round(Vt.T, 4).tolist(),
    }


def identify(robot: str, *, seed: int = 0, progress=None) -> IdentificationReport:
    """The chapter-4 report of ``robot`` (see the module docstring).

    ``progress``, if given, is called with a short text at each stage (the
    redundant arms take a minute or two)."""

    def say(text: str) -> None:
        if progress is not None:
            progress(text)

    say("symbolic Jacobian")
    ident = Identifier(robot, seed=seed)
    say("factors")
    conditions, factors = find_conditions(ident)
    families_raw, drop_of = find_families(ident, conditions, progress=progress)
    say("types and directions")
    families = []
    for conds, drop, q in families_raw:
        fam = _family(ident, conds, drop, q)
        (
            fam.singularity_type,
            fam.escape_fraction,
            fam.escape_range,
            fam.type_samples,
            fam.exit_share_range,
        ) = family_type(ident, conds, q)
        fam.solutions = (
            _solutions_text(ident, conds[0]) if len(conds) == 1 else []
        ) or _fixed_joints(ident, conds)
        families.append(fam)
    minimal = [
        (c, d, q)
        for c, d, q in families_raw
        if not any(
            {x.key() for x in f} < {x.key() for x in c} for f, _, _ in families_raw
        )
    ]
    say("sub-families")
    subfamilies = []
    for conds, drop, q, parent in find_subfamilies(
        ident, conditions, minimal, drop_of, families_raw
    ):
        fam = _family(ident, conds, drop, q, parent=" ∧ ".join(c.text for c in parent))
        subfamilies.append(fam)
    say("completeness check")
    completeness = completeness_check(ident, conditions)
    notes = []
    svd_examples = []
    spec = ident.spec
    if robot == "planar2r":
        svd_examples = [svd_at(ident, [0.0, 0.0]), svd_at(ident, [150.0, 0.0])]
    if robot == "puma560":
        svd_examples = [svd_at(ident, spec.poses["qB"], rows=(0, 1, 2))]
        notes.append(
            "Eq. 4.28-4.30 print σ = 1.4216, 0.1187, 0 for J_v at the head lock "
            "(q2 = -45°, q3 = 2.9177°); Table A.1 gives the σ above. The singular "
            "direction (third column of U = ±y0) agrees."
        )
        notes.append(
            "Eq. 4.14 prints -0.06 in row 3, column 1 of ⁴J at qA; Table A.1 gives "
            "-(d2 + d3) = -0.1501."
        )
    poses = []
    for pose_name in spec.poses:
        q = spec.pose(ident.plant, pose_name)
        # named poses are rounded (q3 = 92.6836°): a looser rank tolerance
        drop = ident.rank_drop(q, tol=1e-5)
        if drop:
            directions, zero_rows = singular_directions(ident, q, tol=1e-5)
            poses.append(
                {
                    "pose": pose_name,
                    "q_deg": [round(float(v), 4) for v in _to_display(ident, q)],
                    "rank_drop": drop,
                    "directions": [d.description for d in directions],
                    "zero_rows": zero_rows,
                }
            )
    say("the thesis's statements")
    thesis_checks = check_statements(ident, THESIS_STATEMENTS.get(robot, []))
    return IdentificationReport(
        robot=robot,
        thesis_checks=thesis_checks,
        poses=poses,
        joints=[j.name for j in ident.chain.joints],
        factors=factors,
        families=families,
        subfamilies=subfamilies,
        completeness=completeness,
        svd_examples=svd_examples,
        notes=notes,
    )


# --------------------------------------------------------------------------
# How much of the joint space is singular (§8.4: the mobile base shrinks it)
# --------------------------------------------------------------------------


def singular_region_fraction(
    ident: Identifier,
    families: list[list[Condition]],
    *,
    samples: int = 20000,
    relative_threshold: float = 0.05,
    seed: int = 1,
) -> float:
    """Fraction of a uniform sample of the joint space (within the limits)
    that lies in a singular region D = {q : |s_i(q)| ≤ s0_i} (eq. 5.2) of one
    of ``families`` (all of a family's factors small at once). s0_i is
    ``relative_threshold`` times the largest |s_i| over the sample, so that
    factors in metres and in sines compare."""
    rng = np.random.default_rng(seed)
    Q = rng.uniform(ident.lower, ident.upper, size=(samples, ident.lower.size)).T
    inside = np.zeros(samples, dtype=bool)
    for conds in families:
        member = np.ones(samples, dtype=bool)
        for c in conds:
            values = np.abs(
                np.broadcast_to(np.asarray(c.function(Q), dtype=float), (samples,))
            )
            member &= values <= relative_threshold * values.max()
        inside |= member
    return float(inside.mean())
