"""flex on synthetic observations, grip by grip: the motor commands, co-control of the arm,
and when (and why) it ends."""

import math

import numpy as np
import pytest

from hand_drake.grasp.approach import X_EH
from hand_drake.control.hand_commands import MotorCommand
from hand_drake.puma.kinematics import flange_pose
from tests.grasp_synthetic import TICK_S, Run, grasp_joints, make_setup, observe, palm_pose

BOTH = dict(link1_contact=[True] * 3, link2_contact=[True] * 3)


def _flex(mode="cylindrical"):
    return Run("flex", setup=make_setup(mode)).start(observe(0.0, palm_contact=True))


def _envelop_to_stall(run, **contacts):
    """Closing at speed, slowing on the object, then three still ticks: the outcome."""
    assert run.step(observe(0.028, motor_speed=[150.0] * 3 + [0], palm_contact=True, **contacts)) is None
    assert run.step(observe(0.056, motor_speed=[50.0] * 3 + [0], palm_contact=True, **contacts)) is None
    outcome = None
    for t in (0.084, 0.112, 0.140):
        assert outcome is None
        outcome = run.step(observe(t, palm_contact=True, **contacts))
    return outcome


def test_an_enveloping_flex_closes_at_speed_then_presses_until_every_finger_stalls():
    run = _flex()
    st = run.setup.settings
    assert run.motors[:3] == (MotorCommand("velocity", st.flex_speed_rad_per_s),) * 3
    assert run.motors[3] == run.setup.initial_hand_command().motors[3]
    assert run.step(observe(0.028, motor_speed=[150.0, 150.0, 150.0, 0], palm_contact=True)) is None
    # finger_a slows on the object: it presses with the motor torque that breaks joint 1 away.
    assert run.step(observe(0.056, motor_speed=[150.0, 50.0, 150.0, 0], palm_contact=True)) is None
    assert run.motors[1] == MotorCommand("torque", run.setup.flex_motor_torque_Nm)
    assert run.motors[0].mode == "velocity" and run.motors[2].mode == "velocity"
    outcome = _envelop_to_stall(run, **BOTH)
    assert outcome.success and outcome.detail == "every flexing finger touches with both links"
    assert run.motors[:3] == (MotorCommand("torque", run.setup.flex_motor_torque_Nm),) * 3
    [record] = run.seq.contact_points_H
    assert record["attempt"] == 1 and record["approach_angle_deg"] == 0.0


def test_a_finger_that_starts_slow_has_not_met_the_object_yet():
    run = _flex()
    for t in (0.028, 0.056, 0.084, 0.112):
        assert run.step(observe(t, palm_contact=True, **BOTH)) is None
    assert run.motors[0].mode == "velocity"


def test_an_enveloping_flex_without_link_1_on_the_object_leaves_it_to_the_closure_test():
    run = _flex()
    outcome = _envelop_to_stall(run, link2_contact=[True] * 3)
    assert outcome.success
    assert outcome.detail == ("only link 2 of thumb touched: the object is too far or too small for an enveloping "
                              "grasp; the closure test judges the grasp")
    assert len(run.seq.contact_points_H) == 1


def test_an_enveloping_flex_fails_when_a_finger_senses_nothing():
    outcome = _envelop_to_stall(_flex(), link1_contact=[False, True, True])
    assert not outcome.success and outcome.detail == "thumb stalled without sensing contact"


def test_a_finger_that_closes_fully_on_nothing_fails_the_flex():
    run = _flex()
    closed = run.setup.hand.finger.joint1_closed_rad - math.radians(1)
    outcome = run.step(observe(0.5, motor_speed=[150.0] * 3 + [0], finger_q1=[closed, 0.3, 0.3],
                               palm_contact=True, link1_contact=[False, True, True]))
    assert not outcome.success and outcome.detail == "thumb closed fully without touching anything"


def test_fingers_closing_on_nothing_after_a_reach_that_met_nothing_end_the_grasp():
    run = _flex()
    run.seq.palm_met_object = False
    closed = run.setup.hand.finger.joint1_closed_rad - math.radians(1)
    outcome = run.step(observe(0.5, motor_speed=[150.0] * 3 + [0], finger_q1=[closed, 0.3, 0.3]))
    assert not outcome.success and outcome.ends_program
    assert outcome.detail.endswith("there is no object where the estimate puts it")


def test_a_flex_that_never_stalls_times_out():
    run = _flex()
    outcome, t = run.until_done(lambda t: observe(t, motor_speed=[150.0] * 3 + [0], palm_contact=True))
    assert not outcome.success and outcome.detail == "fingers still moving after 3 s"
    assert t == pytest.approx(run.setup.settings.flex_timeout_s, abs=TICK_S + 1e-9)


def _palm_of(q):
    return flange_pose(q) @ X_EH()


Q = grasp_joints()


def test_co_control_shifts_the_palm_towards_the_side_whose_finger_closes_further():
    run = Run("flex").start(observe(0.0, q=Q, palm_contact=True))
    X_AH0 = palm_pose(Q)
    # The thumb (−x) closed 0.5 rad further than the movable fingers: the object is towards +x.
    run.step(observe(0.028, q=Q, motor_speed=[150.0] * 3 + [0], finger_q1=[0.7, 0.2, 0.2], palm_contact=True))
    assert run.arm.mode == "joint"
    shift = _palm_of(np.array(run.arm.q_target_rad))[:3, 3] - X_AH0[:3, 3]
    np.testing.assert_allclose(shift, 0.02 * 0.5 * X_AH0[:3, 0], atol=1e-6)
    # Balanced again: back to the start.
    run.step(observe(0.056, q=Q, motor_speed=[150.0] * 3 + [0], finger_q1=[0.4, 0.4, 0.4], palm_contact=True))
    np.testing.assert_allclose(_palm_of(np.array(run.arm.q_target_rad))[:3, 3], X_AH0[:3, 3], atol=1e-6)


def test_co_control_follows_the_object_with_the_palm_when_the_palm_loses_touch():
    run = Run("flex").start(observe(0.0, q=Q, palm_contact=True))
    X_AH0 = palm_pose(Q)
    for k in range(1, 4):
        run.step(observe(k * TICK_S, q=Q, motor_speed=[150.0] * 3 + [0], palm_contact=False))
        shift = _palm_of(np.array(run.arm.q_target_rad))[:3, 3] - X_AH0[:3, 3]
        np.testing.assert_allclose(shift, k * run.setup.settings.palm_follow_step_m * X_AH0[:3, 2], atol=1e-6)


def test_a_fingertip_flex_closes_the_movable_fingers_in_the_force_servo():
    run = _flex("tip")
    assert run.motors[0] == run.setup.initial_hand_command().motors[0]  # the thumb does not flex
    assert run.motors[1:3] == (MotorCommand("force", run.setup.flex_tendon_torque_Nm),) * 2
    tips = dict(link2_contact=[False, True, True])
    # Not stalled before the motors have turned 5 rad from where they started.
    for t in (0.028, 0.056, 0.084, 0.112):
        assert run.step(observe(t, motor_angle=[0, 3.0, 3.0, 0], **tips)) is None
    assert run.step(observe(0.14, motor_angle=[0, 6.0, 6.0, 0], **tips)) is None
    assert run.step(observe(0.168, motor_angle=[0, 6.0, 6.0, 0], **tips)) is None
    outcome = run.step(observe(0.196, motor_angle=[0, 6.0, 6.0, 0], **tips))
    assert outcome.success and outcome.detail == "fingers stalled on the object"
    assert run.motors[1].mode == "force"  # it never switches to pressing harder


def test_a_fingertip_flex_fails_when_the_fingertips_do_not_touch():
    run = _flex("tip")
    outcome = None
    for t in (0.028, 0.056, 0.084):
        outcome = run.step(observe(t, motor_angle=[0, 6.0, 6.0, 0], link1_contact=[False, True, True]))
    assert not outcome.success
    assert outcome.detail == "the fingertip of finger_a did not touch: the object is too big or too near the palm"


def _tip_readings(p_a_H, p_b_H):
    """Fingertip contacts of finger_a and finger_b sensed at these points (H, m)."""
    normal = np.array([0.0, 1.0, 0.0])
    return [[[], []], [[], [(np.asarray(p_a_H), normal)]], [[], [(np.asarray(p_b_H), -normal)]]]


def test_a_fingertip_flex_ends_the_program_when_the_fingertips_meet_each_other():
    """Both tips sense contact at one place: they touch each other, nothing is between them
    (the object fell from its stand); turning the approach about the same centre cannot
    help, so the program ends at once instead of groping until its time limit."""
    run = _flex("tip")
    tips = dict(link2_contact=[False, True, True], motor_angle=[0, 60.0, 60.0, 0],
                link_contacts_H=_tip_readings([0.0, 0.001, 0.1], [0.0, -0.001, 0.1]))
    outcome = run.step(observe(0.028, **tips))
    assert not outcome.success and outcome.ends_program
    assert outcome.detail == ("the fingertips of finger_a and finger_b met each other: there is no object where the "
                              "estimate puts it")
    # Tips 2 cm apart hold something between them: the flex goes on.
    run = _flex("tip")
    apart = dict(tips, link_contacts_H=_tip_readings([0.0, 0.01, 0.1], [0.0, -0.01, 0.1]))
    assert run.step(observe(0.028, **apart)) is None


def test_the_hook_flex_leaves_the_fingers_as_they_are_and_checks_the_handle_rests_on_them():
    setup = make_setup("hook")
    run = Run("flex", setup=setup)
    before = run.seq.hand_command
    run.start(observe(0.0))
    assert run.seq.hand_command == before
    outcome = run.step(observe(0.0, link2_contact=[False, True, True]))
    assert outcome.success and outcome.detail == "the handle rests on the pre-curled hooks"
    run = Run("flex", setup=setup).start(observe(0.0))
    outcome = run.step(observe(0.0, link2_contact=[False, True, False]))
    assert not outcome.success and outcome.detail == "the handle does not rest on the hook of finger_b"


def _pinch_to_stall(run, palm_angle):
    assert run.step(observe(0.028, motor_speed=[0, 0, 0, 35.0])) is None
    assert run.step(observe(0.056, motor_speed=[0, 0, 0, 15.0])) is None
    assert run.motors[3] == MotorCommand("torque", run.setup.settings.pinch_motor_torque_Nm)
    outcome = None
    for t in (0.084, 0.112, 0.140):
        assert outcome is None
        outcome = run.step(observe(t, palm_angle=palm_angle))
    return outcome


def test_the_pinch_flex_closes_the_palm_dof_until_it_stalls_on_the_object():
    run = _flex("pinch")
    assert run.motors[3] == MotorCommand("velocity", run.setup.settings.pinch_speed_rad_per_s)
    assert run.motors[:3] == run.setup.initial_hand_command().motors[:3]
    outcome = _pinch_to_stall(run, palm_angle=math.radians(5.0))
    assert outcome.success and outcome.detail == "the movable fingers pinch the object at ψ = 5.0°"


def test_a_pinch_that_closes_to_where_the_faces_meet_has_nothing_between_them():
    outcome = _pinch_to_stall(_flex("pinch"), palm_angle=math.radians(9.5))
    assert not outcome.success
    assert outcome.detail == "the movable fingers closed to ψ = 9.5° without pinching anything"


def test_a_pinch_that_keeps_moving_times_out():
    run = _flex("pinch")
    outcome, _ = run.until_done(lambda t: observe(t, motor_speed=[0, 0, 0, 35.0]))
    assert not outcome.success and outcome.detail == "the palm DOF still moving after 3 s"
