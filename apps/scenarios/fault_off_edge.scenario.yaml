# Reliability: pressing 15 N, the pad slides off the plate's edge and back
# (a 0.16 m excursion in world -x, towards the base, from a start 0.1 m inside the 0.2 m half
# width: 6 cm beyond the edge, about 1.2 s off the plate). Off the surface
# the force law finds nothing to push on: its integral must not wind up (it
# integrates only in contact and is clamped), the pad must not plunge when
# the plate comes back under it, and contact is found again
# (docs/reliability.md). Towards the base, not away: 16 cm outwards from
# the press pose takes the arm near its elbow lock, where the torques
# saturate (measured).
description: "reliability: the pad runs off the plate's edge and back while pressing 15 N"
robot: puma560
duration: 7.0
initial: {pose: press}
controller:
  motion_axes: [1, 1, 0, 1, 1, 1]
  force_kp: 0.1
  force_ki: 2.0
  force_kv: 80.0
  force_integral_limit: 2.0
  # Hold the last contact height when the plate is gone (without it the pad
  # sinks at the force law's approach speed and, coming back, catches the
  # plate's side: docs/reliability.md).
  contact_loss_hold: true
force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 15, 0, 0, 0]}]}
trajectory: !Waypoints
  start_time: 1.0
  dwell: 0.5
  displacements: [[-0.16, 0.0, 0.0], [0.0, 0.0, 0.0]]
  durations: [2.0, 2.0]
environment:
  surfaces:
  - {name: plate, size: [0.4, 0.4, 0.05], gap_below_tool: 0.001, offset_xy: [0.1, 0.0]}
sensor:
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
