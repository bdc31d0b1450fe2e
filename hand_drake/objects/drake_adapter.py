"""Adding an object to a MultibodyPlant: its inertia from its parts, its collision and
visual geometry (a non-convex prism as the convex prisms of its triangulation, a mesh as
its convex hull) and its contact material. With :mod:`~hand_drake.objects.mesh` the only
modules of :mod:`hand_drake.objects` that import pydrake."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common import MemoryFile
from pydrake.geometry import (
    AddContactMaterial, Box, Convex, Cylinder, Ellipsoid, InMemoryMesh, Mesh, ProximityProperties, Sphere)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import CoulombFriction
from pydrake.multibody.tree import RotationalInertia, SpatialInertia, UnitInertia

from hand_drake.errors import InputError
from hand_drake.objects.geometry import convex_pieces, polygon_area, polygon_second_moments, prism_obj_text
from hand_drake.objects.spec import ObjectSpec, Part


@dataclass(frozen=True)
class ContactMaterial:
    """Compliant point-contact parameters (SAP) of the objects' surfaces."""

    # Choice: stiff enough that a 0.5 kg object sinks < 0.5 mm into one contact.
    point_stiffness_N_per_m: float = 2.0e4
    hunt_crossley_dissipation_s_per_m: float = 20.0


def prism_unit_inertia(part: Part):
    """Unit inertia (per kg) of a prism part about its centroid, from the polygon's area
    moments: Ixx = ∫y² + h²/12, Iyy = ∫x² + h²/12, Izz = ∫(x² + y²), per unit area."""
    v = np.array(part.vertices_m, dtype=float)
    area = polygon_area(v)
    jx, jy, jxy = polygon_second_moments(v)
    h2 = part.size_m[0] ** 2 / 12.0
    return UnitInertia(jx / area + h2, jy / area + h2, (jx + jy) / area, -jxy / area, 0.0, 0.0)


def add_object(plant, spec: ObjectSpec, *, material: ContactMaterial = ContactMaterial(),
               model_instance_name: str = "object"):
    """Adds ``spec`` as a free body ``object`` in its own model instance. Returns the body.

    Geometry names are ``object_part_<i>`` (collision and visual).
    """
    instance = plant.AddModelInstance(model_instance_name)
    com = spec.center_of_mass_in_parts_frame()
    nominal = spec.nominal_mass_kg
    scale = spec.mass_kg / nominal
    I_Ocm = np.zeros((3, 3))
    shapes = []  # (X_OG, collision shape, visual shape)
    for part in spec.parts:
        m = part.volume_m3() * part.density_kg_per_m3 * scale
        X_OP = RigidTransform(RollPitchYaw(part.rpy_rad), np.array(part.xyz_m) - com)
        s = part.size_m
        if part.kind == "box":
            unit, placed = UnitInertia.SolidBox(*s), [(X_OP, Box(*s))]
        elif part.kind == "cylinder":
            unit, placed = UnitInertia.SolidCylinder(s[0], s[1], [0, 0, 1]), [(X_OP, Cylinder(s[0], s[1]))]
        elif part.kind == "sphere":
            unit, placed = UnitInertia.SolidSphere(s[0]), [(X_OP, Sphere(s[0]))]
        elif part.kind == "ellipsoid":
            unit, placed = UnitInertia.SolidEllipsoid(*s), [(X_OP, Ellipsoid(*s))]
        elif part.kind == "prism":
            unit = prism_unit_inertia(part)
            placed = [(X_OP, Convex(InMemoryMesh(mesh_file=MemoryFile(prism_obj_text(piece, s[0]), ".obj",
                                                                      f"{spec.name}_{k}"))))
                      for k, piece in enumerate(convex_pieces(part))]
        elif part.kind == "mesh":
            G = np.array(part.mesh.unit_inertia_m2)
            unit = UnitInertia(G[0, 0], G[1, 1], G[2, 2], G[0, 1], G[0, 2], G[1, 2])
            # The file's frame F sits at p_PF in P. Point contact needs a convex shape: the
            # mesh collides as its hull and is drawn as itself.
            X_OF = X_OP @ RigidTransform(np.array(part.mesh.p_PF_m))
            placed = [(X_OF, Convex(part.path, part.scale), Mesh(part.path, part.scale))]
        else:
            raise InputError(f"unknown part kind {part.kind!r}")
        G_P = unit.ReExpress(X_OP.rotation()).CopyToFullMatrix3()
        p = X_OP.translation()
        I_Ocm += m * (G_P + (p @ p) * np.eye(3) - np.outer(p, p))
        shapes += [(X_OG, shape[0], shape[-1]) for X_OG, *shape in placed]
    inertia = SpatialInertia.MakeFromCentralInertia(
        spec.mass_kg, np.zeros(3),
        RotationalInertia(I_Ocm[0, 0], I_Ocm[1, 1], I_Ocm[2, 2], I_Ocm[0, 1], I_Ocm[0, 2], I_Ocm[1, 2]))
    body = plant.AddRigidBody("object", instance, inertia)
    friction = CoulombFriction(spec.friction, spec.friction)
    for i, (X_OG, collision, visual) in enumerate(shapes):
        props = ProximityProperties()
        AddContactMaterial(
            dissipation=material.hunt_crossley_dissipation_s_per_m,
            point_stiffness=material.point_stiffness_N_per_m, friction=friction, properties=props)
        plant.RegisterCollisionGeometry(body, X_OG, collision, f"object_part_{i}", props)
        plant.RegisterVisualGeometry(body, X_OG, visual, f"object_part_{i}", np.array(spec.color_rgba))
    return body

