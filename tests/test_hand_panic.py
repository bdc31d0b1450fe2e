"""The hand side of the panic line (App. C): each cause trips the hand servo, every motor
then holds near its angle at the trip and commands are ignored until a reset, a normal
stall (closing until stall, the squeeze) never trips, and a panic from the arm holds the
hand. Closed loop on the hand-only bench (SAP plant, drives, sensors, servo)."""

import numpy as np
import pytest

from hand_drake.control.hand_panic import (
    HandPanicLimits, hand_hold_excursion_bound_rad, hand_trip_cause, injected_hand_cause)
from hand_drake.control.hand_servo import HandServo, ServoMode
from hand_drake.control.panic import NOT_TRIPPED_TIME_S, PanicCause
from hand_drake.errors import InputError
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.units import CM, DEG

C = PanicCause
P = UPennHandParams()
S = HandServoParams()
PEAK = P.motor.peak_torque_Nm
POS, VEL, FORCE, TORQUE = ServoMode.POSITION, ServoMode.VELOCITY, ServoMode.FORCE, ServoMode.TORQUE
# The peg of the clutch tests: the thumb's link 1 meets it at q1 ≈ 20°, link 2 at q2 ≈ 82°.
PEG = Peg(radius_m=1.5 * CM, p_HoPo_H=(-0.47 * CM, 0.0, 3.97 * CM))
HOLD_BOUND = hand_hold_excursion_bound_rad(S.max_speed_rad_per_s, S.max_acceleration_rad_per_s2,
                                           S.max_jerk_rad_per_s3, S.period_s)


def thumb_command(bench, mode, setpoint):
    bench.command([mode, POS, POS, POS], [setpoint, 0.0, 0.0, bench.palm_motor_angle(bench.palm_angle_rad)])


def fix(bench, name, value):
    bench.diagram.GetInputPort(f"hand.{name}").FixValue(bench.context, [float(value)])


def panic(bench):
    return {name: bench.output(f"hand.{name}")[0] for name in ("panic_out", "panic_cause", "panic_trip_time_s")}


def run(bench, duration):
    """Samples every servo period: time, encoder angles, panic outputs."""
    rows = []
    end = bench.time + duration
    while bench.time < end - 1e-9:
        bench.advance(bench.time + S.period_s)
        rows.append({"t": bench.time, "angles": bench.output("hand.motor_position_measured"),
                     "torque": bench.output("hand.motor_torque_commanded"), **panic(bench)})
    return rows


def angles_at(rows, t):
    """Encoder angles of the first sample at or after ``t``."""
    return next(r["angles"] for r in rows if r["t"] >= t - 1e-9)


def assert_holds(bench, rows, trip_time_s):
    """After the trip every motor holds the angle the servo measured at the trip (its
    position reference at rest): that angle is at most one servo period of motion at the
    speed limit from the sample around the trip, no motor goes further from it than the
    excursion bound, and each ends at rest close to it (a finger held against an object
    keeps a small steady error: the hold's PD does not press the pad in again)."""
    servo = bench.systems.servo
    hold = servo.GetOutputPort("position_reference").Eval(servo.GetMyContextFromRoot(bench.context))
    np.testing.assert_allclose(hold, angles_at(rows, trip_time_s), atol=S.max_speed_rad_per_s * S.period_s)
    after = np.array([r["angles"] for r in rows if r["t"] >= trip_time_s])
    assert np.max(np.abs(after - hold)) <= HOLD_BOUND
    np.testing.assert_allclose(after[-1], hold, atol=0.1)  # motor rad: 0.06° of joint 2


def test_trip_causes_in_order_and_limits_are_validated():
    quiet = dict(tracking_errors_rad=[0.0] * 4, saturated_times_s=[0.0] * 4)
    assert hand_trip_cause(HandPanicLimits(), fault=0.0, **quiet) == C.NONE
    assert hand_trip_cause(HandPanicLimits(), fault=1.0, **quiet) == C.HAND_FAULT
    assert injected_hand_cause(C.HAND_MOTOR_OVERLOAD) == C.HAND_MOTOR_OVERLOAD
    assert injected_hand_cause(C.ARM_FAULT) == C.HAND_FAULT, "an arm code injected on the hand is the hand's fault"
    assert injected_hand_cause(float("nan")) == C.HAND_FAULT
    both = dict(tracking_errors_rad=[0.0, 11.0, 0.0, 0.0], saturated_times_s=[2.1, 0.0, 0.0, 0.0])
    assert hand_trip_cause(HandPanicLimits(), fault=0.0, **both) == C.HAND_TRACKING_ERROR
    assert hand_trip_cause(HandPanicLimits(), fault=0.0, tracking_errors_rad=[0.0] * 4,
                           saturated_times_s=[0.0, 0.0, 2.01, 0.0]) == C.HAND_MOTOR_OVERLOAD
    assert hand_trip_cause(None, fault=0.0, **both) == C.NONE
    for field, value in (("tracking_error_rad", 0.0), ("overload_time_s", float("inf")), ("overload_time_s", True)):
        with pytest.raises(InputError, match=f"HandPanicLimits.{field}"):
            HandPanicLimits(**{field: value})
    with pytest.raises(InputError, match="panic_limits"):
        HandServo(PEAK, 1e-5, panic_limits=10.0)


def test_a_fault_trips_the_hand_and_every_motor_holds_until_reset():
    bench = HandBench(mode="tip")
    thumb_command(bench, VEL, 600.0)  # closing fast when the fault comes
    run(bench, 0.05)
    assert panic(bench)["panic_cause"] == 0.0 and panic(bench)["panic_trip_time_s"] == NOT_TRIPPED_TIME_S
    fix(bench, "fault", 1.0)
    rows = run(bench, 0.3)
    trip = rows[-1]["panic_trip_time_s"]
    assert rows[-1]["panic_out"] == rows[-1]["panic_cause"] == C.HAND_FAULT
    assert 0.05 < trip <= 0.05 + S.period_s + 1e-9, "trips at the first update that sees the fault"
    assert_holds(bench, rows, trip)
    # The fault gone, the latch holds: the velocity command stays ignored ...
    fix(bench, "fault", 0.0)
    rows = run(bench, 0.05)
    assert rows[-1]["panic_cause"] == C.HAND_FAULT
    assert np.ptp([r["angles"][0] for r in rows]) < 0.1
    # ... until a rising edge on panic_reset; then the thumb closes again.
    fix(bench, "panic_reset", 1.0)
    rows = run(bench, 0.05)
    assert rows[-1]["panic_cause"] == 0.0 and rows[-1]["panic_trip_time_s"] == NOT_TRIPPED_TIME_S
    assert rows[-1]["angles"][0] - rows[0]["angles"][0] > 5.0


def peg_bench():
    """The thumb just short of both contacts with the peg (as in the servo's force test)."""
    bench = HandBench(mode="tip", peg=PEG)
    bench.set_finger("thumb", 19.5 * DEG, 78 * DEG)
    return bench


def close_onto_the_peg(bench):
    """Closes the thumb at a low speed until link 2 presses on the peg."""
    thumb_command(bench, VEL, 60.0)
    while bench.output("hand.tendon_torque_measured")[0] < 0.05:
        bench.advance(bench.time + S.period_s)
        assert bench.time < 0.5


def test_a_position_move_blocked_by_the_peg_trips_on_tracking_error():
    bench = peg_bench()
    target = P.gear_train.joint2_ratio * 89 * DEG  # joint 2 nearly closed: link 2 meets the peg first
    thumb_command(bench, POS, target)
    rows = run(bench, 0.6)
    tripped = [r for r in rows if r["panic_cause"] != 0.0]
    assert tripped and tripped[0]["panic_out"] == C.HAND_TRACKING_ERROR
    trip = tripped[0]["panic_trip_time_s"]
    assert rows[-1]["angles"][0] < target - HandPanicLimits().tracking_error_rad
    assert_holds(bench, rows, trip)


def test_a_velocity_loop_stalled_on_the_peg_trips_on_overload():
    bench = peg_bench()
    thumb_command(bench, VEL, 150.0)
    rows = run(bench, HandPanicLimits().overload_time_s + 0.5)
    tripped = [r for r in rows if r["panic_cause"] != 0.0]
    assert tripped and tripped[0]["panic_out"] == C.HAND_MOTOR_OVERLOAD
    trip = tripped[0]["panic_trip_time_s"]
    # The velocity loop sat at the peak torque (link 2 stalled on the peg) for the
    # overload time before the trip, to within a servo period.
    before = [r for r in rows if r["t"] <= trip]
    start = next(r["t"] for r in reversed(before) if abs(r["torque"][0]) < PEAK * (1 - 1e-9))
    assert trip - start == pytest.approx(HandPanicLimits().overload_time_s, abs=2 * S.period_s)
    assert_holds(bench, rows, trip)


@pytest.mark.parametrize("mode, setpoint", [(TORQUE, PEAK), (FORCE, 1.0)])
def test_stalling_on_purpose_never_trips(mode, setpoint):
    """Closing until stall at the peak torque (TORQUE) and the squeeze (FORCE) hold the
    motor stalled on the peg for as long as they are asked: never an overload."""
    bench = peg_bench()
    close_onto_the_peg(bench)
    thumb_command(bench, mode, setpoint)
    rows = run(bench, HandPanicLimits().overload_time_s + 0.5)
    assert all(r["panic_cause"] == 0.0 for r in rows)
    assert np.ptp([r["angles"][0] for r in rows[-100:]]) < 0.05, "stalled"


def test_a_panic_from_the_arm_holds_the_hand_without_echoing():
    bench = HandBench(mode="tip")
    thumb_command(bench, VEL, 600.0)
    run(bench, 0.04)
    fix(bench, "panic_in", C.ARM_TRACKING_ERROR)
    rows = run(bench, 0.3)
    assert rows[-1]["panic_cause"] == C.ARM_TRACKING_ERROR
    assert all(r["panic_out"] == 0.0 for r in rows), "the hand's own line stays quiet"
    trip = rows[-1]["panic_trip_time_s"]
    assert 0.04 < trip <= 0.04 + S.period_s + 1e-9
    assert_holds(bench, rows, trip)
