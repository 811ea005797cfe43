# The thesis's Figs. 6.2 (case 2) and 6.7: the arm leaves the elbow region
# ahead of its reference. From the elbow lock a slow retraction (3 cm in
# 4 s) along x of {B}; the type-1 potential carries the arm out faster. With
# re_plan off the full controller pulls it back towards the reference, still
# inside, and it rattles across the boundary; with re-planning (the default)
# the new quintic starts where the arm is and it crosses once.
description: "PUMA leaving the elbow region ahead of its reference (Figs. 6.2, 6.7)"
robot: puma560
duration: 5.0
initial: {pose: elbow_lock}
controller_model: {mass_scale: 1.05}
trajectory: !Quintic {start_time: 0.3, duration: 4.0, displacement: [-0.0256, -0.0051, -0.0148]}
singularity_handler: {replan_on_exit: true}
