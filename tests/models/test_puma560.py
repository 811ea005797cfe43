"""The PUMA 560 model: frames, dynamics and reference values.

References: thesis Table A.1 (kinematics), reference/README.md (AKB dynamics,
the qA / qB values, the closed form of det J).
"""

import numpy as np
import pytest

from opspace.analysis import task_space as ts

from conftest import bare_puma, random_puma_poses
from mdh_reference import A3, D4, det_closed_form
from mdh_reference import frames as mdh_frames
from mdh_reference import jacobian as mdh_jacobian

DEG = np.pi / 180
QA = np.array([0, -45, 135, 0, 0, 0]) * DEG
QB = np.array([0, -45, 2.9177, 0, 0, 0]) * DEG


def _set(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def test_joint_order_and_names(puma_tool):
    names = [puma_tool.get_joint(i).name() for i in puma_tool.GetJointIndices()]
    movable = [
        puma_tool.get_joint(i)
        for i in puma_tool.GetJointIndices()
        if puma_tool.get_joint(i).num_positions() == 1
    ]
    assert [j.name() for j in movable] == [f"joint{i}" for i in range(1, 7)]
    assert [j.position_start() for j in movable] == list(range(6))
    assert "link6_welds_to_ft_sensor" in names
    for name in ["link0", "link1", "link6", "ft_sensor", "tool"]:
        puma_tool.GetFrameByName(name)


def test_body_frames_are_the_mdh_frames(puma_bare):
    for q in random_puma_poses(puma_bare, 20, seed=1):
        context = _set(puma_bare, q)
        for i, T_0i in enumerate(mdh_frames(q), start=1):
            X = puma_bare.GetFrameByName(f"link{i}").CalcPoseInWorld(context)
            np.testing.assert_allclose(X.GetAsMatrix4(), T_0i, atol=1e-12)


def test_jacobian_wrist_point_matches_mdh_at_random_poses(puma_bare):
    poses = random_puma_poses(puma_bare, 60, seed=2)
    for q in poses:
        context = _set(puma_bare, q)
        J = ts.jacobian(puma_bare, context, puma_bare.GetFrameByName("link6"))
        np.testing.assert_allclose(J, mdh_jacobian(q), atol=1e-9)


def test_jacobian_tool_offset_matches_mdh_at_random_poses(puma_bare, puma_tool):
    rng = np.random.default_rng(3)
    link6 = puma_bare.GetFrameByName("link6")
    for q in random_puma_poses(puma_bare, 60, seed=4):
        p_6P = rng.uniform(-0.3, 0.3, 3)
        context = _set(puma_bare, q)
        J = ts.jacobian(puma_bare, context, link6, p_6P)
        np.testing.assert_allclose(J, mdh_jacobian(q, p_6P), atol=1e-9)
        # The tool model's `tool` frame: 0.05625 (flange) + 0.155 (tool) on z6.
        J_tool = ts.jacobian(
            puma_tool, _set(puma_tool, q), puma_tool.GetFrameByName("tool")
        )
        np.testing.assert_allclose(
            J_tool, mdh_jacobian(q, [0, 0, 0.05625 + 0.155]), atol=1e-9
        )


def test_tool_shift_matrix_moves_wrist_jacobian_to_tool(puma_tool):
    """Eq. 2.22: ⁰J_T = J* ⁰J_W, and det J* = 1 (sec. 4.3)."""
    wrist = puma_tool.GetFrameByName("link6")
    tool = puma_tool.GetFrameByName("tool")
    for q in random_puma_poses(puma_tool, 10, seed=5):
        context = _set(puma_tool, q)
        X_WT = tool.CalcPose(context, wrist)  # tool in the wrist frame
        R_0W = wrist.CalcPoseInWorld(context).rotation()
        J_star = ts.tool_shift_matrix(R_0W, X_WT.translation())
        np.testing.assert_allclose(
            J_star @ ts.jacobian(puma_tool, context, wrist),
            ts.jacobian(puma_tool, context, tool),
            atol=1e-12,
        )
        assert np.linalg.det(J_star) == pytest.approx(1.0, abs=1e-12)


# Reference values (reference/README.md), valid AKB set, no tool, no motors.
QA_JV = [
    [-0.1501, 0.3256, 0.0203, 0, 0, 0],
    [0.7384, 0, 0, 0, 0, 0],
    [0, -0.7384, -0.4331, 0, 0, 0],
]
QA_JW = [[0, 0, 0, 1, 0, 1], [0, 1, 1, 0, 1, 0], [1, 0, 0, 0, 0, 0]]
QA_G = [0, -35.5356, -8.4825, 0, -0.0283, 0]
QA_M = {
    (1, 1): 3.19778,
    (1, 2): -0.47514,
    (1, 3): -0.00381,
    (2, 2): 2.62787,
    (2, 3): 0.60800,
    (3, 3): 0.33624,
    (2, 5): 0.00277,
    (3, 5): 0.00189,
    (4, 4): 0.00164,
    (4, 6): 0.00004,
    (5, 5): 0.00064,
    (6, 6): 0.00004,
    (1, 4): 0,
    (1, 5): 0,
    (1, 6): 0,
}
QB_JV = [
    [-0.1501, 0.6132, 0.3078, 0, 0, 0],
    [0, 0, 0, 0, 0, 0],
    [0, 0, 0.3053, 0, 0, 0],
]
QB_G = [0, -21.1835, 5.8697, 0, 0.0189, 0]
QB_M = {
    (1, 1): 2.14514,
    (1, 2): -0.56860,
    (1, 3): -0.09726,
    (2, 2): 2.10048,
    (2, 3): 0.34430,
    (3, 3): 0.33624,
    (1, 4): 0.00122,
    (1, 5): -0.00032,
    (1, 6): 0.00003,
    (2, 5): 0.00195,
    (3, 5): 0.00189,
    (4, 4): 0.00164,
    (4, 6): 0.00004,
    (5, 5): 0.00064,
    (6, 6): 0.00004,
}


@pytest.mark.parametrize(
    "q, wrist, Jv, Jw, g, M",
    [
        (QA, [0.73843, 0.15010, 0.32563], QA_JV, QA_JW, QA_G, QA_M),
        (QB, [0.0, 0.1501, 0.61316], QB_JV, None, QB_G, QB_M),
    ],
    ids=["qA", "qB"],
)
def test_reference_values(puma_bare_no_motors, q, wrist, Jv, Jw, g, M):
    plant = puma_bare_no_motors
    context = _set(plant, q)
    link6 = plant.GetFrameByName("link6")
    np.testing.assert_allclose(
        link6.CalcPoseInWorld(context).translation(), wrist, atol=1e-4
    )
    J = ts.jacobian(plant, context, link6)
    np.testing.assert_allclose(J[:3], Jv, atol=1e-4)
    if Jw is not None:
        np.testing.assert_allclose(J[3:], Jw, atol=1e-4)
    np.testing.assert_allclose(ts.gravity_vector(plant, context), g, atol=1e-4)
    A = ts.mass_matrix(plant, context)
    for (i, j), value in M.items():
        assert A[i - 1, j - 1] == pytest.approx(value, abs=1e-4), (i, j)
        assert A[j - 1, i - 1] == pytest.approx(value, abs=1e-4), (j, i)


def test_motor_inertia_adds_reflected_inertia_to_the_diagonal(
    puma_bare, puma_bare_no_motors
):
    reflected = [1.1408, 4.7542, 0.8624, 0.2024, 0.1811, 0.2058]
    for q in random_puma_poses(puma_bare, 5, seed=6):
        difference = ts.mass_matrix(puma_bare, _set(puma_bare, q)) - ts.mass_matrix(
            puma_bare_no_motors, _set(puma_bare_no_motors, q)
        )
        np.testing.assert_allclose(difference, np.diag(reflected), atol=1e-4)
        # exactly G^2 Jm from the actuators, and nothing off the diagonal
        G2_Jm = [
            puma_bare.GetJointActuatorByName(f"joint{i}").default_gear_ratio() ** 2
            * puma_bare.GetJointActuatorByName(f"joint{i}").default_rotor_inertia()
            for i in range(1, 7)
        ]
        np.testing.assert_allclose(difference, np.diag(G2_Jm), atol=1e-12)


def test_drake_keeps_the_inertias_written_in_the_model(puma_bare):
    """Drake replaces physically invalid inertias; ours must survive as written."""
    table = {  # mass, com in {i}, (Ixx, Iyy, Izz) about the com
        "link1": (10.0, (0, 0, 0), (0.175, 0.175, 0.35)),
        "link2": (17.4, (0.068, 0.006, -0.016), (0.13, 0.524, 0.539)),
        "link3": (4.8, (0, -0.070, 0.014), (0.0735, 0.0125, 0.086)),
        "link4": (0.82, (0, 0, -0.019), (1.8e-3, 1.8e-3, 1.3e-3)),
        "link5": (0.34, (0, 0, 0), (0.3e-3, 0.3e-3, 0.4e-3)),
        "link6": (0.09, (0, 0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3)),
    }
    for name, (mass, com, moments) in table.items():
        body = puma_bare.GetBodyByName(name)
        M_BBo_B = body.default_spatial_inertia()
        assert M_BBo_B.get_mass() == pytest.approx(mass)
        np.testing.assert_allclose(M_BBo_B.get_com(), com, atol=1e-15)
        I_BBcm_B = (
            M_BBo_B.CalcRotationalInertia()
            .ShiftToCenterOfMass(mass, M_BBo_B.get_com())
            .CopyToFullMatrix3()
        )
        np.testing.assert_allclose(I_BBcm_B, np.diag(moments), atol=1e-12)


def test_limits_effort_and_motor_parameters(puma_bare):
    efforts = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
    gear = [62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686]
    rotor = [291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6]
    for i in range(6):
        actuator = puma_bare.GetJointActuatorByName(f"joint{i + 1}")
        assert actuator.effort_limit() == pytest.approx(efforts[i])
        assert actuator.default_gear_ratio() == pytest.approx(gear[i])
        assert actuator.default_rotor_inertia() == pytest.approx(rotor[i])
    lower = np.rad2deg(puma_bare.GetPositionLowerLimits())
    upper = np.rad2deg(puma_bare.GetPositionUpperLimits())
    np.testing.assert_allclose(lower, [-160, -225, -45, -110, -100, -446])
    np.testing.assert_allclose(upper, [160, 45, 225, 170, 100, 86])
    for q in (QA, QB, np.array([0, -30, 92.6836, 0, 45, 0]) * DEG):
        assert np.all(q >= np.deg2rad(lower)) and np.all(q <= np.deg2rad(upper))


# ---------------------------------------------------------------------------
# The thesis's facts about the PUMA's singularities (ch. 4).
# ---------------------------------------------------------------------------


def test_det_J_equals_closed_form_at_random_poses(puma_bare):
    link6 = puma_bare.GetFrameByName("link6")
    for q in random_puma_poses(puma_bare, 50, seed=7):
        J = ts.jacobian(puma_bare, _set(puma_bare, q), link6)
        assert np.linalg.det(J) == pytest.approx(det_closed_form(q), abs=1e-12)


def test_elbow_lock_at_q3_92_6836_deg(puma_bare):
    """d4 c3 - a3 s3 = 0 (eq. 4.2-4.3): Jv loses rank at q3 = atan2(d4, a3)."""
    assert np.rad2deg(np.arctan2(D4, A3)) == pytest.approx(92.6836, abs=1e-4)
    link6 = puma_bare.GetFrameByName("link6")

    def det_Jv(q3_deg):
        q = np.array([0.3, -0.5, np.deg2rad(q3_deg), 0.2, 0.7, 0.1])
        return np.linalg.det(ts.jacobian(puma_bare, _set(puma_bare, q), link6)[:3, :3])

    from scipy.optimize import brentq

    root = brentq(det_Jv, 80.0, 100.0, xtol=1e-10)
    assert root == pytest.approx(92.6836, abs=1e-4)
    assert abs(det_Jv(91.0)) > 1e-3 and abs(det_Jv(94.0)) > 1e-3


def test_head_lock_at_qB_has_a_zero_vy_row(puma_bare):
    J = ts.jacobian(puma_bare, _set(puma_bare, QB), puma_bare.GetFrameByName("link6"))
    np.testing.assert_allclose(J[1], 0.0, atol=1e-4)
    assert np.linalg.norm(J[0]) > 0.5 and np.linalg.norm(J[2]) > 0.3


def test_wrist_singularity_in_frame_4(puma_bare):
    """At q5 = 0: ⁴J has eq. 4.14's dependent rows, ⁴J22 a zero first row (7.13)."""
    context = _set(puma_bare, QA)
    J4 = ts.jacobian(
        puma_bare,
        context,
        puma_bare.GetFrameByName("link6"),
        expressed_in=puma_bare.GetFrameByName("link4"),
    )
    # Eq. 4.14, with its misprinted -0.06 (row 3, column 1) corrected to
    # -(d2 + d3) = -0.1501 (reference/README.md); printed to two decimals.
    eq_4_14 = [
        [0, 0.74, 0.43, 0, 0, 0],
        [0.74, 0, 0, 0, 0, 0],
        [-0.1501, 0.33, 0.02, 0, 0, 0],
        [-1, 0, 0, 0, 0, 0],
        [0, 1, 1, 0, 1, 0],
        [0, 0, 0, 1, 0, 1],
    ]
    np.testing.assert_allclose(J4, eq_4_14, atol=6e-3)
    # translation along y4 and rotation about x4 are dependent rows
    np.testing.assert_allclose(J4[1], -J4[1, 0] * J4[3], atol=1e-12)
    np.testing.assert_allclose(J4[3, 3:], 0.0, atol=1e-12)  # ⁴J22 first row
    assert np.linalg.matrix_rank(J4, tol=1e-9) == 5
    # eq. 7.13 at a general q5: ⁴J22 = [[0, 0, s5], [0, 1, 0], [1, 0, c5]]
    q = QA.copy()
    q[4] = 0.4
    J4 = ts.jacobian(
        puma_bare,
        _set(puma_bare, q),
        puma_bare.GetFrameByName("link6"),
        expressed_in=puma_bare.GetFrameByName("link4"),
    )
    s5, c5 = np.sin(0.4), np.cos(0.4)
    np.testing.assert_allclose(
        J4[3:, 3:], [[0, 0, s5], [0, 1, 0], [1, 0, c5]], atol=1e-12
    )


def test_bare_plant_builder_is_independent_of_tool_model():
    plant = bare_puma()
    assert plant.num_positions() == 6
    assert not plant.HasFrameNamed("tool")
