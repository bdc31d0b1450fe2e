"""The panic line (App. C): cause codes and the latch protocol, the arm's trip conditions,
and, closed loop with the simulated arm (SAP plant at 0.875 ms), that every cause trips
the PUMA controller and that the arm then stops within its stated bound."""

import math

import numpy as np
import pytest
from puma_loop import PERIOD_S, X_EH, build_puma_loop, hand_payload

from hand_drake.control.arm_command import ArmCommand
from hand_drake.control.arm_panic import (ARM_AT_REST_RAD_PER_S, ARM_SETTLE_MARGIN_S, ArmPanicLimits,
                                          arm_stop_time_bound_s, arm_trip_cause)
from hand_drake.control.panic import (NOT_TRIPPED_TIME_S, PanicCause, PanicEvent, PanicLatch, panic_cause_from_signal,
                                      panic_cause_text, panic_events, panic_side)
from hand_drake.control.puma_controller import MotionPhase
from hand_drake.control.puma_controller_params import DEFAULT_MOTION_LIMITS, PumaControllerParams
from hand_drake.errors import InputError
from hand_drake.puma.kinematics import flange_pose
from hand_drake.puma.named_poses import named_pose

C = PanicCause


def test_cause_codes_are_unique_and_grouped_by_side():
    values = [c.value for c in C]
    assert len(set(values)) == len(values) and C.NONE == 0
    sides = {c: panic_side(c) for c in C}
    assert sides[C.NONE] == "none" and sides[C.EXTERNAL] == "external"
    assert {c for c, s in sides.items() if s == "arm"} == {
        C.ARM_TORQUE_SATURATED, C.ARM_TRACKING_ERROR, C.ARM_JOINT_LIMIT, C.ARM_FAULT}
    assert {c for c, s in sides.items() if s == "hand"} == {C.HAND_MOTOR_OVERLOAD, C.HAND_TRACKING_ERROR, C.HAND_FAULT}
    texts = [panic_cause_text(c) for c in C]
    assert len(set(texts)) == len(texts)
    assert panic_cause_text(2.0).startswith("arm:") and panic_cause_text(C.HAND_FAULT).startswith("hand:")


@pytest.mark.parametrize("value, cause", [
    (0.0, C.NONE), (-0.0, C.NONE), (2.0, C.ARM_TRACKING_ERROR), (11, C.HAND_MOTOR_OVERLOAD),
    (21.0, C.EXTERNAL), (7.0, C.EXTERNAL), (2.5, C.EXTERNAL), (float("nan"), C.EXTERNAL),
    (float("inf"), C.EXTERNAL), ("x", C.EXTERNAL), (None, C.EXTERNAL),
])
def test_signal_values_read_as_causes(value, cause):
    # A garbled line still stops both sides (EXTERNAL); only an exact 0 is no panic.
    assert panic_cause_from_signal(value) == cause


def test_latch_protocol():
    latch = PanicLatch()
    assert not latch.tripped and latch.trip_time_s == NOT_TRIPPED_TIME_S
    latch = latch.update(0.007)
    assert not latch.tripped
    latch = latch.update(0.014, own_cause=C.ARM_TRACKING_ERROR)
    assert (latch.own_cause, latch.cause, latch.trip_time_s) == (C.ARM_TRACKING_ERROR, C.ARM_TRACKING_ERROR, 0.014)
    # The first cause stays latched.
    latch = latch.update(0.021, own_cause=C.ARM_JOINT_LIMIT, panic_in=C.HAND_FAULT)
    assert (latch.own_cause, latch.cause, latch.trip_time_s) == (C.ARM_TRACKING_ERROR, C.ARM_TRACKING_ERROR, 0.014)
    # A rising reset edge clears it once the cause is gone ...
    latch = latch.update(0.028, reset_input=1.0)
    assert not latch.tripped and latch.own_cause == C.NONE and latch.trip_time_s == NOT_TRIPPED_TIME_S
    # ... a reset held high does not keep clearing: the other side's panic latches ...
    latch = latch.update(0.035, panic_in=C.HAND_MOTOR_OVERLOAD, reset_input=1.0)
    assert (latch.own_cause, latch.cause, latch.trip_time_s) == (C.NONE, C.HAND_MOTOR_OVERLOAD, 0.035)
    latch = latch.update(0.042, panic_in=C.HAND_MOTOR_OVERLOAD, reset_input=1.0)
    assert latch.tripped and latch.trip_time_s == 0.035
    # ... and a new edge while the other side still panics trips again at once.
    latch = latch.update(0.049, panic_in=C.HAND_MOTOR_OVERLOAD, reset_input=0.0)
    latch = latch.update(0.056, panic_in=C.HAND_MOTOR_OVERLOAD, reset_input=1.0)
    assert latch.cause == C.HAND_MOTOR_OVERLOAD and latch.trip_time_s == 0.056
    # Own causes take precedence over the received one at the same update.
    both = PanicLatch().update(0.1, own_cause=C.ARM_FAULT, panic_in=C.HAND_FAULT)
    assert both.own_cause == both.cause == C.ARM_FAULT


def test_panic_events_from_logged_samples():
    causes = [0, 0, 2, 2, 2, 0, 0, 11, 11]
    times = [-1, -1, 0.21, 0.21, 0.21, -1, -1, 0.882, 0.882]
    assert panic_events(causes, times) == [PanicEvent(0.21, C.ARM_TRACKING_ERROR),
                                           PanicEvent(0.882, C.HAND_MOTOR_OVERLOAD)]
    assert panic_events(causes, times)[1].side == "hand"
    with pytest.raises(InputError, match="as many cause samples"):
        panic_events(causes, times[:-1])


ZERO = np.zeros(6)
LOWER, UPPER = -np.full(6, 2.0), np.full(6, 2.0)


def trip(limits=ArmPanicLimits(), *, fault=0.0, q=ZERO, position=ZERO, velocity=ZERO, stop=None, saturated=0.0):
    return arm_trip_cause(limits, fault=fault, q=q, reference_position=position, reference_velocity=velocity,
                          reference_stop_position=position if stop is None else stop, saturated_time_s=saturated,
                          lower_rad=LOWER, upper_rad=UPPER)


def joint1(value):
    x = np.zeros(6)
    x[0] = value
    return x


def test_arm_trip_conditions():
    margin = ArmPanicLimits().joint_limit_margin_rad
    assert trip() == C.NONE
    assert trip(fault=4.0) == C.ARM_FAULT and trip(fault=99.0) == C.ARM_FAULT and trip(fault=21.0) == C.EXTERNAL
    assert trip(fault=float("nan")) == C.ARM_FAULT
    assert trip(q=joint1(math.radians(2.1))) == C.ARM_TRACKING_ERROR
    assert trip(q=joint1(math.radians(1.9))) == C.NONE
    assert trip(saturated=0.105) == C.ARM_TORQUE_SATURATED and trip(saturated=0.098) == C.NONE
    # Joint limit: braking would end inside the band, or the joint is inside it, moving towards the limit.
    inside = 2.0 - margin / 2.0
    assert trip(velocity=joint1(0.5), stop=joint1(inside)) == C.ARM_JOINT_LIMIT
    assert trip(q=joint1(-inside), position=joint1(-inside), velocity=joint1(-0.1)) == C.ARM_JOINT_LIMIT
    assert trip(q=joint1(inside), position=joint1(inside), velocity=joint1(-0.1)) == C.NONE  # moving out
    assert trip(q=joint1(inside), position=joint1(inside)) == C.NONE  # at rest in the band
    assert trip(velocity=joint1(0.5), stop=joint1(2.0 - 1.5 * margin)) == C.NONE
    # The fault comes first; without limits only the fault trips.
    assert trip(fault=4.0, q=joint1(1.0)) == C.ARM_FAULT
    assert trip(None, q=joint1(1.0), saturated=10.0) == C.NONE and trip(None, fault=1.0) == C.ARM_TORQUE_SATURATED


@pytest.mark.parametrize("field", ["tracking_error_rad", "torque_saturation_time_s", "joint_limit_margin_rad"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan"), True, "1"])
def test_bad_panic_limits_are_rejected(field, value):
    with pytest.raises(InputError, match=f"ArmPanicLimits.{field}"):
        ArmPanicLimits(**{field: value})
    with pytest.raises(InputError, match="panic_limits"):
        PumaControllerParams(panic_limits=0.1)


def test_stop_time_bound():
    # Joint brake: v/a + 2a/j = 1/2 + 2·2/20 = 0.7 s on joints 1–3 (2/4 + 8/40 on the
    # wrist); a default line brake is shorter (0.1/0.5 + 2·0.5/5 = 0.4 s).
    assert arm_stop_time_bound_s(DEFAULT_MOTION_LIMITS, (0.1, 0.5, 5.0)) == pytest.approx(
        0.7 + PERIOD_S + ARM_SETTLE_MARGIN_S)
    assert arm_stop_time_bound_s(DEFAULT_MOTION_LIMITS, (0.1, 0.05, 5.0)) == pytest.approx(
        2.0 + 0.02 + PERIOD_S + ARM_SETTLE_MARGIN_S)


def time_to_rest_after_trip(loop):
    """Time (s) from the trip to the arm at rest for good (every joint |v| below
    ARM_AT_REST_RAD_PER_S at every later sample)."""
    trip_time = loop.samples[-1]["panic_trip_time_s"][0]
    t = loop.series("time")
    moving = np.flatnonzero(np.abs(loop.series("v")).max(axis=1) >= ARM_AT_REST_RAD_PER_S)
    assert moving.size == 0 or moving[-1] + 1 < len(t), "still moving at the end of the run"
    return (t[moving[-1] + 1] if moving.size else t[0]) - trip_time


def assert_stopped_within_bound(loop, cause, *, own=True):
    last = loop.samples[-1]
    assert last["panic_cause"][0] == cause
    assert last["panic_out"][0] == (cause if own else 0.0)
    trip_time = last["panic_trip_time_s"][0]
    assert trip_time / PERIOD_S == pytest.approx(round(trip_time / PERIOD_S), abs=1e-9)  # at an update
    stop_time = time_to_rest_after_trip(loop)
    assert 0.0 < stop_time <= loop.controller.stop_time_bound_s()
    assert last["motion_phase"][0] in (MotionPhase.STOP_JOINT, MotionPhase.STOP_LINE)
    assert not last["velocity_commanded"].any()
    # A brake, not a jump: the reference velocity changes by at most a_max per second.
    dv = np.abs(np.diff(loop.series("velocity_commanded"), axis=0))
    assert np.all(dv <= np.array(DEFAULT_MOTION_LIMITS.max_acceleration) * PERIOD_S * 1.01 + 1e-12)
    for name in ("position_commanded", "torque_commanded"):
        assert np.all(np.isfinite(loop.series(name)))
    return trip_time, stop_time


def move(q0, joint_offsets, *, params=None, seconds, on_tick=None, forces=False):
    loop = build_puma_loop(q0, params=params)
    loop.command(ArmCommand.joint(q0 + np.asarray(joint_offsets)))
    loop.fix("fault", [0.0])
    loop.fix("panic_in", [0.0])
    if forces:
        loop.fix("applied_generalized_force", np.zeros(6))
    loop.simulator.Initialize()
    loop.advance_ticks(int(seconds / PERIOD_S), on_tick)
    return loop


def test_torque_saturation_trips_and_the_arm_stops():
    # Joint 5 clamped at 0.5 N·m: accelerating it at 4 rad/s² needs ≈ 0.7 N·m.
    params = PumaControllerParams(torque_limit_Nm=(97.6, 186.4, 89.4, 24.2, 0.5, 21.3))
    loop = move(named_pose("qz"), [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], params=params, seconds=1.5)
    saturated = loop.series("torque_saturated")[:, 4]
    first = np.flatnonzero(saturated)[0]
    trip_time, _ = assert_stopped_within_bound(loop, C.ARM_TORQUE_SATURATED)
    # Clamped for more than 0.1 s in a row before the trip (measured: 15 periods).
    assert np.all(saturated[first:int(round(trip_time / PERIOD_S))] == 1.0)
    assert 0.1 < trip_time - first * PERIOD_S <= 0.1 + 2 * PERIOD_S


def test_tracking_error_trips_and_the_arm_stops():
    # 60 N·m pushed onto joint 1 mid-move: the PD (1.46 kN·m/rad) gives way by ≈ 2.4°.
    def push(loop, k):
        if k == 43:
            loop.fix("applied_generalized_force", [60.0, 0.0, 0.0, 0.0, 0.0, 0.0])

    loop = move(named_pose("qz"), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], seconds=1.8, on_tick=push, forces=True)
    trip_time, _ = assert_stopped_within_bound(loop, C.ARM_TRACKING_ERROR)
    assert trip_time > 43 * PERIOD_S
    # It trips at the first update whose measured q is off by more than 2° from the
    # reference of the period just over: sample k-1 holds both (read at k·T).
    k = int(round(trip_time / PERIOD_S))
    error = np.abs(loop.series("q") - loop.series("position_commanded")).max(axis=1)
    assert error[k - 1] > math.radians(2.0) >= error[:k - 1].max()


def test_joint_limit_trips_before_the_band_and_the_arm_stops():
    # Joint 5 sent to its 100° limit.
    loop = move(named_pose("qz"), [0.0, 0.0, 0.0, 0.0, math.radians(100.0), 0.0], seconds=2.0)
    assert_stopped_within_bound(loop, C.ARM_JOINT_LIMIT)
    # Into the 2° band by at most one period at full wrist speed (2 rad/s · 7 ms = 0.8°).
    band = math.radians(100.0 - 2.0)
    assert loop.series("q")[:, 4].max() < band + math.radians(0.9)
    assert loop.series("position_commanded")[:, 4].max() < band + math.radians(0.9)


def test_fault_input_trips_commands_are_ignored_until_reset():
    q0 = named_pose("qz")
    q_new = q0 + np.array([-0.3, 0.2, 0.0, 0.0, 0.0, 0.0])

    def script(loop, k):
        if k == 70:
            loop.fix("fault", [float(C.ARM_FAULT)])
        if k == 180:  # a new command while tripped
            loop.command(ArmCommand.joint(q_new))
        if k == 220:
            loop.fix("fault", [0.0])
        if k == 230:
            loop.fix("panic_reset", [1.0])

    loop = move(q0, [0.8, 0.5, -0.5, 0.0, 0.0, 0.0], seconds=1.7, on_tick=script)
    tripped = loop.samples[:229]
    # Still tripped and holding through the new command.
    assert loop.samples[228]["panic_cause"][0] == C.ARM_FAULT
    assert loop.samples[228]["panic_trip_time_s"][0] == pytest.approx(70 * PERIOD_S, abs=1e-12)
    rest = loop.series("position_commanded")[170:229]
    assert np.all(rest == rest[0])
    # After the reset edge: clear, and off to the new target.
    assert loop.samples[230]["panic_cause"][0] == 0.0
    assert loop.samples[230]["panic_trip_time_s"][0] == NOT_TRIPPED_TIME_S
    assert loop.samples[232]["motion_phase"][0] == MotionPhase.JOINT
    loop.advance_ticks(int(2.0 / PERIOD_S))
    assert np.abs(loop.samples[-1]["q"] - q_new).max() < 1e-3 and loop.samples[-1]["target_reached"][0] == 1.0
    # The stop before the reset stayed within its bound.
    moving = np.flatnonzero(np.abs(np.array([s["v"] for s in tripped])).max(axis=1) >= ARM_AT_REST_RAD_PER_S)
    assert (moving[-1] + 2) * PERIOD_S - 70 * PERIOD_S <= loop.controller.stop_time_bound_s()


def test_panic_from_the_hand_stops_the_arm_without_echoing():
    def hand_trips(loop, k):
        if k == 60:
            loop.fix("panic_in", [float(C.HAND_MOTOR_OVERLOAD)])

    loop = move(named_pose("qz"), [0.8, 0.5, -0.5, 0.0, 0.0, 0.0], seconds=1.5, on_tick=hand_trips)
    trip_time, _ = assert_stopped_within_bound(loop, C.HAND_MOTOR_OVERLOAD, own=False)
    assert trip_time == pytest.approx(60 * PERIOD_S, abs=1e-12)
    events = panic_events(loop.series("panic_cause")[:, 0], loop.series("panic_trip_time_s")[:, 0])
    assert events == [PanicEvent(trip_time, C.HAND_MOTOR_OVERLOAD)]


def test_panic_during_a_line_stops_on_the_line():
    q0 = named_pose("qn")
    loop = build_puma_loop(q0, payload=hand_payload(), X_ET=X_EH)
    X_start = flange_pose(q0) @ X_EH
    direction = X_start[:3, 2]
    loop.command(ArmCommand.line(X_start, direction, 0.12))
    loop.fix("panic_in", [0.0])

    def operator_stops(loop, k):
        if k == 80:
            loop.fix("panic_in", [float(C.EXTERNAL)])

    loop.simulator.Initialize()
    loop.advance_ticks(int(1.6 / PERIOD_S), operator_stops)
    _, stop_time = assert_stopped_within_bound(loop, C.EXTERNAL, own=False)
    assert stop_time <= arm_stop_time_bound_s(DEFAULT_MOTION_LIMITS, (0.1, 0.5, 5.0))
    assert loop.samples[-1]["motion_phase"][0] == MotionPhase.STOP_LINE
    s = loop.series("line_progress_m")[:, 0]
    assert s[79] < s[-1] < s[79] + 0.02 and s[-1] < 0.12
    for sample in loop.samples:
        offset = (flange_pose(sample["q"]) @ X_EH)[:3, 3] - X_start[:3, 3]
        lateral = np.linalg.norm(offset - (offset @ direction) * direction)
        assert lateral < 1e-3
