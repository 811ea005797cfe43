"""The thesis's own statements about each robot's singularities (Table 4.2,
Fig. 4.8, eq. 4.2, §4.7, §8.4), kept as data in ``thesis_data.yaml``, and
their check on the model: the rank drop where each statement puts the arm
and whether the directions it names are lost there."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from opspace.analysis.identification.model import AXIS, Identifier

THESIS_DATA = Path(__file__).with_name("thesis_data.yaml")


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


def load_thesis_data(path: Path = THESIS_DATA) -> dict:
    """The thesis's data per robot (``thesis_data.yaml``): its statements
    as :class:`ThesisStatement` objects, its SVD examples and notes."""
    raw = yaml.safe_load(path.read_text())
    out = {}
    for robot, entry in raw.items():
        statements = [
            ThesisStatement(
                text=s["text"],
                source=s["source"],
                fixed_deg={int(k): float(v) for k, v in s["fixed_deg"].items()},
                rank_drop=int(s["rank_drop"]),
                tie=tuple(s["tie"]) if s.get("tie") is not None else None,
                directions=tuple(tuple(d) for d in s.get("directions", ())),
            )
            for s in entry.get("statements", [])
        ]
        out[robot] = {
            "statements": statements,
            "svd_examples": entry.get("svd_examples", []),
            "notes": entry.get("notes", []),
        }
    return out


THESIS_DATA_BY_ROBOT = load_thesis_data()
#: robot -> the thesis's statements about it (checked by check_statements).
THESIS_STATEMENTS = {
    robot: entry["statements"]
    for robot, entry in THESIS_DATA_BY_ROBOT.items()
    if entry["statements"]
}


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
