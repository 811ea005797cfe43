"""Task-space quantities of ch. 2: properties that hold only if the maths is right."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RollPitchYaw, RotationMatrix

from opspace.analysis import task_space as ts

from conftest import random_puma_poses

DEG = np.pi / 180


def _state(plant, q, v):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    return context


def _xr4000_poses(plant, count, seed):
    rng = np.random.default_rng(seed)
    q = np.zeros((count, plant.num_positions()))
    q[:, :3] = rng.uniform([-1, -1, -np.pi], [1, 1, np.pi], size=(count, 3))
    q[:, 3:] = rng.uniform(
        plant.GetPositionLowerLimits()[3:],
        plant.GetPositionUpperLimits()[3:],
        size=(count, 6),
    )
    return q


def _cases(puma_tool, puma_xr4000):
    """(plant, q, v) for the 6- and the 9-joint model at random states."""
    rng = np.random.default_rng(11)
    for q in random_puma_poses(puma_tool, 8, seed=12):
        yield puma_tool, q, rng.normal(size=6)
    for q in _xr4000_poses(puma_xr4000, 8, seed=13):
        yield puma_xr4000, q, rng.normal(size=9)


def test_lambda_jbar_and_null_space_properties(puma_tool, puma_xr4000):
    for plant, q, v in _cases(puma_tool, puma_xr4000):
        context = _state(plant, q, v)
        d = ts.task_space_dynamics(plant, context, plant.GetFrameByName("tool"))
        n = plant.num_velocities()
        A_inv = np.linalg.inv(d.A)
        # Λ (J A⁻¹ Jᵀ) = I (2.45)
        np.testing.assert_allclose(
            d.Lambda @ (d.J @ A_inv @ d.J.T), np.eye(6), atol=1e-8
        )
        # J̄ is a generalized inverse: J J̄ J = J (2.36)
        np.testing.assert_allclose(d.J @ d.Jbar @ d.J, d.J, atol=1e-9)
        # dynamic consistency: J A⁻¹ Nᵀ = 0 (2.41)
        np.testing.assert_allclose(d.J @ A_inv @ d.N.T, 0.0, atol=1e-9)
        # N is a projector: N² = N
        np.testing.assert_allclose(d.N @ d.N, d.N, atol=1e-9)
        # N has the rank of the redundancy: n - 6
        assert np.linalg.matrix_rank(d.N, tol=1e-8) == n - 6
        # J̄ minimizes kinetic energy: J̄ = A⁻¹ Jᵀ Λ
        np.testing.assert_allclose(d.Jbar, A_inv @ d.J.T @ d.Lambda, atol=1e-9)


def test_null_space_torque_leaves_task_acceleration_alone(puma_xr4000):
    """τ0 projected by Nᵀ changes q̈ but not ẍ (J A⁻¹ Nᵀ τ0 = 0)."""
    plant = puma_xr4000
    rng = np.random.default_rng(14)
    for q in _xr4000_poses(plant, 5, seed=15):
        context = _state(plant, q, rng.normal(size=9))
        d = ts.task_space_dynamics(plant, context, plant.GetFrameByName("tool"))
        tau0 = rng.normal(scale=10.0, size=9)
        qdd = np.linalg.solve(d.A, d.N.T @ tau0)
        assert np.linalg.norm(qdd) > 1e-3
        np.testing.assert_allclose(d.J @ qdd, 0.0, atol=1e-9)


def test_mu_and_p_decouple_the_task_dynamics(puma_tool, puma_xr4000):
    """With τ = Jᵀ (Λ a* + μ + p) the plant's own forward dynamics give ẍ = a*.

    This checks μ = J̄ᵀ b - Λ J̇q̇ and p = J̄ᵀ g (2.5) against Drake's dynamics
    (A q̈ + b + g = τ, eq. 2.4) and ẍ = J q̈ + J̇q̇ (2.39).
    """
    rng = np.random.default_rng(16)
    for plant, q, v in _cases(puma_tool, puma_xr4000):
        context = _state(plant, q, v)
        tool = plant.GetFrameByName("tool")
        d = ts.task_space_dynamics(plant, context, tool)
        a_star = rng.normal(size=6)
        tau = d.J.T @ (d.Lambda @ a_star + d.mu + d.p)
        # Drake's forward dynamics with this actuation
        qdd = np.linalg.solve(d.A, tau - d.b - d.g)
        np.testing.assert_allclose(d.J @ qdd + d.Jdot_v, a_star, atol=1e-7)


def test_jdot_v_against_a_finite_difference_of_J_v(puma_tool, puma_xr4000):
    for plant, q, v in _cases(puma_tool, puma_xr4000):
        tool = plant.GetFrameByName("tool")
        Jdot_v = ts.jacobian_dot_times_v(plant, _state(plant, q, v), tool)
        h = 1e-6
        J_plus = ts.jacobian(plant, _state(plant, q + h * v, v), tool)
        J_minus = ts.jacobian(plant, _state(plant, q - h * v, v), tool)
        np.testing.assert_allclose(Jdot_v, (J_plus - J_minus) @ v / (2 * h), atol=1e-6)


def test_jacobian_expressed_in_another_frame(puma_tool):
    q = random_puma_poses(puma_tool, 1, seed=17)[0]
    context = _state(puma_tool, q, np.zeros(6))
    link4 = puma_tool.GetFrameByName("link4")
    tool = puma_tool.GetFrameByName("tool")
    R_W4 = link4.CalcPoseInWorld(context).rotation()
    np.testing.assert_allclose(
        ts.jacobian(puma_tool, context, tool, expressed_in=link4),
        ts.rotation_to_6d(R_W4.inverse()) @ ts.jacobian(puma_tool, context, tool),
        atol=1e-12,
    )


def test_ordering_conversion_round_trip():
    x = np.arange(6.0)
    np.testing.assert_array_equal(ts.drake_to_thesis(x), [3, 4, 5, 0, 1, 2])
    np.testing.assert_array_equal(ts.thesis_to_drake(ts.drake_to_thesis(x)), x)
    with pytest.raises(ValueError, match="6 rows"):
        ts.drake_to_thesis(np.zeros(5))


# --------------------------------------------------------------------------
# Orientation error dφ (2.46)
# --------------------------------------------------------------------------


def test_orientation_error_is_zero_for_equal_orientations():
    R = RotationMatrix(RollPitchYaw(0.3, -1.2, 2.0))
    np.testing.assert_allclose(ts.orientation_error(R, R), 0.0, atol=1e-15)


def test_orientation_error_is_sin_theta_axis_and_rotation_vector_when_small():
    rng = np.random.default_rng(18)
    for _ in range(20):
        R_d = RotationMatrix(RollPitchYaw(rng.uniform(-np.pi, np.pi, 3)))
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        theta = rng.uniform(0.0, np.pi)
        R = RotationMatrix(AngleAxis(theta, axis)) @ R_d  # rotated in the world
        np.testing.assert_allclose(
            ts.orientation_error(R, R_d), np.sin(theta) * axis, atol=1e-12
        )
        small = 1e-4
        R_small = RotationMatrix(AngleAxis(small, axis)) @ R_d
        np.testing.assert_allclose(
            ts.orientation_error(R_small.matrix(), R_d.matrix()),
            small * axis,
            rtol=1e-7,
        )


def test_orientation_error_rejects_non_3x3():
    with pytest.raises(ValueError, match="3×3"):
        ts.orientation_error(np.eye(2), np.eye(3))


# --------------------------------------------------------------------------
# What happens when Λ does not exist
# --------------------------------------------------------------------------


def test_singular_task_raises_a_clear_error_or_gives_the_pseudo_inverse(puma_tool):
    q = np.array([0, -45, 135, 0, 0, 0]) * DEG  # qA: wrist-singular (q5 = 0)
    context = _state(puma_tool, q, np.zeros(6))
    J = ts.jacobian(puma_tool, context, puma_tool.GetFrameByName("tool"))
    A = ts.mass_matrix(puma_tool, context)
    with pytest.raises(ts.SingularTaskError, match="rank 5 < 6") as info:
        ts.operational_space_inertia(J, A)
    assert info.value.rank == 5 and info.value.size == 6
    Lambda_pinv = ts.operational_space_inertia(J, A, on_singular="pinv")
    np.testing.assert_allclose(
        Lambda_pinv, np.linalg.pinv(J @ np.linalg.solve(A, J.T), rcond=1e-12), atol=1e-6
    )
    # Removing the degenerate row (rotation about x4, expressed in {4}) gives
    # a full-rank 5-row task whose Λ exists: an arbitrary J is accepted.
    J4 = ts.jacobian(
        puma_tool,
        context,
        puma_tool.GetFrameByName("tool"),
        expressed_in=puma_tool.GetFrameByName("link4"),
    )
    J_reduced = np.delete(J4, 3, axis=0)
    d = ts.task_space_dynamics_from_arrays(
        J_reduced, np.zeros(5), A, np.zeros(6), np.zeros(6)
    )
    assert d.Lambda.shape == (5, 5)
    np.testing.assert_allclose(d.J @ d.Jbar @ d.J, d.J, atol=1e-9)


def test_shapes_are_checked():
    with pytest.raises(ValueError, match="columns"):
        ts.operational_space_inertia(np.zeros((6, 5)), np.eye(6))
    with pytest.raises(ValueError, match="on_singular"):
        ts.operational_space_inertia(np.eye(2), np.eye(2), on_singular="ignore")


def test_augmented_jacobian_with_an_extra_column():
    """A virtual-joint column (ch. 7) on a planar 2-link arm at q2 = 0."""
    l1, l2 = 5.0, 3.0
    q1 = 0.0
    J = np.array(
        [
            [-(l1 + l2) * np.sin(q1), -l2 * np.sin(q1)],
            [(l1 + l2) * np.cos(q1), l2 * np.cos(q1)],
        ]
    )
    with pytest.raises(ts.SingularTaskError):
        ts.operational_space_inertia(J, np.eye(2))
    J_aug = np.hstack([J, [[1.0], [0.0]]])  # a virtual prismatic joint along x
    A_aug = np.diag([2.0, 1.0, 0.5])
    Lambda = ts.operational_space_inertia(J_aug, A_aug)
    np.testing.assert_allclose(
        Lambda @ J_aug @ np.linalg.solve(A_aug, J_aug.T), np.eye(2), atol=1e-12
    )


def test_cross_is_the_cross_product():
    rng = np.random.default_rng(3)
    for _ in range(10):
        a, b = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(ts.cross(a, b), np.cross(a, b), atol=1e-15)
        np.testing.assert_allclose(ts.cross(a, b), ts.skew(a) @ b, atol=1e-15)
