# Figs. 7.5-7.6: the planar two-link arm with a virtual prismatic joint
# between its links (along link 1, Fig. 7.4), under the torque law (§7.3.3).
# The potential (7.2) holds the virtual joint at zero, so the two real joints
# must do the motion alone: the joint trajectories should be those of the
# same arm controlled as a two-link arm (the same file with
# `--scenario_text "virtual_joints: null"`; `opspace compare` diffs the two).
description: "two-link arm + virtual prismatic joint, torque control (Figs. 7.5-7.6)"
robot: two_link
duration: 3.0
initial: {pose: home}
controller:
  task_rows: [1, 1, 0, 0, 0, 0]   # the tool's x, y in the world's plane
trajectory: !Quintic {start_time: 0.2, duration: 2.0, displacement: [-0.35, 0.25, 0.0]}
virtual_joints:
  gain: 1600.0     # k of (7.2) [1/s²]
  damping: 80.0    # [1/s], critical with k
  joints:
  - {name: d_v, type: prismatic, frame: link1, axis: [1, 0, 0], inertia: 100.0}
