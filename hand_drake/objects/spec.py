"""The data model of a graspable object: its parts, the stand it may rest on, and the
object itself (:class:`ObjectSpec`), with the mass and extents that follow from them.

Each object has a body frame O at its centre of mass; "resting" means O's z axis is up
and the object's lowest point is ``rest_height_m`` below O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hand_drake.errors import InputError
from hand_drake.objects.geometry import (
    part_axis_extents, part_highest_z, part_horizontal_radius, part_lowest_z, polygon_area)
from hand_drake.units import CM


PART_KINDS = ("box", "cylinder", "sphere", "ellipsoid", "prism", "mesh")


@dataclass(frozen=True)
class MeshProperties:
    """What a closed triangle mesh (an OBJ file, scaled) contributes to an object, in the
    part's frame P, which sits at the mesh's centroid with the file's axes: its volume
    (m³), its unit inertia about the centroid (m², per kg: a 3 × 3 nested tuple), its
    vertices (m, in P) and where the file's origin lies in P (m). Computed from the file
    by :func:`hand_drake.objects.mesh.mesh_properties`."""

    volume_m3: float
    unit_inertia_m2: tuple
    vertices_m: tuple
    p_PF_m: tuple


@dataclass(frozen=True)
class Part:
    """One piece of an object: ``kind`` ∈ box, cylinder, sphere, ellipsoid, prism, mesh,
    with its ``size_m`` (box: full x, y, z; cylinder: radius, length along z; sphere:
    radius; ellipsoid: semi-axes a, b, c; prism: height along z; mesh: none) and its pose
    in O (``xyz_m``, ``rpy_rad``) before the composite COM is moved to O. A prism is the
    polygon ``vertices_m`` (counter-clockwise, in the part's x-y plane, centroid at the
    origin) extruded symmetrically along z; a non-convex one collides as the convex prisms
    of its triangulation. A mesh is the closed OBJ file ``path`` scaled by ``scale``, with
    its frame at the mesh's centroid (``mesh``: its volume, inertia and vertices); it
    collides as its convex hull."""

    kind: str
    size_m: tuple
    density_kg_per_m3: float
    xyz_m: tuple = (0.0, 0.0, 0.0)
    rpy_rad: tuple = (0.0, 0.0, 0.0)
    vertices_m: tuple = ()
    path: str = ""
    scale: float = 1.0
    mesh: MeshProperties | None = None

    def volume_m3(self) -> float:
        s = self.size_m
        if self.kind == "box":
            return s[0] * s[1] * s[2]
        if self.kind == "cylinder":
            return math.pi * s[0] ** 2 * s[1]
        if self.kind == "sphere":
            return 4.0 / 3.0 * math.pi * s[0] ** 3
        if self.kind == "ellipsoid":
            return 4.0 / 3.0 * math.pi * s[0] * s[1] * s[2]
        if self.kind == "prism":
            return polygon_area(np.array(self.vertices_m)) * s[0]
        if self.kind == "mesh":
            return self.mesh.volume_m3
        raise InputError(f"part kind must be one of {', '.join(PART_KINDS)}, got {self.kind!r}")


@dataclass(frozen=True)
class Stand:
    """What a small object rests on instead of the table: thin steel posts (radius
    ``post_radius_m``) ``height_m`` tall, ``"post"`` one under the object's centre,
    ``"tripod"`` three on a circle of ``tripod_radius_m`` at ``tripod_angles_deg`` (in W,
    from +x) round it. A stand lifts the object clear of the table, which the fingers of
    a top approach would otherwise hit (open, they reach 9 cm below the palm; a fingertip
    sweeps down to 11.7 cm); a tripod also leaves the space under the object's centre to
    fingertips that wrap under it."""

    kind: str
    height_m: float = 12.0 * CM
    post_radius_m: float = 0.4 * CM
    tripod_radius_m: float = 0.0
    tripod_angles_deg: tuple = (0.0, 110.0, -110.0)

    def post_offsets_m(self) -> list:
        """(dx, dy) of each post from the object's centre, m in W."""
        if self.kind == "post":
            return [(0.0, 0.0)]
        r = self.tripod_radius_m
        return [(r * math.cos(math.radians(a)), r * math.sin(math.radians(a))) for a in self.tripod_angles_deg]


@dataclass(frozen=True)
class ObjectSpec:
    """A graspable object.

    ``friction`` is the Coulomb coefficient (static = dynamic) of its surface;
    ``crush_force_limit_N`` (if set) is the contact force that breaks it;
    ``default_mode`` the grasp mode (Fig. 7) it suits.
    """

    name: str
    parts: tuple
    friction: float
    default_mode: str
    description: str
    crush_force_limit_N: float | None = None
    mass_override_kg: float | None = None
    color_rgba: tuple = (0.85, 0.85, 0.8, 1.0)
    # Height above its support at which a side (cylindrical) approach meets it, m; None:
    # the centre of mass.
    grasp_height_m: float | None = None
    # Small objects met from above rest on a stand (:class:`Stand`); None: on the table.
    stand: Stand | None = None
    # τ_break this object is grasped with by default (N·m); None: the station's rule
    # (``hand_drake.station.builder._default_break_torque``).
    break_torque_Nm: float | None = None

    @property
    def on_stand(self) -> bool:
        return self.stand is not None

    @property
    def nominal_mass_kg(self) -> float:
        return sum(p.volume_m3() * p.density_kg_per_m3 for p in self.parts)

    @property
    def mass_kg(self) -> float:
        return self.nominal_mass_kg if self.mass_override_kg is None else self.mass_override_kg

    def center_of_mass_in_parts_frame(self) -> np.ndarray:
        masses = np.array([p.volume_m3() * p.density_kg_per_m3 for p in self.parts])
        centres = np.array([p.xyz_m for p in self.parts], dtype=float)
        return masses @ centres / masses.sum()

    @property
    def rest_height_m(self) -> float:
        """Distance from the object's lowest point to O when resting (O's z up)."""
        com_z = self.center_of_mass_in_parts_frame()[2]
        return com_z - min(part_lowest_z(p) for p in self.parts)

    @property
    def height_m(self) -> float:
        return max(part_highest_z(p) for p in self.parts) - min(part_lowest_z(p) for p in self.parts)

    @property
    def side_grasp_height_m(self) -> float:
        return self.rest_height_m if self.grasp_height_m is None else self.grasp_height_m

    @property
    def bounding_radius_m(self) -> float:
        """Largest horizontal distance of the object's surface from O (resting), m."""
        com = self.center_of_mass_in_parts_frame()
        return max(part_horizontal_radius(p, com) for p in self.parts)

    @property
    def bounding_box_m(self) -> tuple:
        """Full x, y, z sizes of the object's axis-aligned bounding box, resting, m."""
        lows, highs = zip(*(part_axis_extents(p) for p in self.parts))
        low = np.min([np.array(p.xyz_m) + lo for p, lo in zip(self.parts, lows)], axis=0)
        high = np.max([np.array(p.xyz_m) + hi for p, hi in zip(self.parts, highs)], axis=0)
        return tuple(float(x) for x in high - low)
