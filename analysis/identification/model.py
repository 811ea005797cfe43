"""The identification's data (conditions, directions, families, the report)
and the analysis object that holds a robot's plant, symbolic chain and
numeric helpers (J, rank drop, the condition-set solver)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from opspace.analysis import task_space as ts
from opspace.analysis.symbolic_kinematics import SymbolicChain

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
    """Holds the robot's plant, its symbolic chain and numeric helpers.

    Args:
        spec: the robot's description (``opspace.diagrams.robots.RobotSpec``:
            its frames, DH length names, task rows, named poses).
        plant: a finalized MultibodyPlant of that robot alone.
        seed: for the random starts of the solver.
    """

    def __init__(self, spec, plant, *, seed: int = 0):
        self.spec = spec
        self.plant = plant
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
