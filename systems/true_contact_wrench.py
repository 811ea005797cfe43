"""TrueContactWrench: the contact wrench on one body, from the plant's
contact results (the truth the F/T sensor only estimates).

.. pydrake_system::

    name: TrueContactWrench
    input_ports:
    - contact_results
    - body_poses
    - query_object
    output_ports:
    - wrench

``wrench`` = [f; m]: the force the environment exerts on the body through
its contacts (hydroelastic and point), and its moment about the origin of
the body frame S, both expressed in S. No noise, no filter, no inertial or
gravity terms: what the contact solver applied.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import LeafSystem

from opspace.analysis import task_space as ts


class TrueContactWrench(LeafSystem):
    """See the module docstring.

    Args:
        plant: the finalized MultibodyPlant (its ports feed the inputs).
        scene_graph: its SceneGraph (for the query object's inspector).
        body_name: the body S whose contacts are summed (default the F/T
            sensor's tool body).
    """

    def __init__(self, plant, scene_graph, body_name: str = "ft_sensor"):
        super().__init__()
        self._plant = plant
        self._scene_graph = scene_graph
        self._body = plant.GetBodyByName(body_name)
        self._body_index = int(self._body.index())
        self._body_of_geometry = {
            geometry.get_value(): int(index)
            for index in range(plant.num_bodies())
            for geometry in plant.GetCollisionGeometriesForBody(
                plant.get_body(BodyIndex(index))
            )
        }
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", plant.get_contact_results_output_port().Allocate()
        )
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", plant.get_body_poses_output_port().Allocate()
        )
        self._query = self.DeclareAbstractInputPort(
            "query_object", scene_graph.get_query_output_port().Allocate()
        )
        self.DeclareVectorOutputPort("wrench", 6, self._calc)

    def _body_of(self, context, geometry_id) -> int:
        """The index of the body a geometry is on (the plant's collision
        geometries mapped once, at construction; another one looked up in
        the scene's inspector)."""
        index = self._body_of_geometry.get(geometry_id.get_value())
        if index is None:
            inspector = self._query.Eval(context).inspector()
            frame = inspector.GetFrameId(geometry_id)
            index = int(self._plant.GetBodyFromFrameId(frame).index())
        return index

    def _calc(self, context, output):
        results = self._contacts.Eval(context)
        if not (
            results.num_hydroelastic_contacts() or results.num_point_pair_contacts()
        ):
            output.SetFromVector(np.zeros(6))  # free motion: skip the geometry
            return
        X_WS = self._poses.Eval(context)[self._body_index]
        f_W = np.zeros(3)
        m_S_W = np.zeros(3)  # moment about S's origin, in W
        p_WS = X_WS.translation()
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            body_M = self._body_of(context, surface.id_M())
            body_N = self._body_of(context, surface.id_N())
            # F_Ac_W: on body A (of geometry M) at the centroid C, in W.
            sign = 0.0
            if body_M == self._body_index:
                sign = 1.0
            elif body_N == self._body_index:
                sign = -1.0
            if sign == 0.0:
                continue
            F = info.F_Ac_W().get_coeffs()  # [m; f] (Drake's order)
            f = sign * F[3:]
            f_W += f
            m_S_W += sign * F[:3] + ts.cross(surface.centroid() - p_WS, f)
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            # contact_force(): on body B, applied at the contact point, in W.
            if info.bodyB_index() == self._body_index:
                sign = 1.0
            elif info.bodyA_index() == self._body_index:
                sign = -1.0
            else:
                continue
            f = sign * info.contact_force()
            f_W += f
            m_S_W += ts.cross(info.contact_point() - p_WS, f)
        # (a numpy product: RotationMatrix @ vector costs ~13 µs from Python)
        R_WS = X_WS.rotation().matrix()
        output.SetFromVector(np.concatenate([R_WS.T @ f_W, R_WS.T @ m_S_W]))
