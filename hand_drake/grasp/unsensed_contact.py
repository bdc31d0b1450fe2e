"""Contact a finger makes where no tactile array senses it, inferred from the clutch.

ch. 5's flex closes "until contact is made with both joints", and the clutch itself says
when link 1 has met something: joint 1 stops while the motor turns on (breakaway, ch. 4),
which the encoder and the joint-1 potentiometer show as clutch memory,
θ̂/G1 − (q̂1 − q1_open) (:func:`hand_drake.control.slip_inference.clutch_memory_rad`). The
arrays do not cover the whole of a link (App. C gives the joint-one array 72 taxels, 6 × 12
at 2.5 mm: 3.0 cm of link 1's 5.2 cm pad; link 2's proximal 2.7 cm carries none), so a
corner or a narrow face can stop a finger where nothing is sensed. Such a finger is on the
object, but where on its unsensed surface is not known: the closure test then places its
contact at each unsensed stretch in turn (its midpoint, normal to the palmar surface) and
calls the grasp stable only if it is stable wherever the contact lies.
"""

from __future__ import annotations

import numpy as np

from hand_drake.control.slip_inference import clutch_memory_rad
from hand_drake.params.upenn_hand import FingerGeometry

# Clutch memory (joint-1 rad, 3°) that says joint 1 was stopped while the motor turned
# on: thousands of encoder counts / G1 and far beyond the joint lock's deflection (≈ 3e-5
# rad), so only a breakaway makes it.
BROKEN_AWAY_MEMORY_RAD = 3.0 * np.pi / 180.0
# A joint 1 within this (rad, 2°) of its closed stop has closed onto the stop, not the object.
CLOSED_STOP_MARGIN_RAD = 2.0 * np.pi / 180.0


def unsensed_points_K(finger: FingerGeometry, link: int, array_length_m: float) -> list:
    """Where an unsensed contact may lie on ``link`` (1 or 2): the midpoint of each stretch
    of its palmar surface that the link's array (frame K: x along the link towards the tip,
    z out of the palmar surface, origin at the array's centre; ``array_length_m`` along x)
    does not cover, as points in K (m). As the hand's model builds it
    (:mod:`hand_drake.hand.upenn_hand_sdf`), link 1's pad runs from a quarter thickness past
    joint 1 to a quarter thickness short of joint 2, the array centred on it; link 2's flat
    array (K at its centre) starts ``fingertip_flat_length_m`` before the tip's centre of
    curvature, and link 2's shell before it (taken from a quarter thickness past joint 2)
    lies a pad thickness below the pad's surface."""
    clear = 0.25 * finger.thickness_m
    if link == 1:
        pad = finger.link1_length_m - 2.0 * clear
        along = 0.25 * (pad + array_length_m)  # the middle of each uncovered end
        return [np.array([-along, 0.0, 0.0]), np.array([along, 0.0, 0.0])]
    flat_start_from_joint2 = finger.link2_length_m - finger.tip_radius_m - finger.fingertip_flat_length_m
    middle_from_joint2 = 0.5 * (clear + flat_start_from_joint2)
    x_K = middle_from_joint2 - flat_start_from_joint2 - 0.5 * array_length_m
    return [np.array([x_K, 0.0, -finger.pad_thickness_m])]


def stopped_without_sensing(setup, obs) -> np.ndarray:
    """(3,) bool: each flexing finger whose arrays sense nothing while its clutch broke
    away short of the closed stop, i.e. the object stopped it on an unsensed part."""
    f, g = setup.hand.finger, setup.hand.gear_train
    result = np.zeros(3, dtype=bool)
    for i, use in enumerate(setup.behaviour.flex_fingers):
        if not use or obs.finger_contacts[i].any():
            continue
        memory = clutch_memory_rad(float(obs.motor_angle[i]), float(obs.finger_q1[i]), f.joint1_open_rad,
                                   g.joint1_ratio)
        result[i] = memory > BROKEN_AWAY_MEMORY_RAD and obs.finger_q1[i] < f.joint1_closed_rad - CLOSED_STOP_MARGIN_RAD
    return result
