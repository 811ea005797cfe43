# The thesis's Fig. 5.8: a feasible path through the wrist singularity
# (q5 from 30° to -30°; the tool path a joint-space quintic traces, so that
# the motion needs nothing of the lost direction), with the singular frame
# ⁰R₄: in the region |s5| ≤ 0.1, ω about x4 is dropped from the task.
description: "PUMA feasible path through the wrist lock, frame 0R4 (Fig. 5.8)"
robot: puma560
duration: 4.0
initial: {q: [10, -40, 140, 20, 30, -10]}
controller_model: {mass_scale: 1.05}
trajectory: !JointPath {start_time: 0.2, duration: 3.0, q_end: [-10, -50, 130, 25, -30, 10]}
singularity_handler: {singular_frame: predefined}
