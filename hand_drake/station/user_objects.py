"""A scenario's own objects (its ``objects:`` section), as written in YAML, and the
:class:`~hand_drake.objects.spec.ObjectSpec` each one becomes.

::

    objects:
      hex_can:
        parts:
          - kind: prism
            vertices_m: [[0.04, 0.0], [0.02, 0.0346], [-0.02, 0.0346], [-0.04, 0.0], [-0.02, -0.0346], [0.02, -0.0346]]
            size_m: [0.10]
            density_kg_per_m3: 275
        friction: 0.8
        default_mode: cylindrical
    object: {name: hex_can}

Parts take the catalogue's fields (:class:`~hand_drake.objects.spec.Part`); ``kind: mesh``
takes ``path`` (a closed OBJ file, relative to the scenario file) and ``scale`` instead of
``size_m``. Each part gives its density, or the object its whole ``mass_kg`` (then the
parts share one density). A prism's polygon may be given in either orientation and about
any point: it is placed with its centroid at the part's origin, as a mesh is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Optional

import numpy as np

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.hand.breakaway_clutch import check_break_torque
from hand_drake.objects.geometry import polygon_area, polygon_centroid, polygon_is_simple
from hand_drake.objects.mesh import mesh_properties
from hand_drake.objects.spec import ObjectSpec, Part, Stand
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle

# How many size_m entries each kind takes, and what they are.
SIZE_ENTRIES = {"box": (3, "full x, y, z"), "cylinder": (2, "radius, length"), "sphere": (1, "radius"),
                "ellipsoid": (3, "semi-axes a, b, c"), "prism": (1, "height"), "mesh": (0, "none: give path and scale")}
# Choice: parts from 1 mm to 1 m, within 0.5 m of O, of materials from foam to lead.
SIZE_RANGE_M = (0.001, 1.0)
OFFSET_RANGE_M = 0.5
DENSITY_RANGE_KG_PER_M3 = (1.0, 20000.0)


@dataclass(frozen=True)
class PartConfig:
    """One part of a user object (see :class:`~hand_drake.objects.spec.Part`)."""

    kind: Literal["box", "cylinder", "sphere", "ellipsoid", "prism", "mesh"]
    size_m: tuple[float, ...] = ()
    density_kg_per_m3: Optional[float] = None
    xyz_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vertices_m: tuple[tuple[float, float], ...] = ()
    path: Optional[str] = None
    scale: Optional[float] = None

    def __post_init__(self):
        if self.kind not in SIZE_ENTRIES:
            raise InputError(f"kind must be one of {', '.join(SIZE_ENTRIES)}; got {self.kind!r}")
        count, meaning = SIZE_ENTRIES[self.kind]
        if len(self.size_m) != count:
            raise InputError(f"size_m must have {count} entries for a {self.kind} ({meaning}), got {len(self.size_m)}")
        for i, s in enumerate(self.size_m):
            require_finite_in_range(f"size_m[{i}]", s, *SIZE_RANGE_M, unit="m")
        if self.density_kg_per_m3 is not None:
            require_finite_in_range("density_kg_per_m3", self.density_kg_per_m3, *DENSITY_RANGE_KG_PER_M3,
                                    unit="kg/m³")
        for i, x in enumerate(self.xyz_m):
            require_finite_in_range(f"xyz_m[{i}]", x, -OFFSET_RANGE_M, OFFSET_RANGE_M, unit="m")
        for i, a in enumerate(self.rpy_rad):
            require_finite_in_range(f"rpy_rad[{i}]", a, -2 * math.pi, 2 * math.pi, unit="rad")
        if self.kind == "prism":
            self._check_polygon()
        elif self.vertices_m:
            raise InputError(f"vertices_m is for a prism only, not a {self.kind}")
        if self.kind == "mesh":
            if self.path is None:
                raise InputError("path must name the mesh's OBJ file (relative to the scenario file)")
            if self.scale is not None:
                require_finite_in_range("scale", self.scale, 1e-4, 100.0)
        else:
            for name in ("path", "scale"):
                if getattr(self, name) is not None:
                    raise InputError(f"{name} is for a mesh only, not a {self.kind}")

    def _check_polygon(self):
        if len(self.vertices_m) < 3:
            raise InputError(f"vertices_m must give at least 3 (x, y) vertices for a prism, got {len(self.vertices_m)}")
        for i, (x, y) in enumerate(self.vertices_m):
            require_finite_in_range(f"vertices_m[{i}][0]", x, -OFFSET_RANGE_M, OFFSET_RANGE_M, unit="m")
            require_finite_in_range(f"vertices_m[{i}][1]", y, -OFFSET_RANGE_M, OFFSET_RANGE_M, unit="m")
        v = np.array(self.vertices_m, dtype=float)
        if not polygon_is_simple(v):
            raise InputError("vertices_m must be a simple polygon (its edges may not cross or touch)")
        if abs(polygon_area(v)) < 1e-6:
            raise InputError(f"vertices_m must enclose at least 1 cm², got {abs(polygon_area(v)) * 1e4:.3g} cm²")
        if any(abs(a) > 1e-12 for a in self.rpy_rad):
            raise InputError("rpy_rad must be [0, 0, 0] for a prism (prisms stand upright)")


@dataclass(frozen=True)
class StandConfig:
    """What the object rests on instead of the table (see :class:`~hand_drake.objects.spec.Stand`)."""

    kind: Literal["post", "tripod"]
    height_m: float = Stand("post").height_m
    post_radius_m: float = Stand("post").post_radius_m
    tripod_radius_m: float = 0.0
    tripod_angles_deg: tuple[float, ...] = Stand("tripod").tripod_angles_deg

    def __post_init__(self):
        require_finite_in_range("height_m", self.height_m, 0.01, 0.5, unit="m")
        require_finite_in_range("post_radius_m", self.post_radius_m, 0.001, 0.05, unit="m")
        low = 0.005 if self.kind == "tripod" else 0.0
        require_finite_in_range("tripod_radius_m", self.tripod_radius_m, low, 0.2, unit="m")
        if not self.tripod_angles_deg:
            raise InputError("tripod_angles_deg must give at least one angle")
        for i, a in enumerate(self.tripod_angles_deg):
            require_finite_in_range(f"tripod_angles_deg[{i}]", a, -360.0, 360.0, unit="deg")


@dataclass(frozen=True)
class UserObjectConfig:
    """A user object: its ``parts`` and the optional fields of a catalogue object
    (:class:`~hand_drake.objects.spec.ObjectSpec`). ``mass_kg`` gives the whole mass
    (instead of, or overriding, the parts' densities)."""

    parts: tuple[PartConfig, ...] = ()
    mass_kg: Optional[float] = None
    friction: float = 0.8
    default_mode: str = "cylindrical"
    description: str = ""
    crush_force_limit_N: Optional[float] = None
    grasp_height_m: Optional[float] = None
    color_rgba: tuple[float, float, float, float] = (0.85, 0.85, 0.8, 1.0)
    stand: Optional[StandConfig] = None
    break_torque_Nm: Optional[float] = None

    def __post_init__(self):
        if not self.parts:
            raise InputError("parts must list at least one part")
        if self.mass_kg is None:
            missing = [i for i, p in enumerate(self.parts) if p.density_kg_per_m3 is None]
            if missing:
                raise InputError(f"parts[{missing[0]}].density_kg_per_m3 is missing: give every part's density, or "
                                 "the object's mass_kg")
        else:
            require_finite_in_range("mass_kg", self.mass_kg, 0.001, 50.0, unit="kg")
        require_finite_in_range("friction", self.friction, 0.0, 5.0)
        try:
            grasp_mode_palm_angle(self.default_mode)
        except InputError as e:
            raise InputError(f"default_mode: {e}") from None
        if self.crush_force_limit_N is not None:
            require_finite_in_range("crush_force_limit_N", self.crush_force_limit_N, 0.1, 10000.0, unit="N")
        if self.grasp_height_m is not None:
            require_finite_in_range("grasp_height_m", self.grasp_height_m, 0.0, 1.0, unit="m")
        for i, c in enumerate(self.color_rgba):
            require_finite_in_range(f"color_rgba[{i}]", c, 0.0, 1.0)
        if self.break_torque_Nm is not None:
            try:
                check_break_torque(UPennHandParams(), self.break_torque_Nm)
            except InputError as e:
                raise InputError(f"break_torque_Nm: {e}") from None


def user_object_spec(name: str, config: UserObjectConfig, *, where: str) -> ObjectSpec:
    """The ObjectSpec of the user object ``name``; ``where`` (``scenario.objects.<name>``)
    names it in errors. Mesh files are read here (relative paths from the working
    directory; :func:`resolve_mesh_paths` makes a scenario file's absolute)."""
    shared_density = 1.0  # with mass_kg and no densities: uniform, and mass_kg scales it
    parts = []
    for i, p in enumerate(config.parts):
        density = p.density_kg_per_m3 if p.density_kg_per_m3 is not None else shared_density
        if p.kind == "prism":
            v = np.array(p.vertices_m, dtype=float)
            if polygon_area(v) < 0:
                v = v[::-1]
            v = v - polygon_centroid(v)
            parts.append(Part("prism", tuple(p.size_m), density, tuple(p.xyz_m), tuple(p.rpy_rad),
                              vertices_m=tuple(map(tuple, v.tolist()))))
        elif p.kind == "mesh":
            scale = 1.0 if p.scale is None else p.scale
            mesh = mesh_properties(p.path, scale, name=f"{where}.parts[{i}].path")
            # Absolute, so that the plant built later reads the same file wherever it runs.
            parts.append(Part("mesh", (), density, tuple(p.xyz_m), tuple(p.rpy_rad), path=str(Path(p.path).resolve()),
                              scale=scale, mesh=mesh))
        else:
            parts.append(Part(p.kind, tuple(p.size_m), density, tuple(p.xyz_m), tuple(p.rpy_rad)))
    stand = None
    if config.stand is not None:
        s = config.stand
        stand = Stand(s.kind, height_m=s.height_m, post_radius_m=s.post_radius_m, tripod_radius_m=s.tripod_radius_m,
                      tripod_angles_deg=tuple(s.tripod_angles_deg))
    spec = ObjectSpec(name, tuple(parts), friction=config.friction, default_mode=config.default_mode,
                      description=config.description, crush_force_limit_N=config.crush_force_limit_N,
                      mass_override_kg=config.mass_kg, color_rgba=tuple(config.color_rgba),
                      grasp_height_m=config.grasp_height_m, stand=stand, break_torque_Nm=config.break_torque_Nm)
    if config.grasp_height_m is not None and config.grasp_height_m > spec.height_m:
        raise InputError(f"{where}.grasp_height_m must be within the object's height ({spec.height_m:g} m), got "
                         f"{config.grasp_height_m:g} m")
    return spec


def resolve_mesh_paths(data, base_dir: Path):
    """``data`` (a scenario file's mapping) with each relative mesh ``path`` in its
    ``objects`` section made absolute from ``base_dir`` (the file's directory). Anything
    malformed is left as it is, for the typed loading to report."""
    objects = data.get("objects") if isinstance(data, dict) else None
    if not isinstance(objects, dict):
        return data
    for obj in objects.values():
        parts = obj.get("parts") if isinstance(obj, dict) else None
        for part in parts if isinstance(parts, list) else ():
            if isinstance(part, dict) and isinstance(part.get("path"), str) and not Path(part["path"]).is_absolute():
                part["path"] = str((base_dir / part["path"]).resolve())
    return data
