"""Geometry of an object's parts (extents about the centre of mass, bounding boxes) and of
the polygons that prism parts extrude: area and area moments, convexity, simplicity,
triangulation, and the Wavefront OBJ text of a convex prism."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from hand_drake.errors import InputError


def part_z_extent(p) -> float:
    """Half the vertical extent of part ``p`` (a :class:`~hand_drake.objects.spec.Part`)
    about its own origin, m."""
    s = p.size_m
    if p.kind == "box":
        half = np.array(s) / 2.0
        R = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()
        return float(np.abs(R[2]) @ half)
    if p.kind == "cylinder":
        axis = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()[:, 2]
        return abs(axis[2]) * s[1] / 2.0 + math.sqrt(max(0.0, 1.0 - axis[2] ** 2)) * s[0]
    if p.kind == "sphere":
        return s[0]
    if p.kind == "prism":
        if any(abs(a) > 1e-12 for a in p.rpy_rad):
            raise InputError("prism parts must stand upright (rpy_rad = 0)")
        return s[0] / 2.0
    if p.kind == "ellipsoid":
        R = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()
        return float(math.sqrt(sum((R[2, i] * s[i]) ** 2 for i in range(3))))
    if p.kind == "mesh":
        return float(np.max(np.abs(_mesh_points(p)[:, 2])))
    raise InputError(f"unknown part kind {p.kind!r}")


def _mesh_points(p) -> np.ndarray:
    """A mesh part's vertices about its own origin, in O's axes (n × 3), m."""
    R = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()
    return np.array(p.mesh.vertices_m, dtype=float) @ R.T


def part_axis_extents(p):
    """(low, high): the corners of part ``p``'s axis-aligned bounding box about its own
    origin, in O's axes, m."""
    R = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()
    s = p.size_m
    if p.kind == "box":
        half = np.abs(R) @ (np.array(s) / 2.0)
        return -half, half
    if p.kind == "cylinder":
        axis = R[:, 2]
        half = np.abs(axis) * s[1] / 2.0 + s[0] * np.sqrt(np.clip(1.0 - axis ** 2, 0.0, None))
        return -half, half
    if p.kind == "sphere":
        return -np.full(3, s[0]), np.full(3, s[0])
    if p.kind == "ellipsoid":
        half = np.sqrt((R ** 2) @ np.array(s, dtype=float) ** 2)
        return -half, half
    if p.kind == "prism":
        v = np.array(p.vertices_m, dtype=float)
        low = np.array([v[:, 0].min(), v[:, 1].min(), -s[0] / 2.0])
        high = np.array([v[:, 0].max(), v[:, 1].max(), s[0] / 2.0])
        return low, high
    if p.kind == "mesh":
        points = _mesh_points(p)
        return points.min(axis=0), points.max(axis=0)
    raise InputError(f"unknown part kind {p.kind!r}")


def part_horizontal_radius(p, com: np.ndarray) -> float:
    """Largest horizontal distance of part ``p``'s surface from ``com`` (x-y only)."""
    R = Rotation.from_euler("xyz", p.rpy_rad).as_matrix()
    s = p.size_m
    if p.kind == "box":
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * np.array(s) / 2
        points = corners @ R.T
    elif p.kind == "cylinder":
        t = np.linspace(0.0, 2 * math.pi, 72, endpoint=False)
        ring = np.stack([s[0] * np.cos(t), s[0] * np.sin(t), np.zeros_like(t)], axis=1)
        points = np.concatenate([ring + [0, 0, h] for h in (-s[1] / 2, s[1] / 2)]) @ R.T
    elif p.kind == "sphere":
        return float(np.linalg.norm(np.array(p.xyz_m[:2]) - com[:2]) + s[0])
    elif p.kind == "ellipsoid":
        return float(np.linalg.norm(np.array(p.xyz_m[:2]) - com[:2]) + max(s))
    elif p.kind == "prism":
        points = np.array([[x, y, 0.0] for x, y in p.vertices_m])
    elif p.kind == "mesh":
        points = _mesh_points(p)
    else:
        raise InputError(f"unknown part kind {p.kind!r}")
    xy = points[:, :2] + np.array(p.xyz_m[:2]) - com[:2]
    return float(np.max(np.linalg.norm(xy, axis=1)))


def part_lowest_z(p) -> float:
    if p.kind == "mesh":
        return p.xyz_m[2] + float(np.min(_mesh_points(p)[:, 2]))
    return p.xyz_m[2] - part_z_extent(p)


def part_highest_z(p) -> float:
    if p.kind == "mesh":
        return p.xyz_m[2] + float(np.max(_mesh_points(p)[:, 2]))
    return p.xyz_m[2] + part_z_extent(p)


def polygon_area(v: np.ndarray) -> float:
    """Signed area of the polygon ``v`` (n × 2; positive counter-clockwise), m²."""
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))


def polygon_second_moments(v: np.ndarray):
    """Area moments (∫y² dA, ∫x² dA, ∫xy dA) of a counter-clockwise polygon about its
    origin, m⁴."""
    w = np.roll(v, -1, axis=0)
    cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
    jx = np.sum((v[:, 1] ** 2 + v[:, 1] * w[:, 1] + w[:, 1] ** 2) * cross) / 12.0
    jy = np.sum((v[:, 0] ** 2 + v[:, 0] * w[:, 0] + w[:, 0] ** 2) * cross) / 12.0
    jxy = np.sum((v[:, 0] * w[:, 1] + 2 * v[:, 0] * v[:, 1] + 2 * w[:, 0] * w[:, 1] + w[:, 0] * v[:, 1]) * cross) / 24.0
    return float(jx), float(jy), float(jxy)


def polygon_centroid(v: np.ndarray) -> np.ndarray:
    """Area centroid of the polygon ``v`` (n × 2, either orientation), m."""
    w = np.roll(v, -1, axis=0)
    cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
    return np.array([np.sum((v[:, 0] + w[:, 0]) * cross), np.sum((v[:, 1] + w[:, 1]) * cross)]) / (3.0 * np.sum(cross))


def polygon_is_simple(v: np.ndarray) -> bool:
    """True when no two non-adjacent edges of the closed polygon ``v`` meet."""
    n = len(v)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def meet(a, b, c, d):
        d1, d2, d3, d4 = cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d)
        if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and 0 not in (d1, d2, d3, d4):
            return True
        def on(p, q, r):  # r collinear with p-q and inside its box
            return (cross(p, q, r) == 0 and min(p[0], q[0]) <= r[0] <= max(p[0], q[0])
                    and min(p[1], q[1]) <= r[1] <= max(p[1], q[1]))
        return on(c, d, a) or on(c, d, b) or on(a, b, c) or on(a, b, d)

    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]):
                return False
    return True


def _is_convex(v: np.ndarray) -> bool:
    d1 = np.roll(v, -1, axis=0) - v
    d2 = np.roll(d1, -1, axis=0)
    return bool(np.all(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0] >= -1e-15))


def _ear_clip(v: np.ndarray) -> list:
    """Triangles (index triples) of a simple counter-clockwise polygon, by ear clipping."""
    idx = list(range(len(v)))
    triangles = []

    def inside(p, a, b, c):
        def side(p1, p2, p3):
            return (p1[0] - p3[0]) * (p2[1] - p3[1]) - (p2[0] - p3[0]) * (p1[1] - p3[1])
        d1, d2, d3 = side(p, a, b), side(p, b, c), side(p, c, a)
        return d1 >= 0 and d2 >= 0 and d3 >= 0

    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, m = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = v[i], v[j], v[m]
            if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 0:
                continue  # reflex or degenerate corner: not an ear
            if any(inside(v[q], a, b, c) for q in idx if q not in (i, j, m)):
                continue
            triangles.append((i, j, m))
            del idx[k]
            break
        else:
            raise InputError("prism polygon could not be triangulated (is it simple?)")
    triangles.append(tuple(idx))
    return triangles


def convex_pieces(part) -> list:
    """The convex polygons (vertex arrays) a prism part collides as."""
    v = np.array(part.vertices_m, dtype=float)
    if _is_convex(v):
        return [v]
    return [v[list(t)] for t in _ear_clip(v)]


def prism_obj_text(vertices_xy: np.ndarray, height_m: float) -> str:
    """Wavefront OBJ text of a convex polygon extruded ±height/2 along z."""
    n = len(vertices_xy)
    half = float(height_m) / 2.0
    xy = [(float(x), float(y)) for x, y in vertices_xy]
    lines = [f"v {x!r} {y!r} {-half!r}" for x, y in xy]
    lines += [f"v {x!r} {y!r} {half!r}" for x, y in xy]
    lines.append("f " + " ".join(str(i + 1) for i in reversed(range(n))))
    lines.append("f " + " ".join(str(n + i + 1) for i in range(n)))
    for i in range(n):
        j = (i + 1) % n
        lines.append(f"f {i + 1} {j + 1} {n + j + 1} {n + i + 1}")
    return "\n".join(lines) + "\n"
