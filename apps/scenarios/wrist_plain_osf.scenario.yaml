# The baseline that fails: the path of wrist_feasible_rotation under the
# plain OSF (no handler). Near q5 = 0, Λ = (J A⁻¹ Jᵀ)⁻¹ grows as 1/σ², and
# the small tracking error along the near-lost direction asks for torques
# that saturate.
description: "PUMA feasible wrist path under the plain OSF: the baseline that fails"
robot: puma560
duration: 4.0
initial: {q: [10, -40, 140, 20, 30, -10]}
controller_model: {mass_scale: 1.05}
trajectory: !JointPath {start_time: 0.2, duration: 3.0, q_end: [-10, -50, 130, 25, -30, 10]}
