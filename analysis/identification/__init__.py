"""Singularity identification (thesis ch. 4): factors, families, singular
directions, types, and the completeness check of §4.7.

The pipeline, one module per stage, for a robot described by a spec
(``opspace.diagrams.robots.RobotSpec``, passed in) and its plant:

1. **Symbolic J at the wrist point** (§2.3, §4.3) from the model
   (:class:`~opspace.analysis.symbolic_kinematics.SymbolicChain`), split into
   J11 (position rows, the joints that move the wrist point), J21 and J22
   (the wrist).
2. **Factors** s_i(q): of det J11 · det J22 for a 6-DoF arm (eq. 4.2), of the
   3×3 minors of J11 and of J_ω = [J21 | J22] for redundant ones (the
   Binet–Cauchy identity, eq. 4.6, §4.4.2), of det J for planar arms.
3. **Families**: condition sets {s_i = 0} of up to four factors whose
   generic rank drop of the full J exceeds that of every proper subset,
   checked numerically on solutions within the joint limits; sub-families
   (extra factors of the same block, Table 4.2) with their rank drops.
4. **Singular directions** of each family: the zero-row search of eq. 4.21
   (J in every DH frame), the left singular vectors of J_v, J_ω and J for
   σ = 0 (§3.2.2, §4.6.4, §4.6.6), their description in the DH frames, and
   lines through the wrist point (the elbow's frame {B}, eq. 4.19-4.20).
5. **Type** (§4.2, Table 5.1): type 1 if a null-space motion of J at the
   singularity changes some s_i to first order (it can leave), type 2 if
   every null motion keeps s = 0 (it only shifts the singular direction).
6. **Completeness check** (§4.7) for redundant arms with a spherical wrist:
   the dot products of the wrist's singular direction with the axes in J21
   give candidate factors; every combination with the wrist factor is
   substituted into the full J, and those that make J singular while J_ω
   keeps full rank are reported as coupled singularities the J_ω condition
   misses.
7. **The thesis's statements** (``thesis_statements.py``, data in
   ``thesis_data.yaml``), checked on the model.

``pipeline.identify`` runs the stages; ``report.format_report`` is the one
place the report's text is written.
"""

from opspace.analysis.identification.completeness import completeness_check
from opspace.analysis.identification.directions import singular_directions
from opspace.analysis.identification.factors import find_conditions
from opspace.analysis.identification.families import (
    find_families,
    find_subfamilies,
    fixed_joints,
)
from opspace.analysis.identification.model import (
    CompletenessCheck,
    Condition,
    Direction,
    Family,
    IdentificationReport,
    Identifier,
)
from opspace.analysis.identification.pipeline import (
    identify,
    singular_region_fraction,
    svd_at,
)
from opspace.analysis.identification.report import format_report
from opspace.analysis.identification.singularity_types import (
    escape_fraction,
    exit_share,
    family_type,
    singularity_type,
)
from opspace.analysis.identification.thesis_statements import (
    THESIS_STATEMENTS,
    ThesisStatement,
    check_statements,
)

__all__ = [
    "THESIS_STATEMENTS",
    "CompletenessCheck",
    "Condition",
    "Direction",
    "Family",
    "IdentificationReport",
    "Identifier",
    "ThesisStatement",
    "check_statements",
    "completeness_check",
    "escape_fraction",
    "exit_share",
    "family_type",
    "find_conditions",
    "find_families",
    "find_subfamilies",
    "fixed_joints",
    "format_report",
    "identify",
    "singular_directions",
    "singular_region_fraction",
    "singularity_type",
    "svd_at",
]
