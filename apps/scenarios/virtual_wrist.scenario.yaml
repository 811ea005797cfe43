# Fig. 7.11: the PUMA, a 10-joint mechanism to its controller (three virtual
# prismatic joints along the base's axes, Fig. 7.8, and a virtual revolute
# joint in the wrist, Fig. 7.7), on a vertical path (constant x and y,
# increasing z, fixed orientation) through the wrist singularity: q5 goes
# from -12.5° to +17.3° and passes 0 halfway, where the wrist loses the
# rotation about x4. The start is the tool pose of qA (0, -45, 135, 0, 0, 0)
# moved 0.1 m down (inverse kinematics). 5 % mass error in the controller's
# model, as in the handler's runs.
description: "PUMA + virtual joints on a vertical path through q5 = 0 (Fig. 7.11)"
robot: puma560
duration: 4.0
initial: {q: [0.0, -43.893, 146.3692, 0.0, -12.4763, 0.0]}
controller_model: {mass_scale: 1.05}
trajectory: !Quintic {start_time: 0.5, duration: 3.0, displacement: [0.0, 0.0, 0.2]}
virtual_joints:
  gain: 1600.0    # k of (7.19) [1/s²]
  damping: 80.0   # [1/s], critical with k
  joints:
  - {name: d_x, type: prismatic, frame: world, axis: [1, 0, 0], inertia: 10000.0}
  - {name: d_y, type: prismatic, frame: world, axis: [0, 1, 0], inertia: 10000.0}
  - {name: d_z, type: prismatic, frame: world, axis: [0, 0, 1], inertia: 10000.0}
  # about x4 through the wrist centre (the origin of {4}, {5}, {6}): the
  # direction the wrist loses at s5 = 0 (see analysis/virtual_joints.py)
  - {name: q_w, type: revolute, frame: link4, axis: [1, 0, 0], inertia: 100.0}
