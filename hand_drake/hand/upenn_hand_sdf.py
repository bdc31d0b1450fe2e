"""Generates ``models/upenn_hand/upenn_hand.sdf`` from :mod:`hand_drake.params.upenn_hand`.

The model file is checked in (package data) and a test regenerates it and compares, so the
parameters and the model cannot drift apart. Regenerate after changing a parameter::

    python -m hand_drake.hand.upenn_hand_sdf

Frames (all right-handed; see ``models/upenn_hand/README.md`` for the full table):

* ``hand_base`` body frame = M (``hand_mount``): on the arm mounting plate, z towards the
  palm. ``hand_palm`` body frame = H: palm surface centre, z the palm normal, x from the
  thumb towards the movable fingers.
* Every finger link frame has its origin on the link's proximal joint axis, z along the
  link (distal), x towards the palmar side, y along the joint axis (positive rotation
  closes the finger).
* A finger's base frame (``hand_<finger>_knuckle``) has x along the direction the finger
  closes over the palm and z along H z; at q1 = 0 link 1 stands along the palm normal.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hand_drake.io import atomic_write_text
from hand_drake.params.upenn_hand import FINGERS, UPennHandParams
from hand_drake.parsing import MODELS_DIR

MODEL_RELATIVE_PATH = "upenn_hand/upenn_hand.sdf"
# Collision meshes of the crowned pads, beside the SDF (which names them relatively).
MESH_DIR = "meshes"
# Joint order in the file, hence of the plant's hand actuators: the three fingers' joints
# 1 and 2, then the palm DOF (joint b mimics joint a and has no actuator).
JOINT_ORDER = tuple(f"hand_{f}_joint_{i}" for f in FINGERS for i in (1, 2)) + (
    "hand_palm_joint_a", "hand_palm_joint_b")

_BLACK_ANODISED = (0.12, 0.12, 0.13, 1.0)
_PAD_RUBBER = (0.55, 0.42, 0.30, 1.0)
_HOUSING = (0.25, 0.25, 0.27, 1.0)
# Tactile and force/moment frames relative to their link frame: x_K = z_F (along the
# link), z_K = x_F (out of the palmar surface), y_K = -y_F.
_TACTILE_RPY = (0.0, -math.pi / 2, math.pi)


@dataclass(frozen=True)
class _Box:
    """An axis-aligned box in its body frame, by its extent on each axis (m)."""

    x: tuple
    y: tuple
    z: tuple

    @property
    def size(self):
        return tuple(hi - lo for lo, hi in (self.x, self.y, self.z))

    @property
    def centre(self):
        return tuple(0.5 * (lo + hi) for lo, hi in (self.x, self.y, self.z))


def _fmt(*values) -> str:
    return " ".join(f"{v:.12g}" if abs(v) > 1e-15 else "0" for v in values)


def _box_inertia(mass, size):
    a, b, c = size
    return (mass * (b * b + c * c) / 12.0, mass * (a * a + c * c) / 12.0, mass * (a * a + b * b) / 12.0)


class _SdfWriter:
    def __init__(self, params: UPennHandParams):
        self.p = params
        self.sdf = ET.Element("sdf", version="1.9")
        self.model = ET.SubElement(self.sdf, "model", name="upenn_hand")
        self._joints = {}
        self.meshes = {}  # OBJ name -> text, of the crowned pads

    # --- element helpers -------------------------------------------------------------
    def frame(self, name, attached_to, xyz=(0, 0, 0), rpy=(0, 0, 0)):
        f = ET.SubElement(self.model, "frame", name=name, attached_to=attached_to)
        ET.SubElement(f, "pose", relative_to=attached_to).text = _fmt(*xyz, *rpy)
        return f

    def link(self, name, pose_relative_to, mass, com, size):
        link = ET.SubElement(self.model, "link", name=name)
        ET.SubElement(link, "pose", relative_to=pose_relative_to).text = _fmt(0, 0, 0, 0, 0, 0)
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "pose").text = _fmt(*com, 0, 0, 0)
        ET.SubElement(inertial, "mass").text = _fmt(mass)
        inertia = ET.SubElement(inertial, "inertia")
        ixx, iyy, izz = _box_inertia(mass, size)
        for tag, value in (("ixx", ixx), ("ixy", 0), ("ixz", 0), ("iyy", iyy), ("iyz", 0), ("izz", izz)):
            ET.SubElement(inertia, tag).text = _fmt(value)
        return link

    def box(self, link, name, box: _Box, color, surface=None):
        """A visual and, when ``surface`` is given, a collision box named ``name``."""
        self._geometry(link, "visual", name, box.centre, (0, 0, 0), ("box", box.size), color)
        if surface is not None:
            self._geometry(link, "collision", name, box.centre, (0, 0, 0), ("box", box.size), None, surface)

    def crowned_pad(self, link, name, box: _Box, mesh, normal_axis: int, length_axis: int, color, surface):
        """A pad that looks like the box and collides as a crowned convex shell: its
        outer face (the ``normal_axis`` maximum) is domed down towards the edges by the
        contact params' sagittas (HandContact). ``mesh`` names the OBJ."""
        self._geometry(link, "visual", name, box.centre, (0, 0, 0), ("box", box.size), color)
        width_axis = 3 - normal_axis - length_axis
        half = [0.5 * s for s in box.size]
        c = self.p.contact
        points = []
        for u in np.linspace(-1.0, 1.0, 9):
            for v in np.linspace(-1.0, 1.0, 9):
                point = [0.0, 0.0, 0.0]
                point[normal_axis] = half[normal_axis] - c.pad_crown_width_m * u * u - c.pad_crown_length_m * v * v
                point[width_axis] = u * half[width_axis]
                point[length_axis] = v * half[length_axis]
                points.append(point)
        for u in (-1.0, 1.0):
            for v in (-1.0, 1.0):
                point = [0.0, 0.0, 0.0]
                point[normal_axis] = -half[normal_axis]
                point[width_axis], point[length_axis] = u * half[width_axis], v * half[length_axis]
                points.append(point)
        self.meshes[mesh] = _convex_obj(np.array(points))
        self._geometry(link, "collision", name, box.centre, (0, 0, 0), ("mesh", f"{MESH_DIR}/{mesh}.obj"), None,
                       surface)

    def crowned_tip(self, link, name, centre, radius, length, color, surface, mesh):
        """The fingertip: a cylinder about the body's y axis that collides as a barrel,
        its radius smaller towards the ends by the width crown."""
        self._geometry(link, "visual", name, centre, (math.pi / 2, 0, 0), ("cylinder", radius, length), color)
        sag = self.p.contact.pad_crown_width_m
        points = []
        for u in np.linspace(-1.0, 1.0, 9):
            r = radius - sag * u * u
            for a in np.linspace(0.0, 2 * math.pi, 36, endpoint=False):
                points.append([r * math.cos(a), 0.5 * length * u, r * math.sin(a)])
        self.meshes[mesh] = _convex_obj(np.array(points))
        self._geometry(link, "collision", name, centre, (0, 0, 0), ("mesh", f"{MESH_DIR}/{mesh}.obj"), None, surface)

    def cylinder_y(self, link, name, centre, radius, length, color, surface=None):
        """A cylinder whose axis is the body's y axis."""
        rpy = (math.pi / 2, 0, 0)
        self._geometry(link, "visual", name, centre, rpy, ("cylinder", radius, length), color)
        if surface is not None:
            self._geometry(link, "collision", name, centre, rpy, ("cylinder", radius, length), None, surface)

    def cylinder_z(self, link, name, centre, radius, length, color):
        self._geometry(link, "visual", name, centre, (0, 0, 0), ("cylinder", radius, length), color)

    def _geometry(self, link, kind, name, xyz, rpy, shape, color, surface=None):
        element = ET.SubElement(link, kind, name=name)
        ET.SubElement(element, "pose").text = _fmt(*xyz, *rpy)
        geometry = ET.SubElement(element, "geometry")
        if shape[0] == "box":
            ET.SubElement(ET.SubElement(geometry, "box"), "size").text = _fmt(*shape[1])
        elif shape[0] == "mesh":
            mesh = ET.SubElement(geometry, "mesh")
            ET.SubElement(mesh, "uri").text = shape[1]
            ET.SubElement(mesh, "drake:declare_convex")
        else:
            cylinder = ET.SubElement(geometry, "cylinder")
            ET.SubElement(cylinder, "radius").text = _fmt(shape[1])
            ET.SubElement(cylinder, "length").text = _fmt(shape[2])
        if kind == "visual":
            material = ET.SubElement(element, "material")
            ET.SubElement(material, "diffuse").text = _fmt(*color)
        else:
            props = ET.SubElement(element, "drake:proximity_properties")
            ET.SubElement(props, "drake:point_contact_stiffness").text = _fmt(surface.stiffness_N_per_m)
            ET.SubElement(props, "drake:hunt_crossley_dissipation").text = _fmt(
                surface.hunt_crossley_dissipation_s_per_m)
            ET.SubElement(props, "drake:mu_dynamic").text = _fmt(surface.friction_coefficient)
            ET.SubElement(props, "drake:mu_static").text = _fmt(surface.friction_coefficient)

    def revolute(self, name, parent, child, axis, lower, upper, effort=None, gains=None, mimic=None):
        """Queues a revolute joint; :meth:`emit_joints` writes them in ``JOINT_ORDER``, which
        fixes the order of the plant's actuators (Drake adds one per joint with an effort
        limit, in the order of the file)."""
        self._joints[name] = (parent, child, axis, lower, upper, effort, gains, mimic)

    def emit_joints(self):
        for name in JOINT_ORDER:
            self._revolute(name, *self._joints.pop(name))
        assert not self._joints, f"joints missing from JOINT_ORDER: {sorted(self._joints)}"

    def _revolute(self, name, parent, child, axis, lower, upper, effort, gains, mimic):
        joint = ET.SubElement(self.model, "joint", name=name, type="revolute")
        ET.SubElement(joint, "parent").text = parent
        ET.SubElement(joint, "child").text = child
        axis_element = ET.SubElement(joint, "axis")
        ET.SubElement(axis_element, "xyz").text = _fmt(*axis)
        limit = ET.SubElement(axis_element, "limit")
        ET.SubElement(limit, "lower").text = _fmt(lower)
        ET.SubElement(limit, "upper").text = _fmt(upper)
        # Drake adds a joint actuator for every joint with a non-zero effort limit.
        ET.SubElement(limit, "effort").text = _fmt(effort if effort is not None else 0.0)
        if gains is not None:
            ET.SubElement(joint, "drake:controller_gains", p=_fmt(gains[0]), d=_fmt(gains[1]))
        if mimic is not None:
            ET.SubElement(joint, "drake:mimic", joint=mimic, multiplier="1", offset="0")
        return joint

    def fixed(self, name, parent, child):
        joint = ET.SubElement(self.model, "joint", name=name, type="fixed")
        ET.SubElement(joint, "parent").text = parent
        ET.SubElement(joint, "child").text = child

    def filter_group(self, name, members, ignored):
        group = ET.SubElement(self.model, "drake:collision_filter_group", name=name)
        for member in members:
            ET.SubElement(group, "drake:member").text = member
        for other in ignored:
            ET.SubElement(group, "drake:ignored_collision_filter_group").text = other

    # --- the hand --------------------------------------------------------------------
    def build(self) -> str:
        p = self.p
        palm, finger, mass = p.palm, p.finger, p.mass
        pad, shell = p.contact.pad, p.contact.shell
        lock = p.lock

        # Housing: M (the mounting plate) up to the underside of the palm plate.
        housing_top = palm.mount_to_palm_m - palm.plate_thickness_m
        housing = _Box((-palm.housing_length_x_m / 2, palm.housing_length_x_m / 2),
                       (-palm.housing_width_y_m / 2, palm.housing_width_y_m / 2), (0.0, housing_top))
        housing_kg = (mass.total_kg - mass.palm_plate_kg - 2 * mass.movable_finger_base_kg
                      - 3 * (finger.link1_mass_kg + finger.link2_mass_kg))
        base = self.link("hand_base", "__model__", housing_kg, housing.centre, housing.size)
        self.box(base, "hand_base_shell", housing, _HOUSING, shell)
        self.frame("hand_mount", "hand_base")

        # Palm plate: body frame H on its top surface.
        self.frame("hand_palm_origin", "hand_base", (0, 0, palm.mount_to_palm_m))
        half_x, half_y = palm.length_x_m / 2, palm.width_y_m / 2
        plate = _Box((-half_x, half_x), (-half_y, half_y), (-palm.plate_thickness_m, 0.0))
        palm_link = self.link("hand_palm", "hand_palm_origin", mass.palm_plate_kg, plate.centre, plate.size)
        self.crowned_pad(palm_link, "hand_palm_pad", _Box(plate.x, plate.y, (-finger.pad_thickness_m, 0.0)), "palm_pad",
                         2, 0, _PAD_RUBBER, pad)
        self.box(palm_link, "hand_palm_shell",
                 _Box(plate.x, plate.y, (-palm.plate_thickness_m, -finger.pad_thickness_m)), _BLACK_ANODISED, shell)
        self.fixed("hand_palm_weld", "hand_base", "hand_palm")
        self.frame("hand_palm_tactile", "hand_palm")

        # Thumb: fixed base, joint-1 axis along H y, closing towards +x.
        half_t = finger.thickness_m / 2
        w1 = finger.width_base_m
        self.frame("hand_thumb_knuckle", "hand_palm", (palm.thumb_joint1_x_m, 0, palm.joint1_height_m))
        knuckle_block = _Box((palm.thumb_joint1_x_m - half_t, palm.thumb_joint1_x_m + half_t),
                             (-w1 / 2, w1 / 2), (0.0, palm.joint1_height_m - half_t))
        self.box(palm_link, "hand_thumb_base_shell", knuckle_block, _BLACK_ANODISED, shell)
        self.cylinder_y(palm_link, "hand_thumb_knuckle_visual",
                        (palm.thumb_joint1_x_m, 0, palm.joint1_height_m), half_t, w1, _BLACK_ANODISED)
        self._finger("thumb", "hand_palm", "hand_thumb_knuckle")

        # Movable fingers: a base body turning about a palm-normal lobe axis; joint 1 sits
        # r behind the lobe (away from the closing direction).
        r = palm.movable_joint1_offset_m
        for name, y_sign, axis_z in (("finger_a", +1, +1), ("finger_b", -1, -1)):
            lobe = f"hand_{name}_lobe"
            self.frame(lobe, "hand_palm", (palm.movable_lobe_x_m, y_sign * palm.movable_lobe_y_m, 0), (0, 0, math.pi))
            base_block = _Box((-r - half_t, half_t), (-w1 / 2, w1 / 2), (0.0, palm.joint1_height_m - half_t))
            base_link = self.link(f"hand_{name}_base", lobe, mass.movable_finger_base_kg, base_block.centre,
                                  base_block.size)
            self.box(base_link, f"hand_{name}_base_shell", base_block, _BLACK_ANODISED, shell)
            self.cylinder_z(base_link, f"hand_{name}_lobe_visual", (0, 0, 0.5 * (palm.joint1_height_m - half_t)),
                            w1 / 2, palm.joint1_height_m - half_t, _BLACK_ANODISED)
            self.cylinder_y(base_link, f"hand_{name}_knuckle_visual", (-r, 0, palm.joint1_height_m), half_t, w1,
                            _BLACK_ANODISED)
            gains = None
            effort = None
            mimic = None
            if name == "finger_a":
                gains = (lock.palm_stiffness_Nm_per_rad, lock.palm_damping_Nm_s_per_rad)
                effort = p.palm_drive.static_limit_Nm
            else:
                mimic = "hand_palm_joint_a"
            self.revolute(f"hand_palm_joint_{name[-1]}", "hand_palm", f"hand_{name}_base", (0, 0, axis_z),
                          palm.palm_dof_min_rad, palm.palm_dof_max_rad, effort, gains, mimic)
            self.frame(f"hand_{name}_knuckle", f"hand_{name}_base", (-r, 0, palm.joint1_height_m))
            self._finger(name, f"hand_{name}_base", f"hand_{name}_knuckle")

        self.emit_joints()

        # Collisions: nothing inside the hand collides except different fingers' links
        # (the pinch mode squeezes the movable fingers' side faces together).
        finger_groups = [f"hand_{f}_links" for f in FINGERS]
        self.filter_group("hand_palm_and_bases",
                          ["hand_base", "hand_palm", "hand_finger_a_base", "hand_finger_b_base"],
                          ["hand_palm_and_bases", *finger_groups])
        for f, group in zip(FINGERS, finger_groups):
            self.filter_group(group, [f"hand_{f}_link1", f"hand_{f}_link2"], [group])

        ET.indent(self.sdf, space="  ")
        header = ('<?xml version="1.0"?>\n'
                  "<!-- GENERATED by `python -m hand_drake.hand.upenn_hand_sdf` from "
                  "hand_drake/params/upenn_hand.py: do not edit by hand. -->\n")
        return header + ET.tostring(self.sdf, encoding="unicode") + "\n"

    def _finger(self, name, parent_link, knuckle_frame):
        p, f, lock = self.p, self.p.finger, self.p.lock
        pad, shell = p.contact.pad, p.contact.shell
        half_t, pad_t = f.thickness_m / 2, f.pad_thickness_m
        w1, w2 = f.width_base_m, f.width_tip_m
        l1, l2, tip_r = f.link1_length_m, f.link2_length_m, f.tip_radius_m
        # The pads leave the knuckles (within a half thickness of an axis) to the shells.
        pad_x = (half_t - pad_t, half_t)

        link1 = f"hand_{name}_link1"
        body1 = _Box((-half_t, half_t), (-w1 / 2, w1 / 2), (0.0, l1))
        lk1 = self.link(link1, knuckle_frame, f.link1_mass_kg, body1.centre, body1.size)
        self.box(lk1, f"hand_{name}_link1_back", _Box((-half_t, half_t - pad_t), body1.y, body1.z), _BLACK_ANODISED,
                 shell)
        self.crowned_pad(lk1, f"hand_{name}_link1_pad", _Box(pad_x, body1.y, (half_t / 2, l1 - half_t / 2)),
                         "link1_pad", 0, 2, _PAD_RUBBER, pad)
        self.revolute(f"hand_{name}_joint_1", parent_link, link1, (0, 1, 0), f.joint1_open_rad, f.joint1_closed_rad,
                      p.joint1_static_limit_Nm, (lock.joint1_stiffness_Nm_per_rad, lock.joint1_damping_Nm_s_per_rad))
        self.frame(f"hand_{name}_link1_tactile", link1, (half_t, 0, l1 / 2), _TACTILE_RPY)

        self.frame(f"hand_{name}_joint2_frame", link1, (0, 0, l1))
        link2 = f"hand_{name}_link2"
        body2 = _Box((-half_t, half_t), (-w2 / 2, w2 / 2), (0.0, l2))
        lk2 = self.link(link2, f"hand_{name}_joint2_frame", f.link2_mass_kg, body2.centre, body2.size)
        tip_centre_z = l2 - tip_r
        flat_start_z = tip_centre_z - f.fingertip_flat_length_m
        self.box(lk2, f"hand_{name}_link2_back", _Box((-half_t, half_t - pad_t), body2.y, (0.0, tip_centre_z)),
                 _BLACK_ANODISED, shell)
        self.crowned_pad(lk2, f"hand_{name}_link2_pad", _Box(pad_x, body2.y, (half_t / 2, flat_start_z)),
                         "link2_pad", 0, 2, _PAD_RUBBER, pad)
        self.crowned_pad(lk2, f"hand_{name}_tip_pad", _Box(pad_x, body2.y, (flat_start_z, tip_centre_z)),
                         "tip_pad", 0, 2, _PAD_RUBBER, pad)
        self.crowned_tip(lk2, f"hand_{name}_tip", (half_t - tip_r, 0, tip_centre_z), tip_r, w2, _PAD_RUBBER, pad,
                         "tip")
        self.revolute(f"hand_{name}_joint_2", link1, link2, (0, 1, 0), f.joint2_open_rad, f.joint2_closed_rad,
                      p.joint2_static_limit_Nm, (lock.joint2_stiffness_Nm_per_rad, lock.joint2_damping_Nm_s_per_rad))
        # Tactile and force/moment frames: x along the link, z out of the palmar surface.
        self.frame(f"hand_{name}_tip_tactile", link2, (half_t - tip_r, 0, tip_centre_z), _TACTILE_RPY)
        self.frame(f"hand_{name}_tip_ft", link2, (0, 0, flat_start_z), _TACTILE_RPY)


def _convex_obj(points) -> str:
    """Wavefront OBJ text of the convex hull of ``points`` (n × 3, m)."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    used = sorted(set(hull.simplices.ravel()))
    index = {v: i + 1 for i, v in enumerate(used)}
    centre = points[used].mean(axis=0)
    lines = [f"v {_fmt(*points[v])}" for v in used]
    for a, b, c in hull.simplices:
        normal = np.cross(points[b] - points[a], points[c] - points[a])
        if normal @ (points[a] - centre) < 0:
            b, c = c, b  # outward winding
        lines.append(f"f {index[a]} {index[b]} {index[c]}")
    return "\n".join(lines) + "\n"


def generate_model(params: UPennHandParams | None = None):
    """(SDF text, {mesh name: OBJ text}) for ``params`` (default: the thesis' hand)."""
    writer = _SdfWriter(params or UPennHandParams())
    return writer.build(), dict(writer.meshes)


def generate_sdf(params: UPennHandParams | None = None) -> str:
    """The UPenn Hand SDF text for ``params`` (default: the thesis' hand)."""
    return generate_model(params)[0]


def mesh_path(name: str) -> Path:
    return model_path().parent / MESH_DIR / f"{name}.obj"


def model_path() -> Path:
    return MODELS_DIR / MODEL_RELATIVE_PATH


def main() -> int:
    sdf, meshes = generate_model()
    for name, text in meshes.items():
        print(f"wrote {atomic_write_text(mesh_path(name), text)}")
    print(f"wrote {atomic_write_text(model_path(), sdf)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
