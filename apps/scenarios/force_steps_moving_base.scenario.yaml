# The thesis's §8.5.2, Fig. 8.6 (right): the force steps of
# force_steps_fixed_base (20 N <-> 15 N every 2 s, pressing down on a flat
# rigid plate) by the PUMA on the velocity-controlled XR4000 while the base
# moves: its null-space posture target runs an ellipse of 20 cm × 10 cm in
# 8 s. The end-effector holds x, y and the rotations; the base goes over the
# 200 Hz, 4 ms link to its servo; the controller's base inertia is diagonal.
description: "PUMA on the moving XR4000: force steps 20 N <-> 15 N (Fig. 8.6 right)"
robot: puma560_xr4000
duration: 8.5
initial: {pose: press}
controller:
  motion_axes: [1, 1, 0, 1, 1, 1]
  force_kp: 0.1
  force_ki: 2.0
  force_kv: 80.0
  force_integral_limit: 2.0
  posture_kp: 10.0
  posture_kd: 5.0
  posture_weights: [1, 1, 1, 0, 0, 0, 0, 0, 0]
controller_model:
  diagonal_inertia_joints: [base_x, base_y, base_theta]
force: !Square {axis: 2, values: [20.0, 15.0], interval: 2.0}
environment:
  surfaces:
  - {name: plate, size: [0.6, 0.6, 0.05], gap_below_tool: 0.001}
sensor:
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
base: {}
posture_reference: {semi_axes: [-0.1, 0.05], period: 8.0, start_time: 0.3}
