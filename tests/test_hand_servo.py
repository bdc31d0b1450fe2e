"""The 1.75 ms hand servo: its modes in closed loop with the real drives and plant, its
limits (peak torque, open → closed no faster than 0.20 s), and bad commands."""

import math

import numpy as np
import pytest

from hand_drake.control.hand_servo import HandServo, ServoMode, check_mode
from hand_drake.errors import InputError
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.units import CM, DEG

P = UPennHandParams()
S = HandServoParams()
PEAK = P.motor.peak_torque_Nm
POS, VEL, FORCE, TORQUE = ServoMode.POSITION, ServoMode.VELOCITY, ServoMode.FORCE, ServoMode.TORQUE
PEG = Peg(radius_m=1.5 * CM, p_HoPo_H=(-0.47 * CM, 0.0, 3.97 * CM))


def thumb_command(bench, mode, setpoint):
    bench.command([mode, POS, POS, POS], [setpoint, 0.0, 0.0, bench.palm_motor_angle(bench.palm_angle_rad)])


def run(bench, duration):
    rows = []
    end = bench.time + duration
    while bench.time < end - 1e-9:
        bench.advance(bench.time + S.period_s)
        q1, q2 = bench.finger_angles("thumb")
        rows.append({"t": bench.time, "q1": q1, "q2": q2,
                     "speed": bench.drive_output("thumb", "motor_state")[1],
                     "torque": bench.output("hand.motor_torque_commanded"),
                     "tendon": bench.output("hand.tendon_torque_measured")[0],
                     "encoder": bench.output("hand.motor_position_measured")[0]})
    return rows


def servo_context(mode, setpoint, angle=0.0):
    servo = HandServo(PEAK, P.motor.viscous_damping_Nm_s_per_rad)
    context = servo.CreateDefaultContext()
    servo.GetInputPort("mode").FixValue(context, [mode, POS, POS, POS])
    servo.GetInputPort("setpoint").FixValue(context, [setpoint, 0.0, 0.0, 0.0])
    servo.GetInputPort("motor_position_measured").FixValue(context, [angle, 0.0, 0.0, 0.0])
    servo.GetInputPort("tendon_torque_measured").FixValue(context, [0.0, 0.0, 0.0])
    # Fingers half closed (no reset in progress), the motors delivering nothing.
    servo.GetInputPort("joint_position_measured").FixValue(context, [0.5] * 7)
    servo.GetInputPort("motor_torque_measured").FixValue(context, [0.0] * 4)
    servo.set_break_torque_predicted(context, 0.9)
    return servo, context


def test_torque_mode_passes_the_setpoint_clipped_to_the_peak():
    from pydrake.systems.analysis import Simulator

    for setpoint, expected in ((0.02, 0.02), (-0.5, -PEAK), (1.0, PEAK)):
        servo, context = servo_context(TORQUE, setpoint)
        Simulator(servo, context).AdvanceTo(S.period_s)
        assert servo.GetOutputPort("torque_commanded").Eval(context)[0] == pytest.approx(expected)


def test_position_mode_moves_to_its_target_within_the_limits():
    bench = HandBench(mode="tip")
    target = P.gear_train.joint2_ratio * 45 * DEG  # joint 2 rigid to the motor: q2 = 45°
    thumb_command(bench, POS, target)
    rows = run(bench, 0.35)
    count = 2 * math.pi / P.motor.encoder_counts_per_rev
    assert rows[-1]["encoder"] == pytest.approx(target, abs=2 * count)
    assert rows[-1]["q2"] == pytest.approx(45 * DEG, abs=0.05 * DEG)
    assert max(abs(r["speed"]) for r in rows) <= 1.02 * S.max_speed_rad_per_s
    assert max(np.max(np.abs(r["torque"])) for r in rows) <= PEAK + 1e-12
    assert abs(rows[-1]["speed"]) < 1.0, "at rest on the target"


# At a 1.75 ms plant step the drives update at 1.3125 ms, after the servo's 0.875 ms: at
# the 0.875 ms drive phase (half a step) they applied each torque a servo period late and
# the loop overshot to 154 rad/s for 150.
@pytest.mark.parametrize("plant_step_s", [0.875e-3, 1.75e-3])
def test_velocity_mode_tracks_its_setpoint(plant_step_s):
    bench = HandBench(mode="tip", time_step_s=plant_step_s)
    bench.set_finger("thumb", 40 * DEG)
    for setpoint in (-300.0, 150.0):
        thumb_command(bench, VEL, setpoint)
        rows = run(bench, 0.06)
        speeds = [r["speed"] for r in rows[-10:]]
        assert np.mean(speeds) == pytest.approx(setpoint, rel=0.02)


def test_force_mode_holds_the_tendon_torque_after_breakaway():
    bench = HandBench(mode="tip", peg=PEG)
    bench.set_finger("thumb", 19.5 * DEG, 78 * DEG)  # just short of both contacts
    thumb_command(bench, VEL, 60.0)
    while bench.output("hand.tendon_torque_measured")[0] < 0.05:  # link 2 touches
        bench.advance(bench.time + S.period_s)
        assert bench.time < 0.5
    assert bench.output("hand.clutch_state")[0] == 1, "joint 1 has broken away"
    for setpoint in (0.5, 1.0, 1.2):
        thumb_command(bench, FORCE, setpoint)
        rows = run(bench, 0.05)
        for r in rows[-10:]:
            assert r["tendon"] == pytest.approx(setpoint, rel=0.02)
    # Easing: the worm holds the tendon, so the motor must turn back; that re-grips the
    # clutch and backs joint 1 off too, and the tension dips before it settles.
    thumb_command(bench, FORCE, 0.6)
    rows = run(bench, 0.3)
    assert rows[-1]["tendon"] == pytest.approx(0.6, rel=0.05)
    assert min(r["tendon"] for r in rows) > 0.2, "link 2 stays on the peg"


@pytest.mark.parametrize("plant_step_s", [0.875e-3, 1.75e-3])
@pytest.mark.parametrize("mode, setpoint", [(POS, 64.0 * 135 * DEG), (TORQUE, PEAK), (VEL, 1e4)])
def test_open_to_closed_takes_no_less_than_0_20_s(mode, setpoint, plant_step_s):
    """App. A: "Fully Open to Fully Closed, Minimum Time: 0.20 seconds", whatever the
    command: the servo's speed limit (a position move's trajectory, a velocity reference
    and the speed governor) keeps every mode above it."""
    bench = HandBench(mode="tip", time_step_s=plant_step_s)
    thumb_command(bench, mode, setpoint)
    rows = run(bench, 0.35)
    closed = next(r["t"] for r in rows if r["q1"] >= P.finger.joint1_closed_rad - 0.5 * DEG)
    assert 0.20 <= closed < 0.30
    assert max(abs(r["speed"]) for r in rows) <= 1.02 * S.max_speed_rad_per_s


def test_switching_modes_mid_move_is_bumpless():
    bench = HandBench(mode="tip")
    thumb_command(bench, VEL, 300.0)
    run(bench, 0.05)
    before = bench.output("hand.motor_torque_commanded")[0]
    thumb_command(bench, POS, P.gear_train.joint2_ratio * 60 * DEG)
    rows = run(bench, 0.01)
    # The position loop starts from the measured angle and speed: no step to the peak.
    assert abs(rows[0]["torque"][0] - before) < 0.25 * PEAK
    assert rows[0]["speed"] > 250.0


def test_bad_servo_commands_raise_input_errors():
    from pydrake.systems.analysis import Simulator

    assert check_mode("force") is FORCE and check_mode(3) is TORQUE
    for bad in (4, -1, 1.5, "spin"):
        with pytest.raises(InputError, match="servo mode of thumb must be one of 0 .position., 1"):
            check_mode(bad, "thumb")
    servo, context = servo_context(7, 0.0)
    with pytest.raises(InputError, match="servo mode"):
        Simulator(servo, context).AdvanceTo(S.period_s)
    servo, context = servo_context(VEL, float("nan"))
    with pytest.raises(InputError, match="setpoint of thumb must be finite"):
        Simulator(servo, context).AdvanceTo(S.period_s)
    with pytest.raises(InputError, match="servo peak torque"):
        HandServo(-1.0, 1e-5)


def test_force_mode_closing_freely_approaches_its_speed_limit_smoothly():
    """A finger closing freely in force mode (a fingertip flex before contact) is governed
    to the force loop's speed limit by a velocity-loop torque, not by a brake that acts only
    above the limit: the command does not switch period by period between the full force
    command and the brake (which, with a noisy speed estimate, jolts a light clutch — the
    egg's 0.25 N·m — away before contact), and the clutch stays engaged."""
    bench = HandBench(mode="tip", break_torque_Nm=0.25)
    thumb_command(bench, FORCE, 0.3)
    rows = run(bench, 0.15)
    governed = (1.0 - S.governor_margin) * S.force_max_speed_rad_per_s
    cruising = [r for r in rows if r["t"] > 0.05]
    speeds = [r["speed"] for r in cruising]
    assert max(speeds) <= 1.02 * S.force_max_speed_rad_per_s
    assert min(speeds) >= 0.8 * governed, "it cruises near the limit"
    torques = [r["torque"][0] for r in cruising]
    feedforward = (0.25 / S.joint1_ratio + 0.3 / S.joint2_ratio) / S.worm_efficiency
    steps = np.abs(np.diff(torques))
    assert np.max(steps) < 0.1 * feedforward, "no switching between the force command and a brake"
    assert bench.output("hand.clutch_state")[0] == 0, "joint 1 still follows the motor"


@pytest.mark.parametrize("plant_step_s", [0.875e-3, 1.75e-3])
def test_force_mode_wraps_link_2_on_at_its_speed_limit_after_breakaway(plant_step_s):
    """Once link 1 stops on the object and its clutch slips, the force loop's speed limit
    leaves the motor the torque the slipping clutch takes (Eq. 1: τ_break / (G1 η)), so
    link 2 wraps on at the governed speed instead of crawling (a squeeze starts so). At
    a 1.75 ms step the motor–contact loop is stiff (ω_n h ≈ 1): with the contact's load
    measured a step late the squeeze hunted between 0.5 and 3.2 N·m."""
    bench = HandBench(mode="tip", peg=PEG, time_step_s=plant_step_s)
    bench.set_finger("thumb", 19.5 * DEG, 68 * DEG)  # link 1 just short of the peg, link 2 14° short
    thumb_command(bench, FORCE, 1.2)
    rows = run(bench, 0.5)
    # 14° of joint 2 is 23 rad of motor: 0.24 s at the governed 97 rad/s.
    reached = next((r["t"] for r in rows if r["tendon"] >= 1.0), None)
    assert reached is not None and reached < 0.35, "link 2 wrapped on at the governed speed and pressed"
    governed = (1.0 - S.governor_margin) * S.force_max_speed_rad_per_s
    wrapping = [r["speed"] for r in rows if 0.05 < r["t"] < reached - 0.03]
    assert min(wrapping) >= 0.9 * governed and max(wrapping) <= 1.02 * S.force_max_speed_rad_per_s
    assert rows[-1]["tendon"] == pytest.approx(1.2, rel=0.05)
