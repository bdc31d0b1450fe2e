"""The shipped objects (:data:`CATALOGUE`), the object each grasp mode grasps by default,
and the one look-up, with mass and friction overrides (:func:`get_object_spec`).

A scenario may define its own objects (its ``objects:`` section); they extend the
catalogue for that scenario only, passed to the look-up as ``extra`` (name →
:class:`~hand_drake.objects.spec.ObjectSpec`) and never shadowing a catalogue name."""

from __future__ import annotations

import math
from dataclasses import replace

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.objects.payload import check_payload
from hand_drake.objects.spec import ObjectSpec, Part, Stand
from hand_drake.params.upenn_hand import grasp_mode_palm_angle
from hand_drake.planar.shapes import named_shape
from hand_drake.units import CM, G

# Densities (kg/m³) of the materials the objects are made of.
WOOD_DENSITY = 700.0
PLASTIC_DENSITY = 1100.0
STEEL_DENSITY = 7850.0


# Choice: the ball's tripod stands in the middle of the gaps between the spherical mode's
# flexion planes (the thumb's at 180°, the movable fingers' at ±39.3° in H, which is W's
# frame turned over for a top approach): at 0° and ±110°, on a 3 cm circle, so that the
# posts clear the fingers (the 0° post 1.9 cm from the movable fingers' planes, their
# half-widths 1.1 cm) and the ball (5 cm radius) sits 1 cm into the triangle.
BALL_TRIPOD = Stand("tripod", tripod_radius_m=3.0 * CM)
# Choice: a small object on one post under its centre; fingertip and pinch grips never go
# under it.
SINGLE_POST = Stand("post")


def prism_from_planar_shape(shape_name: str, height_m: float, density: float, scale: float = 1.0) -> Part:
    """A prism part from one of the planar analysis' shapes (ch. 5, Figs. 17–19), centred
    on its centroid and scaled by ``scale``."""
    shape = named_shape(shape_name)
    vertices = scale * (shape.vertices - shape.centroid_m)
    return Part("prism", (height_m,), density, vertices_m=tuple(map(tuple, vertices)))


# Choice: the prisms are drawn 1.4 times the planar stand-ins (5–6 cm across, sized for
# ch. 5's hand): 7–9 cm across, they span the hand as the can does; narrower, link 1
# meets them only near its end and link 2 first (the thesis' "too small").
PRISM_SCALE = 1.4


def _catalogue() -> dict:
    objects = [
        ObjectSpec(
            "box", (Part("box", (8.0 * CM, 8.0 * CM, 12.0 * CM), PLASTIC_DENSITY * 0.25),),
            friction=0.8, default_mode="cylindrical",
            description="8 × 8 × 12 cm thin-walled plastic box standing on end (Fig. 9, box-shaped objects)",
            color_rgba=(0.9, 0.55, 0.2, 1.0)),
        ObjectSpec(
            "cylinder", (Part("cylinder", (4.5 * CM, 12.0 * CM), PLASTIC_DENSITY * 0.25),),
            friction=0.8, default_mode="cylindrical",
            description="4.5 cm radius, 12 cm tall thin-walled plastic can standing upright (Fig. 9)",
            color_rgba=(0.2, 0.5, 0.9, 1.0)),
        ObjectSpec(
            "sphere", (Part("sphere", (5.0 * CM,), PLASTIC_DENSITY * 0.5),),
            friction=0.8, default_mode="spherical", stand=BALL_TRIPOD,
            description="10 cm light plastic ball, 0.29 kg, resting on a tripod stand (Fig. 10)",
            color_rgba=(0.3, 0.8, 0.3, 1.0)),
        ObjectSpec(
            "small_cube", (Part("box", (2.0 * CM, 2.0 * CM, 2.0 * CM), WOOD_DENSITY),),
            friction=0.9, default_mode="tip", stand=SINGLE_POST,
            description="2 cm wooden cube on a post, for fingertip (tip) and pinch grasps",
            color_rgba=(0.8, 0.7, 0.4, 1.0)),
        ObjectSpec(
            "handle",
            (
                Part("cylinder", (1.0 * CM, 14.0 * CM), WOOD_DENSITY, xyz_m=(0.0, 0.0, 12.4 * CM),
                     rpy_rad=(math.pi / 2, 0.0, 0.0)),
                Part("box", (2.0 * CM, 2.0 * CM, 10.0 * CM), WOOD_DENSITY, xyz_m=(0.0, 6.0 * CM, 7.4 * CM)),
                Part("box", (2.0 * CM, 2.0 * CM, 10.0 * CM), WOOD_DENSITY, xyz_m=(0.0, -6.0 * CM, 7.4 * CM)),
                Part("box", (8.0 * CM, 14.0 * CM, 2.0 * CM), WOOD_DENSITY, xyz_m=(0.0, 0.0, 1.4 * CM)),
            ) + tuple(Part("sphere", (0.4 * CM,), WOOD_DENSITY, xyz_m=(sx * 3.5 * CM, sy * 6.5 * CM, 0.4 * CM))
                      for sx in (-1, 1) for sy in (-1, 1)),
            friction=0.7, default_mode="hook",
            # Choices: the bar stands 11 cm above the base, clear of the open thumb (which
            # reaches 9.3 cm below the palm) when the hooks slide under it; the base rests
            # on four feet: on its flat underside point contact would touch the table at
            # one point, about which nothing resists a turn, and the basket would creep round.
            description="a basket: a 2 cm wooden bar 12 cm up on two posts over an 8 × 14 cm wooden base on "
                        "four feet, 0.25 kg (Fig. 11, hook on a handle)",
            color_rgba=(0.6, 0.4, 0.25, 1.0)),
        ObjectSpec(
            "hammer",
            (
                Part("cylinder", (1.4 * CM, 25.0 * CM), WOOD_DENSITY, xyz_m=(0.0, 0.0, 2.4 * CM + 12.5 * CM)),
                Part("box", (7.0 * CM, 2.4 * CM, 2.4 * CM), STEEL_DENSITY, xyz_m=(0.0, 0.0, 1.2 * CM)),
            ),
            # Choice: met from above in the spherical mode's three-fingertip grip round the
            # handle's upper end (ch. 3: "similar to the chuck on a drill"): a 2.8 cm
            # handle is far too thin for the cylindrical wrap, whose links need about 6 cm.
            friction=0.7, default_mode="spherical", grasp_height_m=14.0 * CM,
            description="hammer standing on its 7 × 2.4 × 2.4 cm steel head, 25 cm wooden handle up "
                        "(App. A: eggs and hammers)",
            color_rgba=(0.55, 0.35, 0.2, 1.0)),
        ObjectSpec(
            "pentagon_prism", (prism_from_planar_shape("five_sided", 10.0 * CM, PLASTIC_DENSITY * 0.5, PRISM_SCALE),),
            friction=0.8, default_mode="cylindrical",
            description="the five-sided polygon of Fig. 17 (drawn 1.4 × the planar stand-in) extruded 10 cm, standing",
            color_rgba=(0.7, 0.3, 0.8, 1.0)),
        ObjectSpec(
            "ellipse_prism", (prism_from_planar_shape("ellipse", 10.0 * CM, PLASTIC_DENSITY * 0.5, PRISM_SCALE),),
            friction=0.8, default_mode="cylindrical",
            description="the ellipse of Fig. 18 (drawn 9.8 × 7 cm) extruded 10 cm, standing",
            color_rgba=(0.3, 0.7, 0.7, 1.0)),
        ObjectSpec(
            "irregular_prism", (prism_from_planar_shape("irregular", 10.0 * CM, PLASTIC_DENSITY * 0.5, PRISM_SCALE),),
            friction=0.8, default_mode="cylindrical",
            description="the irregular polygon of Fig. 19 (drawn 1.4 × the planar stand-in) extruded 10 cm, standing",
            color_rgba=(0.8, 0.4, 0.4, 1.0)),
        ObjectSpec(
            "egg", (Part("ellipsoid", (2.8 * CM, 2.1 * CM, 2.1 * CM), 1030.0),),
            friction=0.6, default_mode="spherical", crush_force_limit_N=25.0, stand=SINGLE_POST,
            description="hen's egg lying on its side on a post, 53 g, breaks above 25 N of contact force "
                        "(App. A: eggs and hammers)",
            color_rgba=(0.97, 0.94, 0.85, 1.0)),
    ]
    return {o.name: o for o in objects}


CATALOGUE = _catalogue()
OBJECT_NAMES = tuple(CATALOGUE)


# The object each grasp mode (Fig. 7) grasps when none is named, and the object when
# neither is named.
MODE_DEFAULT_OBJECT = {"pinch": "small_cube", "cylindrical": "cylinder", "spherical": "sphere", "tip": "small_cube",
                       "hook": "handle"}
DEFAULT_OBJECT = "cylinder"


def default_object_name(mode: str | None) -> str:
    """The object grasped when the scenario names none: the mode's, or the cylinder."""
    if mode is None:
        return DEFAULT_OBJECT
    grasp_mode_palm_angle(mode)
    return MODE_DEFAULT_OBJECT[mode]


def check_extra_objects(extra) -> None:
    """InputError when a user object (``extra``: name → ObjectSpec) shadows a catalogue name."""
    for name in extra or {}:
        if name in CATALOGUE:
            raise InputError(f"objects.{name}: {name!r} is a catalogue object's name; give your object another name "
                             f"(catalogue: {', '.join(OBJECT_NAMES)})")


def object_names(extra=None) -> tuple:
    """Every object name that can be grasped: the catalogue's, then ``extra``'s."""
    check_extra_objects(extra)
    return OBJECT_NAMES + tuple(extra or {})


def get_object_spec(name: str, *, mass_kg=None, friction=None, force_overweight: bool = False,
                    extra=None) -> ObjectSpec:
    """The object ``name`` (from the catalogue or ``extra``, a scenario's own objects:
    name → ObjectSpec) with optional mass and friction overrides.

    Raises InputError for an unknown name, a user object shadowing a catalogue name, a
    non-positive mass or friction, or a mass over the payload limit (unless
    ``force_overweight``).
    """
    names = object_names(extra)
    spec = CATALOGUE.get(name) or (extra or {}).get(name)
    if spec is None:
        raise InputError(f"object must be one of {', '.join(names)}; got {name!r}")
    if mass_kg is not None:
        spec = replace(spec, mass_override_kg=require_finite_in_range("object mass_kg", mass_kg, 1.0 * G, 50.0, unit="kg"))
    if friction is not None:
        spec = replace(spec, friction=require_finite_in_range("object friction", friction, 0.0, 5.0))
    check_payload(spec.mass_kg, force_overweight=force_overweight)
    return spec
