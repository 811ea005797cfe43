"""PoseToVector: a RigidTransform as a 7-vector, for logging.

.. pydrake_system::

    name: PoseToVector
    input_ports:
    - X
    output_ports:
    - pose

``pose`` = [x y z qw qx qy qz]: the translation and the unit quaternion of
the rotation (Drake's ``RotationMatrix.ToQuaternion``, w first).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class PoseToVector(LeafSystem):
    """See the module docstring."""

    def __init__(self):
        super().__init__()
        self._port = self.DeclareAbstractInputPort(
            "X", AbstractValue.Make(RigidTransform())
        )
        self.DeclareVectorOutputPort("pose", 7, self._calc)

    def _calc(self, context, output) -> None:
        X = self._port.Eval(context)
        q = X.rotation().ToQuaternion()
        output.SetFromVector(
            np.concatenate([X.translation(), [q.w(), q.x(), q.y(), q.z()]])
        )
