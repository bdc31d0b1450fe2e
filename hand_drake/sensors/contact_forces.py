"""The contact forces a set of sensed geometries receives, read from ContactResults.

MultibodyPlant's contact results output port reports the contact solved in the previous
plant step (it is empty before the first step). Two contact models are read:

* point contact: one ``PointPairContactInfo`` per touching geometry pair, with the
  contact point C and the force on body B at C (``contact_force() = f_Bc_W``); geometry
  ``id_B`` of the pair belongs to body B, so a sensed ``id_A`` receives ``-f_Bc_W``;
* hydroelastic contact: one ``HydroelasticContactInfo`` per pair, with its contact
  surface between geometries M and N, whose face normals point out of N into M, and the
  spatial force ``F_Ac_W`` on body A (the body of M) at the surface centroid C.

Functions here return forces applied ON the sensed geometries BY everything else.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

_EMPTY = np.zeros((0, 3))


def _cross_rows(a, b) -> np.ndarray:
    """Row-wise a × b of (n, 3) arrays (numpy.cross costs ~20 µs a call; this ~3 µs)."""
    return np.column_stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]])


def geometry_id_values(geometry_ids) -> frozenset:
    """The integer values of GeometryIds (what :class:`ContactDigest` compares)."""
    return frozenset(g.get_value() for g in geometry_ids)


class _Surface(NamedTuple):
    """One hydroelastic contact surface between geometries M and N (face normals out of N
    into M), with the spatial force F_Ac_W on body A (the body of M) at its centroid C."""

    id_M: int
    id_N: int
    face_centroids_W: np.ndarray  # (faces, 3), m
    face_forces_W: np.ndarray  # (faces, 3), N: pressure × area along the face normal, on M
    centroid_W: np.ndarray  # (3,), m
    force_W: np.ndarray  # F_Ac_W's translational part, N
    moment_W: np.ndarray  # F_Ac_W's rotational part, N·m


def _face_pressures_Pa(surface) -> np.ndarray:
    """Pressure at each face's centroid, which for the linear pressure field times the face
    area is the exact face integral. (Drake's hydroelastic surfaces carry the field's
    gradients, so polygon faces can be evaluated inside too.)"""
    field = surface.tri_e_MN() if surface.is_triangle() else surface.poly_e_MN()
    return np.array([field.EvaluateCartesian(f, surface.centroid(f)) for f in range(surface.num_faces())])


def _surface(info) -> _Surface:
    surface = info.contact_surface()
    faces = surface.num_faces()
    if faces:
        pressures = _face_pressures_Pa(surface)
        centroids = np.array([surface.centroid(f) for f in range(faces)])
        forces = np.array([pressures[f] * surface.area(f) * surface.face_normal(f) for f in range(faces)])
    else:
        centroids = forces = _EMPTY
    F_Ac_W = info.F_Ac_W()
    return _Surface(surface.id_M().get_value(), surface.id_N().get_value(), centroids, forces,
                    np.asarray(surface.centroid()), F_Ac_W.translational(), F_Ac_W.rotational())


class ContactDigest:
    """The contacts of one ContactResults read into plain arrays once, for every sensor
    that samples them (each sensor only selects its rows): the station's 13 hand sensors
    used to read all the plant's point pairs each, 12 of them at a time in a grasp.

    ``geometry_ids`` below are integer GeometryId values (:func:`geometry_id_values`).
    A sign of +1 takes the force on B's side of a pair (N's side of a surface), −1 A's
    side (M's); a pair with both sides sensed cancels (internal force)."""

    def __init__(self, contact_results=None):
        pair_ids, points, forces = [], [], []
        surfaces = []
        if contact_results is not None:
            for i in range(contact_results.num_point_pair_contacts()):
                info = contact_results.point_pair_contact_info(i)
                pair = info.point_pair()
                pair_ids.append((pair.id_A.get_value(), pair.id_B.get_value()))
                points.append(info.contact_point())
                forces.append(info.contact_force())  # f_Bc_W, on body B at C
            surfaces = [_surface(contact_results.hydroelastic_contact_info(i))
                        for i in range(contact_results.num_hydroelastic_contacts())]
        self._pair_ids = pair_ids
        self._p_WC = np.array(points) if points else _EMPTY
        self._f_Bc_W = np.array(forces) if forces else _EMPTY
        self._surfaces = surfaces

    def _pairs(self, geometry_ids) -> tuple[np.ndarray, np.ndarray]:
        """Contact points p_WC and the forces on the sensed side of the point pairs."""
        signs = [(b in geometry_ids) - (a in geometry_ids) for a, b in self._pair_ids]
        rows = [i for i, sign in enumerate(signs) if sign]
        if not rows:
            return _EMPTY, _EMPTY
        return self._p_WC[rows], np.array([signs[i] for i in rows], dtype=float)[:, None] * self._f_Bc_W[rows]

    def point_forces(self, geometry_ids) -> tuple[np.ndarray, np.ndarray]:
        """Contact points and the forces the sensed geometries receive there.

        Returns ``(p_WC, f_C_W)``, arrays of shape (n, 3) in m and N, expressed in W. A
        point contact gives its whole force (normal and friction); a hydroelastic contact
        surface gives one normal pressure force per face (pressure × area along the face
        normal), the part a pressure-sensing skin responds to.
        """
        points, forces = self._pairs(geometry_ids)
        point_parts, force_parts = [points], [forces]
        for s in self._surfaces:
            # The normal points out of N into M: N pushes M along +n, M pushes N along -n.
            sign = (s.id_M in geometry_ids) - (s.id_N in geometry_ids)
            if sign and len(s.face_centroids_W):
                point_parts.append(s.face_centroids_W)
                force_parts.append(float(sign) * s.face_forces_W)
        if len(point_parts) == 1:
            return points, forces
        return np.concatenate(point_parts), np.concatenate(force_parts)

    def wrench(self, geometry_ids, p_WSo) -> tuple[np.ndarray, np.ndarray]:
        """Total contact wrench on the sensed geometries about point So (m, in W).

        Returns ``(m_So_W, f_W)``: moment about So (N·m) and force (N), expressed in W.
        Point contacts contribute ``p_SoC × f``; a hydroelastic contact its whole spatial
        force ``F_Ac_W`` (pressure and friction) shifted from the surface centroid C to So.
        """
        p_WSo = np.asarray(p_WSo, dtype=float)
        points, forces = self._pairs(geometry_ids)
        point_parts, force_parts = [points], [forces]
        torque = np.zeros(3)
        for s in self._surfaces:
            # F_Ac_W acts on A, the body of M.
            sign = (s.id_M in geometry_ids) - (s.id_N in geometry_ids)
            if sign:
                point_parts.append(s.centroid_W[None, :])
                force_parts.append(sign * s.force_W[None, :])
                torque += sign * s.moment_W
        if sum(len(part) for part in point_parts) == 0:
            return torque, np.zeros(3)
        p_SoC_W = np.concatenate(point_parts) - p_WSo
        f_W = np.concatenate(force_parts)
        return torque + _cross_rows(p_SoC_W, f_W).sum(axis=0), f_W.sum(axis=0)


def sensed_point_forces(contact_results, geometry_ids) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`ContactDigest.point_forces` of ``contact_results`` for the GeometryIds
    ``geometry_ids``."""
    return ContactDigest(contact_results).point_forces(geometry_id_values(geometry_ids))


def sensed_wrench(contact_results, geometry_ids, p_WSo) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`ContactDigest.wrench` of ``contact_results`` for the GeometryIds
    ``geometry_ids`` about So at ``p_WSo`` (m, in W)."""
    return ContactDigest(contact_results).wrench(geometry_id_values(geometry_ids), p_WSo)


class ContactDigester(LeafSystem):
    """The plant's contact results as a :class:`ContactDigest`, for the sensors that
    sample them: input ``contact_results`` (abstract ContactResults), output
    ``contact_digest`` (abstract ContactDigest), computed when the results change (Drake
    caches it), so every sensor sampling at one instant shares one read."""

    def __init__(self):
        super().__init__()
        self._results = self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareAbstractOutputPort("contact_digest", lambda: AbstractValue.Make(ContactDigest()), self._calc)

    def _calc(self, context, output):
        output.set_value(ContactDigest(self._results.Eval(context)))


def add_contact_digester(builder, plant):
    """Adds a :class:`ContactDigester` fed by ``plant``'s contact results to ``builder``;
    returns its ``contact_digest`` output port (for the sensors that share it)."""
    digester = builder.AddSystem(ContactDigester())
    builder.Connect(plant.get_contact_results_output_port(), digester.get_input_port())
    return digester.get_output_port()
