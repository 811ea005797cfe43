"""The PUMA on the XR4000 (Table A.2, Appendix B.3) and the planar examples."""

import numpy as np
import pytest

from opspace.analysis import task_space as ts
from opspace.diagrams.robots import (
    UnknownRobotError,
    add_robot,
    get_robot,
    make_robot_plant,
    robot_names,
)
from opspace.models import ModelFileNotFoundError, model_url

from conftest import bare_puma

DEG = np.pi / 180


def _context(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def test_nine_joints_in_table_a2_order(puma_xr4000):
    names = [
        puma_xr4000.get_joint(i).name()
        for i in puma_xr4000.GetJointIndices()
        if puma_xr4000.get_joint(i).num_positions() == 1
    ]
    expected = ["base_x", "base_y", "base_theta"] + [f"joint{i}" for i in range(1, 7)]
    assert names == expected
    starts = [puma_xr4000.GetJointByName(n).position_start() for n in expected]
    assert starts == list(range(9))
    assert puma_xr4000.num_velocities() == 9
    assert puma_xr4000.num_actuators() == 9


def test_base_columns_and_arm_columns(puma_xr4000):
    """Columns 1-2 are unit x and y, column 3 a rotation about z (App. B.3);
    the arm's columns are the stand-alone PUMA's, expressed where it is mounted."""
    puma = bare_puma()
    rng = np.random.default_rng(21)
    for _ in range(30):
        q_arm = rng.uniform(
            puma.GetPositionLowerLimits(), puma.GetPositionUpperLimits()
        )
        q_base = rng.uniform([-2, -2, -np.pi], [2, 2, np.pi])
        context = _context(puma_xr4000, np.concatenate([q_base, q_arm]))
        link6 = puma_xr4000.GetFrameByName("link6")
        J = ts.jacobian(puma_xr4000, context, link6)
        np.testing.assert_allclose(J[:, 0], [1, 0, 0, 0, 0, 0], atol=1e-15)
        np.testing.assert_allclose(J[:, 1], [0, 1, 0, 0, 0, 0], atol=1e-15)
        # base_theta: rotation about world z through the base's axis
        p_W = link6.CalcPoseInWorld(context).translation()
        axis_point = np.array([q_base[0], q_base[1], 0.0])
        np.testing.assert_allclose(
            J[:, 2],
            np.concatenate([np.cross([0, 0, 1], p_W - axis_point), [0, 0, 1]]),
            atol=1e-12,
        )
        # arm columns = the stand-alone PUMA's J in {0}, rotated into the world
        X_W0 = puma_xr4000.GetFrameByName("link0").CalcPoseInWorld(context)
        J_arm_0 = ts.jacobian(puma, _context(puma, q_arm), puma.GetFrameByName("link6"))
        np.testing.assert_allclose(
            J[:, 3:], ts.rotation_to_6d(X_W0.rotation()) @ J_arm_0, atol=1e-12
        )
        # joint 1 of the arm turns about the same axis as base_theta (Table A.2)
        np.testing.assert_allclose(J[:, 3], J[:, 2], atol=1e-12)


def test_mount_height_and_base_mass(puma_xr4000):
    context = puma_xr4000.CreateDefaultContext()
    X_W0 = puma_xr4000.GetFrameByName("link0").CalcPoseInWorld(context)
    np.testing.assert_allclose(X_W0.translation(), [0, 0, 1.292])
    assert puma_xr4000.GetBodyByName("chassis").default_mass() == pytest.approx(120.0)
    A = ts.mass_matrix(puma_xr4000, context)
    total = (
        sum(
            puma_xr4000.get_body(i).default_mass()
            for i in puma_xr4000.GetBodyIndices(
                puma_xr4000.GetModelInstanceByName("puma")
            )
        )
        + 120.0
        + 0.9
    )
    # the prismatic joints carry everything: A11 = A22 = total mass
    assert A[0, 0] == pytest.approx(total)
    assert A[1, 1] == pytest.approx(total)


def test_planar_two_link_jacobian_eq_4_22():
    plant = make_robot_plant("planar2r")
    rng = np.random.default_rng(22)
    l1, l2 = 5.0, 3.0
    for q in rng.uniform(-np.pi, np.pi, size=(10, 2)):
        J = ts.jacobian(plant, _context(plant, q), plant.GetFrameByName("tip"))
        s1, c1 = np.sin(q[0]), np.cos(q[0])
        s12, c12 = np.sin(q.sum()), np.cos(q.sum())
        expected = [[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]]
        np.testing.assert_allclose(J[:2], expected, atol=1e-12)
        np.testing.assert_allclose(J[5], [1, 1], atol=1e-15)


def test_planar_rpr_jacobian_eq_7_9():
    plant = make_robot_plant("planar_rpr")
    l1, l2 = 1.0, 0.8
    for q in np.random.default_rng(23).uniform([-3, -0.4, -3], [3, 0.4, 3], (10, 3)):
        q1, dv, q2 = q
        J = ts.jacobian(plant, _context(plant, q), plant.GetFrameByName("tip"))
        s1, c1 = np.sin(q1), np.cos(q1)
        s12, c12 = np.sin(q1 + q2), np.cos(q1 + q2)
        expected = [
            [-(l1 + dv) * s1 - l2 * s12, c1, -l2 * s12],
            [(l1 + dv) * c1 + l2 * c12, s1, l2 * c12],
        ]  # eq. 7.9 with a2 -> l2 (the tip instead of the centre of mass)
        np.testing.assert_allclose(J[:2], expected, atol=1e-12)


def test_planar_three_link_loads():
    plant = make_robot_plant("planar3r")
    assert plant.num_positions() == 3
    spec = get_robot("planar3r")
    q = spec.pose(plant)
    J = ts.jacobian(plant, _context(plant, q), plant.GetFrameByName("tip"))
    assert np.linalg.matrix_rank(J[:2]) == 2


def test_every_robot_and_pose_loads():
    for name in robot_names():
        spec = get_robot(name)
        plant = make_robot_plant(name)
        for pose in spec.poses:
            q = spec.pose(plant, pose)
            assert q.shape == (plant.num_positions(),)
        for frame in spec.frames + (spec.operational_frame, spec.wrist_frame):
            plant.GetFrameByName(frame)


def test_unknown_robot_is_a_one_line_error_naming_it():
    with pytest.raises(UnknownRobotError) as info:
        get_robot("puma561")
    message = str(info.value)
    assert "puma561" in message and "puma560" in message and "\n" not in message
    with pytest.raises(UnknownRobotError, match="no pose 'qZ'"):
        get_robot("puma560").pose(make_robot_plant("puma560"), "qZ")


def test_missing_model_file_is_a_one_line_error_naming_it(monkeypatch):
    with pytest.raises(ModelFileNotFoundError) as info:
        model_url("puma999.urdf")
    assert "puma999.urdf" in str(info.value) and "\n" not in str(info.value)
    from dataclasses import replace

    from opspace.diagrams import robots

    broken = replace(robots.ROBOTS["puma560"], model_file="gone.dmd.yaml")
    monkeypatch.setitem(robots.ROBOTS, "puma560", broken)
    from pydrake.multibody.plant import MultibodyPlant

    with pytest.raises(ModelFileNotFoundError, match="gone.dmd.yaml"):
        add_robot(MultibodyPlant(0.0), "puma560")
