# The thesis's Fig. 5.10: from rest at the wrist lock (q5 = 0) into the
# degenerate direction. The goal is the tool pose that turning joint 4 by
# 90° (joint 6 back by 90°) and then bending the wrist by 20° gives: from
# the start, a rotation about x of {4}, the direction the wrist has lost
# (a task-space quintic, straight line and fixed axis). The type-2
# potential turns joint 4 until the lost direction is orthogonal to the
# desired motion (5.11-5.12); then joint 5 does it.
description: "PUMA from the wrist lock into its degenerate direction (Fig. 5.10)"
robot: puma560
duration: 5.0
initial: {q: [10, -40, 140, 20, 0, -10]}
controller_model: {mass_scale: 1.05}
trajectory: !QuinticToPose {start_time: 0.5, duration: 3.0, q_goal: [10, -40, 140, 110, 20, -100]}
singularity_handler: {}
