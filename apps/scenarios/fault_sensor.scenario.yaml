# Reliability: the F/T sensor misbehaves while the PUMA presses 15 N on the
# plate (force_steps_fixed_base at a constant force). At 2.0 s the reading is
# NaN for 50 ms (a dropout: the controller's safe mode, gravity
# compensation and joint damping, holds the arm), at 3.0 s it repeats its
# last sample for 50 ms (a stale sensor: the law runs on it), at 4.0 s a
# 60 N spike along z lasts 5 ms. The run must go on to its end with no NaN,
# torques within their limits and the force back on 15 N (docs/reliability.md).
description: "reliability: F/T dropout (NaN, stale) and a spike while pressing 15 N"
robot: puma560
duration: 5.5
initial: {pose: press}
controller:
  motion_axes: [1, 1, 0, 1, 1, 1]
  force_kp: 0.1
  force_ki: 2.0
  force_kv: 80.0
  force_integral_limit: 2.0
force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 15, 0, 0, 0]}]}
environment:
  surfaces:
  - {name: plate, size: [0.4, 0.4, 0.05], gap_below_tool: 0.001}
sensor:
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
faults:
  sensor:
  - {kind: nan, start: 2.0, duration: 0.05}
  - {kind: stale, start: 3.0, duration: 0.05}
  - {kind: spike, start: 4.0, duration: 0.005, wrench: [0, 0, 60, 0, 0, 0]}
