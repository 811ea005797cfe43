# Figs. 7.13-7.14: a non-singular path (that of free_motion: 0.35 m and 40°
# in 3 s) under the OSF with the four virtual joints of virtual_wrist, to be
# compared with the plain OSF on the same path (`--scenario_text
# "virtual_joints: null"`, then `opspace compare`): the virtual joints should
# stay at zero and change nothing. 5 % mass error in the controller's model.
description: "PUMA non-singular path with virtual joints, against the plain OSF (Figs. 7.13-7.14)"
robot: puma560
duration: 4.0
initial: {pose: home}
controller_model: {mass_scale: 1.05}
trajectory: !Quintic
  start_time: 0.2
  duration: 3.0
  displacement: [-0.20, 0.25, 0.15]
  rotation_rpy_deg: [20.0, -15.0, 30.0]
virtual_joints:
  gain: 1600.0    # k of (7.19) [1/s²]
  damping: 80.0   # [1/s], critical with k
  joints:
  - {name: d_x, type: prismatic, frame: world, axis: [1, 0, 0], inertia: 10000.0}
  - {name: d_y, type: prismatic, frame: world, axis: [0, 1, 0], inertia: 10000.0}
  - {name: d_z, type: prismatic, frame: world, axis: [0, 0, 1], inertia: 10000.0}
  - {name: q_w, type: revolute, frame: link4, axis: [1, 0, 0], inertia: 100.0}
