# Force control on the stand-alone PUMA (thesis §8.5.2, Fig. 8.6 left): the
# pad starts 1 mm above a flat rigid plate, presses along the tool's z axis
# (pointing down) and the desired normal force switches 20 N <-> 15 N every
# 2 s, while x, y and the three rotations hold their pose.
description: "PUMA force steps 20 N <-> 15 N on a flat plate (Fig. 8.6 left)"
robot: puma560
duration: 8.5
initial: {pose: press}
controller:
  motion_axes: [1, 1, 0, 1, 1, 1]
  force_kp: 0.1
  force_ki: 2.0
  force_kv: 80.0
  force_integral_limit: 2.0
force: !Square {axis: 2, values: [20.0, 15.0], interval: 2.0}
environment:
  surfaces:
  - {name: plate, size: [0.4, 0.4, 0.05], gap_below_tool: 0.001}
sensor:
  # Assumed sensor noise (standard deviation per axis, before the filter).
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
