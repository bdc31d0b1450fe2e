"""DH forward kinematics against Drake's model, and the closed-form inverse kinematics
(all 8 solutions) round-tripped through Drake's own forward kinematics."""

import math
import re

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant

from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560
from hand_drake.puma.kinematics import (
    UnreachablePoseError, arm_inverse_kinematics, dh_frame_poses, flange_pose, inverse_kinematics,
    inverse_kinematics_wrist, nearest_solution, solve_nearest, tool_jacobian, tool_jacobians, wrist_pose)
from hand_drake.puma.kinematics import _fit_angle
from hand_drake.puma.model import add_puma560
from hand_drake.puma.named_poses import NAMED_POSES, named_pose

LOWER = np.array(PUMA560.position_lower_rad)
UPPER = np.array(PUMA560.position_upper_rad)
TOL_M = 1e-9
TOL_RAD = 1e-9


@pytest.fixture(scope="module")
def drake_fk():
    plant = MultibodyPlant(0.0)
    model = add_puma560(plant)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    A = plant.GetFrameByName("puma_base", model)

    def X_A(q, frame_name="puma_flange"):
        plant.SetPositions(context, q)
        return plant.CalcRelativeTransform(context, A, plant.GetFrameByName(frame_name, model))

    return X_A


def pose_errors(X_expected: RigidTransform, X: RigidTransform):
    """(position error m, rotation angle error rad)."""
    dp = np.linalg.norm(X.translation() - X_expected.translation())
    # ‖R1 - R2‖_F = √8 sin(θ/2) for two rotations θ apart; exact near θ = 0, unlike acos.
    gap = np.linalg.norm(X.rotation().matrix() - X_expected.rotation().matrix())
    return dp, 2.0 * math.asin(min(1.0, gap / math.sqrt(8.0)))


def random_configurations(n, seed):
    return np.random.default_rng(seed).uniform(LOWER, UPPER, size=(n, 6))


def test_dh_product_matches_drake_for_every_dh_frame(drake_fk):
    frame_names = [f"puma_dh{i}" for i in range(1, 6)] + ["puma_wrist"]
    for q in random_configurations(50, seed=1):
        poses = dh_frame_poses(q)
        for i, name in enumerate(frame_names, start=1):
            np.testing.assert_allclose(drake_fk(q, name).GetAsMatrix4(), poses[i], atol=1e-12)
        np.testing.assert_allclose(drake_fk(q).GetAsMatrix4(), flange_pose(q), atol=1e-12)


def test_all_eight_solutions_reproduce_random_reachable_flange_poses_through_drake(drake_fk):
    worst_position, worst_angle = 0.0, 0.0
    for q in random_configurations(220, seed=2):
        X_AE = drake_fk(q)
        solutions = inverse_kinematics(X_AE.GetAsMatrix4())
        assert len(solutions) == 8
        assert len({s.label for s in solutions}) == 8
        for solution in solutions:
            assert np.all(np.isfinite(solution.q))
            dp, dangle = pose_errors(X_AE, drake_fk(solution.q))
            worst_position, worst_angle = max(worst_position, dp), max(worst_angle, dangle)
        # The configuration the pose came from is among them (up to 2π).
        gaps = [np.abs(np.remainder(np.array(s.q) - q + np.pi, 2 * np.pi) - np.pi).max() for s in solutions]
        assert min(gaps) < 1e-7
    assert worst_position < TOL_M
    assert worst_angle < TOL_RAD


def test_labels_match_the_geometry():
    by_label = {s.label: s for s in inverse_kinematics(flange_pose(named_pose("qn")))}
    # qn is a right-arm, elbow-up, θ5 > 0 configuration.
    np.testing.assert_allclose(by_label["right/up/noflip"].q, named_pose("qn"), atol=1e-12)
    for s in by_label.values():
        q = np.array(s.q)
        frames = dh_frame_poses(q)
        shoulder, elbow, wrist = frames[1][:3, 3], frames[2][:3, 3], frames[4][:3, 3]
        x1 = frames[1][:3, 0]
        assert (s.shoulder == "right") == ((wrist - shoulder) @ x1 >= 0)
        # Elbow above the shoulder–wrist line (in the vertical arm plane).
        line = wrist - shoulder
        t = ((elbow - shoulder) @ line) / (line @ line)
        assert (s.elbow == "up") == ((elbow - (shoulder + t * line))[2] > 0)
        assert (s.wrist == "noflip") == (q[4] >= 0)


def test_wrist_centre_target_gives_four_arm_solutions():
    q = np.array([0.3, 0.4, -1.2, 0.0, 0.0, 0.0])
    p = wrist_pose(q)[:3, 3]
    solutions = arm_inverse_kinematics(p)
    assert {(s["shoulder"], s["elbow"]) for s in solutions} == {
        ("right", "up"), ("right", "down"), ("left", "up"), ("left", "down")}
    for s in solutions:
        np.testing.assert_allclose(wrist_pose(np.r_[s["q"], 0, 0, 0])[:3, 3], p, atol=1e-12)


def test_wrist_pose_input_equals_flange_pose_input():
    q = np.array([0.1, 0.7, -2.0, 0.4, 0.9, -0.3])
    from_flange = inverse_kinematics(flange_pose(q))
    from_wrist = inverse_kinematics_wrist(wrist_pose(q))
    for a, b in zip(from_flange, from_wrist):
        assert a.label == b.label
        np.testing.assert_allclose(a.q, b.q, atol=1e-12)


def test_singular_wrist_keeps_theta4_and_is_exact(drake_fk):
    q = np.array([0.2, 0.5, -1.0, 0.7, 0.0, 0.4])  # θ5 = 0: only θ4 + θ6 = 1.1 matters
    X_AE = drake_fk(q)
    solutions = inverse_kinematics(X_AE.GetAsMatrix4(), theta4_singular_rad=0.25)
    noflip = [s for s in solutions if s.wrist == "noflip" and s.shoulder == "right" and s.elbow == "down"]
    assert noflip and noflip[0].wrist_singular
    assert noflip[0].q[3] == pytest.approx(0.25)
    assert noflip[0].q[3] + noflip[0].q[5] == pytest.approx(1.1, abs=1e-12)
    for s in solutions:
        assert np.all(np.isfinite(s.q))
        dp, dangle = pose_errors(X_AE, drake_fk(s.q))
        assert dp < TOL_M and dangle < TOL_RAD


def test_nearest_solution_picks_the_reference_configuration():
    for q in random_configurations(30, seed=4):
        best = solve_nearest(flange_pose(q), q)
        assert best.within_limits
        np.testing.assert_allclose(best.q, q, atol=1e-7)


def test_solutions_outside_the_joint_limits_are_flagged_and_skipped():
    # Reach far forward and low: the left-arm solutions need θ2 beyond its [-45°, 225°].
    q = np.array([0.0, -0.6, -0.9, 0.0, 0.3, 0.0])
    solutions = inverse_kinematics(flange_pose(q))
    flagged = [s for s in solutions if not s.within_limits]
    assert flagged
    for s in flagged:
        # Some joint has no 2π representation inside its range.
        shifts = np.array(s.q)[:, None] + 2 * np.pi * np.arange(-2, 3)[None, :]
        inside = (shifts >= LOWER[:, None]) & (shifts <= UPPER[:, None])
        assert not np.all(inside.any(axis=1))
    best = nearest_solution(solutions, np.zeros(6))
    assert best.within_limits
    assert np.all(np.array(best.q) >= LOWER - 1e-12) and np.all(np.array(best.q) <= UPPER + 1e-12)
    with pytest.raises(UnreachablePoseError, match="joint limits"):
        nearest_solution(flagged, np.zeros(6))


@pytest.mark.parametrize("p, match", [
    ([2.0, 0.0, 0.7], "reaches only"),  # beyond the 0.86 m reach
    ([0.05, 0.05, 0.9], "shoulder offset"),  # inside the d3 cylinder round the joint-1 axis
])
def test_unreachable_targets_raise_a_clear_input_error(p, match):
    X = np.eye(4)
    X[:3, 3] = p
    with pytest.raises(UnreachablePoseError, match=match):
        inverse_kinematics_wrist(X)
    assert issubclass(UnreachablePoseError, InputError)


@pytest.mark.parametrize("X", [np.eye(3), np.full((4, 4), np.nan), np.diag([1.0, 1.0, -1.0, 1.0]),
                               np.diag([2.0, 1.0, 1.0, 1.0])])
def test_malformed_poses_are_rejected(X):
    with pytest.raises(InputError, match="X_AE"):
        inverse_kinematics(X)


def test_named_poses_lie_within_the_joint_limits_and_unknown_names_list_the_choices():
    for name in NAMED_POSES:
        q = named_pose(name)
        assert np.all(q >= LOWER) and np.all(q <= UPPER), name
    with pytest.raises(InputError, match="qz, qr, qs, qn"):
        named_pose("home")


def test_ready_pose_points_the_arm_straight_up():
    X = flange_pose(named_pose("qr"))
    np.testing.assert_allclose(X[:3, 2], [0, 0, 1], atol=1e-15)
    assert X[2, 3] == pytest.approx(0.67183 + 0.4318 + 0.4318 + 0.05625)
    assert math.hypot(X[0, 3], X[1, 3]) == pytest.approx(math.hypot(0.0203, 0.15005))


@pytest.fixture(scope="module")
def drake_tool_jacobian():
    """J(q, X_ET) (6×6, ω then v, in puma_base) of a tool point on the flange, from Drake."""
    from pydrake.multibody.tree import JacobianWrtVariable

    plant = MultibodyPlant(0.0)
    model = add_puma560(plant)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    A, E = plant.GetFrameByName("puma_base", model), plant.GetFrameByName("puma_flange", model)

    def J(q, X_ET):
        plant.SetPositions(context, q)
        return plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, E, X_ET[:3, 3], A, A)

    return J


def test_tool_jacobian_matches_drake(drake_tool_jacobian):
    # A tool 8 cm out along the flange's z and 1 cm to the side, turned about x.
    X_ET = RigidTransform(RollPitchYaw(0.3, 0.0, 0.0), [0.01, 0.0, 0.08]).GetAsMatrix4()
    for q in random_configurations(20, seed=9):
        J_drake = drake_tool_jacobian(q, X_ET)
        np.testing.assert_allclose(tool_jacobian(q, X_ET), J_drake, atol=1e-12)
    np.testing.assert_allclose(tool_jacobian(q)[:3], J_drake[:3], atol=1e-12)  # ω does not depend on T
    with pytest.raises(InputError, match="X_ET"):
        tool_jacobian(q, np.eye(3))


def test_stacked_tool_jacobians_are_the_single_ones_bit_for_bit_and_match_drake(drake_tool_jacobian):
    X_ET = RigidTransform(RollPitchYaw(-0.4, 0.2, 1.1), [0.02, -0.01, 0.08]).GetAsMatrix4()
    qs = random_configurations(30, seed=21)
    for stack in (qs[:1], qs[1:3], qs[3:]):
        J = tool_jacobians(stack, X_ET)
        assert J.shape == (len(stack), 6, 6) and J.flags.c_contiguous
        for q, J_q in zip(stack, J):
            assert np.array_equal(J_q, tool_jacobian(q, X_ET))
            np.testing.assert_allclose(J_q, drake_tool_jacobian(q, X_ET), rtol=0, atol=1e-9)
    assert np.array_equal(tool_jacobians(qs[:2].tolist(), X_ET), tool_jacobians(qs[:2], X_ET))  # lists too


def _all_eight_nearest(X_AE, reference):
    """What solve_nearest stands for: all 8 solutions fitted nearest the reference (a
    singular wrist keeping its θ4), then the nearest within the limits."""
    return nearest_solution(inverse_kinematics(X_AE, theta4_singular_rad=reference[3], q_reference=reference),
                            reference)


def test_solve_nearest_is_the_nearest_of_all_eight_solutions_bit_for_bit():
    """solve_nearest solves only the branches that can be nearest; it must return exactly
    the solution the full enumeration picks (or raise the same error), also at singular
    wrists, on the joint limits and for references far from every solution."""
    rng = np.random.default_rng(5)
    for k, q in enumerate(random_configurations(400, seed=17)):
        if k % 4 == 0:
            q[4] = (0.0, 1e-13, 1e-9, math.pi - 1e-7)[k // 4 % 4]  # singular and nearly singular wrists
        if k % 5 == 1:
            j = k % 6
            q[j] = (LOWER, UPPER)[k % 2][j]  # on a joint limit
        X_AE = flange_pose(q)
        for reference in (q + rng.normal(0.0, 0.01, 6), q + rng.normal(0.0, 1.0, 6), rng.uniform(LOWER, UPPER), q):
            try:
                expected = _all_eight_nearest(X_AE, reference)
            except UnreachablePoseError as e:
                with pytest.raises(UnreachablePoseError, match=re.escape(str(e))):
                    solve_nearest(X_AE, reference)
                continue
            got = solve_nearest(X_AE, reference)
            assert got == expected
            assert [x.hex() for x in got.q] == [x.hex() for x in expected.q]


def _fit_angle_by_search(value, target, lower, upper):
    """Every 2π shift of ``value`` into [lower, upper], the first nearest ``target``
    (what kinematics._fit_angle stands for)."""
    k_low = math.ceil((lower - value) / (2.0 * math.pi) - 1e-12)
    k_high = math.floor((upper - value) / (2.0 * math.pi) + 1e-12)
    best = None
    for k in range(k_low, k_high + 1):
        candidate = value + 2.0 * math.pi * k
        if best is None or abs(candidate - target) < abs(best - target):
            best = candidate
    return None if best is None else min(max(best, lower), upper)


def test_angle_fitting_shortcut_is_the_search_bit_for_bit():
    """An in-range angle near its target is returned without the search: the same float
    (the sign of a zero included) for angles in and out of range, near and far."""
    rng = np.random.default_rng(3)
    for lower, upper in zip(LOWER, UPPER):
        values = np.concatenate((rng.uniform(-7.0, 7.0, 300), [0.0, -0.0, lower, upper, math.pi, -math.pi]))
        for value in values.tolist():
            for target in (value, value + 2.9, value - 3.1, rng.uniform(-7.0, 7.0), 0.0):
                expected = _fit_angle_by_search(value, target, lower, upper)
                got = _fit_angle(value, target, lower, upper)
                assert (got is None and expected is None) or got.hex() == expected.hex(), (value, target)
