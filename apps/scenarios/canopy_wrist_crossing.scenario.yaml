# Fig. 8.8: the canopy polished while the arm crosses its straight-wrist
# configuration. canopy_strip (the same canopy, task, sweep, gains and
# base), started with the wrist less bent (q5 = 25 deg, q3 = 159 deg: the
# same tool orientation), so that the sweep takes the wrist straight four
# times (near 8, 10, 18 and 19 s; det J of the arm alone changes sign).
#
# The 9-joint task keeps its rank there (sigma_min of J about 0.3: the base
# supplies what the arm loses, §8.4), but the arm's wrist does not: the
# rotation about x4 can only come from the heavy joints and the base, and
# the plain law, which asks it of them through the model's Λ, saturates and
# loses the canopy (docs/canopy.md). The singularity handler removes the
# degenerate component, as ch. 8 does with the arm-base system's remaining
# singularity, inside |s8| < 0.08 (q5 within 4.6 deg), blended out to 0.16,
# with two things a redundant robot needs: no force integral along the
# dropped row (it wound up and kicked the exit) and the posture projected
# with the full task's null space (posture_null_space: full; the reduced
# one let the posture turn the tool about the dropped axis).
description: "Fig. 8.8: polishing the canopy across the arm's straight wrist (singularity handler on the 9-joint robot)"
robot: puma560_xr4000
duration: 45.0
initial: {q: [0, 0, 90, 0, -25, 159, 0, 25, 0]}
# 500 Hz with the sensor's two options, as canopy_strip (see there).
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
# The arm's wrist factor s8 = sin q5 (the 9-joint numbering of ch. 8; `opspace
# identify puma560_xr4000`), its lost row ωx of {4} (the PUMA's link4).
singularity_handler:
  singularities:
    - {name: arm_wrist, factor: s8, threshold: 0.08, type: 1, frame: link4, lost_row: wx}
  null_space_potentials: false
  blend: 1.0
  posture_null_space: full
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
