"""Where the palm goes before a reach: the pre-grasp pose for an approach angle.

The thesis' planner changes the *approach angle* between attempts (ch. 5, Figs. 20–22):
in the plane of the fingers, the object is met from a direction rotated 5° further each
time. In 3-D that plane is the fingers' flexion plane (H's x–z plane), so the approach
angle turns the palm about the axis normal to that plane through the object:

* ``side`` approach (cylindrical mode: the object stands on the table and is met at its
  grasp height): the palm normal z_H is horizontal, H's y axis points up, and the approach
  angle φ turns the approach direction about W's z, from the line pointing from the arm's
  base to the object. The flexion plane is horizontal — exactly the plane of ch. 5.
* ``top`` approach (spherical, tip, hook, pinch): the palm faces down (z_H = −z_W) and φ
  turns the palm about W's z (H's x from W's x).

The supervisor knows the object only approximately (the thesis' "approximate spatial
location", e.g. from vision): a centre, a height and a bounding radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hand_drake.errors import InputError
from hand_drake.grasp.finger_sweep import (fingertip_depth_m, free_closing_angles, joint2_point, knuckles_H,
                                           link2_palmar_normal, link2_palmar_point)
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.setup import HOOK_PRESHAPE_Q1_RAD, PINCH_PRESHAPE_Q1_RAD
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle
from hand_drake.units import CM

SIDE_APPROACH_MODES = ("cylindrical",)
TOP_APPROACH_MODES = ("spherical", "tip", "hook", "pinch")


@dataclass(frozen=True)
class ApproachPlan:
    """A pre-grasp palm pose and the straight reach that follows it.

    ``X_WH`` (4×4) is the palm pose at the start of the reach, ``direction_W`` the unit
    reach direction (= the palm normal z_H), ``max_distance_m`` how far the reach may go
    before it has met nothing (a failure), ``depth_reach_m`` how far a reach that ends at
    a depth goes (None for a reach that ends on contact).
    """

    kind: str
    approach_angle_deg: float
    X_WH: np.ndarray
    direction_W: np.ndarray
    max_distance_m: float
    depth_reach_m: float | None = None


def approach_kind(mode: str) -> str:
    if mode in SIDE_APPROACH_MODES:
        return "side"
    if mode in TOP_APPROACH_MODES:
        return "top"
    raise InputError(f"mode must be one of {', '.join(SIDE_APPROACH_MODES + TOP_APPROACH_MODES)}; got {mode!r}")


# Choices for the hook (a passive grip, ch. 3: "the fingers act as a hook"): the movable
# fingers are pre-curled into hooks whose link 2 rises gently towards the fingertip; the
# palm comes down beside the handle, beyond the fingertips by HOOK_CLEARANCE_M, with a
# handle up to HOOK_HANDLE_DIAMETER_M thick passing HOOK_CLEARANCE_M above them; it slides
# the hooks under the handle until the handle is over link 2's fingertip array,
# HOOK_SEAT_ALONG_LINK2_M from joint 2; and rises until the arrays carry the handle.
HOOK_HANDLE_DIAMETER_M = 2.0 * CM
HOOK_CLEARANCE_M = 0.5 * CM
HOOK_BEYOND_TIPS_M = 1.5 * CM
HOOK_SEAT_ALONG_LINK2_M = 3.8 * CM


@dataclass(frozen=True)
class HookEntry:
    """Where the hook meets its handle, in H (m): the handle's axis starts at
    ``start_x_H`` (beyond the fingertips) with its top ``top_depth_m`` below the palm, and
    slides to ``seat_x_H`` (over the fingertip arrays)."""

    start_x_H: float
    seat_x_H: float
    top_depth_m: float

    @property
    def slide_m(self) -> float:
        return self.start_x_H - self.seat_x_H


def hook_entry(hand: UPennHandParams = UPennHandParams()) -> HookEntry:
    """The hook's entry (:class:`HookEntry`) for the pre-curled movable fingers."""
    f = hand.finger
    knuckle, direction = knuckles_H(grasp_mode_palm_angle("hook"), hand)[1]
    q1, q2 = free_closing_angles(HOOK_PRESHAPE_Q1_RAD - f.joint1_open_rad, hand)
    radius = 0.5 * HOOK_HANDLE_DIAMETER_M
    tip = link2_palmar_point(q1, q2, f.link2_length_m - f.tip_radius_m, hand)  # the hook's highest point
    tip_far_u = float(tip[0]) + f.tip_radius_m
    seat = link2_palmar_point(q1, q2, HOOK_SEAT_ALONG_LINK2_M, hand) + radius * link2_palmar_normal(q1, q2)
    start_u = tip_far_u + HOOK_BEYOND_TIPS_M + radius
    top_v = float(tip[1]) - HOOK_CLEARANCE_M - HOOK_HANDLE_DIAMETER_M
    x0 = float(knuckle @ direction)
    return HookEntry(start_x_H=x0 + start_u, seat_x_H=x0 + float(seat[0]),
                     top_depth_m=hand.palm.joint1_height_m + top_v)


# Choice: the lateral pinch puts the object's mid-height this far above the pre-curled
# fingers' joint-2 axes, where both links' side faces stand (ch. 3, Fig. 8).
PINCH_ABOVE_JOINT2_M = 0.25 * CM
# Choice: fingertip grips aim the fingertips this far above the object's mid-height: two
# opposed fingertips then hold the centre of mass below the line between them (a hanging
# pendulum, not an inverted one).
FINGERTIP_ABOVE_MIDDLE_M = 0.3 * CM
# Choice: ... but never with the palm less than this above the object's top.
FINGERTIP_PALM_ABOVE_TOP_MIN_M = 1.0 * CM


def grasp_centre_x_H(mode: str, hand: UPennHandParams = UPennHandParams()) -> float:
    """Where along H's x the object's centre should sit for ``mode`` (m).

    * cylindrical: midway between the thumb's and the movable fingers' joint-1 axes, so
      that opposing fingers meet it at equal joint angles;
    * spherical, tip: where the fingers' flexion planes meet. A movable finger's plane
      contains its lobe axis (x_l, ±y_l) and its closing direction, turned by ψ from −x;
      the thumb's plane is y = 0; they meet at x = x_l − y_l·cot ψ (at ψ = 90° the
      movable fingers close along ∓y through x = x_l);
    * hook (ψ = 180°, every finger closing towards +x): the handle beyond the pre-curled
      movable fingers' tips (:func:`hook_entry`);
    * pinch: under the pre-curled movable fingers' joint-2 axes.
    """
    palm = hand.palm
    if mode == "cylindrical":
        return 0.5 * (palm.thumb_joint1_x_m + palm.movable_lobe_x_m + palm.movable_joint1_offset_m)
    psi = grasp_mode_palm_angle(mode)
    if mode == "spherical":
        return palm.movable_lobe_x_m - palm.movable_lobe_y_m / math.tan(psi)
    if mode == "hook":
        return hook_entry(hand).start_x_H
    if mode == "pinch":
        knuckle, direction = knuckles_H(0.0, hand)[1]
        return float(knuckle[0] + joint2_point(PINCH_PRESHAPE_Q1_RAD, hand)[0] * direction[0])
    return palm.movable_lobe_x_m


def depth_reach_target_m(mode: str, behaviour, estimate: ObjectEstimate,
                         hand: UPennHandParams = UPennHandParams()) -> float:
    """For a reach that ends at a depth (top approaches): how far below the palm the
    object's top is when the palm stops (m).

    * fingertip grips: the flexing fingertips, closing freely, meet the object (its
      estimated radius from the centre) ``FINGERTIP_ABOVE_MIDDLE_M`` above its mid-height,
      or, for an object taller than that allows, with the palm
      ``FINGERTIP_PALM_ABOVE_TOP_MIN_M`` above its top;
    * hook: the handle's top passes over the pre-curled fingertips (:func:`hook_entry`);
    * lateral pinch: mid-height ``PINCH_ABOVE_JOINT2_M`` above the pre-curled fingers'
      joint-2 axes.
    """
    half = 0.5 * estimate.height_m
    if behaviour.grip == "hook":
        return hook_entry(hand).top_depth_m
    if behaviour.grip == "lateral_pinch":
        joint2_depth = hand.palm.joint1_height_m + joint2_point(PINCH_PRESHAPE_Q1_RAD, hand)[1]
        return float(joint2_depth - PINCH_ABOVE_JOINT2_M - half)
    centre = np.array([grasp_centre_x_H(mode, hand), 0.0])
    depths = []
    for use, (knuckle, direction) in zip(behaviour.flex_fingers, knuckles_H(grasp_mode_palm_angle(mode), hand)):
        if use:
            reach = float((centre - knuckle) @ direction) - estimate.radius_m
            depths.append(fingertip_depth_m(reach, hand))
    # An object taller than the fingertips reach is met near its top, the palm just above it.
    return max(FINGERTIP_PALM_ABOVE_TOP_MIN_M, float(np.mean(depths)) + FINGERTIP_ABOVE_MIDDLE_M - half)


def _rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def plan_approach(estimate: ObjectEstimate, mode: str, approach_angle_deg: float, *,
                  X_WA: np.ndarray = np.eye(4), clearance_m: float = 0.04,
                  reach_margin_m: float = 0.02, target_depth_m: float | None = None,
                  roll_deg: float = 0.0, hand: UPennHandParams = UPennHandParams()) -> ApproachPlan:
    """The pre-grasp palm pose ``clearance_m`` outside the object's bounding radius (side)
    or above its top (top), facing it, and a reach that may pass the estimate's far side
    (side) or mid-height (top) by ``reach_margin_m``. ``X_WA`` is the arm base's pose (the
    base→object line of the side approach starts at its origin). For a top approach
    whose reach ends at a depth, ``target_depth_m`` is how far below the palm the
    object's top should end (:func:`depth_reach_target_m`): the approach then starts that
    much higher, and the reach travels ``clearance_m``. ``roll_deg`` turns the palm about
    its normal z_H (a side approach at 180° has y_H down: the same grasp of a standing
    object, mirrored)."""
    kind = approach_kind(mode)
    phi = math.radians(approach_angle_deg)
    center = np.asarray(estimate.center_W, dtype=float)
    R = np.eye(3)
    depth_reach = None
    if kind == "side":
        base_to_object = center[:2] - np.asarray(X_WA)[:2, 3]
        if np.linalg.norm(base_to_object) < 1e-6:
            raise InputError("object estimate is at the arm's base: no side approach direction")
        azimuth = math.atan2(base_to_object[1], base_to_object[0]) + phi
        z_H = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
        y_H = np.array([0.0, 0.0, 1.0])
        x_H = np.cross(y_H, z_H)
        grasp_point = center + np.array([0.0, 0.0, estimate.grasp_height_m])
        start = grasp_point - z_H * (estimate.radius_m + clearance_m)
        max_distance = clearance_m + 2.0 * estimate.radius_m + reach_margin_m
    else:
        z_H = np.array([0.0, 0.0, -1.0])
        y_H = _rot_z(phi) @ np.array([0.0, -1.0, 0.0])
        x_H = np.cross(y_H, z_H)
        top = center + np.array([0.0, 0.0, estimate.height_m])
        start = top - z_H * (clearance_m + (target_depth_m or 0.0))
        # Past the estimated object's mid-height the palm would have met it: a reach that
        # got that far has found nothing (and has kept the fingers off the table).
        max_distance = clearance_m + 0.5 * estimate.height_m + reach_margin_m
        if target_depth_m is not None:
            depth_reach = clearance_m
    if roll_deg:
        c, s = math.cos(math.radians(roll_deg)), math.sin(math.radians(roll_deg))
        x_H, y_H = c * x_H + s * y_H, -s * x_H + c * y_H
    # Put the object's centre where this mode's fingers meet (grasp_centre_x_H).
    start = start - x_H * grasp_centre_x_H(mode, hand)
    R[:, 0], R[:, 1], R[:, 2] = x_H, y_H, z_H
    X_WH = np.eye(4)
    X_WH[:3, :3], X_WH[:3, 3] = R, start
    return ApproachPlan(kind, float(approach_angle_deg), X_WH, z_H.copy(), float(max_distance),
                        None if depth_reach is None else float(max(0.0, depth_reach)))


def X_EH(hand: UPennHandParams = UPennHandParams()) -> np.ndarray:
    """Palm pose in the PUMA flange frame: the hand's mounting plate M is welded to E with
    the identity, and the palm H is ``mount_to_palm_m`` (8.0 cm, App. A) along M's z."""
    X = np.eye(4)
    X[2, 3] = hand.palm.mount_to_palm_m
    return X


def flange_target(X_WH: np.ndarray, X_WA: np.ndarray = np.eye(4),
                  hand: UPennHandParams = UPennHandParams()) -> np.ndarray:
    """X_AE for a palm pose X_WH."""
    return np.linalg.inv(X_WA) @ X_WH @ np.linalg.inv(X_EH(hand))
