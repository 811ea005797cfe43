# The thesis's Fig. 5.11: from rest at the elbow lock (q3 = 92.68°, the arm
# stretched) into the degenerate direction: the tool retracts 8 cm along the
# line from the base to the wrist point (x of {B}, eq. 4.20) at a fixed
# orientation. In the region |a3 s3 - d4 c3| ≤ 0.03 m that direction is
# dropped and the type-1 potential (5.9) bends the elbow out (to the side of
# the home pose); on exit the reference is re-planned from the current pose
# and twist to the goal at the original end time (§6.3.3).
description: "PUMA from the elbow lock into its degenerate direction (Fig. 5.11)"
robot: puma560
duration: 4.0
initial: {pose: elbow_lock}
controller_model: {mass_scale: 1.05}
trajectory: !Quintic {start_time: 0.3, duration: 2.5, displacement: [-0.0684, -0.0137, -0.0395]}
singularity_handler: {}
