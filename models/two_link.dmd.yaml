# The planar two-link arm (two_link.urdf) welded to the world, with the
# polishing tool on its tip, the tool's axis along link 2 (rotation of +90°
# about y takes the tool's z to the link's x).
directives:
- add_model:
    name: two_link
    file: package://opspace/two_link.urdf
- add_model:
    name: tool
    file: package://opspace/polishing_tool.urdf
- add_weld:
    parent: two_link::tip
    child: tool::ft_sensor
    X_PC:
      rotation: !Rpy {deg: [0, 90, 0]}
