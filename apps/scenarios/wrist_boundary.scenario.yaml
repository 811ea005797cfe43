# The thesis's Fig. 6.5: from (0.681, 0.149, 0.013) to (0.681, 0.150, 0.50) m
# in the base frame, straight up with 1 mm of y, through the wrist region
# (the tool tilted 15° down from horizontal, so that q5 crosses 0 halfway;
# the start configuration is that pose's inverse kinematics). The 1 mm of y
# lies partly along the lost direction (rotation about x4 coupled with y):
# with removal only it drifts inside the region and snaps back at the exit;
# the type-2 handling turns joint 4 so that the lost direction is orthogonal
# to the motion before the exit. Run it both ways:
#   opspace run wrist_boundary
#   opspace run wrist_boundary --scenario_text "singularity_handler: {null_space_potentials: false}"
description: "PUMA up through the wrist region, type-2 exit handling (Fig. 6.5)"
robot: puma560
duration: 3.5
initial: {q: [-0.1322, -64.4592, 205.0872, -0.2192, -35.6282, 0.1440]}
controller_model: {mass_scale: 1.05}
trajectory: !Quintic {start_time: 0.2, duration: 3.0, displacement: [0.0, 0.001, 0.487]}
singularity_handler: {singular_frame: svd, misalignment_tolerance: 0.0, blend: 1.0}
