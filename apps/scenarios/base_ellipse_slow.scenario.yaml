# The thesis's §8.5.1, Fig. 8.5 (left): the end-effector held still in the
# world while the velocity-controlled XR4000 runs an ellipse of 40 cm × 14 cm
# in 30 s. The base's motion is null-space motion: the controller's posture
# target for base_x and base_y runs the ellipse, and the base part of
# δq = J̄ δx + N δq0 (Table 8.1) goes at 200 Hz over a 4 ms link to the
# base's own velocity servo; the arm's six joints get the torques. The
# controller's model keeps the base's inertia diagonal (§8.3) and reads the
# F/T sensor with its noise and filter.
description: "PUMA on the XR4000: end-effector still, base ellipse in 30 s (Fig. 8.5)"
robot: puma560_xr4000
duration: 31.0
initial: {pose: home}
controller:
  posture_kp: 10.0
  posture_kd: 5.0
  posture_weights: [1, 1, 1, 0, 0, 0, 0, 0, 0]
controller_model:
  diagonal_inertia_joints: [base_x, base_y, base_theta]
sensor:
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
base: {}
posture_reference: {semi_axes: [-0.2, 0.07], period: 30.0, start_time: 0.5}
