# The main job (thesis §8.5.3, Figs. 8.7-8.8): the PUMA on the XR4000 polishes
# the whole of an aircraft canopy it has never seen, keeping 10 N on it. The
# canopy is the upper half of a 2.4 m x 0.9 m x 0.35 m ellipsoid, rigid; the
# pad is compliant. The controller knows nothing of its shape: motion control
# on the tool's x, y and rotation about z, 10 N along the tool's z, zero moment
# about x and y, so that the pad turns to the surface by itself.
#
# The job (coverage:, analysis/coverage_job.py) knows the canopy's outline
# seen from above (a jig drawing) and nothing else: rows along the canopy over
# both sides, spaced so that the pad's swaths overlap on slopes up to 60°; the
# base drives a line outside the outline on each side (its x following the
# pad's) and, between the sides, round the canopy's nearer end, turning 180°
# about the pad, which stays on the surface meanwhile: the path never jumps,
# so the pad need not lift off to go on (it lifts off to re-tare the sensor,
# below). The base is steered through the null-space
# posture (its three joints weighted, the arm's free: the task and the base
# fix the arm).
#
# The tool starts over the canopy's near side (21° slope across, 15° along),
# 25 mm above it, 24° off the normal; the sensor is tared, the pad lands
# (about 2.1 s) and the moment control turns it to the surface in the 3 s
# after; from 3 s the pad goes to the first row (the near rim) while the base
# drives to its line.
description: "PUMA on the XR4000 polishing a whole unknown canopy at 10 N (the main job, Fig. 8.7)"
robot: puma560_xr4000
duration: 750.0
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
# Logged every 10 ms (the logs, log.npz and the plots); the figures are
# still every 2 ms tick's (streamed as the run goes, diagrams/run_stream.py):
# a contact lost for one tick, or the normal force's peak, is seen by the
# metrics. Logged every tick, the run took 897 MB at 300 s, against 661 MB
# (docs/canopy.md).
log_period: 0.01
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
# force loop) before it approaches.
tare: {windows: [{start: 0.1, duration: 0.5}]}
base: {}
# The pad turns to the surface in the first 3 s (it starts 24° off the normal).
metrics: {force_band: 1.0, settle_time: 3.0}
# The whole-canopy job: rows spaced for 60° slopes with 10 % overlap there
# (the pad's swath seen from above is 2 r cos 60° wide), over the outline
# shrunk by 6 cm (the rim's first row is at 47° here; on the steeper second
# shape, 52° at 6 cm, it puts the wrist straight: joints 4 and 6 spin
# against each other along it, joint 4 into its limit; there 8-10 cm, which
# covers less of the 45-60° band: docs/canopy.md), the pad at 10 cm/s. The
# base: its chassis may pass under the canopy's overhang (under_rim: its
# lines keep the chassis 6 cm off the jig and the arm's pedestal 6 cm
# outside the outline), at least 0.95 m (in y) from the rim's rows, 0.75 m
# from the ridge's (ridge_reach: at 0.95 m the arm reached the ridge with
# joint 5 at its 100° limit), at 10 cm/s round the end, the pad held for the
# turn 25 cm in from the ridge row's end (turn_inset: on the end cap the
# base going round pointed the forearm along the normal and the wrist
# flipped). Every 24 s the pad lifts off and the sensor is tared in free
# air again, within a row where the interval runs out (retare_within_rows)
# and on either side of the turn: lifted with 1 N for 0.1 s (11-14 mm) and
# landed at 1 N in 3 s, 8.6 s each. The assumed drift (0.003 N/s on fz,
# above, and the tangential drift through the tool's length on the
# moments) tilted the tool 0.5° to 2.4° between re-tares 80 s apart, 3.6°
# at 60 s (the force rang on the ridge's rows late in such an interval);
# at row ends only (zeros up to 33 s old) the second shape reached 3.01°;
# every 24 s within rows: 2.28° here, 1.98° there (2026-12-17;
# docs/canopy.md).
coverage: {start_time: 3.0, overlap: 0.1, steepest_slope_deg: 60.0, margin: 0.06, speed: 0.1, preferred_reach: 0.95, ridge_reach: 0.75, turn_speed: 0.1, retare_interval: 24.0, retare_within_rows: true, lift_force: 1.0, lift_time: 0.1, land_time: 3.0, under_rim: true, turn_inset: 0.25}
