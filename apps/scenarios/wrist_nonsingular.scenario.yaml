# The thesis's Fig. 5.7: a non-singular motion, the reference for the
# tracking error of the paths through the wrist singularity. A joint-space
# quintic's tool path (q5 from 50° to 10°: never near the wrist lock), with
# the handler on (it never enters a region). Like every handler scenario the
# controller's model has 5 % mass error: a real robot's model is not exact,
# and with an exact model every error here is a few micrometres.
description: "PUMA non-singular path, the handler's reference (Fig. 5.7)"
robot: puma560
duration: 4.0
initial: {q: [10, -40, 140, 20, 50, -10]}
controller_model: {mass_scale: 1.05}
trajectory: !JointPath {start_time: 0.2, duration: 3.0, q_end: [-10, -50, 130, 25, 10, 10]}
singularity_handler: {}
