"""Shared fixtures: plants of the project's robots."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from opspace.diagrams.robots import make_robot_plant
from opspace.models import add_package


def bare_puma(with_motors: bool = True) -> MultibodyPlant:
    """The PUMA URDF alone, welded to the world (no tool), finalized."""
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    add_package(parser)
    parser.AddModels(url="package://opspace/puma560.urdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("link0"))
    if not with_motors:
        for index in plant.GetJointActuatorIndices():
            plant.get_joint_actuator(index).set_default_rotor_inertia(0.0)
    plant.Finalize()
    return plant


def random_puma_poses(plant, count, seed):
    """``count`` poses drawn uniformly within the PUMA's joint limits."""
    rng = np.random.default_rng(seed)
    lower = plant.GetPositionLowerLimits()
    upper = plant.GetPositionUpperLimits()
    lower = np.where(np.isfinite(lower), lower, -np.pi)
    upper = np.where(np.isfinite(upper), upper, np.pi)
    return rng.uniform(lower, upper, size=(count, plant.num_positions()))


@pytest.fixture(scope="session")
def puma_bare():
    return bare_puma()


@pytest.fixture(scope="session")
def puma_bare_no_motors():
    return bare_puma(with_motors=False)


@pytest.fixture(scope="session")
def puma_tool():
    return make_robot_plant("puma560")


@pytest.fixture(scope="session")
def puma_xr4000():
    return make_robot_plant("puma560_xr4000")


def make_identifier(robot: str, seed: int = 0):
    """The chapter-4 analysis object of a robot of opspace.diagrams.robots."""
    from opspace.analysis.identification import Identifier
    from opspace.diagrams.robots import get_robot

    return Identifier(get_robot(robot), make_robot_plant(robot), seed=seed)
