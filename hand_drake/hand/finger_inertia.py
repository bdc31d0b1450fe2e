"""The joint-space mass matrix of one UPenn Hand finger (a planar two-link arm).

The finger drive (:mod:`hand_drake.hand.clutch_state_machine`) counts the links it drives
rigidly as part of the motor's inertia and needs their mass matrix to tell the external part
of a measured worm torque (contact, gravity) from what accelerating the links took.
"""

from __future__ import annotations

import math


class FingerInertia:
    """The finger's joint-space mass matrix: a planar two-link arm with the model's box
    links (``upenn_hand_sdf``), kg·m², about the parallel joint axes (joint 1 at the
    knuckle, joint 2 between the links)."""

    def __init__(self, finger_geometry):
        f = finger_geometry
        self._l1 = f.link1_length_m
        self._m2 = f.link2_mass_kg
        self._c2 = 0.5 * f.link2_length_m
        link1 = f.link1_mass_kg * ((f.thickness_m ** 2 + f.link1_length_m ** 2) / 12.0
                                   + (0.5 * f.link1_length_m) ** 2)
        self._m22 = f.link2_mass_kg * (f.thickness_m ** 2 + f.link2_length_m ** 2) / 12.0 + self._m2 * self._c2 ** 2
        self._m11_fixed = link1 + self._m22 + self._m2 * self._l1 ** 2

    def matrix(self, q2: float):
        """(M11, M12, M22), kg·m², at joint-2 angle ``q2`` (rad, 0 = link 2 straight on
        link 1)."""
        coupling = self._m2 * self._l1 * self._c2 * math.cos(q2)
        return self._m11_fixed + 2.0 * coupling, self._m22 + coupling, self._m22
