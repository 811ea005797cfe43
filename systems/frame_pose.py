"""FramePose: the pose in the world of one frame of a plant.

.. pydrake_system::

    name: FramePose
    input_ports:
    - body_poses
    output_ports:
    - X_WF

X_WF = X_WB X_BF from the plant's ``body_poses`` output (B the body the
frame F is fixed to, X_BF the frame's fixed offset in it).
"""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class FramePose(LeafSystem):
    """See the module docstring.

    Args:
        plant: the finalized MultibodyPlant whose ``body_poses`` feed the input.
        frame_name: the frame F (e.g. ``tool``).
    """

    def __init__(self, plant, frame_name: str):
        super().__init__()
        frame = plant.GetFrameByName(frame_name)
        self._body_index = int(frame.body().index())
        self._X_BF = frame.GetFixedPoseInBodyFrame()
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate()
        )
        self.DeclareAbstractOutputPort(
            "X_WF", lambda: AbstractValue.Make(RigidTransform()), self._calc
        )

    def _calc(self, context, output) -> None:
        X_WB = self._poses.Eval(context)[self._body_index]
        output.set_value(X_WB @ self._X_BF)
