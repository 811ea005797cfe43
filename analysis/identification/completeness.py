"""Stage 6: the completeness check of §4.7 for redundant arms with a
spherical wrist: coupled singularities that the J_ω condition misses."""

from __future__ import annotations

import itertools

import numpy as np
import sympy as sp

from opspace.analysis.identification.directions import short_name
from opspace.analysis.identification.factors import (
    factors_of,
    joint_numbers,
    normalize,
)
from opspace.analysis.identification.families import to_display
from opspace.analysis.identification.model import (
    AXIS,
    CompletenessCheck,
    Condition,
    Identifier,
)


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
        for factor in factors_of(expr, chain):
            factor = normalize(factor)
            if str(factor) not in pool:
                c = Condition(
                    factor,
                    chain.pretty(factor),
                    "candidate",
                    joint_numbers(factor, chain),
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
                    "sample_q_deg": [round(v, 4) for v in to_display(ident, qs)],
                }
            )
    return CompletenessCheck(
        wrist_factor=w.text,
        wrist_direction=f"rotation about {AXIS[r]} of {{{short_name(name)}}}",
        candidate_factors=[c.text for c in candidates],
        results=results,
    )
