"""Singularity identification (thesis ch. 4) against the thesis's statements."""

import numpy as np
import pytest

from opspace.analysis.identification import (
    THESIS_STATEMENTS,
    check_statements,
    completeness_check,
    find_conditions,
    singular_directions,
    singular_region_fraction,
    svd_at,
)
from opspace.apps.identify import identify_robot

from conftest import make_identifier

A2, A3, D4 = 0.4318, -0.0203, 0.4331


def _by_text(conditions, text):
    matches = [c for c in conditions if c.text == text]
    assert matches, f"no factor {text!r} in {[c.text for c in conditions]}"
    return matches[0]


def _proportional(f, g, ident, samples=20):
    """f(q) = k g(q) for one constant k ≠ 0, at random q."""
    ratios = []
    for _ in range(samples):
        q = ident.random_q()
        gv = g(q)
        if abs(gv) > 1e-3:
            ratios.append(float(f(q)) / gv)
    return (
        np.ptp(ratios) < 1e-9 * max(1.0, abs(np.mean(ratios)))
        and abs(np.mean(ratios)) > 0
    )


# --------------------------------------------------------------------------
# PUMA 560
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def puma_report():
    return identify_robot("puma560")


def test_puma_has_exactly_the_three_factors_of_eq_4_2():
    ident = make_identifier("puma560")
    conditions, _ = find_conditions(ident)
    assert len(conditions) == 3
    expected = [
        lambda q: D4 * np.cos(q[2]) - A3 * np.sin(q[2]),
        lambda q: (
            A2 * np.cos(q[1]) + A3 * np.cos(q[1] + q[2]) + D4 * np.sin(q[1] + q[2])
        ),
        lambda q: np.sin(q[4]),
    ]
    for g in expected:
        assert sum(_proportional(c.function, g, ident) for c in conditions) == 1


def test_puma_families_types_solutions_and_directions(puma_report):
    families = {
        f.conditions[0]: f for f in puma_report.families if len(f.conditions) == 1
    }
    elbow = families["a3*s3 - d4*c3"]
    head = families["a2*c2 + a3*c23 + d4*s23"]
    wrist = families["s5"]
    assert elbow.solutions == ["q3 = 92.6836°"]
    assert elbow.singularity_type == "type 1"
    assert head.singularity_type == "type 2"
    assert wrist.singularity_type == "type 2"
    for family in (elbow, head, wrist):
        assert family.rank_drop == 1
    # elbow: along the line from the wrist point to the base origin, {B}
    assert any(
        "line from the origin of {0} to the wrist point" in d.description
        for d in elbow.directions
    )
    # head: translation along y of {1} (eq. 4.18), a zero row of ¹J
    assert any(
        d.description.startswith("translation along y of {1}") for d in head.directions
    )
    assert any("i = 1: translation along y of {1}" in z for z in head.zero_rows)
    # wrist: no zero row in any DH frame (§4.6.3), but a coupled direction
    assert wrist.zero_rows == []
    assert any(
        d.kind == "coupled" and "rotation about x of {4}" in d.description
        for d in wrist.directions
    )


def test_puma_wrist_at_qA_is_rotation_x4_coupled_with_translation_y4(puma_report):
    qA = next(p for p in puma_report.poses if p["pose"] == "qA")
    assert qA["rank_drop"] == 1
    assert any(
        "rotation about x of {4} with translation along y of {4}" in d
        for d in qA["directions"]
    )


def test_puma_head_lock_svd_values_and_direction(puma_report):
    (svd,) = puma_report.svd_examples
    # reference/README.md: Table A.1 gives 0.7171, 0.2688, 0 (the thesis
    # misprints 1.4216, 0.1187); the singular direction is ±y0.
    np.testing.assert_allclose(svd["sigma"], [0.7171, 0.2688, 0.0], atol=1e-4)
    np.testing.assert_allclose(np.abs(np.array(svd["U"])[:, 2]), [0, 1, 0], atol=1e-4)


# --------------------------------------------------------------------------
# Planar two-link (eq. 4.22-4.25)
# --------------------------------------------------------------------------


def test_planar_two_link_svd_of_eq_4_24_and_4_25():
    ident = make_identifier("planar2r")
    conditions, _ = find_conditions(ident)
    assert [c.text for c in conditions] == ["s2"]
    V_printed = np.array([[0.9363, -0.3511], [0.3511, 0.9363]])
    for q, u_singular in (([0.0, 0.0], [-1.0, 0.0]), ([150.0, 0.0], [-0.8660, 0.5000])):
        svd = svd_at(ident, q)
        assert svd["sigma"][0] == pytest.approx(8.5440, abs=1e-4)
        assert svd["sigma"][1] == pytest.approx(0.0, abs=1e-9)
        V = np.array(svd["V"])
        for k in range(2):  # columns up to sign
            assert abs(V[:, k] @ V_printed[:, k]) == pytest.approx(1.0, abs=1e-4)
        assert abs(np.array(svd["U"])[:, 1] @ u_singular) == pytest.approx(
            1.0, abs=1e-4
        )


def test_redundant_planar_arms():
    """R-R-R on a 2D task (Fig. 2.5): singular only with all links in line,
    s2 = s3 = 0 (the minors' common zeros); R-P-R (§7.3.2): every 2×2 minor
    vanishes only where l1 + q2 = 0 and c3 = 0, outside the slider's range
    [-0.5, 0.5] m, so no family within the limits. Checked against σ_min
    of J over a uniform sample too."""
    rrr = identify_robot("planar3r")
    assert [(f.name, f.rank_drop) for f in rrr.families] == [
        ("l2*s2 + l3*s23 = 0 ∧ s3 = 0", 1)
    ]
    assert all(abs(v) < 1e-6 for v in rrr.families[0].sample_q_deg[1:])
    rpr = identify_robot("planar_rpr")
    assert rpr.families == []
    ident = make_identifier("planar_rpr", seed=9)
    sigma_min = min(
        np.linalg.svd(ident.task_J(ident.random_q()), compute_uv=False)[-1]
        for _ in range(2000)
    )
    assert sigma_min > 0.2  # 0.37 with this seed; the R-R-R arm gets to 0.01


def test_exit_share_planar_closed_form_and_puma_wrist_zero():
    """Planar arm at q2 = 0: J = [[-L s1, -l2 s1], [L c1, l2 c1]], L = l1 + l2,
    null vector ∝ (l2, -L), ∇s2 = (0, 1): share L / √(L² + l2²), with the
    lengths behind σ1 = √(L² + l2²) = 8.5440 (l1 = 5, l2 = 3). PUMA wrist: the
    null motion is joint 4 against joint 6, which keeps s5 = 0: share 0."""
    from opspace.analysis.identification import exit_share

    planar = make_identifier("planar2r")
    (s2,) = find_conditions(planar)[0]
    for q1 in (0.0, 0.7, 2.6):
        share = exit_share(planar, [s2], np.array([q1, 0.0]))
        assert share == pytest.approx(8.0 / np.sqrt(73.0), abs=1e-9)
    puma = make_identifier("puma560", seed=4)
    conditions, _ = find_conditions(puma)
    s5 = _by_text(conditions, "s5")
    elbow = _by_text(conditions, "a3*s3 - d4*c3")
    for q in puma.solve([s5], tries=4):
        assert exit_share(puma, [s5], q) < 1e-9
    for q in puma.solve([elbow], tries=4):
        assert exit_share(puma, [elbow], q) > 0.3


# --------------------------------------------------------------------------
# Mitsubishi PA-10 (§4.4.3, Table 4.1, Table 4.2)
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pa10():
    ident = make_identifier("pa10", seed=3)
    conditions, _ = find_conditions(ident)
    return ident, conditions


def _drop_and_directions(ident, conditions):
    drop, q = ident.generic_drop(conditions)
    assert q is not None, [c.text for c in conditions]
    directions, _ = singular_directions(ident, q)
    return drop, [d.description for d in directions]


@pytest.mark.parametrize(
    "names, drop, lost",
    [
        (["s4"], 1, ["translation along", "z of {4}"]),  # elbow
        (["s2", "s4"], 1, ["z of {4}"]),
        (["s3", "s4"], 1, ["z of {4}"]),
        (["c3", "s4"], 1, ["z of {4}"]),
        (["s2", "c3", "s4"], 1, ["z of {4}"]),
        (["s2", "c3"], 1, ["z of {4}"]),  # internal singularity
        (["s2", "s3", "s4"], 2, ["z of {4}", "y of {4}"]),
        # Table 4.2 gives 3 lost DoF at q2 = ... = q5 = 0; with the DH of
        # reference/README.md that needs the wrist straight too (q6 = 0):
        # at q2..q5 = 0 alone axis 7 still gives the rotation (2 lost).
        (["s2", "s3", "s4", "s5"], 2, ["z of {4}", "y of {4}"]),
        (["s2", "s3", "s4", "s5", "s6"], 3, ["z of {4}", "y of {4}", "x of {4}"]),
    ],
)
def test_pa10_families_and_table_4_2(pa10, names, drop, lost):
    ident, conditions = pa10
    found_drop, descriptions = _drop_and_directions(
        ident, [_by_text(conditions, n) for n in names]
    )
    assert found_drop == drop
    text = " | ".join(descriptions)
    for words in lost:
        assert words in text, text


def test_thesis_statement_checks_of_the_pa10(pa10):
    """The report's check of the thesis's own statements: every PA-10 one
    holds on the model except Table 4.2's 3 DoF at q2..q5 = 0 (2 found), and
    Fig. 4.8's straightened arm *and wrist* (q6 = 0 too) loses the 3."""
    ident, _ = pa10
    checks = check_statements(ident, THESIS_STATEMENTS["pa10"], samples=20)
    found = {c["statement"][:12]: c for c in checks}
    assert all(c["found_rank_drop"]["samples"] == 20 for c in checks)
    differing = [c for c in checks if not c["agrees"]]
    assert [c["statement"][:11] for c in differing] == ["q2 … q5 = 0"]
    assert differing[0]["found_rank_drop"] == {"generic": 2, "max": 2, "samples": 20}
    # Z4 and Y4 are lost at q2..q5 = 0, the rotation about X4 only with q6 = 0.
    assert [d["lost_at"] for d in differing[0]["directions"]] == [20, 20, 0]
    assert found["the arm and "]["found_rank_drop"]["generic"] == 3
    assert [d["lost_at"] for d in found["the arm and "]["directions"]] == [20] * 3


def test_thesis_direction_check_rejects_a_wrong_direction():
    """The direction check can fail: at the planar arm's outstretched pose
    translation along x of {1} (along the arm) is lost, along y of {1} is
    not; at the PUMA's elbow lock the line to the wrist point is lost, the
    vertical z of {0} is not; at its wrist lock a rotation about x of {4} is,
    about z of {4} is not."""
    from opspace.analysis.identification import ThesisStatement

    def lost_at(robot, fixed, directions):
        st = ThesisStatement("probe", "-", fixed, 1, directions=directions)
        (check,) = check_statements(make_identifier(robot), [st], samples=10)
        return [d["lost_at"] for d in check["directions"]]

    x1, y1 = ("translation", "x", "link1"), ("translation", "y", "link1")
    assert lost_at("planar2r", {2: 0.0}, (x1, y1)) == [10, 0]
    line, z0 = ("line", None, "link0"), ("translation", "z", "link0")
    assert lost_at("puma560", {3: 92.6836}, (line, z0)) == [10, 0]
    rx4, rz4 = ("rotation part", "x", "link4"), ("rotation part", "z", "link4")
    assert lost_at("puma560", {5: 0.0}, (rx4, rz4)) == [10, 0]


@pytest.mark.parametrize("robot", ["puma560", "puma7", "planar2r"])
def test_thesis_statement_checks_agree_elsewhere(robot):
    checks = check_statements(
        make_identifier(robot), THESIS_STATEMENTS[robot], samples=10
    )
    assert checks and all(c["agrees"] for c in checks), checks


def test_pa10_elbow_alone_is_singular_but_s2_alone_is_not(pa10):
    ident, conditions = pa10
    assert ident.generic_drop([_by_text(conditions, "s2")])[0] == 0
    assert ident.generic_drop([_by_text(conditions, "c3")])[0] == 0


# --------------------------------------------------------------------------
# 7-DoF PUMA-like (§4.5, §4.7)
# --------------------------------------------------------------------------


@pytest.mark.slow
def test_puma7_completeness_check_finds_the_coupled_singularity():
    ident = make_identifier("puma7")
    conditions, _ = find_conditions(ident)
    check = completeness_check(ident, conditions)
    assert check.wrist_factor == "s6"
    assert check.wrist_direction == "rotation about x of {5}"
    results = {tuple(r["conditions"]): r for r in check.results}
    coupled = results[("s6", "s5")]
    assert coupled["J_singular"] and coupled["missed_by_J_omega"]
    # the other candidates (with s234 or c5) keep J full rank
    others = [r for key, r in results.items() if "s5" not in key]
    assert others and not any(r["J_singular"] for r in others)


# --------------------------------------------------------------------------
# PUMA on the XR4000 (§8.4)
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def xr4000():
    ident = make_identifier("puma560_xr4000", seed=5)
    conditions, _ = find_conditions(ident)
    return ident, conditions


@pytest.mark.slow
def test_xr4000_position_singularity_q5_minus_90_and_q56_plus_2_68(xr4000):
    from opspace.analysis.identification import fixed_joints as _fixed_joints

    ident, conditions = xr4000
    family = [
        _by_text(conditions, "a5*c5 + a6*c56 + d7*s56"),
        _by_text(conditions, "a6*c56 + d7*s56"),
    ]  # eq. 8.1, 8.2
    drop, descriptions = _drop_and_directions(ident, family)
    assert drop == 1
    assert any(d.startswith("translation along z of {chassis}") for d in descriptions)
    # within the joint limits only q5 = -90° (arm up) fits, with q5 + q6 = +2.68°
    solutions = _fixed_joints(ident, family)
    assert "q5 = -90.0000°" in solutions
    assert "q5 + q6 = 2.6836°" in solutions
    # neither condition alone is singular: the base supplies x and y
    for c in family:
        assert ident.generic_drop([c])[0] == 0


@pytest.mark.slow
def test_xr4000_orientation_singularity_s7_s8_s56(xr4000):
    ident, conditions = xr4000
    triple = [_by_text(conditions, n) for n in ("s8", "s56", "s7")]
    assert ident.generic_drop(triple)[0] == 1
    check = completeness_check(ident, conditions)
    assert check.wrist_factor == "s8"
    assert check.wrist_direction == "rotation about x of {4}"  # the thesis's {7}
    results = {tuple(r["conditions"]): r for r in check.results}
    for pair in (("s8", "s7"), ("s8", "s56"), ("s8", "c7")):
        assert not results[pair]["J_singular"]
    assert not any(r["missed_by_J_omega"] for r in check.results)


@pytest.mark.slow
def test_the_base_shrinks_the_singular_part_of_the_joint_space(xr4000):
    ident_xr, conditions_xr = xr4000
    ident_puma = make_identifier("puma560")
    conditions_puma, _ = find_conditions(ident_puma)
    puma = singular_region_fraction(ident_puma, [[c] for c in conditions_puma])
    xr = singular_region_fraction(
        ident_xr,
        [
            [
                _by_text(conditions_xr, "a5*c5 + a6*c56 + d7*s56"),
                _by_text(conditions_xr, "a6*c56 + d7*s56"),
            ],
            [_by_text(conditions_xr, n) for n in ("s8", "s56", "s7")],
        ],
    )
    assert 0.05 < puma < 0.5
    assert xr < puma / 10


def test_pa10_jacobian_in_frame_4_is_eq_4_7_to_4_9(pa10):
    """The model's ⁴J at the wrist point is the thesis's eq. 4.7-4.9 exactly.

    This also shows that at q2 = ... = q5 = 0 the last column of ⁴J22,
    (s6 c5, s5 s6, c6), still turns about x4 unless s6 = 0: Table 4.2's
    3-DoF loss needs q6 = 0 too (see docs/identification.md)."""
    import sympy as sp

    ident, _ = pa10
    chain = ident.chain
    c = {j.index + 1: j.c for j in chain.joints}
    s = {j.index + 1: j.s for j in chain.joints}
    d3, d5 = sp.Symbol("d3", real=True), sp.Symbol("d5", real=True)
    J11 = sp.Matrix(
        [
            [(d5 + d3 * c[4]) * s[2] * s[3], c[3] * (d5 + d3 * c[4]), 0, d5],
            [
                c[3] * (d3 + d5 * c[4]) * s[2] + d5 * c[2] * s[4],
                (-d3 - d5 * c[4]) * s[3],
                d5 * s[4],
                0,
            ],
            [d3 * s[2] * s[3] * s[4], d3 * c[3] * s[4], 0, 0],
        ]
    )  # eq. 4.7
    J21 = sp.Matrix(
        [
            [-c[3] * c[4] * s[2] - c[2] * s[4], c[4] * s[3], -s[4], 0],
            [s[2] * s[3], c[3], 0, 1],
            [c[2] * c[4] - c[3] * s[2] * s[4], s[3] * s[4], c[4], 0],
        ]
    )  # eq. 4.8
    J22 = sp.Matrix(
        [
            [0, -s[5], c[5] * s[6]],
            [0, c[5], s[5] * s[6]],
            [1, 0, c[6]],
        ]
    )  # eq. 4.9
    J4 = chain.jacobian(ident.spec.wrist_frame, expressed_in="dh4")
    # equal as functions of q (the raw polynomials differ by c_i² + s_i² - 1)
    difference = chain.lambdify(
        sp.Matrix.hstack(J4[:3, :4] - J11, J4[3:, :4] - J21, J4[3:, 4:] - J22)
    )
    for _ in range(10):
        np.testing.assert_allclose(
            np.array(difference(ident.random_q()), dtype=float), 0.0, atol=1e-12
        )
    assert J4[:3, 4:] == sp.zeros(3, 3)  # the wrist point: J12 = 0 (eq. 4.10)


@pytest.mark.slow
def test_prune_drops_a_set_whose_branches_lie_in_simpler_families():
    """puma7: A ∧ H ∧ P ∧ s5 = 0 (A, P elbow-type factors, H the head) has a
    drop-2 branch (the arm straight up, inside A ∧ H ∧ E = 0, E = a4 s4 - d5 c4)
    and a drop-1 branch (inside the head H = 0). Labelled drop 2 when its
    first samples fell on the first branch, it must still go."""
    from opspace.analysis.identification.families import _prune

    ident = make_identifier("puma7", seed=0)
    conditions, _ = find_conditions(ident)
    A = _by_text(conditions, "a3*s3 + a4*s34 - d5*c34")
    H = _by_text(conditions, "a2*c2 + a3*c23 + a4*c234 + d5*s234")
    P = _by_text(conditions, "a2*a4*s34 - a2*d5*c34 + a3*a4*s4 - a3*d5*c4")
    E = _by_text(conditions, "a4*s4 - d5*c4")
    s5 = _by_text(conditions, "s5")
    candidate = [A, H, P, s5]
    points = ident.solve(candidate, tries=16)
    drops = {ident.rank_drop(x) for x in points}
    assert drops == {1, 2}, drops  # both branches exist
    straight_up = next(x for x in points if ident.rank_drop(x) == 2)
    families = [([H], 1, None), ([A, H, E], 2, None), (candidate, 2, straight_up)]
    kept = [[c.text for c in conds] for conds, _, _ in _prune(ident, families)]
    assert [c.text for c in candidate] not in kept
    assert [H.text] in kept and [A.text, H.text, E.text] in kept
