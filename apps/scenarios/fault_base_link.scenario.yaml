# Reliability: the base's link loses every packet for 100 ms at 2.0 s while
# the XR4000 runs its ellipse under the pressing arm (force_steps_moving_base
# at 15 N). The base's watchdog (base.link.watchdog, 50 ms) stops the base
# until packets arrive again; the arm keeps the force (docs/reliability.md).
description: "reliability: the base's link drops its packets for 100 ms"
robot: puma560_xr4000
duration: 5.0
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
force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 15, 0, 0, 0]}]}
environment:
  surfaces:
  - {name: plate, size: [0.6, 0.6, 0.05], gap_below_tool: 0.001}
sensor:
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
base: {}
posture_reference: {semi_axes: [-0.1, 0.05], period: 8.0, start_time: 0.3}
faults:
  link_loss: [{start: 2.0, duration: 0.1}]
