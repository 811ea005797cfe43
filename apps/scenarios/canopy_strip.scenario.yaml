# One strip of the main job (thesis §8.5.3, Figs. 8.7-8.8; the main job until
# 2026-12-17, now canopy_polishing: the whole canopy). The PUMA on the XR4000
# polishes an aircraft canopy it has never seen, keeping 10 N on it while the base
# carries it along. The canopy is the upper half of a 2.4 m x 0.9 m x 0.35 m
# ellipsoid (doubly curved, longer than the arm reaches), rigid; the pad is
# compliant. The controller knows nothing of its shape: motion control on the
# tool's x, y and rotation about z, 10 N along the tool's z, zero moment about
# x and y, so that the pad turns to the surface by itself.
#
# The tool starts over the canopy's near side (21° slope across, 15° along),
# 25 mm above it (so that the tilted pad's rim clears the surface: started
# 3 mm above, the rim dips in and the start is an 86 N impact), tilted 21°
# across, 24° off the normal; the sensor is tared, the pad lands (about
# 2.1 s) and the moment control turns it to the surface in the 3 s after.
# From 3 s it sweeps for 40 s: 4 cm/s along the canopy (world x,
# 1.6 m of its 2.4 m) with a ±12 cm, 0.1 Hz sinusoid across it (world y), where
# the slope runs from 8° to 35°. The wrist starts bent 45° and stays bent
# (q5 from about 20° to 60°): started less bent (25°) the sweep takes the
# wrist straight after 6 s and, started nearly straight (3°, to cross the
# arm's straight-wrist configuration as in Fig. 8.8), at once; both times
# joints 4 and 6 spin up and the run loses contact and saturates
# (docs/canopy.md). canopy_wrist_crossing is this job started at 25 deg with
# the singularity handler, which crosses the straight wrist (Fig. 8.8).
#
# The base is velocity controlled (200 Hz, 4 ms link); a null-space posture
# holds the arm near its start configuration (eq. 8.5's joint 4 among them),
# so the base follows the tool along the canopy.
description: "One strip of the canopy at 10 N (the main job before the whole-canopy coverage job; Fig. 8.7)"
robot: puma560_xr4000
duration: 45.0
initial: {q: [0, 0, 90, 0, -25, 139, 0, 45, 0]}
# 500 Hz (the thesis's servo rate is 500-1000 Hz): the plant, the controller
# and the sensor at 2 ms, for real time (docs/canopy.md). What makes the
# force and moment loops hold at 2 ms: the sensor compensates the tool's own
# inertial wrench (else the moment gains close a loop on the tool's 0.008
# kg m2, gain about 1.6) and hands the controller this tick's reading (the
# thesis-era one-sample latency makes the normal force ring at 25-80 Hz).
plant: {time_step: 0.002, discrete_contact_approximation: sap}
# The control period (the controller, the loggers): the task section.
task: {period: 0.002}
controller:
  motion_axes: [1, 1, 0, 0, 0, 1]
  force_kp: 0.3
  force_ki: 3.0
  force_kv: 20.0
  force_integral_limit: 2.0
  # doubled in the fourth session: the pad turns to a steeper normal within
  # the 3 s settle window (second shape: 2.2° instead of 4.0°)
  moment_kp: 200.0
  moment_ki: 2000.0
  moment_kv: 50.0
  # The measured wrench fed forward on every axis (2.13 as printed), not
  # only the force axes: it takes the pad's friction off the motion axes
  # (docs/canopy.md: tangential error 0.83 mm against 1.24 mm).
  force_feedforward: measured_all_axes
  # The sweep is planned in the world's x-y over a canopy of unknown height:
  # the motion axes see the pad's deviation from it on the surface, not the
  # height gap through the tilted tool (without: the pad strays 45 mm in x-y
  # in the first 20 s of the main job where the tool-axis error reads 0.9 mm;
  # with: 0.2 mm; docs/canopy.md).
  surface_following: true
  posture_kp: 10.0
  posture_kd: 5.0
  # the arm's six joints and the base's heading (base_theta): with the
  # heading free, the redundancy drifts while the tool polishes in place (a
  # 10-minute run: the heading turned 1.5 rad in 250 s, the wrist went
  # straight and the run lost the canopy; docs/reliability.md)
  posture_weights: [0, 0, 1, 1, 1, 1, 1, 1, 1]
controller_model:
  diagonal_inertia_joints: [base_x, base_y, base_theta]
# The sweep starts at 3 s, its speed blended in over 1 s (started at full
# speed, a 7.8 cm/s step, it kicked the shoulder by 50 N m in a tick).
# 1.6 m along the canopy: where the sweep ends (x = 0.7 m from the centre)
# the canopy is still 0.73 m wide, room for the ±12 cm sinusoid and the pad.
# (The sweep went 2 m until 2026-12-16, onto the narrow end where the
# sinusoid crosses the rim: the pad, straying from the plan, stayed on the
# canopy; following the plan on the surface, it ran off the edge.)
trajectory: !SineSweep {start_time: 3.0, velocity: [0.04, 0.0, 0.0], amplitude: [0.0, 0.12, 0.0], frequency: 0.1, drift_time: 40.0, ramp_time: 1.0}
# Held still while the sensor is tared (0-0.6 s), then a soft landing: 1 N
# while the pad approaches (at up to 1.5 cm/s: the force law's kp F_d /
# kv; at 2 N, 3 cm/s, the impact kicked the shoulder by 16 N m in a tick),
# then a ramp to 10 N over 2.5-3.5 s, once it has landed (at about 2.1 s; the
# second shape at 1.8 s).
force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 0, 0, 0, 0]}, {time: 0.6, wrench: [0, 0, 1, 0, 0, 0]}, {time: 2.5, wrench: [0, 0, 10, 0, 0, 0]}], ramp_time: 1.0}
environment:
  canopy: {semi_axes: [1.2, 0.45, 0.35], tool_over: [-0.9, -0.2], gap_below_tool: 0.025}
# A real sensor's reading (docs/canopy.md, "A real sensor and a smooth
# arm"): noise, a power-on offset of tenths of a newton and a zero that
# drifts (a ramp and a random walk) on every axis; the stack tares it in
# free air before the landing (tare: below). The tangential forces and the
# moments are filtered at 10 Hz, the normal force at 125 Hz: the moment loop
# (kp 200) acts on the moment at the pad, m_T = m_S + p_ST × f_S, where the
# tangential force noise (0.1 N) weighs through the tool's length; read at
# 125 Hz it made the shoulder chatter (99th percentile of the change per
# tick 18 N m here, 30 N m on the fixed base), at 10 Hz 2.2 N m.
sensor:
  period: 0.002
  compensate_tool_inertia: true
  sample_latency: false
  noise_std: [0.1, 0.1, 0.1, 0.005, 0.005, 0.005]
  axis_cutoff_frequencies: [10, 10, 125, 10, 10, 10]
  bias: [0.3, -0.4, 0.5, 0.015, -0.02, 0.01]
  drift_rate: [0.002, -0.002, 0.003, 0.0001, -0.0001, 0.00005]
  drift_std: [0.01, 0.01, 0.01, 0.0005, 0.0005, 0.0005]
# The zero taken in free air, the tool held still (nothing asked of the
# force loop) before it approaches; once, for a 45 s strip. Pressed for
# minutes on one zero, its drift tilts the pad off the normal (6.5° after
# 300 s, 17° after 780 s in place) until the wrist goes straight (at about
# 840 s) and this plain law loses the canopy: the whole-canopy job re-tares
# every 24 s (docs/reliability.md, "What the drift does in the end").
tare: {windows: [{start: 0.1, duration: 0.5}]}
base: {}
# The pad turns to the surface in the first 3 s (it starts 24° off the normal).
metrics: {force_band: 1.0, settle_time: 3.0}
