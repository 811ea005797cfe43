# What the thesis states about each robot's singularities, as data for
# `opspace identify` (opspace.analysis.identification.thesis_statements).
#
# statements: a singular configuration as the thesis states it.
#   text, source: the statement in the thesis's terms, and where it is made.
#   fixed_deg: joint number (1-based, model joint order; on the XR4000 q1-q3
#     are the base) -> value [deg].
#   rank_drop: the number of lost DoF the thesis states.
#   tie: [i, j, offset_deg] for q_i = offset - q_j (e.g. s56 = 0).
#   directions: the lost directions it names, each [kind, axis, frame]:
#     translation / rotation (that axis of that model frame is lost),
#     "rotation part" (a lost direction turns about that axis, coupled with
#     a translation: the PUMA wrist, §4.5), or "line" (translation along the
#     line from the frame's origin to the wrist point, axis null: {B}).
# svd_examples: the SVDs of §4.6.6, at a named pose or at q_deg, optionally
#   of some rows of J only.
# notes: printed at the end of the report.

puma560:
  statements:
  - text: "elbow lock d4 c3 - a3 s3 = 0 at q3 = 92.68°: translation along x of {B}, the line from the base to the wrist point"
    source: "eq. 4.2, 4.19-4.20"
    fixed_deg: {3: 92.6836}
    rank_drop: 1
    directions: [[line, null, link0]]
  - text: "wrist s5 = 0: rotation about x of {4} (coupled with a translation)"
    source: "eq. 4.2, §4.5, §4.6.3"
    fixed_deg: {5: 0.0}
    rank_drop: 1
    directions: [[rotation part, x, link4]]
  svd_examples:
  - {pose: qB, rows: [0, 1, 2]}
  notes:
  - "Eq. 4.28-4.30 print σ = 1.4216, 0.1187, 0 for J_v at the head lock (q2 = -45°, q3 = 2.9177°); Table A.1 gives the σ above. The singular direction (third column of U = ±y0) agrees."
  - "Eq. 4.14 prints -0.06 in row 3, column 1 of ⁴J at qA; Table A.1 gives -(d2 + d3) = -0.1501."

pa10:
  statements:
  - text: "elbow s4 = 0: translation along Z4"
    source: "Table 4.2"
    fixed_deg: {4: 0.0}
    rank_drop: 1
    directions: [[translation, z, dh4]]
  - text: "s2 = s3 = s4 = 0: translation along Z4 and Y4"
    source: "Table 4.2"
    fixed_deg: {2: 0.0, 3: 0.0, 4: 0.0}
    rank_drop: 2
    directions: [[translation, z, dh4], [translation, y, dh4]]
  - text: "internal s2 = 0 ∧ c3 = 0: translation along Z4"
    source: "§4.4.4, §4.6.7"
    fixed_deg: {2: 0.0, 3: 90.0}
    rank_drop: 1
    directions: [[translation, z, dh4]]
  - text: "q2 … q5 = 0: translation along Z4, Y4 and rotation about X4, 3 DoF"
    source: "Table 4.2, §4.4.4, §4.6.7"
    fixed_deg: {2: 0.0, 3: 0.0, 4: 0.0, 5: 0.0}
    rank_drop: 3
    directions: [[translation, z, dh4], [translation, y, dh4], [rotation, x, dh4]]
  - text: "the arm and the wrist straightened (q2 … q6 = 0): 3 DoF, Table 4.2's Z4, Y4 and rotation about X4"
    source: "Fig. 4.8"
    fixed_deg: {2: 0.0, 3: 0.0, 4: 0.0, 5: 0.0, 6: 0.0}
    rank_drop: 3
    directions: [[translation, z, dh4], [translation, y, dh4], [rotation, x, dh4]]

puma7:
  statements:
  - text: "s5 = 0 ∧ s6 = 0: coupled, missed by J_ω alone"
    source: "§4.5, §4.7"
    fixed_deg: {5: 0.0, 6: 0.0}
    rank_drop: 1

puma560_xr4000:
  statements:
  - text: "position q5 = -90° ∧ q5 + q6 = +2.68° (the sign the model's limits allow): translation along Z0"
    source: "§8.4.1"
    fixed_deg: {5: -90.0, 6: 92.6836}
    rank_drop: 1
    directions: [[translation, z, link0]]
  - text: "orientation s7 = s8 = s56 = 0: rotation about X7 (the arm's {4})"
    source: "§8.4.2"
    fixed_deg: {7: 0.0, 8: 0.0}
    rank_drop: 1
    tie: [6, 5, 0.0]
    directions: [[rotation, x, link4]]

planar2r:
  statements:
  - text: "outstretched q2 = 0: translation along x of {1}"
    source: "§4.6.6, Fig. 5.1"
    fixed_deg: {2: 0.0}
    rank_drop: 1
    directions: [[translation, x, link1]]
  svd_examples:
  - {q_deg: [0.0, 0.0]}
  - {q_deg: [150.0, 0.0]}
