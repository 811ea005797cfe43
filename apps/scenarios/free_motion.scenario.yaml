# A non-singular point-to-point motion of the stand-alone PUMA, in the manner
# of thesis Fig. 5.7: the tool moves 0.35 m and turns 40° in 3 s (quintic,
# rest to rest) under full six-axis motion control, then holds.
description: "PUMA free motion, non-singular point-to-point (Fig. 5.7)"
robot: puma560
duration: 4.0
initial: {pose: home}
trajectory: !Quintic
  start_time: 0.2
  duration: 3.0
  displacement: [-0.20, 0.25, 0.15]
  rotation_rpy_deg: [20.0, -15.0, 30.0]
