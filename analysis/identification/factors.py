"""Stage 2: the factors s_i(q) of det J (eq. 4.2), of the Binet–Cauchy minors
(eq. 4.6, §4.4.2) or of the planar det J, as conditions s_i = 0."""

from __future__ import annotations

import itertools

import sympy as sp

from opspace.analysis.identification.model import Condition, Identifier
from opspace.analysis.symbolic_kinematics import drop_unit_factors


def joint_numbers(expr, chain) -> tuple[int, ...]:
    free = expr.free_symbols
    out = []
    for j in chain.joints:
        syms = {j.q} | ({j.c, j.s} if j.kind == "revolute" else set())
        if free & syms:
            out.append(j.index + 1)
    return tuple(out)


def factors_of(expr, chain) -> list[sp.Expr]:
    if expr == 0:
        return []
    _, factors = sp.factor_list(sp.expand(expr))
    return [f for f, _ in drop_unit_factors(factors, chain.joints)]


def _single_angle(text: str) -> bool:
    """True if the pretty form uses one angle only (s4, c4, s56, c234...)."""
    import re

    angles = set(re.findall(r"\b[sc](\d+)\b", text))
    return len(angles) <= 1


def normalize(expr) -> sp.Expr:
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
        for factor in factors_of(expr, chain):
            factor = normalize(factor)
            if single_angle_only and not _single_angle(chain.pretty(factor)):
                continue
            key = str(factor)
            if key not in found:
                found[key] = Condition(
                    expr=factor,
                    text=chain.pretty(factor),
                    block=block,
                    joints=joint_numbers(factor, chain),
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
