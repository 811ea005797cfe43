"""PostureReference: a time-varying target of the controller's null-space
posture (thesis §8.5.1: the base's motion as null-space motion).

.. pydrake_system::

    name: PostureReference
    output_ports:
    - posture_desired

``posture_desired`` = [q_d; v_d] of a plain object with
``evaluate(t) -> (q_d, v_d)`` (``opspace.analysis.trajectories.JointEllipse``),
for the ``OperationalSpaceController``'s ``posture_desired`` input.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem


class PostureReference(LeafSystem):
    """See the module docstring.

    Args:
        reference: an object with ``evaluate(t) -> (q_d, v_d)``.
        num_positions, num_velocities: the sizes of q_d and v_d.
    """

    def __init__(self, reference, num_positions: int, num_velocities: int):
        super().__init__()
        self._reference = reference
        self.DeclareVectorOutputPort(
            "posture_desired", num_positions + num_velocities, self._calc
        )

    @property
    def reference(self):
        return self._reference

    def _calc(self, context, output) -> None:
        q_d, v_d = self._reference.evaluate(context.get_time())
        output.SetFromVector(np.concatenate([q_d, v_d]))
