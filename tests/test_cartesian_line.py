"""A straight tool line mapped to PUMA joint space: joint rates against finite differences
of the closed-form IK, the joint reference keeping the tool on the line, and the reach
scan stopping where the line can no longer be followed."""

import warnings

import numpy as np
import pytest

from hand_drake.control.cartesian_line import (REACH_RESOLUTION_M, CartesianLine, extend_reach, joint_reference,
                                               start_reach)
from hand_drake.control.puma_controller_params import DEFAULT_MOTION_LIMITS
from hand_drake.params.puma560 import PUMA560
from hand_drake.puma.kinematics import flange_pose, tool_jacobian, tool_jacobians
from hand_drake.puma.named_poses import named_pose

X_EH = np.eye(4)
X_EH[2, 3] = 0.08
LOWER, UPPER = np.array(PUMA560.position_lower_rad), np.array(PUMA560.position_upper_rad)


def line_from(q, direction, speed=0.1, acceleration=0.5, limits=DEFAULT_MOTION_LIMITS):
    return CartesianLine(flange_pose(q) @ X_EH, np.asarray(direction, dtype=float), X_EH, LOWER, UPPER,
                         limits, speed, acceleration)


def test_joint_rates_match_finite_differences_of_the_ik():
    q0 = named_pose("qn")
    line = line_from(q0, [0.6, 0.0, -0.8])
    q = q0
    for s in (0.0, 0.03, 0.06):
        q = line.joint_position(s, q)
        h = 1e-4
        q_plus, q_minus = line.joint_position(s + h, q), line.joint_position(s - h, q)
        dq, ddq = line.joint_rates_per_metre(q)
        np.testing.assert_allclose(dq, (q_plus - q_minus) / (2 * h), atol=1e-6)
        np.testing.assert_allclose(ddq, (q_plus - 2 * q + q_minus) / h**2, atol=1e-4)


def test_joint_reference_moves_the_tool_along_the_line_with_fixed_orientation():
    q0 = named_pose("qn")
    direction = np.array([0.0, 0.6, -0.8])
    line = line_from(q0, direction)
    q, q_dot, q_ddot = joint_reference(line, 0.05, 0.08, -0.3, q0)
    X = flange_pose(q) @ X_EH
    np.testing.assert_allclose(X[:3, 3], line.X_AT_start[:3, 3] + 0.05 * direction, atol=1e-12)
    np.testing.assert_allclose(X[:3, :3], line.X_AT_start[:3, :3], atol=1e-12)
    twist = tool_jacobian(q, X_EH) @ q_dot
    np.testing.assert_allclose(twist, np.r_[0.0, 0.0, 0.0, 0.08 * direction], atol=1e-12)


def test_reach_scan_stops_where_the_joints_could_not_keep_up():
    q0 = named_pose("qn")  # tool along x; out along x the arm stretches straight
    line = line_from(q0, [1.0, 0.0, 0.0], acceleration=0.1)
    reach = extend_reach(line, start_reach(line, q0), 0.5)
    assert reach.boundary_found and 0.15 < reach.reachable_m < 0.3
    # Followable up to the boundary, not REACH_RESOLUTION_M beyond it.
    q_end = line.joint_position(reach.reachable_m, q0)
    assert line.followable(reach.reachable_m, q_end) is not None
    assert line.followable(reach.reachable_m + REACH_RESOLUTION_M, q_end) is None
    # A boundary once found is final; a slower line reaches further.
    assert extend_reach(line, reach, 1.0) is reach
    slower = line_from(q0, [1.0, 0.0, 0.0], speed=0.02, acceleration=0.02)
    assert extend_reach(slower, start_reach(slower, q0), 0.5).reachable_m > reach.reachable_m


def test_reach_scan_extends_in_pieces_to_the_same_result():
    q0 = named_pose("qn")
    line = line_from(q0, [0.0, 0.0, -1.0])
    whole = extend_reach(line, start_reach(line, q0), 0.12)
    pieces = extend_reach(line, extend_reach(line, start_reach(line, q0), 0.05), 0.12)
    assert not whole.boundary_found and whole.scanned_m == whole.reachable_m == 0.12
    np.testing.assert_allclose(pieces.q_at_scanned_rad, whole.q_at_scanned_rad, atol=1e-9)


def test_joint_limits_and_singularities_end_a_line():
    q0 = named_pose("qn")
    # Limits shrunk so that joint 2 (at 45°) may not go below 44°: a line that lowers
    # the shoulder ends almost at once.
    lower = LOWER.copy()
    lower[1] = np.radians(44.0)
    line = CartesianLine(flange_pose(q0) @ X_EH, np.array([0.0, 0.0, -1.0]), X_EH, lower, UPPER,
                         DEFAULT_MOTION_LIMITS, 0.1, 0.5)
    reach = extend_reach(line, start_reach(line, q0), 0.1)
    assert reach.boundary_found and reach.reachable_m < 0.03
    # At a singular wrist (θ5 = 0) the line cannot start.
    q_singular = np.array([0.0, 0.5, -2.5, 0.0, 0.0, 0.0])
    assert start_reach(line_from(q_singular, [0.0, 0.0, -1.0]), q_singular) is None


def test_an_unreachable_start_is_reported_as_none():
    q0 = named_pose("qn")
    X_far = flange_pose(q0) @ X_EH
    X_far[0, 3] = 2.0
    line = CartesianLine(X_far, np.array([0.0, 0.0, -1.0]), X_EH, LOWER, UPPER, DEFAULT_MOTION_LIMITS, 0.1, 0.5)
    assert start_reach(line, q0) is None
    assert joint_reference(line, 0.0, 0.0, 0.0, q0) is None


def test_joint_rates_at_a_singular_wrist_are_none_without_a_warning():
    """The LAPACK solve is called without numpy.linalg.solve's wrapper: a singular J must
    still give None (not NaN rates, not a RuntimeWarning)."""
    q_singular = np.zeros(6)  # wrist and elbow singular: LU meets an exact zero pivot
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(tool_jacobians(q_singular.reshape(1, 6), X_EH)[0], np.ones(6))
    line = line_from(q_singular, [0.0, 0.0, -1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert line.joint_rates_per_metre(q_singular) is None
        assert line.joint_rates_per_metre(named_pose("qn")) is not None


def test_a_repeated_joint_reference_is_the_same_and_its_own_copy():
    """joint_reference keeps the last point of the line (a line held at rest asks for it
    every period): the same bits again, in arrays of its own."""
    q0 = named_pose("qn")
    line = line_from(q0, [0.6, 0.0, -0.8])
    first = joint_reference(line, 0.02, 0.05, 0.1, q0)
    first_copy = [x.copy() for x in first]
    for x in first:
        x[:] = np.nan  # the caller's arrays are its own
    again = joint_reference(line, 0.02, 0.05, 0.1, q0)
    fresh = joint_reference(line_from(q0, [0.6, 0.0, -0.8]), 0.02, 0.05, 0.1, q0)
    for a, b, c in zip(first_copy, again, fresh):
        assert a.tobytes() == b.tobytes() == c.tobytes()
    moved = joint_reference(line, 0.021, 0.05, 0.1, q0)
    assert not np.array_equal(moved[0], again[0])
