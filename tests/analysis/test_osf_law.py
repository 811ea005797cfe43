"""The kernels of the OSF law (analysis/osf_law.py), each alone, against an
independent computation or a property that could fail."""

import numpy as np
import pytest
from pydrake.math import RollPitchYaw, RotationMatrix

from opspace.analysis import osf_law as law
from opspace.analysis import task_space as ts

RNG = np.random.default_rng(7)


def _rotation(rpy):
    return RollPitchYaw(rpy).ToRotationMatrix().matrix()


def test_pose_error_is_the_position_gap_and_the_small_rotation():
    """dφ (2.46) of a small rotation δ about a world axis, R = exp(δ) R_d,
    is δ to second order; the position part is p − p_d."""
    R_d = _rotation([0.3, -0.2, 0.5])
    delta = np.array([1e-4, -2e-4, 3e-4])
    R = RotationMatrix(RollPitchYaw(delta).ToRotationMatrix()).matrix() @ R_d
    e = law.pose_error(np.array([1.0, 2.0, 3.0]), R, np.array([0.5, 2.5, 3.0]), R_d)
    np.testing.assert_allclose(e[:3], [0.5, -0.5, 0.0])
    np.testing.assert_allclose(e[3:], delta, atol=1e-7)


def test_motion_command_is_the_pd_law_with_feed_forward():
    """At zero error and matched velocity the command is the desired
    acceleration; each gain acts on its own term, with the sign that
    opposes the error (2.2)."""
    A_d, V = RNG.normal(size=6), RNG.normal(size=6)
    np.testing.assert_allclose(
        law.motion_command(np.zeros(6), V, V, A_d, 2025.0, 72.0), A_d
    )
    e = np.eye(6)[2] * 1e-3
    f = law.motion_command(e, np.zeros(6), np.zeros(6), np.zeros(6), 2025.0, 72.0)
    assert f[2] == pytest.approx(-2.025) and np.count_nonzero(f) == 1
    f = law.motion_command(np.zeros(6), np.eye(6)[4], np.zeros(6), np.zeros(6),
                           2025.0, 72.0)  # fmt: skip
    assert f[4] == pytest.approx(-72.0)


def test_force_integral_clamps_and_integrates_only_when_asked():
    limit = np.array([2.0, 2.0, 2.0, 1.0, 1.0, 1.0])
    I0 = np.array([1.9, 0.0, -1.95, 0.0, 0.99, 0.0])
    e_f = np.array([100.0, 3.0, -100.0, 0.0, 50.0, 0.0])
    held = law.force_integral_step(I0, e_f, 0.001, limit, integrate=False)
    np.testing.assert_array_equal(held, I0)
    stepped = law.force_integral_step(I0, e_f, 0.001, limit, integrate=True)
    np.testing.assert_allclose(stepped, [2.0, 0.003, -2.0, 0.0, 1.0, 0.0])
    np.testing.assert_array_equal(I0[0], 1.9)  # the input is not changed


def test_force_integral_does_not_run_along_a_dropped_direction():
    """With a row dropped (weight 1), the increment is orthogonal to it."""
    R = _rotation([0.4, 0.1, -0.7])
    R6 = np.kron(np.eye(2), R)
    dropped = R6[[3]]  # a direction, in T
    e_f = RNG.normal(size=6)
    step = law.force_integral_step(
        np.zeros(6), e_f, 1.0, np.full(6, 1e9), integrate=True,
        dropped_T=dropped, weight=1.0, force_axes=np.ones(6),
    )  # fmt: skip
    assert abs(float((dropped @ step)[0])) < 1e-12
    # the rest of the error is integrated unchanged
    rest = e_f - dropped[0] * (dropped[0] @ e_f)
    np.testing.assert_allclose(step, rest, atol=1e-12)


def test_force_command_masks_and_damps():
    kp = np.array([0.3, 0.3, 0.3, 0.0, 0.0, 0.0])
    f = law.force_command(np.ones(6), 2 * np.ones(6), np.ones(6), kp, 3 * kp, 20 * kp)
    np.testing.assert_allclose(f, [0.3 + 1.8 - 6.0] * 3 + [0.0] * 3)


def _gains(**kwargs):
    values = dict(enabled=True, search_depth=0.003, average_time=0.5,
                  established_time=0.2, solid_fraction=0.5, threshold=1.0,
                  kp=400.0, kv=40.0)  # fmt: skip
    values.update(kwargs)
    return law.ContactHoldGains(**values)


def test_contact_hold_holds_a_spring_at_the_averaged_point_once_established():
    """Solid contact for the established time, then the force drops: the
    hold is a spring (kp, kv) towards the held point moved search_depth
    along the desired force; before that, or disabled, there is none."""
    R = _rotation([0.0, 0.0, 0.3])
    F_d = np.array([0.0, 0.0, 10.0, 0.0, 0.0, 0.0])
    axes = np.array([0.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    p = np.array([0.4, 0.1, 0.2])
    last = np.zeros(4)
    solid = np.array([0.0, 0.0, 8.0, 0.0, 0.0, 0.0])
    for _ in range(50):  # 0.1 s: not established yet
        last, hold = law.contact_hold(last, p, R, np.zeros(6), solid, F_d, axes,
                                      0.002, _gains())  # fmt: skip
        assert hold is None
    lost = np.zeros(6)
    _, hold = law.contact_hold(last, p, R, np.zeros(6), lost, F_d, axes, 0.002,
                               _gains())  # fmt: skip
    assert hold is None  # not established
    for _ in range(100):
        last, _ = law.contact_hold(last, p, R, np.zeros(6), solid, F_d, axes,
                                   0.002, _gains())  # fmt: skip
    np.testing.assert_allclose(last[:3], p)  # the average of a still point
    assert last[3] == pytest.approx(0.2)
    p_off = p + np.array([0.0, 0.0, 0.01])  # lifted 1 cm
    V = np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0])
    _, hold = law.contact_hold(last, p_off, R, V, lost, F_d, axes, 0.002, _gains())
    target = p + 0.003 * (R @ np.array([0.0, 0.0, 1.0]))
    expected = -400.0 * (R.T @ (p_off - target)) - 40.0 * (R.T @ V[:3])
    np.testing.assert_allclose(hold, expected)
    _, none = law.contact_hold(last, p_off, R, V, lost, F_d, axes, 0.002,
                               _gains(enabled=False))  # fmt: skip
    assert none is None


def test_posture_command_is_minus_A_times_the_potentials_gradient():
    """τ0 = −A ∇v0 (5.3) for v0 = ½ kp Σ w (q − q_d)², by finite differences;
    its dual δq0 = −∇v0 / ... = −kp w (q − q_d) (+ w q̇_d)."""
    n = 7
    M = RNG.normal(size=(n, n))
    A = M @ M.T + n * np.eye(n)
    q, q_d, w = RNG.normal(size=n), RNG.normal(size=n), RNG.uniform(0, 1, n)
    kp = 10.0

    def v0(x):
        return 0.5 * kp * np.sum(w * (x - q_d) ** 2)

    h = 1e-6
    grad = np.array([(v0(q + h * e) - v0(q - h * e)) / (2 * h) for e in np.eye(n)])
    tau0, dq0 = law.posture_command(q, np.zeros(n), q_d, None, w, A, kp, 5.0)
    np.testing.assert_allclose(tau0, -A @ grad, rtol=1e-6)
    np.testing.assert_allclose(dq0, -grad, rtol=1e-6)
    v, v_d = RNG.normal(size=n), RNG.normal(size=n)
    tau0, dq0 = law.posture_command(q, v, q_d, v_d, w, A, kp, 5.0)
    np.testing.assert_allclose(tau0, -A @ (grad + 5.0 * w * (v - v_d)), rtol=1e-6)
    np.testing.assert_allclose(dq0, -grad + w * v_d, rtol=1e-6)


def test_saturate_clips_and_flags():
    limit = np.array([1.0, 2.0, np.inf])
    tau, flag = law.saturate(np.array([3.0, -1.0, 1e9]), limit, True)
    np.testing.assert_array_equal(tau, [1.0, -1.0, 1e9])
    assert flag == 1.0
    tau, flag = law.saturate(np.array([3.0, -1.0, 1e9]), limit, False)
    assert flag == 0.0 and tau[0] == 3.0
    assert law.saturate(np.array([0.5, 0.5, 0.5]), limit, True)[1] == 0.0


def test_feedforward_modes():
    R6 = np.kron(np.eye(2), _rotation([0.2, 0.3, 0.4]))
    axes = np.array([0.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    f, F = RNG.normal(size=6), RNG.normal(size=6)
    np.testing.assert_allclose(law.feedforward_wrench("measured", R6, axes, f, F),
                               R6 @ (axes * f))  # fmt: skip
    np.testing.assert_allclose(
        law.feedforward_wrench("measured_all_axes", R6, axes, f, F), R6 @ f
    )
    np.testing.assert_allclose(law.feedforward_wrench("desired", R6, axes, f, F),
                               R6 @ (axes * F))  # fmt: skip
    assert not law.feedforward_wrench("none", R6, axes, f, F).any()


def test_condition_figures_against_numpy():
    J = RNG.normal(size=(6, 9))
    M = RNG.normal(size=(9, 9))
    A = M @ M.T + 9 * np.eye(9)
    spectrum = np.sort(np.linalg.eigvalsh(J @ np.linalg.solve(A, J.T)))
    sigma_min, cond = law.condition_figures(J, spectrum)
    assert sigma_min == pytest.approx(np.linalg.svd(J, compute_uv=False).min())
    Lambda = np.linalg.inv(J @ np.linalg.solve(A, J.T))
    assert cond == pytest.approx(np.linalg.cond(Lambda), rel=1e-9)


def test_diagonal_blocks_keep_the_diagonal_of_the_chosen_joints():
    M = RNG.normal(size=(5, 5))
    A = M @ M.T
    D = law.with_diagonal_blocks(A.copy(), np.array([0, 2]))
    for i in range(5):
        for j in range(5):
            if i != j and (i in (0, 2) or j in (0, 2)):
                assert D[i, j] == 0.0
            else:
                assert D[i, j] == A[i, j]


def test_orientation_error_sign_matches_the_task_space_module():
    """The kernel uses task_space.orientation_error (2.46) as it is."""
    R, R_d = _rotation([0.1, 0.2, 0.3]), _rotation([0.1, 0.25, 0.3])
    e = law.pose_error(np.zeros(3), R, np.zeros(3), R_d)
    np.testing.assert_array_equal(e[3:], ts.orientation_error(R, R_d))


def test_the_surface_reference_puts_the_error_in_the_tangent_plane():
    """surface_reference: the desired point moves along the world's z only,
    into the plane through the tool point ⊥ the tool's z, so the error has no
    component along the tool's z and vanishes exactly when the pad is over
    the planned x-y; the desired velocity and acceleration keep their x, y
    and lie in that plane."""
    from opspace.analysis.osf_law import surface_reference

    rng = np.random.default_rng(11)
    for _ in range(20):
        R = _rotation(rng.uniform(-0.7, 0.7, 3))
        R = R @ np.diag([1.0, -1.0, -1.0])  # the tool's z points down, tilted
        pose = np.column_stack([R, rng.normal(size=3)])
        pose_d = np.column_stack([np.eye(3), rng.normal(size=3)])
        refs = rng.normal(size=18)
        pose_d2, refs2 = surface_reference(pose_d, refs, pose)
        n = R[:, 2]
        e = pose[:, 3] - pose_d2[:, 3]
        np.testing.assert_allclose(pose_d2[:2, 3], pose_d[:2, 3])  # x, y kept
        np.testing.assert_array_equal(pose_d2[:, :3], pose_d[:, :3])
        assert abs(n @ e) < 1e-12
        # in the tool frame the error is all on x and y, and its size is at
        # least the horizontal deviation
        e_T = R.T @ e
        assert abs(e_T[2]) < 1e-12
        assert np.linalg.norm(e_T[:2]) >= np.linalg.norm(e[:2]) - 1e-12
        for i in (0, 6):
            np.testing.assert_allclose(refs2[i : i + 2], refs[i : i + 2])
            assert abs(n @ refs2[i : i + 3]) < 1e-12
        np.testing.assert_array_equal(refs2[3:6], refs[3:6])
        np.testing.assert_array_equal(refs2[12:], refs[12:])
        # the pad over the planned point: no error at all
        over = pose.copy()
        over[:2, 3] = pose_d[:2, 3]
        p2, _ = surface_reference(pose_d, refs, over)
        np.testing.assert_allclose(p2[:, 3], over[:, 3], atol=1e-12)
    # a tool lying on its side: no lift (n_z ≈ 0), the reference as given
    side = np.column_stack([np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0.0]]), [1, 2, 3]])
    p3, r3 = surface_reference(pose_d, refs, side)
    np.testing.assert_array_equal(p3, pose_d)
    np.testing.assert_array_equal(r3, refs)


def test_path_deviation_is_the_horizontal_distance_to_the_planned_point():
    from opspace.analysis.metrics import path_deviation_figures, path_deviations

    p = np.array([[0.0, 0.3, 1.0, 5.0], [0.0, 0.4, 1.0, 5.0], [0.0, -9.0, 7.0, 0.0]])
    p_d = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]])
    # distances 0, 0.5, 1 (the z difference counts for nothing), and 7.07 off
    # the mask
    d = path_deviations(p, p_d)
    out = path_deviation_figures(d, [True, True, True, False])
    assert out["path_deviation_max_m"] == pytest.approx(1.0)
    assert out["path_deviation_rms_m"] == pytest.approx(np.sqrt((0.25 + 1.0) / 3))
    none = path_deviation_figures(d, [False] * 4)
    assert none == {"path_deviation_max_m": None, "path_deviation_rms_m": None}
