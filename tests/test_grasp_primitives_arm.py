"""approach, reach, retract, hold and move_arm on synthetic observations: the arm commands
they issue and when (and why) they end."""

import numpy as np
import pytest

from hand_drake.grasp.approach import ObjectEstimate, flange_target, hook_entry
from hand_drake.puma.kinematics import flange_pose
from hand_drake.puma.named_poses import named_pose
from tests.grasp_synthetic import ESTIMATES, TICK_S, Run, grasp_joints, make_setup, observe, palm_pose, plan

FAST = [0.5] * 6  # joint speeds (rad/s) of an arm in motion


def _contacts(link1=(True, True, True), link2=(False, False, False)):
    return dict(link1_contact=np.array(link1), link2_contact=np.array(link2))


# --- approach ---------------------------------------------------------------------------

def test_approach_moves_in_joint_space_above_the_pre_grasp_pose_then_straight_down():
    run = Run("approach").start(observe(0.0))
    plan_ = run.seq.plan
    assert plan_ is not None and plan_.approach_angle_deg == 0.0
    assert run.arm.mode == "joint"
    X_WH_above = flange_pose(run.arm.q_target_rad) @ np.linalg.inv(flange_target(np.eye(4), np.eye(4), run.setup.hand))
    np.testing.assert_allclose(X_WH_above[:3, 3], plan_.X_WH[:3, 3] + [0, 0, 0.12], atol=1e-6)
    # Each leg runs at least 0.1 s, even if the controller reports it done.
    assert run.step(observe(0.028, arm_done=True)) is None
    assert run.step(observe(0.2, arm_done=True)) is None
    assert run.arm.mode == "line" and run.arm.distance_m == pytest.approx(0.12)
    np.testing.assert_allclose(run.arm.direction_A, [0, 0, -1], atol=1e-12)
    assert run.step(observe(0.25, arm_done=True)) is None
    outcome = run.step(observe(0.4, arm_done=True))
    assert outcome.success and outcome.detail == "at the pre-grasp pose for 0°"


def test_approach_from_below_the_safe_height_climbs_first():
    low = palm_pose().copy()
    low[2, 3] = 0.35
    run = Run("approach").start(observe(0.0, X_AH=low))
    assert run.arm.mode == "line"
    np.testing.assert_allclose(run.arm.direction_A, [0, 0, 1], atol=1e-12)
    assert run.arm.distance_m == pytest.approx(run.seq.plan.X_WH[2, 3] + 0.12 - 0.35)
    assert run.step(observe(0.2, X_AH=low, arm_done=True)) is None
    assert run.arm.mode == "joint"


def test_approach_fails_at_once_for_a_pre_grasp_pose_out_of_reach():
    far = ObjectEstimate((3.0, 0.0, 0.3), 0.12, 0.045, 0.06)
    run = Run("approach", setup=make_setup(estimate=far)).start(observe(0.0))
    outcome = run.step(observe(0.028))
    assert not outcome.success and outcome.ends_program
    assert outcome.detail == "object out of reach: no approach direction puts the palm within the arm's reach at the " \
                             "pre-grasp pose"
    assert run.arm is None  # the arm was never commanded


def test_approach_times_out_when_the_arm_never_gets_there():
    run = Run("approach").start(observe(0.0))
    outcome, t = run.until_done(lambda t: observe(t, arm_v=FAST))
    assert not outcome.success and t > run.setup.settings.approach_timeout_s
    assert outcome.detail == "the arm did not reach the pre-grasp pose in time (joint)"


# --- reach ------------------------------------------------------------------------------

def _reach(mode="cylindrical", **plan_kw):
    run = Run("reach", setup=make_setup(mode))
    run.seq.plan = plan(**plan_kw)
    return run.start(observe(0.0))


def test_reach_moves_along_the_palm_normal_and_stops_on_palm_contact():
    run = _reach(max_distance_m=0.1)
    assert run.arm.mode == "line" and run.arm.distance_m == pytest.approx(0.1)
    np.testing.assert_allclose(run.arm.direction_A, palm_pose()[:3, 2], atol=1e-12)
    assert run.arm.line_max_speed_m_per_s == run.setup.settings.reach_speed_m_per_s
    assert run.step(observe(0.3, arm_v=FAST, line_progress_m=0.012)) is None
    assert run.step(observe(0.5, arm_v=FAST, line_progress_m=0.02, palm_contact=True, palm_force=2.0)) is None
    assert run.arm.mode == "stop"
    assert run.step(observe(0.53, arm_v=FAST, line_progress_m=0.021, palm_contact=True)) is None
    outcome = run.step(observe(0.56, line_progress_m=0.022, palm_contact=True, palm_force=3.0))
    assert outcome.success
    assert outcome.detail == "palm contact after 0.020 m, stopped at 0.022 m (3.0 N on the palm)"


def test_reach_pressing_on_the_object_ends_after_its_stop_time_budget():
    run = _reach()
    run.step(observe(0.5, arm_v=FAST, line_progress_m=0.02, palm_contact=True))
    assert run.step(observe(0.9, arm_v=FAST, palm_contact=True)) is None
    assert run.step(observe(1.01, arm_v=FAST, palm_contact=True)).success


def test_reach_that_meets_nothing_fails():
    run = _reach(max_distance_m=0.1)
    assert run.step(observe(0.05, arm_done=True)) is None  # the controller has not taken the line yet
    outcome = run.step(observe(2.6, arm_done=True, line_progress_m=0.1))
    assert not outcome.success and outcome.detail == "reach met nothing within 0.100 m"


def test_a_reach_across_the_table_ends_short_of_the_estimated_centre_without_palm_contact():
    """From the pre-grasp pose (the estimate's radius + the 4 cm clearance from its centre),
    a reach still without palm contact 2 cm short of the centre stops there: the knuckle
    housings hold the object off the palm, and flex is to close round it."""
    q = grasp_joints()
    run = Run("reach", setup=make_setup())
    run.seq.plan = plan(max_distance_m=0.2)
    run.start(observe(0.0, q=q))
    push_limit = ESTIMATES["cylindrical"].radius_m + 0.04 - run.primitive.settings.min_near_depth_m
    assert run.step(observe(1.0, q=q, arm_v=FAST, line_progress_m=push_limit - 0.002)) is None
    assert run.arm.mode == "line"
    assert run.step(observe(1.1, q=q, arm_v=FAST, line_progress_m=push_limit + 0.001)) is None
    assert run.arm.mode == "stop"
    outcome = run.step(observe(1.2, q=q, line_progress_m=push_limit + 0.002))
    assert outcome.success and outcome.detail.startswith(f"no palm contact by {push_limit + 0.001:.3f} m")
    assert run.seq.palm_met_object is False


def test_reach_fails_where_the_arm_cannot_follow_the_line():
    run = _reach(max_distance_m=0.1)
    outcome = run.step(observe(1.0, arm_done=True, line_progress_m=0.04, line_unreachable=True))
    assert not outcome.success and outcome.detail.startswith("the arm cannot follow the reach line beyond 0.040 m")


def test_a_blocked_reach_times_out():
    run = _reach(max_distance_m=0.1)
    outcome, t = run.until_done(lambda t: observe(t, arm_v=FAST, line_progress_m=0.03))
    assert not outcome.success and outcome.detail == "reach blocked after 0.030 m without palm contact"
    assert t == pytest.approx(0.1 / 0.04 + 3.0, abs=TICK_S)


def test_reach_takes_its_max_distance_parameter():
    run = Run("reach", params={"max_distance_m": 0.07})
    run.seq.plan = plan(max_distance_m=0.1)
    run.start(observe(0.0))
    assert run.arm.distance_m == pytest.approx(0.07)


def test_a_depth_reach_goes_to_the_grip_depth_and_ignores_the_palm():
    run = _reach("tip", depth_reach_m=0.05)
    assert run.arm.distance_m == pytest.approx(0.05)
    assert run.step(observe(0.5, arm_v=FAST, palm_contact=True, line_progress_m=0.02)) is None
    assert run.arm.mode == "line"
    outcome = run.step(observe(1.4, arm_done=True, line_progress_m=0.05))
    assert outcome.success and outcome.detail == "at the grasp depth after 0.050 m"


def _hook_reach():
    run = Run("reach", setup=make_setup("hook"))
    run.seq.plan = plan()
    return run.start(observe(0.0))


def test_the_hook_slides_under_the_handle_rises_onto_it_and_takes_its_weight():
    run = _hook_reach()
    X_AH = palm_pose()
    np.testing.assert_allclose(run.arm.direction_A, X_AH[:3, 0], atol=1e-12)
    assert run.arm.distance_m == pytest.approx(hook_entry(run.setup.hand).slide_m)
    assert run.step(observe(1.0, arm_done=True, line_progress_m=0.05)) is None
    # Then up (−z_H, the palm faces down) by twice the clearance plus the handle's diameter.
    np.testing.assert_allclose(run.arm.direction_A, -X_AH[:3, 2], atol=1e-12)
    assert run.arm.distance_m == pytest.approx(0.03)
    assert run.arm.line_max_speed_m_per_s == run.setup.settings.hook_seat_speed_m_per_s
    assert run.step(observe(1.5, arm_v=FAST, **_contacts((False,) * 3, (False, True, False)))) is None
    assert run.arm.distance_m == pytest.approx(0.03)  # one hook alone does not carry it
    carried = _contacts((False,) * 3, (False, True, True))
    assert run.step(observe(1.8, arm_v=FAST, line_progress_m=0.012, **carried)) is None
    assert run.arm.distance_m == pytest.approx(run.setup.settings.hook_seat_load_m)
    assert run.step(observe(1.85, arm_done=True, **carried)) is None  # not within 0.1 s of the contact
    outcome = run.step(observe(2.0, arm_done=True, **carried))
    assert outcome.success
    assert outcome.detail == "slid 0.050 m under the handle; it rests on the hooks after rising 0.012 m"


def test_hooks_that_run_into_the_handle_fail():
    run = _hook_reach()
    outcome = run.step(observe(0.5, arm_v=FAST, line_progress_m=0.02, **_contacts((False, True, False))))
    assert not outcome.success and outcome.detail == "the hooks ran into the handle after 0.020 m"


def test_hooks_that_rise_without_meeting_a_handle_fail():
    run = _hook_reach()
    run.step(observe(1.0, arm_done=True, line_progress_m=0.05))
    outcome = run.step(observe(4.0, arm_done=True, line_progress_m=0.03))
    assert not outcome.success and outcome.detail == "the hooks rose 0.030 m without meeting a handle"


def test_hooks_that_cannot_take_the_weight_fail():
    run = _hook_reach()
    run.step(observe(1.0, arm_done=True))
    carried = _contacts((False,) * 3, (False, True, True))
    run.step(observe(1.5, arm_v=FAST, **carried))
    assert run.step(observe(3.4, arm_v=FAST, **carried)) is None
    outcome = run.step(observe(3.6, arm_v=FAST, **carried))
    assert not outcome.success and outcome.detail == "the hooks could not take the handle's weight"


# --- retract and hold -------------------------------------------------------------------

def test_a_lift_goes_up_and_ends_when_the_line_is_done():
    run = Run("retract", params={"direction": "up", "distance_m": 0.12}).start(observe(0.0, **_contacts()))
    assert run.arm.mode == "line" and run.arm.distance_m == pytest.approx(0.12)
    np.testing.assert_allclose(run.arm.direction_A, [0, 0, 1], atol=1e-12)
    assert run.arm.line_max_speed_m_per_s == run.setup.settings.retract_speed_m_per_s
    # One tick of a contact flickering off an array's edge is not a slip.
    assert run.step(observe(0.5, arm_v=FAST, **_contacts((True, False, True)))) is None
    assert run.step(observe(0.53, arm_v=FAST, **_contacts())) is None
    outcome = run.step(observe(1.8, line_progress_m=0.12, **_contacts()))
    assert outcome.success and outcome.detail == "moved 0.120 m up"


def test_a_lift_that_loses_a_finger_contact_for_three_ticks_fails():
    run = Run("retract", params={"direction": "up"}).start(observe(0.0, **_contacts()))
    lost = _contacts((True, False, True))
    assert run.step(observe(0.3, arm_v=FAST, **lost)) is None
    assert run.step(observe(0.328, arm_v=FAST, **lost)) is None
    outcome = run.step(observe(0.356, arm_v=FAST, **lost))
    assert not outcome.success and outcome.detail == "object slipped: 1 finger(s) lost contact"


def test_retracting_back_moves_away_from_the_object_and_ignores_contacts():
    run = Run("retract", params={"direction": "back", "distance_m": 0.06}).start(observe(0.0, **_contacts()))
    np.testing.assert_allclose(run.arm.direction_A, -palm_pose()[:3, 2], atol=1e-12)
    assert run.arm.distance_m == pytest.approx(0.06)
    for t in (0.3, 0.328, 0.356, 0.384):
        assert run.step(observe(t, arm_v=FAST, **_contacts((False,) * 3))) is None
    outcome = run.step(observe(1.0, arm_done=True, line_progress_m=0.06))
    assert outcome.success and outcome.detail == "moved 0.060 m back"


def test_retract_moves_a_tenth_of_a_metre_by_default():
    run = Run("retract").start(observe(0.0))
    assert run.arm.distance_m == pytest.approx(0.1)


def test_hold_keeps_the_grasp_for_its_duration():
    run = Run("hold", params={"duration_s": 0.5}).start(observe(2.0, **_contacts()))
    assert run.arm is None and run.seq.hand_command == run.setup.initial_hand_command()  # commands nothing new
    assert run.step(observe(2.4, **_contacts())) is None
    outcome = run.step(observe(2.5, **_contacts()))
    assert outcome.success and outcome.detail == "held"


def test_hold_notices_a_pinch_closing_further():
    run = Run("hold", setup=make_setup("pinch")).start(observe(0.0, palm_angle=0.1))
    assert run.step(observe(0.3, palm_angle=0.1 + np.radians(0.5))) is None
    outcome = run.step(observe(0.6, palm_angle=0.1 + np.radians(2.0)))
    assert not outcome.success and outcome.detail == "object slipped: the pinch closed 2.0° further"


# --- move_arm ---------------------------------------------------------------------------

def test_move_arm_goes_to_a_named_pose_and_ends_at_rest_on_it():
    run = Run("move_arm", params={"pose": "qz"}).start(observe(0.0))
    qz = named_pose("qz")
    assert run.arm.mode == "joint"
    np.testing.assert_allclose(run.arm.q_target_rad, qz)
    assert run.step(observe(0.028, q=qz)) is None  # the controller has not taken the command yet
    assert run.step(observe(1.0, q=qz + 0.05)) is None
    outcome = run.step(observe(2.0, q=qz + 0.001))
    assert outcome.success and outcome.detail == "at rest 0.06° from the target"


def test_move_arm_times_out():
    run = Run("move_arm", params={"joints_deg": [0, 10, 0, 0, 0, 0], "timeout_s": 1.0}).start(observe(0.0))
    np.testing.assert_allclose(run.arm.q_target_rad, np.radians([0, 10, 0, 0, 0, 0]))
    outcome, t = run.until_done(lambda t: observe(t, arm_v=FAST))
    assert not outcome.success and outcome.detail == "the arm did not reach its target in 1 s"
    assert 1.0 < t <= 1.0 + TICK_S
