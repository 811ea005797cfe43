# Figs. 7.9 and 7.12: the PUMA with its four virtual joints into the
# combined wrist, elbow and head singularity, the arm pointing straight up
# (q2 = -90°, q3 = atan2(d4, a3) = 92.68°, q5 = 0: the wrist centre over
# joint 1's axis, the elbow straight, joints 4 and 6 aligned), at rest there,
# and out again to another pose: straight lines in the x-z plane of the base
# (q1 = 0). det J passes 0 at the top. 5 % mass error in the controller's
# model, as in the handler's runs.
description: "PUMA + virtual joints into and out of the arm-straight-up singularity (Figs. 7.9, 7.12)"
robot: puma560
duration: 8.5
initial: {q: [0.0, -60.0, 120.0, 0.0, -30.0, 0.0]}
controller_model: {mass_scale: 1.05}
trajectory: !Waypoints
  start_time: 0.5
  dwell: 0.5
  q_goals:
  - [0.0, -90.0, 92.6836, 0.0, 0.0, 0.0]
  - [0.0, -105.0, 120.0, 0.0, -15.0, 0.0]
  durations: [3.0, 3.0]
virtual_joints:
  gain: 1600.0    # k of (7.19) [1/s²]
  damping: 80.0   # [1/s], critical with k
  joints:
  - {name: d_x, type: prismatic, frame: world, axis: [1, 0, 0], inertia: 10000.0}
  - {name: d_y, type: prismatic, frame: world, axis: [0, 1, 0], inertia: 10000.0}
  - {name: d_z, type: prismatic, frame: world, axis: [0, 0, 1], inertia: 10000.0}
  # about x4 through the wrist centre: the direction the wrist loses at s5 = 0
  - {name: q_w, type: revolute, frame: link4, axis: [1, 0, 0], inertia: 100.0}
