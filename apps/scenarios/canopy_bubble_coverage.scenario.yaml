# The whole-canopy job (canopy_polishing) unchanged on the third canopy
# shape: an asymmetric bubble canopy given as a closed triangle mesh
# (models/canopy_bubble.obj, 2.2 m x 0.84 m x 0.38 m, its apex forward of the
# middle, a long slope to the rear and a steep windscreen; made by
# models/make_canopy_mesh.py), rigid hydroelastic. The planner reads its
# outline from the mesh's height map; the controller, the sensor, the tare
# and the job's settings are the main job's. The tool starts over the
# bubble's near side as in canopy_bubble_mesh (its one strip).
description: "The whole-canopy job on the bubble canopy given as a triangle mesh (OBJ)"
robot: puma560_xr4000
duration: 520.0
# Logged every 10 ms, the figures every tick's (as canopy_polishing).
log_period: 0.01
# The tool spun 180° about its own axis (joint 6 at -180°, mid-range of its
# -446°..86°): on the steep rows the wrist is nearly straight and joints 4
# and 6 turn against each other by up to 130° along a row; from 0° joint 6
# ran into its 86° limit (the force then spiked to 31 N, the torques
# saturated). The pad is round: its own turn does not matter.
initial: {q: [0, 0, 90, 0, -25, 139, 0, 45, -180]}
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
  # the base steered along the job's path (the coverage section) and the
  # arm held, lightly, near its start: with the arm free its wrist went
  # straight and its elbow folded in on the near rim's rows (joint speeds of
  # 30-40 rad/s); held as firmly as the base (weight 1), it fought the base
  # round the turn (the shoulder's torque swinging 47-121 N m, the force
  # 7.8-13.4 N)
  posture_kp: 10.0
  posture_kd: 5.0
  posture_weights: [1, 1, 1, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
controller_model:
  diagonal_inertia_joints: [base_x, base_y, base_theta]
# The motion is the coverage job's (below).
trajectory: !Hold {}
# Held still while the sensor is tared (0-0.6 s), then a soft landing: 1 N
# while the pad approaches (at up to 1.5 cm/s: the force law's kp F_d /
# kv; at 2 N, 3 cm/s, the impact kicked the shoulder by 16 N m in a tick),
# then a ramp to 10 N over 2.5-3.5 s, once it has landed (at about 2.1 s; the
# second shape at 1.8 s).
force: !Steps {steps: [{time: 0.0, wrench: [0, 0, 0, 0, 0, 0]}, {time: 0.6, wrench: [0, 0, 1, 0, 0, 0]}, {time: 2.5, wrench: [0, 0, 10, 0, 0, 0]}], ramp_time: 1.0}
environment:
  canopy: {mesh: canopy_bubble.obj, tool_over: [-0.65, -0.15], gap_below_tool: 0.025}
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
# force loop) before it approaches.
tare: {windows: [{start: 0.1, duration: 0.5}]}
base: {}
# The pad turns to the surface in the first 3 s (it starts 24° off the normal).
metrics: {force_band: 1.0, settle_time: 3.0}
# The whole-canopy job: rows spaced for 60° slopes with 10 % overlap there
# (the pad's swath seen from above is 2 r cos 60° wide), over the outline
# shrunk by 6 cm, the pad at 10 cm/s; the base 6 cm clear of the outline, at
# least 0.95 m (in y) from the rim's rows (the start's reach is 0.87 m) and
# 0.8 m from the ridge's (ridge_reach: at 0.95 m joint 5 reached 87-98° of
# its 100° on the ridge's rows and the tool tilted 4-9°; at 0.85 m the step
# to the turn's point, across the crest by the windscreen, unfolded the
# elbow to its reach and joint 5 to its limit: the pad hammered the canopy
# for 4 s, up to 1.4 kN; at 0.75 m the turn about the pad cuts the jig's
# corner: planned -12 mm, at 0.8 m 28 mm clear), at 10 cm/s round the end,
# the pad held for the turn 10 cm in from the ridge row's end (turn_inset:
# on the end cap the forearm lines up with the normal; further in, the
# turn's circle comes nearer the jig's corner). Every 24 s, within a row
# where the interval runs out and on either side of the turn, the pad lifts
# off and the sensor is tared in free air again: the assumed drift (0.003
# N/s on fz, above; the tangential drift on the moments through the tool's
# length) put the true force 1.4 N off by the job's end without (63.5 % in
# 10 ± 1 N), and, every 100 s, 94.1 % (2026-12-17; docs/canopy.md).
coverage: {start_time: 3.0, overlap: 0.1, steepest_slope_deg: 60.0, margin: 0.06, speed: 0.1, preferred_reach: 0.95, turn_speed: 0.1, retare_interval: 24.0, retare_within_rows: true, lift_force: 1.0, lift_time: 0.1, land_time: 3.0, ridge_reach: 0.8, turn_inset: 0.1}
