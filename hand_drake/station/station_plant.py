"""The station's physics: one MultibodyPlant (and its SceneGraph) holding the PUMA 560 on
the floor, the UPenn Hand welded to its flange (``hand_mount`` = ``puma_flange``), a table
(and a stand for small objects) and the object, finalised.

Shared by :func:`hand_drake.station.builder.build_station` and the physics-floor benchmark
(:mod:`hand_drake.benchmarks.common`), so that both step the same plant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.hand.hand_model import add_upenn_hand, set_default_grasp_mode
from hand_drake.objects.drake_adapter import add_object
from hand_drake.params.puma560 import FLANGE_FRAME_NAME
from hand_drake.puma.model import add_puma560
from hand_drake.station.parts import add_discrete_plant, add_floor
from hand_drake.station.scenario import Scenario

# Objects start this far above their support, so that they settle onto it.
DROP_CLEARANCE_M = 0.0005


def _table_geometry(plant, scenario, friction):
    from pydrake.geometry import Box
    from pydrake.math import RigidTransform

    t = scenario.table
    size = (t.size_xy_m[0], t.size_xy_m[1], t.thickness_m)
    X_WT = RigidTransform(np.array(t.top_center_xyz_m) - [0.0, 0.0, t.thickness_m / 2.0])
    plant.RegisterCollisionGeometry(plant.world_body(), X_WT, Box(*size), "table_collision", friction)
    plant.RegisterVisualGeometry(plant.world_body(), X_WT, Box(*size), "table_visual",
                                 np.array([0.62, 0.5, 0.38, 1.0]))
    add_floor(plant, friction)


# The single post's flat top touches what rests on it at this many points on its rim,
# each the top of a sphere of this radius (m) centred on the rim.
POST_RIM_POINTS = 12
POST_RIM_BUMP_RADIUS_M = 0.0005


def _single_post_collision(plant, X_WS, stand, friction) -> None:
    """The single post's collision geometry (its visual is the whole cylinder, centred at
    ``X_WS``): the cylinder a millimetre short, under ``POST_RIM_POINTS`` spheres whose
    tops are its top face, centred on its rim.

    Point contact touches a flat face on a flat cylinder top at one point, which resists
    no twist about the vertical: a cube let go on such a post kept turning at 4–5°/s for
    seconds, and a regrasp then met it 20° further round. Two flat faces are never flat
    to each other to a hair, so a face on a post rests on the post's rim and resists a
    twist up to μ·N·r; the points on the rim also keep the support as wide as the post
    (twelve: a polygon whose sides are within 3.5 % of the rim)."""
    from pydrake.geometry import Cylinder, Sphere
    from pydrake.math import RigidTransform

    r, h, bump = stand.post_radius_m, stand.height_m, POST_RIM_BUMP_RADIUS_M
    base = np.asarray(X_WS.translation()) - [0.0, 0.0, h / 2.0]
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(base + [0.0, 0.0, (h - 2.0 * bump) / 2.0]),
                                    Cylinder(r, h - 2.0 * bump), "stand_collision_0", friction)
    for k in range(POST_RIM_POINTS):
        a = 2.0 * np.pi * k / POST_RIM_POINTS
        centre = base + [r * np.cos(a), r * np.sin(a), h - bump]
        plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(centre), Sphere(bump),
                                        f"stand_collision_0_rim_{k}", friction)


def support_height_W(scenario, spec) -> float:
    """z in W of the surface the object rests on (table top, or the stand's top)."""
    top = scenario.table.top_center_xyz_m[2]
    return top + (spec.stand.height_m if spec.on_stand else 0.0)


@dataclass
class StationPlant:
    """The station's MultibodyPlant and SceneGraph with handles into them."""

    plant: object
    scene_graph: object
    puma: object  # model instance
    hand: object  # UPennHandModel
    object_body: object | None
    X_WO_initial: object | None
    support_z: float  # z in W of the surface the object rests on (m)


def add_station_plant(builder, scenario: Scenario, spec, mode: str) -> StationPlant:
    """Adds the station's plant to ``builder`` and finalises it: the PUMA 560 with the hand
    welded to its flange (default grasp mode ``mode``), floor, table, the stand of
    ``spec`` (an ObjectSpec) when it needs one, and the object. Shared by
    :func:`build_station` and the physics-floor benchmark, so that both step the same
    plant."""
    from pydrake.geometry import Cylinder
    from pydrake.math import RigidTransform, RollPitchYaw
    from pydrake.multibody.plant import CoulombFriction

    o = scenario.object
    plant, scene_graph = add_discrete_plant(
        builder, time_step_s=scenario.plant.time_step_s,
        discrete_contact_approximation=scenario.plant.discrete_contact_approximation,
        use_sampled_output_ports=scenario.plant.use_sampled_output_ports)
    friction = CoulombFriction(scenario.table.friction, scenario.table.friction)
    _table_geometry(plant, scenario, friction)
    puma = add_puma560(plant)
    hand = add_upenn_hand(plant, parent_frame=plant.GetFrameByName(FLANGE_FRAME_NAME, puma))
    set_default_grasp_mode(hand, mode)

    support_z = support_height_W(scenario, spec)
    object_body = X_WO = None
    if spec.on_stand:
        top = scenario.table.top_center_xyz_m[2]
        h = spec.stand.height_m
        for i, (dx, dy) in enumerate(spec.stand.post_offsets_m()):
            X_WS = RigidTransform([o.xy_m[0] + dx, o.xy_m[1] + dy, top + h / 2.0])
            post = Cylinder(spec.stand.post_radius_m, h)
            if spec.stand.kind == "post":
                _single_post_collision(plant, X_WS, spec.stand, friction)
            else:
                plant.RegisterCollisionGeometry(plant.world_body(), X_WS, post, f"stand_collision_{i}", friction)
            plant.RegisterVisualGeometry(plant.world_body(), X_WS, post, f"stand_visual_{i}",
                                         np.array([0.4, 0.4, 0.42, 1.0]))
    if o.present:
        object_body = add_object(plant, spec)
        X_WO = RigidTransform(RollPitchYaw(0.0, 0.0, np.radians(o.yaw_deg)),
                              [o.xy_m[0], o.xy_m[1], support_z + spec.rest_height_m + DROP_CLEARANCE_M])
    plant.Finalize()
    return StationPlant(plant=plant, scene_graph=scene_graph, puma=puma, hand=hand, object_body=object_body,
                        X_WO_initial=X_WO, support_z=support_z)
