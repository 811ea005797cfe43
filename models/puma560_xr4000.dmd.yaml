# The PUMA 560 on the Nomad XR4000 base (thesis Table A.2, Fig. A.2): the
# base's joints base_x, base_y, base_theta come first (joints 1-3), then the
# arm's joint1..joint6 (joints 4-9). The arm's frame {0} sits on the axis of
# base_theta, 0.672 m (the pedestal) above the base's top plate at 0.62 m.
directives:
- add_model:
    name: xr4000
    file: package://opspace/xr4000.urdf
- add_model:
    name: puma
    file: package://opspace/puma560.urdf
- add_weld:
    parent: xr4000::chassis
    child: puma::link0
    X_PC:
      translation: [0, 0, 1.292]
- add_model:
    name: tool
    file: package://opspace/polishing_tool.urdf
- add_weld:
    parent: puma::link6
    child: tool::ft_sensor
    X_PC:
      translation: [0, 0, 0.05625]
