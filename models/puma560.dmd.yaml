# The PUMA 560 welded to the world (world = the arm's base frame {0}, at the
# shoulder's height) with the polishing tool on its flange.
# Load with Parser(plant).AddModels(url) once the package map knows `opspace`
# (opspace.models.add_package(parser) does that).
directives:
- add_model:
    name: puma
    file: package://opspace/puma560.urdf
- add_weld:
    parent: world
    child: puma::link0
- add_model:
    name: tool
    file: package://opspace/polishing_tool.urdf
- add_weld:
    parent: puma::link6
    child: tool::ft_sensor
    X_PC:
      translation: [0, 0, 0.05625]
