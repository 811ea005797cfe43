"""TrueContactWrench: the contact solver's wrench on one body."""

import numpy as np
import pytest
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    ProximityProperties,
    Sphere,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from opspace.systems.true_contact_wrench import TrueContactWrench

MASS = 2.0
SIDE = 0.1


def _box_on_plate(contact_model: str, yaw_deg: float = 30.0, p_offset=(0.02, 0.0)):
    """A 2 kg body resting on a plate welded to the world, turned about z so
    that its frame differs from the world's: a cube with hydroelastic
    contact, a sphere of the same size with point contact (Drake's box-box
    point contact reports one tilted point pair and rocks)."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(
            time_step=0.001,
            contact_model=contact_model,
            discrete_contact_approximation="sap",
        ),
        builder,
    )
    box = plant.AddRigidBody(
        "box",
        SpatialInertia(MASS, np.zeros(3), UnitInertia.SolidBox(SIDE, SIDE, SIDE)),
    )
    props = ProximityProperties()
    AddCompliantHydroelasticProperties(SIDE / 2, 1e6, props)
    AddContactMaterial(
        dissipation=5.0, friction=CoulombFriction(0.5, 0.5), properties=props
    )
    shape = Box(SIDE, SIDE, SIDE) if contact_model != "point" else Sphere(SIDE / 2)
    plant.RegisterCollisionGeometry(box, RigidTransform(), shape, "box", props)
    plate = ProximityProperties()
    AddRigidHydroelasticProperties(0.5, plate)
    AddContactMaterial(
        dissipation=5.0, friction=CoulombFriction(0.5, 0.5), properties=plate
    )
    plant.RegisterCollisionGeometry(
        plant.world_body(),
        RigidTransform([p_offset[0], p_offset[1], -0.05]),
        Box(1.0, 1.0, 0.1),
        "plate",
        plate,
    )
    plant.Finalize()
    dut = builder.AddSystem(TrueContactWrench(plant, scene_graph, body_name="box"))
    builder.Connect(
        plant.get_contact_results_output_port(), dut.GetInputPort("contact_results")
    )
    builder.Connect(plant.get_body_poses_output_port(), dut.GetInputPort("body_poses"))
    builder.Connect(
        scene_graph.get_query_output_port(), dut.GetInputPort("query_object")
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    X_WB = RigidTransform(RollPitchYaw(0, 0, np.radians(yaw_deg)), [0, 0, SIDE / 2])
    plant.SetFreeBodyPose(plant_context, box, X_WB)
    return simulator, plant, dut, box


@pytest.mark.parametrize("contact_model", ["hydroelastic", "point"])
def test_a_box_at_rest_feels_its_weight(contact_model):
    """At rest on a plate the contact wrench on the box is its weight,
    upwards, expressed in the box frame, with no moment about its centre."""
    simulator, plant, dut, box = _box_on_plate(contact_model)
    simulator.AdvanceTo(1.0)
    context = simulator.get_context()
    F = dut.GetOutputPort("wrench").Eval(dut.GetMyContextFromRoot(context))
    X_WB = plant.EvalBodyPoseInWorld(plant.GetMyContextFromRoot(context), box)
    f_W = X_WB.rotation().matrix() @ F[:3]
    g = -plant.gravity_field().gravity_vector()[2]
    np.testing.assert_allclose(f_W, [0.0, 0.0, MASS * g], atol=0.02 * MASS * g)
    # Expressed in the box frame: the turned box sees it along its own z too,
    # but its x, y components of a world-x force would differ, so check R.
    np.testing.assert_allclose(F[:3], X_WB.rotation().inverse() @ f_W)
    np.testing.assert_allclose(F[3:], 0.0, atol=0.02 * MASS * g * SIDE)


def test_out_of_contact_it_is_zero():
    simulator, plant, dut, box = _box_on_plate("hydroelastic")
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetFreeBodyPose(plant_context, box, RigidTransform([0, 0, 0.5]))
    F = dut.GetOutputPort("wrench").Eval(dut.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(F, np.zeros(6))
