"""The whole chapter-4 report of a robot, stage after stage, and the share of
the joint space that is singular (§8.4)."""

from __future__ import annotations

import numpy as np

from opspace.analysis import task_space as ts
from opspace.analysis.identification.completeness import completeness_check
from opspace.analysis.identification.directions import singular_directions
from opspace.analysis.identification.factors import find_conditions
from opspace.analysis.identification.families import (
    find_families,
    find_subfamilies,
    fixed_joints,
    make_family,
    solutions_text,
    to_display,
)
from opspace.analysis.identification.model import (
    Condition,
    IdentificationReport,
    Identifier,
)
from opspace.analysis.identification.singularity_types import family_type
from opspace.analysis.identification.thesis_statements import (
    THESIS_DATA_BY_ROBOT,
    check_statements,
)


def svd_at(ident: Identifier, q_deg, rows=None) -> dict:
    """U, Σ, V of the task J (or of its ``rows``) at a pose in degrees."""
    q = ts.pose_to_q(ident.plant, q_deg)
    J = ident.J(q)[ident.rows if rows is None else list(rows)]
    U, S, Vt = np.linalg.svd(J)
    return {
        "q_deg": [float(v) for v in q_deg],
        "rows": list(ident.rows if rows is None else rows),
        "sigma": [float(v) for v in S],
        "U": np.round(U, 4).tolist(),
        "V": np.round(Vt.T, 4).tolist(),
    }


def identify(spec, plant, *, seed: int = 0, progress=None) -> IdentificationReport:
    """The chapter-4 report of a robot (see the package docstring).

    Args:
        spec: the robot's description (``opspace.diagrams.robots.RobotSpec``).
        plant: a finalized MultibodyPlant of the robot alone.
        seed: for the solver's random starts.
        progress: if given, called with a short text at each stage (the
            redundant arms take a minute or two).
    """
    robot = spec.name

    def say(text: str) -> None:
        if progress is not None:
            progress(text)

    say("symbolic Jacobian")
    ident = Identifier(spec, plant, seed=seed)
    say("factors")
    conditions, factors = find_conditions(ident)
    families_raw, drop_of = find_families(ident, conditions, progress=progress)
    say("types and directions")
    families = []
    for conds, drop, q in families_raw:
        fam = make_family(ident, conds, drop, q)
        (
            fam.singularity_type,
            fam.escape_fraction,
            fam.escape_range,
            fam.type_samples,
            fam.exit_share_range,
        ) = family_type(ident, conds, q)
        fam.solutions = (
            solutions_text(ident, conds[0]) if len(conds) == 1 else []
        ) or fixed_joints(ident, conds)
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
        fam = make_family(
            ident, conds, drop, q, parent=" ∧ ".join(c.text for c in parent)
        )
        subfamilies.append(fam)
    say("completeness check")
    completeness = completeness_check(ident, conditions)
    data = THESIS_DATA_BY_ROBOT.get(robot, {})
    notes = list(data.get("notes", []))
    svd_examples = [
        svd_at(
            ident,
            spec.poses[example["pose"]] if "pose" in example else example["q_deg"],
            rows=example.get("rows"),
        )
        for example in data.get("svd_examples", [])
    ]
    spec = ident.spec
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
                    "q_deg": [round(float(v), 4) for v in to_display(ident, q)],
                    "rank_drop": drop,
                    "directions": [d.description for d in directions],
                    "zero_rows": zero_rows,
                }
            )
    say("the thesis's statements")
    thesis_checks = check_statements(ident, data.get("statements", []))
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
