"""The closure primitive's 3-D frictional test on sensed contacts."""

import numpy as np

from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.closure import sensed_closure
from hand_drake.grasp.observation import Observation
from hand_drake.grasp.setup import GraspSetup


def setup(mode="spherical"):
    return GraspSetup(mode=mode, estimate=ObjectEstimate((0.6, 0, 0.3), 0.08, 0.04, 0.04), break_torque_Nm=0.8)


def sphere_contacts(directions):
    """Contacts on a 4 cm sphere at the origin: points on the surface, forces inwards."""
    contacts = []
    for d in directions:
        d = np.asarray(d, float) / np.linalg.norm(d)
        contacts.append((0.04 * d, -d))
    return contacts


def observation(contacts, fingers_touching=(True, True, True)):
    obs = Observation()
    obs.contacts_H = contacts
    obs.link1_contact = np.array(fingers_touching)
    obs.link2_contact = np.array(fingers_touching)
    return obs


def test_three_fingers_and_palm_around_a_sphere_close():
    s = 1 / np.sqrt(3)
    contacts = sphere_contacts([(0, 0, 1), (1, 0, -s), (-0.5, 0.87, -s), (-0.5, -0.87, -s)])
    verdict = sensed_closure(setup(), observation(contacts))
    assert verdict["stable"], verdict["reason"]
    assert verdict["tendon_torque_Nm"] is not None


def test_two_opposed_contacts_cannot_resist_a_twist():
    verdict = sensed_closure(setup(), observation(sphere_contacts([(1, 0, 0), (-1, 0, 0)])))
    assert not verdict["stable"]


def test_contacts_all_on_one_side_do_not_close():
    contacts = sphere_contacts([(0, 0, 1), (0.3, 0, 1), (-0.3, 0.2, 1), (0, -0.3, 1)])
    assert not sensed_closure(setup(), observation(contacts))["stable"]


def test_a_flexing_finger_without_contact_fails():
    s = 1 / np.sqrt(3)
    contacts = sphere_contacts([(0, 0, 1), (1, 0, -s), (-0.5, 0.87, -s), (-0.5, -0.87, -s)])
    verdict = sensed_closure(setup(), observation(contacts, fingers_touching=(True, False, True)))
    assert not verdict["stable"] and "finger_a" in verdict["reason"]


def fingertip_observation(contacts_by_finger, palm_angle=0.0):
    """Observation whose fingertip arrays sense (p_H, n_H) per finger (None: no contact)."""
    obs = Observation()
    obs.palm_angle = palm_angle
    for i, c in enumerate(contacts_by_finger):
        if c is not None:
            obs.link2_contact[i] = True
            obs.link_contacts_H[i][1].append(c)
            obs.contacts_H.append(c)
    return obs


def test_two_opposed_soft_fingertips_close_antipodally():
    # The tip mode's fingers pinch a cube across its faces at y = ±1 cm.
    s = setup("tip")
    obs = fingertip_observation([None, (np.array([0.04, 0.01, 0.11]), np.array([0.0, -1.0, 0.0])),
                                 (np.array([0.04, -0.01, 0.11]), np.array([0.0, 1.0, 0.0]))])
    verdict = sensed_closure(s, obs)
    assert verdict["stable"] and verdict["method"] == "antipodal"
    assert verdict["tendon_torque_Nm"] == [s.squeeze_tendon_torque_Nm] * 3


def test_fingertips_whose_line_leaves_the_friction_cones_do_not_close():
    # Each normal is 30° off the line between the contacts: outside μ = 0.3's 16.7° cone.
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    obs = fingertip_observation([None, (np.array([0.04, 0.01, 0.11]), np.array([0.0, -c, s])),
                                 (np.array([0.04, -0.01, 0.11]), np.array([0.0, c, s]))])
    verdict = sensed_closure(setup("tip"), obs)
    assert not verdict["stable"] and "30.0° off" in verdict["reason"]


def cube_turned_fingertips(palm_down: bool):
    """The plant's contacts of a tip grasp of a 2 cm cube turned +7° about z_H from the
    fingertips (a campaign trial): each pad touches its face with one end, 4.8 mm either
    side of the pads' middle; the palm faces down (z_H = −z_W) or, with ``palm_down``
    False, H = W."""
    obs = fingertip_observation([None, (np.array([0.0448, 0.0097, 0.1136]), np.array([0.0, -0.998, 0.07])),
                                 (np.array([0.0352, -0.0094, 0.1135]), np.array([0.0, 0.998, 0.069]))])
    if palm_down:
        obs.X_AH = np.diag([1.0, -1.0, -1.0, 1.0])  # H turned 180° about x from A (= W here)
    return obs


def test_a_rejected_antipodal_grasp_says_which_way_the_palm_should_turn():
    # The faces are turned +7° about z_H: the palm should turn that way, which is about W's
    # +z when H = W and about W's −z when the palm faces down (the top approach).
    for palm_down, sign in ((False, 1), (True, -1)):
        verdict = sensed_closure(setup("tip"), cube_turned_fingertips(palm_down))
        assert not verdict["stable"] and "27.0° off" in verdict["reason"]
        assert verdict["squaring_turn_sign"] == sign
    # A line turned only in the flexion plane (contacts at different heights) says nothing.
    obs = fingertip_observation([None, (np.array([0.04, 0.01, 0.115]), np.array([0.0, -1.0, 0.0])),
                                 (np.array([0.04, -0.01, 0.105]), np.array([0.0, 1.0, 0.0]))])
    verdict = sensed_closure(setup("tip"), obs)
    assert not verdict["stable"] and verdict["squaring_turn_sign"] is None


def test_a_fingertip_without_contact_fails_the_antipodal_test():
    obs = fingertip_observation([None, (np.array([0.04, 0.01, 0.11]), np.array([0.0, -1.0, 0.0])), None])
    verdict = sensed_closure(setup("tip"), obs)
    assert not verdict["stable"] and "finger_b" in verdict["reason"]


def test_the_pinch_closes_when_the_palm_dof_stops_short_of_meeting():
    from hand_drake.params.upenn_hand import grasp_mode_palm_angle

    meet = grasp_mode_palm_angle("pinch")
    held = sensed_closure(setup("pinch"), fingertip_observation([None] * 3, palm_angle=np.radians(6.0)))
    assert held["stable"] and held["method"] == "pinch"
    empty = sensed_closure(setup("pinch"), fingertip_observation([None] * 3, palm_angle=meet - np.radians(0.5)))
    assert not empty["stable"] and "on nothing" in empty["reason"]


def test_the_hook_holds_when_the_handle_rests_on_link_2_facing_up():
    # Palm down (H's z = −W's z): the pre-curled link 2 (q1 + q2 = 95°) faces up.
    s = GraspSetup(mode="hook", estimate=ObjectEstimate((0.6, 0, 0.3), 0.13, 0.08, 0.06), break_torque_Nm=0.8)
    obs = fingertip_observation([None, (np.array([0.10, 0.025, 0.045]), np.array([0.0, 0.0, 1.0])),
                                 (np.array([0.10, -0.025, 0.045]), np.array([0.0, 0.0, 1.0]))],
                                palm_angle=np.pi)
    obs.X_AH = np.diag([1.0, -1.0, -1.0, 1.0])
    obs.finger_q1[:] = np.radians(39.0)
    obs.finger_q2[:] = np.radians(56.0)
    verdict = sensed_closure(s, obs)
    assert verdict["stable"] and verdict["method"] == "hook"
    # Palm up, the same hooks would face down and carry nothing.
    obs.X_AH = np.eye(4)
    assert not sensed_closure(s, obs)["stable"]
    # Nothing on finger_a's hook.
    obs.X_AH = np.diag([1.0, -1.0, -1.0, 1.0])
    obs.link2_contact[1] = False
    assert not sensed_closure(s, obs)["stable"]
