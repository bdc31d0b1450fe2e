"""A mesh part's mass properties from its OBJ file: Drake reads the file
(``ReadObjToTriangleSurfaceMesh``) and integrates the enclosed volume
(``CalcSpatialInertia`` of a ``TriangleSurfaceMesh``, exact for a closed, outward-wound
mesh). Drake does not check that the mesh is closed, so this module does: every edge must
be shared by exactly two triangles that run along it in opposite directions. Imports
pydrake (with :mod:`~hand_drake.objects.drake_adapter`, the only ones of
:mod:`hand_drake.objects` that do)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
from pydrake.geometry import ReadObjToTriangleSurfaceMesh
from pydrake.multibody.tree import CalcSpatialInertia

from hand_drake.errors import InputError
from hand_drake.objects.spec import MeshProperties

# A mesh larger than this across (after its scale) is taken for a file in the wrong unit.
MAX_MESH_SIZE_M = 1.0


def _open_edges(vertices: np.ndarray, triangles: np.ndarray) -> int:
    """How many directed edges lack their opposite twin (0 for a closed, consistently
    wound mesh). Vertices at the same position count as one."""
    _, index = np.unique(vertices, axis=0, return_inverse=True)
    t = index.reshape(-1)[triangles]
    directed = Counter()
    for a, b, c in t:
        for u, v in ((a, b), (b, c), (c, a)):
            if u != v:
                directed[(int(u), int(v))] += 1
    bad = sum(count for edge, count in directed.items() if count != 1 or directed.get(edge[::-1], 0) != 1)
    return bad


def mesh_properties(path, scale: float = 1.0, *, name: str = "mesh") -> MeshProperties:
    """The :class:`~hand_drake.objects.spec.MeshProperties` of the OBJ file ``path``
    scaled by ``scale``. Raises InputError (naming ``name``) for a missing or unreadable
    file, a mesh that is not closed (watertight) or is wound inward, or one more than
    :data:`MAX_MESH_SIZE_M` across."""
    path = Path(path)
    if path.suffix.lower() != ".obj":
        raise InputError(f"{name} must be a Wavefront .obj file, got {str(path)!r}")
    if not path.is_file():
        raise InputError(f"{name} {str(path)!r} does not exist")
    try:
        surface = ReadObjToTriangleSurfaceMesh(str(path), scale)
    except RuntimeError as e:
        first = (str(e).strip().splitlines() or ["unreadable"])[0]
        raise InputError(f"{name} {str(path)!r} is not a readable OBJ mesh ({first})") from None
    vertices = np.array([surface.vertex(i) for i in range(surface.num_vertices())], dtype=float)
    triangles = np.array([[surface.element(i).vertex(j) for j in range(3)] for i in range(surface.num_triangles())],
                         dtype=int)
    if len(triangles) == 0:
        raise InputError(f"{name} {str(path)!r} has no faces")
    open_edges = _open_edges(vertices, triangles)
    if open_edges:
        raise InputError(f"{name} {str(path)!r} is not a closed (watertight) mesh: {open_edges} of its edges are not "
                         "shared by exactly two consistently wound triangles")
    size = vertices.max(axis=0) - vertices.min(axis=0)
    if np.max(size) > MAX_MESH_SIZE_M:
        raise InputError(f"{name} {str(path)!r} is {np.max(size):g} m across at scale {scale:g} (at most "
                         f"{MAX_MESH_SIZE_M:g} m); is the file in mm or cm? Give scale (e.g. 0.001 for mm)")
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    signed_volume = float(np.sum(np.einsum("ij,ij->i", a, np.cross(b, c)))) / 6.0
    if signed_volume <= 0.0:
        raise InputError(f"{name} {str(path)!r} encloses no volume with its faces wound outward (signed volume "
                         f"{signed_volume:.3g} m³): are its faces wound clockwise seen from outside?")
    # Density 1 kg/m³: the mass is the volume, the inertia per kg that of the solid.
    M_FFo_F = CalcSpatialInertia(surface, 1.0)
    volume = M_FFo_F.get_mass()
    p_FScm = np.array(M_FFo_F.get_com())
    G_Scm = M_FFo_F.Shift(p_FScm).get_unit_inertia().CopyToFullMatrix3()
    return MeshProperties(volume_m3=float(volume), unit_inertia_m2=tuple(map(tuple, G_Scm.tolist())),
                          vertices_m=tuple(map(tuple, (vertices - p_FScm).tolist())),
                          p_PF_m=tuple((-p_FScm).tolist()))
