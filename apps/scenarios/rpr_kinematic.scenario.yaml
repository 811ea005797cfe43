# Fig. 7.3: the planar two-link arm with a virtual prismatic joint between
# its links (the R-P-R arm of Fig. 7.2), under velocity control (§7.3.2):
# δq = J̄ δx + N δq0, δq0 = -k d_v (7.3-7.5), every joint driven by a
# velocity servo. k = 100 [1/s] holds the virtual joint at zero; k = 0 lets
# it take part of the motion, which the real arm then does not make:
#   opspace sweep rpr_kinematic --set virtual_joints.gain=0,100
description: "two-link arm + virtual prismatic joint, velocity control, k = 100 (Fig. 7.3)"
robot: two_link
duration: 3.0
initial: {pose: home}
controller:
  task_rows: [1, 1, 0, 0, 0, 0]   # the tool's x, y in the world's plane
  velocity_gain: 20.0             # δx = V_d - 20 e [1/s]
velocity_servo: {damping: 500.0}
trajectory: !Quintic {start_time: 0.2, duration: 2.0, displacement: [-0.35, 0.25, 0.0]}
virtual_joints:
  gain: 100.0     # k of (7.5) [1/s]
  joints:
  - {name: d_v, type: prismatic, frame: link1, axis: [1, 0, 0], inertia: 100.0}
