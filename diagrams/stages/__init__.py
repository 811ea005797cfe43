"""The stages of the controller stack, one module each, in the order they
join (see ``opspace.diagrams.stage``). Adding a stage is one module here and
one line in :data:`STAGES`; a singularity-handling method is a stage with a
``handling_variant`` (one more variant of the scenario's ``handling:``).
"""

import functools
import operator

from opspace.diagrams.stage import Plain, Section, Stage
from opspace.diagrams.stages import (
    base,
    blended,
    coverage,
    damped_least_squares,
    drake_diffik,
    faults,
    posture_reference,
    references,
    robust_qp,
    sensor_tare,
    singular_value_filter,
    singularity_handler,
    velocity_servo,
    virtual_joints,
)

#: Every stage, in the order they join the stack.
STAGES = (
    references.STAGE,
    coverage.STAGE,
    sensor_tare.STAGE,
    singularity_handler.STAGE,
    damped_least_squares.STAGE,
    singular_value_filter.STAGE,
    blended.STAGE,
    robust_qp.STAGE,
    velocity_servo.STAGE,
    virtual_joints.STAGE,
    posture_reference.STAGE,
    base.STAGE,
    drake_diffik.STAGE,
    faults.STAGE,
)

#: The ``handling:`` section: the plain OSF, or one method's variant.
HandlingConfig = functools.reduce(
    operator.or_, [Plain] + [s.handling_variant for s in STAGES if s.handling_variant]
)


class _HandlingSection(Stage):
    """Owns the ``handling:`` section, whose variants the method stages
    join by (``Stage.handling_variant``); joins nothing itself."""

    name = "handling"
    # The singularity-handling method (the plain OSF by default):
    # !DampedLeastSquares, !SingularValueFilter, !Blended, !RobustQp,
    # !DrakeDiffIk (the thesis's handler and the virtual joints are their
    # own sections).
    sections = (Section("handling", HandlingConfig, Plain),)

    def active(self, scenario) -> bool:
        return False


SECTIONS = (_HandlingSection(), *STAGES)


def active_stages(scenario):
    """The stages the scenario has, in :data:`STAGES`' order."""
    return [stage for stage in STAGES if stage.active(scenario)]


__all__ = ["STAGES", "SECTIONS", "HandlingConfig", "active_stages"]
