"""Stage 5: the type of a singularity (§4.2, Table 5.1): whether a null-space
motion can leave it (type 1) or only shifts the singular direction (type 2);
the escape fraction and the exit share."""

from __future__ import annotations

import numpy as np

from opspace.analysis.identification.model import Condition, Identifier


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
