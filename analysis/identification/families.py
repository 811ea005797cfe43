"""Stage 3: families (condition sets whose generic rank drop exceeds that of
every proper subset), their pruning, sub-families (Table 4.2) and the joint
values that solve them within the limits."""

from __future__ import annotations

import itertools

import numpy as np

from opspace.analysis.identification.directions import singular_directions
from opspace.analysis.identification.model import Condition, Family, Identifier


def make_family(ident, conds, drop, q, parent=None) -> Family:
    directions, zero_rows = singular_directions(ident, q)
    return Family(
        conditions=[c.text for c in conds],
        rank_drop=int(drop),
        sample_q_deg=[float(v) for v in to_display(ident, q)],
        directions=directions,
        zero_rows=zero_rows,
        parent=parent,
    )


def to_display(ident, q):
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


def solutions_text(ident, cond: Condition) -> list[str]:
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


def fixed_joints(ident, conds) -> list[str]:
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
