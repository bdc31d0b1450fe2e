"""Renders the five grasp modes of Fig. 7 (ch. 3) from the model, for the model README.

Each picture poses the plant (palm DOF at the mode's preset, fingers part-closed so their
closing directions show) and draws the collision geometry with matplotlib: an oblique
view and the view down the palm normal. Regenerate after changing the model::

    python -m hand_drake.hand.render_grasp_modes
"""

from __future__ import annotations

import math

import numpy as np

from hand_drake.hand.hand_model import add_upenn_hand, finger_joint_names, set_grasp_mode
from hand_drake.params.upenn_hand import FINGERS, GRASP_MODES
from hand_drake.parsing import MODELS_DIR
from hand_drake.units import DEG

# Finger poses (q1, q2) per mode for the picture; the pinch pre-curls the movable fingers
# so that the palm DOF squeezes their sides together (params GRASP_MODE_PALM_ANGLE_RAD).
_POSES = {
    "pinch": {"thumb": (-45 * DEG, 0.0), "finger_a": (45 * DEG, 60 * DEG), "finger_b": (45 * DEG, 60 * DEG)},
}
_DEFAULT_POSE = (10 * DEG, 30 * DEG)
_PAD = (0.62, 0.47, 0.33)
_SHELL = (0.25, 0.25, 0.28)
_LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def _box_faces(size, X):
    hx, hy, hz = (0.5 * s for s in size)
    corners = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    world = (X.rotation().matrix() @ corners.T).T + X.translation()
    quads = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))
    return [world[list(q)] for q in quads]


def _cylinder_faces(radius, length, X, sides=20):
    angles = np.linspace(0, 2 * math.pi, sides, endpoint=False)
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros(sides)], axis=1)
    bottom, top = ring + [0, 0, -0.5 * length], ring + [0, 0, 0.5 * length]
    R, p = X.rotation().matrix(), X.translation()
    bottom, top = (R @ bottom.T).T + p, (R @ top.T).T + p
    faces = [bottom, top]
    faces += [np.array([bottom[i], bottom[(i + 1) % sides], top[(i + 1) % sides], top[i]]) for i in range(sides)]
    return faces


def _convex_faces(shape, X):
    """The faces of a convex mesh's hull (the crowned pads), posed by X."""
    hull = shape.GetConvexHull()
    vertices = np.array([hull.vertex(i) for i in range(hull.num_vertices())])
    world = (X.rotation().matrix() @ vertices.T).T + X.translation()
    faces = []
    for k in range(hull.num_elements()):
        polygon = hull.element(k)
        faces.append(world[[polygon.vertex(j) for j in range(polygon.num_vertices())]])
    return faces


def render(mode: str, path):
    """Writes the picture of ``mode`` to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from pydrake.geometry import Box, Convex, Cylinder
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.875e-3), builder)
    model = add_upenn_hand(plant)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    psi = set_grasp_mode(model, context, mode)
    for finger in FINGERS:
        for name, angle in zip(finger_joint_names(finger), _POSES.get(mode, {}).get(finger, _DEFAULT_POSE)):
            model.joint(name).set_angle(context, angle)
    inspector = model.scene_graph.model_inspector()
    polygons, colors = [], []
    for body_index in plant.GetBodyIndices(model.model_instance):
        body = plant.get_body(body_index)
        if body.name() == "hand_base":
            continue  # the housing hides the palm's underside; the picture is of the palm
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        for geometry_id in plant.GetCollisionGeometriesForBody(body):
            X_WG = X_WB @ inspector.GetPoseInFrame(geometry_id)
            shape = inspector.GetShape(geometry_id)
            if isinstance(shape, Box):
                faces = _box_faces((shape.width(), shape.depth(), shape.height()), X_WG)
            elif isinstance(shape, Cylinder):
                faces = _cylinder_faces(shape.radius(), shape.length(), X_WG)
            elif isinstance(shape, Convex):
                faces = _convex_faces(shape, X_WG)
            else:
                continue
            name = inspector.GetName(geometry_id)
            color = np.array(_PAD if ("pad" in name or name.endswith("_tip")) else _SHELL)
            for face in faces:
                normal = np.cross(face[1] - face[0], face[2] - face[0])
                norm = np.linalg.norm(normal)
                light = abs(normal @ _LIGHT) / norm if norm > 0 else 0.5
                polygons.append(face)
                colors.append(np.clip(color * (0.55 + 0.65 * light), 0, 1))

    figure = plt.figure(figsize=(9.0, 4.6), dpi=100)
    figure.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.9, wspace=0.0)
    palm_z = model.params.palm.mount_to_palm_m
    for k, (elevation, azimuth, title) in enumerate(((25, -60, "oblique"), (90, -90, "down the palm normal"))):
        axes = figure.add_subplot(1, 2, k + 1, projection="3d")
        axes.add_collection3d(Poly3DCollection(polygons, facecolors=colors, edgecolors=(0, 0, 0, 0.3),
                                               linewidths=0.3))
        axes.set_xlim(-0.065, 0.065)
        axes.set_ylim(-0.065, 0.065)
        axes.set_zlim(palm_z - 0.02, palm_z + 0.11)
        axes.set_box_aspect((1, 1, 1))
        axes.view_init(elev=elevation, azim=azimuth)
        axes.set_axis_off()
        axes.set_title(title, fontsize=9, y=0.95)
    figure.suptitle(f"{mode} mode: palm DOF ψ = {math.degrees(psi):.0f}° (Fig. 7)", fontsize=11)
    figure.savefig(path)
    plt.close(figure)


def main() -> int:
    for mode in GRASP_MODES:
        path = MODELS_DIR / "upenn_hand" / f"grasp_{mode}.png"
        render(mode, path)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
