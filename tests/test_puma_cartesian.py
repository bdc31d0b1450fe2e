"""The PUMA controller's line and stop modes (ArmCommand), closed loop with the simulated
arm (SAP plant at 0.875 ms) carrying the 1.5 kg hand as a payload (App. A), and its
command validation."""

import numpy as np
import pytest
from puma_loop import PERIOD_S, STEP_S, X_EH, build_puma_loop, hand_payload

from hand_drake.control.arm_command import (DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2, DEFAULT_LINE_MAX_SPEED_M_PER_S,
                                            ArmCommand)
from hand_drake.control.puma_controller import MotionPhase, PumaController
from hand_drake.control.puma_controller_params import DEFAULT_MOTION_LIMITS
from hand_drake.errors import InputError
from hand_drake.puma.kinematics import flange_pose, solve_nearest
from hand_drake.puma.model import make_puma_controller_plant
from hand_drake.puma.named_poses import named_pose

# Stated tolerances of the approach (the brief's): lateral distance of the measured palm
# from its line, and its orientation error from the start orientation.
LINE_LATERAL_TOLERANCE_M = 1e-3
LINE_ORIENTATION_TOLERANCE_RAD = np.radians(0.5)
# Where the arm must end along the line, measured at rest.
FINAL_DISTANCE_TOLERANCE_M = 0.5e-3
V_MAX = np.array(DEFAULT_MOTION_LIMITS.max_velocity)
A_MAX = np.array(DEFAULT_MOTION_LIMITS.max_acceleration)


def palm_down_start():
    """Joint angles with the palm facing down (H's z along -z of A) 35 cm above the
    pedestal's mounting surface, 55 cm out: a table-top reach (ch. 5)."""
    X_AH = np.eye(4)
    X_AH[:3, :3] = np.diag([1.0, -1.0, -1.0])
    X_AH[:3, 3] = [0.55, 0.15, 0.35]
    return np.array(solve_nearest(X_AH @ np.linalg.inv(X_EH), named_pose("qn")).q)


def palm_pose(q):
    return flange_pose(q) @ X_EH


def line_errors(samples, X_AT_start, direction):
    """Per sample: (arc length along the line, lateral distance from it, orientation
    error), of the measured palm."""
    out = []
    for sample in samples:
        X = palm_pose(sample["q"])
        offset = X[:3, 3] - X_AT_start[:3, 3]
        along = float(offset @ direction)
        lateral = float(np.linalg.norm(offset - along * direction))
        R = X_AT_start[:3, :3].T @ X[:3, :3]
        angle = float(np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)))
        out.append((along, lateral, angle))
    return np.array(out)


def assert_reference_continuous(loop, limits_slack=1.01):
    """Joint reference: no step larger than v_max·T, no velocity step larger than
    a_max·T (a jump in position or velocity would show as one)."""
    p, v = loop.series("position_commanded"), loop.series("velocity_commanded")
    assert np.all(np.abs(np.diff(p, axis=0)) <= V_MAX * PERIOD_S * limits_slack + 1e-12)
    assert np.all(np.abs(np.diff(v, axis=0)) <= A_MAX * PERIOD_S * limits_slack + 1e-12)


def test_palm_approach_with_payload_stays_on_its_line():
    q0 = palm_down_start()
    loop = build_puma_loop(q0, payload=hand_payload(), X_ET=X_EH)
    X_start = palm_pose(q0)
    direction = X_start[:3, 2]  # the palm normal (down)
    distance = 0.12
    loop.command(ArmCommand.line(X_start, direction, distance))
    loop.simulator.Initialize()
    loop.advance_ticks(int(2.2 / PERIOD_S))
    errors = line_errors(loop.samples, X_start, direction)
    assert errors[:, 1].max() < LINE_LATERAL_TOLERANCE_M  # measured ≈ 0.05 mm
    assert errors[:, 2].max() < LINE_ORIENTATION_TOLERANCE_RAD  # measured ≈ 0.007°
    assert errors[-1, 0] == pytest.approx(distance, abs=FINAL_DISTANCE_TOLERANCE_M)
    # The progress output is the reference's arc length; the arm follows it within 2 mm
    # (20 ms of motion at 10 cm/s; measured ≈ 1.3 mm). The reference read at tick k+1 is
    # the one the controller aimed at at tick k.
    progress = loop.series("line_progress_m")[:, 0]
    assert np.abs(progress[:-1] - errors[1:, 0]).max() < 2e-3
    assert np.all(np.diff(progress) >= -1e-12)  # never backwards on a plain approach
    assert np.all(np.diff(progress) <= DEFAULT_LINE_MAX_SPEED_M_PER_S * PERIOD_S + 1e-12)
    assert progress[-1] == distance
    last = loop.samples[-1]
    assert last["target_reached"][0] == 1.0 and last["line_unreachable"][0] == 0.0
    assert last["motion_phase"][0] == MotionPhase.LINE and last["panic_cause"][0] == 0.0
    assert_reference_continuous(loop)


def test_distance_changed_mid_motion_is_followed_smoothly():
    q0 = palm_down_start()
    loop = build_puma_loop(q0, payload=hand_payload(), X_ET=X_EH)
    X_start = palm_pose(q0)
    direction = X_start[:3, 2]
    command = ArmCommand.line(X_start, direction, 0.15)
    loop.command(command)
    loop.simulator.Initialize()
    change_tick = 100  # 0.7 s: at full approach speed, about 5.5 cm along
    new_target = {}

    def contact_sensed(loop, k):
        if k == change_tick:
            # "stop early": 5 mm beyond where the reference is, inside its braking distance.
            new_target["m"] = float(loop.samples[-1]["line_progress_m"][0]) + 0.005
            loop.command(command.with_distance(new_target["m"]))

    loop.advance_ticks(int(2.0 / PERIOD_S), contact_sensed)
    s = loop.series("line_progress_m")[:, 0]
    assert 0.04 < s[change_tick - 1] < 0.07
    s_dot = np.diff(s) / PERIOD_S
    # Arc length: speed and acceleration within the line's limits across the change.
    assert np.all(np.abs(s_dot) <= DEFAULT_LINE_MAX_SPEED_M_PER_S + 1e-9)
    assert np.all(np.abs(np.diff(s_dot)) <= DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2 * PERIOD_S + 1e-9)
    assert_reference_continuous(loop)
    # It brakes through the new target (less than its braking distance beyond) and
    # comes back to it.
    assert new_target["m"] < s.max() < new_target["m"] + 0.02
    errors = line_errors(loop.samples, X_start, direction)
    assert errors[-1, 0] == pytest.approx(new_target["m"], abs=FINAL_DISTANCE_TOLERANCE_M)
    assert errors[:, 1].max() < LINE_LATERAL_TOLERANCE_M
    assert loop.samples[-1]["target_reached"][0] == 1.0


def test_joint_line_stop_switching_is_continuous():
    q0 = named_pose("qn")
    q_goal = q0 + np.array([0.4, 0.0, 0.2, 0.0, -0.2, 0.0])
    loop = build_puma_loop(q0, payload=hand_payload(), X_ET=X_EH)
    loop.command(ArmCommand.joint(q_goal))
    loop.simulator.Initialize()
    line = {}

    def switch(loop, k):
        phase = loop.samples[-1]["motion_phase"][0] if loop.samples else MotionPhase.JOINT
        if k == 60:  # mid joint move: a line from where the palm is now, along its normal
            X_start = palm_pose(loop.samples[-1]["q"])
            line["X"], line["d"] = X_start, X_start[:3, 2]
            loop.command(ArmCommand.line(X_start, X_start[:3, 2], 0.1))
        if phase == MotionPhase.LINE and "first_line_tick" not in line:
            line["first_line_tick"] = k
        if line.get("first_line_tick") == k - 40:  # 0.28 s along the line: stop
            line["s_at_stop"] = float(loop.samples[-1]["line_progress_m"][0])
            loop.command(ArmCommand.stop())

    loop.advance_ticks(int(3.5 / PERIOD_S), switch)
    phases = loop.series("motion_phase")[:, 0]
    assert np.all(phases[:60] == MotionPhase.JOINT)
    # The reference, moving away, first brakes and comes back to join the line's start.
    assert np.all(phases[60:line["first_line_tick"] - 1] == MotionPhase.LINE_JOIN)
    assert phases[line["first_line_tick"] + 39] == MotionPhase.LINE and phases[-1] == MotionPhase.STOP_LINE
    assert_reference_continuous(loop)
    # The stop happens along the line, within the braking distance.
    s_end = loop.samples[-1]["line_progress_m"][0]
    assert 0.01 < line["s_at_stop"] < s_end < line["s_at_stop"] + 0.02
    errors = line_errors(loop.samples[line["first_line_tick"]:], line["X"], line["d"])
    assert errors[:, 1].max() < LINE_LATERAL_TOLERANCE_M
    assert errors[:, 2].max() < LINE_ORIENTATION_TOLERANCE_RAD
    last = loop.samples[-1]
    assert not last["velocity_commanded"].any() and last["target_reached"][0] == 1.0
    assert np.abs(last["v"]).max() < 1e-2


def test_joint_stop_brakes_in_joint_space_and_holds():
    q0 = named_pose("qn")
    loop = build_puma_loop(q0)
    loop.command(ArmCommand.joint(q0 + 0.8))
    loop.simulator.Initialize()
    loop.advance_ticks(100)  # full speed on some joints
    assert np.abs(loop.samples[-1]["velocity_commanded"]).max() > 0.5
    loop.command(ArmCommand.stop())
    loop.advance_ticks(int(1.0 / PERIOD_S))
    v = loop.series("velocity_commanded")
    at_rest = np.flatnonzero(~np.any(v != 0.0, axis=1))
    # Brakes as fast as the limits allow: within v_max/a_max + 2 a_max/j_max = 0.7 s.
    assert at_rest.size and (at_rest[0] - 100) * PERIOD_S <= 0.7
    assert_reference_continuous(loop)
    assert loop.samples[-1]["motion_phase"][0] == MotionPhase.STOP_JOINT
    np.testing.assert_allclose(loop.samples[-1]["q"], loop.samples[-1]["position_commanded"], atol=1e-4)


def test_unreachable_line_stops_at_the_last_followable_point():
    q0 = named_pose("qn")  # tool along x of A
    loop = build_puma_loop(q0, payload=hand_payload(), X_ET=X_EH)
    X_start = palm_pose(q0)
    # Out along x, 50 cm: beyond the arm's reach (the arm stretches straight first).
    loop.command(ArmCommand.line(X_start, [1.0, 0.0, 0.0], 0.5, max_acceleration_m_per_s2=0.1))
    loop.simulator.Initialize()
    loop.advance_ticks(int(4.5 / PERIOD_S))
    for name in ("position_commanded", "velocity_commanded", "torque_commanded", "line_progress_m"):
        assert np.all(np.isfinite(loop.series(name)))
    last = loop.samples[-1]
    assert last["line_unreachable"][0] == 1.0
    s_end = last["line_progress_m"][0]
    assert 0.15 < s_end < 0.3  # the wrist centre can get ≈ 0.27 m further out
    assert last["target_reached"][0] == 1.0  # at rest where the line can no longer be followed
    errors = line_errors(loop.samples, X_start, np.array([1.0, 0.0, 0.0]))
    assert errors[-1, 0] == pytest.approx(s_end, abs=FINAL_DISTANCE_TOLERANCE_M)
    assert errors[:, 1].max() < LINE_LATERAL_TOLERANCE_M
    # The reference never asked more of a joint than its speed and acceleration limits.
    assert_reference_continuous(loop)
    assert np.all(np.abs(loop.series("velocity_commanded")) <= V_MAX + 1e-9)
    assert loop.samples[-1]["panic_cause"][0] == 0.0


def test_line_starting_out_of_reach_holds_and_is_flagged():
    q0 = named_pose("qn")
    loop = build_puma_loop(q0, X_ET=X_EH)
    X_far = palm_pose(q0)
    X_far[0, 3] = 2.0  # 2 m out
    loop.command(ArmCommand.line(X_far, [0.0, 0.0, -1.0], 0.1))
    loop.simulator.Initialize()
    loop.advance_ticks(30)
    last = loop.samples[-1]
    assert last["line_unreachable"][0] == 1.0 and last["motion_phase"][0] == MotionPhase.STOP_JOINT
    np.testing.assert_allclose(last["position_commanded"], q0, atol=1e-9)


def test_every_update_fires_at_a_multiple_of_7_ms_and_outputs_change_only_then():
    times = []

    class Recording(PumaController):
        def _update(self, context, discrete_state):
            times.append(context.get_time())
            super()._update(context, discrete_state)

    q0 = palm_down_start()
    loop = build_puma_loop(q0, X_ET=X_EH, controller_type=Recording)
    X_start = palm_pose(q0)
    loop.command(ArmCommand.line(X_start, X_start[:3, 2], 0.05))
    loop.simulator.Initialize()
    # Sample every plant step for 0.3 s.
    progress, torque = [], []
    steps = int(round(0.3 / STEP_S))
    for m in range(1, steps + 1):
        loop.simulator.AdvanceTo(m * STEP_S)
        progress.append(loop.output("line_progress_m")[0])
        torque.append(loop.output("torque_commanded"))
    ticks = np.array(times) / PERIOD_S
    np.testing.assert_allclose(ticks, np.arange(len(times)), rtol=0, atol=1e-9)
    assert len(times) == int(0.3 / PERIOD_S) + 1  # t = 0 ... 0.294 s (0.3 s itself not yet)
    steps_per_tick = int(round(PERIOD_S / STEP_S))
    changed = np.flatnonzero((np.diff(progress) != 0) | np.any(np.diff(torque, axis=0) != 0, axis=1)) + 1
    assert changed.size > 10
    # progress[m] is read at (m+1)·h; an update at k·T shows from k·T + h on.
    assert np.all(changed % steps_per_tick == 0), changed


X_GOOD = np.eye(4)


@pytest.mark.parametrize("make, match", [
    (lambda: ArmCommand(mode="reach"), "mode must be one of joint, line, stop"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 0.9], 0.1), "unit vector"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, float("nan"), 1.0], 0.1), "direction_A must be 3 finite"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0, 0.0], 0.1), "direction_A must be 3 finite"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], float("nan")), "distance_m must be a finite"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], -0.01), r"distance_m must be in \[0, 2\] m"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], 0.1, max_speed_m_per_s=-0.1), "line_max_speed_m_per_s"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], 0.1, max_speed_m_per_s=2.0), "line_max_speed_m_per_s"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], 0.1, max_acceleration_m_per_s2=0.0),
     "line_max_acceleration_m_per_s2 must be > 0"),
    (lambda: ArmCommand.line(X_GOOD, [0.0, 0.0, 1.0], 0.1, max_jerk_m_per_s3=float("inf")), "line_max_jerk"),
    (lambda: ArmCommand.line(np.diag([1.0, 1.0, 2.0, 1.0]), [0.0, 0.0, 1.0], 0.1), "rigid transform"),
    (lambda: ArmCommand.line(np.full((4, 4), np.nan), [0.0, 0.0, 1.0], 0.1), "finite 4×4"),
    (lambda: ArmCommand.line(np.eye(3), [0.0, 0.0, 1.0], 0.1), "finite 4×4"),
    (lambda: ArmCommand(mode="line", X_AT_start=X_GOOD, direction_A=(0.0, 0.0, 1.0)), "distance_m is required"),
    (lambda: ArmCommand.joint([0.0] * 5), "6 joint angles"),
    (lambda: ArmCommand.joint([0.0, 0.0, 0.0, 0.0, 3.0, 0.0]), r"joint 5 must be in \[-100, 100\] deg"),
    (lambda: ArmCommand.joint([0.0, float("nan"), 0.0, 0.0, 0.0, 0.0]), "joint 2 must be a finite"),
    (lambda: ArmCommand(mode="joint"), "q_target_rad .* is required"),
    (lambda: ArmCommand(mode="stop", q_target_rad=(0.0,) * 6), "q_target_rad does not apply to mode='stop'"),
    (lambda: ArmCommand(mode="joint", q_target_rad=(0.0,) * 6, distance_m=0.1), "distance_m does not apply"),
    (lambda: ArmCommand.joint([0.0] * 6).with_distance(0.1), "with_distance needs a mode='line'"),
])
def test_invalid_arm_commands_are_rejected(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_valid_commands_normalise_their_fields():
    from pydrake.math import RigidTransform

    command = ArmCommand.line(RigidTransform([0.1, 0.2, 0.3]), np.array([0.0, 0.0, 2.0]) / 2.0, 0.1)
    assert command.X_AT_start[0] == (1.0, 0.0, 0.0, 0.1) and command.direction_A == (0.0, 0.0, 1.0)
    assert command.line_limits == (0.1, 0.5, 5.0)
    assert command.with_distance(0.05).distance_m == 0.05
    assert ArmCommand.joint(np.zeros(6)).q_target_rad == (0.0,) * 6
    assert ArmCommand.stop().mode == "stop"


def test_controller_rejects_a_bad_tool_frame_and_a_foreign_command():
    plant = make_puma_controller_plant()
    with pytest.raises(InputError, match="X_ET must be a rigid transform"):
        PumaController(plant, X_ET=np.diag([1.0, 1.0, -1.0, 1.0]))
    loop = build_puma_loop(named_pose("qn"))
    from pydrake.common.value import AbstractValue

    loop.port("arm_command").FixValue(loop.context, AbstractValue.Make({"mode": "joint"}))
    with pytest.raises(InputError, match="arm_command must carry an ArmCommand"):
        loop.simulator.Initialize()
        loop.advance_ticks(1)


def test_without_a_command_the_arm_holds():
    q0 = named_pose("qn")
    loop = build_puma_loop(q0)
    loop.simulator.Initialize()
    loop.advance_ticks(50)
    assert loop.samples[-1]["motion_phase"][0] == MotionPhase.STOP_JOINT
    assert np.abs(loop.samples[-1]["q"] - q0).max() < 1e-5
