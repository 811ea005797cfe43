"""PoseToVector and FramePose."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from opspace.diagrams.robots import get_robot, make_robot_plant
from opspace.systems.frame_pose import FramePose
from opspace.systems.pose_to_vector import PoseToVector


def test_pose_to_vector_round_trips():
    X = RigidTransform(RollPitchYaw(0.3, -0.7, 2.0), [0.1, -0.2, 0.3])
    dut = PoseToVector()
    context = dut.CreateDefaultContext()
    dut.GetInputPort("X").FixValue(context, X)
    v = dut.GetOutputPort("pose").Eval(context)
    np.testing.assert_allclose(v[:3], X.translation())
    assert abs(np.linalg.norm(v[3:]) - 1.0) < 1e-12
    R = RotationMatrix(Quaternion(v[3:])).matrix()
    np.testing.assert_allclose(R, X.rotation().matrix(), atol=1e-12)


def test_frame_pose_is_the_plants_kinematics():
    """The tool's pose from body poses equals the plant's own frame pose."""
    plant = make_robot_plant("puma560")
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, get_robot("puma560").pose(plant, "home") + 0.1)
    dut = FramePose(plant, "tool")
    dut_context = dut.CreateDefaultContext()
    dut.GetInputPort("body_poses").FixValue(
        dut_context, plant.get_body_poses_output_port().Eval(context)
    )
    X = dut.GetOutputPort("X_WF").Eval(dut_context)
    expected = plant.GetFrameByName("tool").CalcPoseInWorld(context)
    # the tool frame is offset from its body: a wrong offset would show here
    assert (
        np.linalg.norm(
            expected.translation()
            - plant.GetFrameByName("tool").body().EvalPoseInWorld(context).translation()
        )
        > 0.01
    )
    np.testing.assert_allclose(X.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-12)
