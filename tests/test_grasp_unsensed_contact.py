"""A finger stopped by the object where no array senses it (grasp/unsensed_contact.py):
the clutch's breakaway tells it, and the closure test judges it wherever it may touch."""

import numpy as np
import pytest

from hand_drake.grasp.closure import sensed_closure
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.observation import Observation
from hand_drake.grasp.primitives.flex_grips import FLEX_BY_GRIP
from hand_drake.grasp.setup import GraspSetup
from hand_drake.grasp.unsensed_contact import stopped_without_sensing, unsensed_points_K
from hand_drake.params.upenn_hand import FingerGeometry, UPennHandParams

FINGER = FingerGeometry()
HAND = UPennHandParams()
G1 = HAND.gear_train.joint1_ratio


def setup(mode="spherical"):
    return GraspSetup(mode=mode, estimate=ObjectEstimate((0.6, 0, 0.3), 0.08, 0.04, 0.04), break_torque_Nm=0.8)


def finger_observation(q1, memory_rad, sensed=(True, True, True)):
    """Every finger at joint-1 angle ``q1`` with clutch memory ``memory_rad`` (joint-1 rad)."""
    obs = Observation()
    obs.finger_q1 = np.full(3, q1)
    obs.motor_angle = np.append(np.full(3, G1 * (q1 - FINGER.joint1_open_rad + memory_rad)), 0.0)
    obs.link1_contact = np.array(sensed)
    obs.link2_contact = np.array(sensed)
    return obs


def test_link_1s_unsensed_places_lie_on_its_pad_beyond_the_array():
    array_m = 12 * 2.5e-3  # App. C: 72 taxels, 12 along the link at 2.5 mm
    points = unsensed_points_K(FINGER, 1, array_m)
    pad_half_m = 0.5 * (FINGER.link1_length_m - 0.5 * FINGER.thickness_m)
    assert sorted(p[0] for p in points) == pytest.approx([-0.0205, 0.0205])
    for p in points:
        assert 0.5 * array_m < abs(p[0]) < pad_half_m and p[1] == p[2] == 0.0


def test_link_2s_unsensed_place_lies_between_joint_2_and_the_flat_array():
    array_m = 9 * 2.5e-3
    (p,) = unsensed_points_K(FINGER, 2, array_m)
    joint2_x_K = -(FINGER.link2_length_m - FINGER.tip_radius_m) + 0.5 * array_m
    assert joint2_x_K < p[0] < -0.5 * array_m
    assert p[2] == pytest.approx(-FINGER.pad_thickness_m)


@pytest.mark.parametrize("q1, memory, sensed, expected", [
    (0.2, 0.3, False, True),        # broke away on the object, nothing sensed
    (0.2, 0.3, True, False),        # ... but the arrays sense it: an ordinary contact
    (0.2, 0.01, False, False),      # joint 1 followed the motor: no breakaway
    (HAND.finger.joint1_closed_rad, 0.3, False, False),  # broke away on its closed stop
])
def test_a_finger_counts_as_stopped_unsensed_only_after_breakaway_short_of_its_stop(q1, memory, sensed, expected):
    obs = finger_observation(q1, memory, sensed=(sensed,) * 3)
    assert list(stopped_without_sensing(setup(), obs)) == [expected] * 3


def sphere_contact(direction, radius=0.04):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    return radius * d, -d


def test_closure_holds_only_if_the_grasp_closes_at_every_unsensed_place():
    s = 1 / np.sqrt(3)
    sensed = [sphere_contact(d) for d in [(0, 0, 1), (1, 0, -s), (-0.5, -0.87, -s)]]
    obs = finger_observation(0.2, 0.3, sensed=(True, False, True))
    obs.contacts_H = sensed
    # finger_a may touch in two places; both close the grasp with the other three.
    obs.unsensed_contacts_H[1] = [sphere_contact((-0.5, 0.87, -s)), sphere_contact((-0.4, 0.9, -0.5))]
    verdict = sensed_closure(setup(), obs)
    assert verdict["stable"], verdict["reason"]
    assert "finger_a at each of its unsensed places" in verdict["reason"]
    # One place (on the sensed contacts' side) would not: the grasp is not judged stable.
    obs.unsensed_contacts_H[1].append(sphere_contact((0.5, 0.0, 0.87)))
    verdict = sensed_closure(setup(), obs)
    assert not verdict["stable"] and "not in force closure" in verdict["reason"]


def test_a_finger_that_did_not_break_away_still_fails_closure_without_contact():
    obs = finger_observation(0.2, 0.0, sensed=(True, False, True))
    obs.contacts_H = [sphere_contact(d) for d in [(0, 0, 1), (1, 0, -0.5), (-0.5, -0.87, -0.5)]]
    obs.unsensed_contacts_H[1] = [sphere_contact((-0.5, 0.87, -0.5))]
    verdict = sensed_closure(setup(), obs)
    assert not verdict["stable"] and "finger_a senses no contact" in verdict["reason"]


def test_the_enveloping_flex_leaves_an_unsensed_stopped_finger_to_closure():
    obs = finger_observation(0.2, 0.3, sensed=(False, True, True))
    contact = FLEX_BY_GRIP["envelop"].contact
    assert contact.failure(setup("cylindrical"), obs) == ""
    assert contact.notes(setup("cylindrical"), obs) == ["thumb broke away on the object where its arrays sense nothing"]
    # Without the breakaway it is a stall on nothing sensed, as before.
    assert "thumb stalled without sensing contact" == contact.failure(setup("cylindrical"),
                                                                      finger_observation(0.2, 0.0, (False, True, True)))
    # A fingertip grip must still sense its fingertips.
    assert "stalled without sensing contact" in FLEX_BY_GRIP["fingertip"].contact.failure(
        setup("tip"), finger_observation(0.2, 0.3, (False, False, False)))
