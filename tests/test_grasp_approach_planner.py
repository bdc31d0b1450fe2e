"""The approach planner's feasibility checks and criterion, without a simulation."""

import math

import numpy as np
import pytest

from hand_drake.control.puma_controller_params import PumaControllerParams, line_limit_margin_rad
from hand_drake.grasp.approach import flange_target, plan_approach
from hand_drake.grasp.approach_checks import PREGRASP, REACH, WRIST_SINGULAR_MARGIN_RAD, MotionChecker, Rejection
from hand_drake.grasp.approach_planner import (NoApproach, PlannedApproach, best_plan, check_candidate,
                                               plan_grasp_approach)
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.primitives.approach import approach_motion
from hand_drake.params.puma560 import PUMA560
from hand_drake.puma.kinematics import solve_nearest
from tests.grasp_synthetic import Q_READY, make_setup

TABLE_Z = 0.30


def can(x, y=0.0, *, z=TABLE_Z, grasp_height_m=0.06):
    """The default can's estimate (4.5 cm bounding radius, 12 cm tall) at (x, y)."""
    return ObjectEstimate((x, y, z), 0.12, 0.045, grasp_height_m)


def candidate(mode, estimate, direction_deg):
    """(setup, motion, pre-grasp plan, IK branch nearest the ready pose) of one direction."""
    setup = make_setup(mode, estimate=estimate)
    motion = approach_motion(setup)
    plan = plan_approach(estimate, mode, direction_deg, clearance_m=motion.clearance_m,
                         target_depth_m=motion.target_depth_m)
    return setup, motion, plan, solve_nearest(flange_target(plan.X_WH), Q_READY)


def test_the_margin_is_the_line_modes():
    # The planner keeps the controller's own line margin: the panic band + the line clearance.
    assert line_limit_margin_rad(PumaControllerParams()) == pytest.approx(math.radians(3.0))
    checker = MotionChecker(make_setup(), PumaControllerParams())
    np.testing.assert_allclose(checker.line_lower, np.array(PUMA560.position_lower_rad) + math.radians(3.0))


def test_a_pre_grasp_pose_inside_a_joint_limit_margin_is_rejected():
    # The can at x = 0.59 m met radially: θ5 = 97.2° at the pre-grasp pose, inside the
    # 3° margin of its 100° limit (the case that failed "reach failed" before).
    setup, motion, plan, solution = candidate("cylindrical", can(0.59), 0.0)
    assert 97.0 < math.degrees(solution.q[4]) < 100.0
    rejection = check_candidate(setup, plan, solution.label, Q_READY, motion)
    assert rejection == Rejection(PREGRASP, "keeps θ5 inside its limit margin")
    assert rejection.reason == "keeps θ5 inside its limit margin at the pre-grasp pose"


def test_a_reach_line_that_crosses_the_margin_partway_is_rejected():
    # The can at x = 0.50 m met 25° off the radial line: θ5 = 96.9° at the pre-grasp pose
    # (just clear of the margin), and the reach line carries it into the margin.
    setup, motion, plan, solution = candidate("cylindrical", can(0.50), 25.0)
    checker = MotionChecker(setup, PumaControllerParams())
    q = solution.as_array()
    assert checker.configuration(q, PREGRASP) is None
    line = checker.line(plan.X_WH, plan.direction_W, plan.max_distance_m, 0.04, q, REACH, object_check_m=0.04)
    assert line == Rejection(REACH, "keeps θ5 inside its limit margin")
    assert line.reason == "keeps θ5 inside its limit margin along the reach line"


def test_a_wrist_at_its_singularity_is_rejected():
    # The 2 cm cube in tip mode on a low support (10 cm) close to the base: the forearm
    # points straight down and θ5 = 1.3°.
    cube = ObjectEstimate((0.44, 0.0, 0.10), 0.02, 0.0141, 0.01)
    setup, motion, plan, solution = candidate("tip", cube, 0.0)
    assert abs(solution.q[4]) < WRIST_SINGULAR_MARGIN_RAD
    rejection = check_candidate(setup, plan, solution.label, Q_READY, motion)
    assert rejection.stage == PREGRASP and "clear of its singularity" in rejection.requirement


def test_an_arm_that_would_touch_the_table_is_rejected():
    # Gripped 3 cm above the table the horizontal wrist's knuckle comes within 1 cm of it.
    setup, motion, plan, solution = candidate("cylindrical", can(0.62, grasp_height_m=0.03), 0.0)
    assert check_candidate(setup, plan, solution.label, Q_READY, motion) == \
        Rejection(PREGRASP, "keeps the arm 1 cm above the table")
    # At the can's own grasp height (6 cm) it is clear.
    setup, motion, plan, solution = candidate("cylindrical", can(0.62), 0.0)
    assert isinstance(check_candidate(setup, plan, solution.label, Q_READY, motion), PlannedApproach)


def test_an_arm_through_the_object_is_rejected():
    # The arm at the default can's pre-grasp pose, and a second can standing right under
    # its flange: the tool plate and wrist are inside that can's bounding cylinder.
    q = solve_nearest(flange_target(plan_approach(can(0.62), "cylindrical", 0.0).X_WH), Q_READY).as_array()
    assert MotionChecker(make_setup(estimate=can(0.62)), PumaControllerParams()).clearance(q, PREGRASP) is None
    p_flange = flange_target(plan_approach(can(0.62), "cylindrical", 0.0).X_WH)[:3, 3]
    under = MotionChecker(make_setup(estimate=can(p_flange[0], p_flange[1])), PumaControllerParams())
    assert under.clearance(q, PREGRASP) == Rejection(PREGRASP, "keeps the arm 1 cm clear of the object")


def _planned(direction, roll, margin_deg, move):
    return PlannedApproach(None, direction, roll, "right/up/noflip", np.zeros(6), np.zeros(6), math.radians(margin_deg),
                           4, move)


def test_the_best_plan_is_nearest_the_requested_direction_then_largest_margin_then_shortest_move():
    plans = [_planned(-25.0, 0.0, 9.0, 1.0), _planned(15.0, 0.0, 4.0, 2.0), _planned(15.0, 180.0, 12.0, 1.0),
             _planned(-15.0, 0.0, 6.0, 3.0), _planned(-15.0, 0.0, 6.0, 2.5)]
    best = best_plan(plans, 0.0)
    assert (best.direction_deg, best.roll_deg, best.joint_move_rad) == (-15.0, 0.0, 2.5)
    # Nearest a requested 20°: 15° (one step), roll 0 before roll 180.
    assert best_plan(plans, 20.0).min_margin_rad == pytest.approx(math.radians(4.0))
    # Directions are compared round the circle: 175° is one step from -180°.
    assert best_plan([_planned(175.0, 0.0, 1.0, 1.0), _planned(150.0, 0.0, 20.0, 1.0)], -180.0).direction_deg == 175.0


def test_the_planner_turns_a_near_can_to_the_nearest_feasible_direction():
    # The can at x = 0.52 m cannot be met radially (θ5 past its margin); the plan is the
    # nearest direction every check passes, with the larger margin of its two sides.
    setup = make_setup(estimate=can(0.52))
    motion = approach_motion(setup)
    planned = plan_grasp_approach(setup, 0.0, Q_READY, motion)
    assert isinstance(planned, PlannedApproach)
    step = round(abs(planned.direction_deg) / 5.0)
    assert step >= 1
    for direction in (-5.0 * (step - 1), 5.0 * (step - 1)):
        _, _, plan, solution = candidate("cylindrical", can(0.52), direction)
        rejected = check_candidate(setup, plan, solution.label, Q_READY, motion)
        assert isinstance(rejected, Rejection)
    assert planned.min_margin_rad >= line_limit_margin_rad(PumaControllerParams())
    # Every configuration of the plan keeps the margin, so no planned motion trips the panic
    # line (2° band) or is cut short by the line mode.
    margin = line_limit_margin_rad(PumaControllerParams())
    for q in (planned.q_above, planned.q_pregrasp):
        assert np.all(q > np.array(PUMA560.position_lower_rad) + margin)
        assert np.all(q < np.array(PUMA560.position_upper_rad) - margin)


def test_the_default_can_is_met_radially():
    planned = plan_grasp_approach(make_setup(), 0.0, Q_READY, approach_motion(make_setup()))
    assert (planned.direction_deg, planned.roll_deg, planned.branch) == (0.0, 0.0, "right/up/noflip")


def test_an_object_beyond_the_arms_reach_has_no_plan():
    setup = make_setup(estimate=can(1.2))
    result = plan_grasp_approach(setup, 0.0, Q_READY, approach_motion(setup))
    assert isinstance(result, NoApproach)
    assert result.reason == "no approach direction puts the palm within the arm's reach at the pre-grasp pose"


def test_a_side_approach_rolled_half_a_turn_has_its_fingers_mirrored():
    plan = plan_approach(can(0.62), "cylindrical", 0.0)
    rolled = plan_approach(can(0.62), "cylindrical", 0.0, roll_deg=180.0)
    np.testing.assert_allclose(rolled.X_WH[:3, 2], plan.X_WH[:3, 2], atol=1e-12)
    np.testing.assert_allclose(rolled.X_WH[:3, :2], -plan.X_WH[:3, :2], atol=1e-12)
    assert rolled.X_WH[2, 1] == pytest.approx(-1.0)  # y_H down


def test_the_approach_angle_turns_the_planned_base_and_passes_over_directions_the_arm_cannot_take():
    from hand_drake.grasp.primitives.approach import plan_attempt
    from hand_drake.grasp.sequencer import SequencerState
    from tests.grasp_synthetic import observe

    setup = make_setup(estimate=can(0.52))
    seq = SequencerState()
    first = plan_attempt(seq, setup, observe(0.0), approach_motion(setup))
    assert seq.approach_base_deg == first.direction_deg != 0.0 and seq.approach_angle_deg == 0.0
    seq.approach_angle_deg = 5.0  # next_approach: Fig. 20's 5° step
    again = plan_attempt(seq, setup, observe(0.0))
    # The base turned by the program's angle; the angles between were passed over because
    # the arm cannot carry them out.
    assert again.direction_deg == pytest.approx(seq.approach_base_deg + seq.approach_angle_deg)
    assert seq.approach_angle_deg >= 5.0 and seq.approach_angle_deg % 5.0 == 0.0
    for angle in np.arange(5.0, seq.approach_angle_deg, 5.0):
        skipped = plan_grasp_approach(setup, seq.approach_base_deg + angle, Q_READY, approach_motion(setup),
                                      max_offset_steps=0)
        assert isinstance(skipped, NoApproach)


def test_at_the_default_spot_the_approach_angle_is_the_thesis_offset_from_the_radial_line():
    from hand_drake.grasp.primitives.approach import plan_attempt
    from hand_drake.grasp.sequencer import SequencerState
    from tests.grasp_synthetic import observe

    seq = SequencerState()
    plan_attempt(seq, make_setup(), observe(0.0))
    seq.approach_angle_deg = 5.0
    assert plan_attempt(seq, make_setup(), observe(0.0)).direction_deg == 5.0 and seq.approach_angle_deg == 5.0
