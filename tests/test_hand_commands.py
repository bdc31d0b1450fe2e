"""Hand commands: the one command type (checked on construction), the joint-term commands'
setpoints and checks, and that they do what they say on the real hand (a reset sets the
τ_break it promises; close until stall stalls)."""

import math

import numpy as np
import pytest

from hand_drake.control.hand_commands import (
    MOTOR_MODES, HandCommand, MotorCommand, break_torque_after_reset, close_at_speed, close_until_stall,
    finger_joint1_to, finger_joint2_to, open_for_reset, palm_to_mode, reset_torque_for, squeeze, unpowered)
from hand_drake.control.hand_servo import ServoMode
from hand_drake.errors import InputError
from hand_drake.params.upenn_hand import MOTORS
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.units import CM, DEG

PEG = Peg(radius_m=1.5 * CM, p_HoPo_H=(-0.47 * CM, 0.0, 3.97 * CM))


def command(thumb=None, palm=None) -> HandCommand:
    """Thumb and palm as given, the other motors unpowered."""
    return HandCommand((thumb or unpowered(), unpowered(), unpowered(), palm or unpowered()))


def test_mode_names_are_the_servo_modes_in_code_order():
    assert MOTOR_MODES == tuple(m.name.lower() for m in sorted(ServoMode))


def test_motor_command_rejects_an_unknown_mode_or_a_non_finite_setpoint():
    with pytest.raises(InputError, match="motor mode must be one of position, velocity, force, torque; got 'grip'"):
        MotorCommand("grip", 0.0)
    with pytest.raises(InputError, match="motor setpoint must be finite"):
        MotorCommand("torque", float("nan"))


def test_commands_convert_joint_terms_to_motor_setpoints():
    joint2 = finger_joint2_to(45 * DEG)
    assert joint2.mode == "position" and joint2.setpoint == pytest.approx(96 * 45 * DEG)
    assert finger_joint1_to(0.0).setpoint == pytest.approx(64 * 45 * DEG)
    assert palm_to_mode("tip").setpoint == pytest.approx(64 * math.pi / 2)
    reset = open_for_reset(0.02)
    assert reset.mode == "torque" and reset.setpoint == -0.02
    assert break_torque_after_reset(0.02) == pytest.approx(41.6 * 0.02)
    assert reset_torque_for(0.5) == pytest.approx(0.5 / 41.6)
    assert squeeze(1.0).mode == "force" and close_at_speed(-0.5).mode == "velocity"
    modes, setpoints = command(thumb=close_until_stall(0.03)).servo_vectors()
    assert len(modes) == len(MOTORS) and modes[0] == ServoMode.TORQUE and setpoints[0] == 0.03
    assert (modes[1], setpoints[1]) == (ServoMode.TORQUE, 0.0)
    assert (unpowered().mode, unpowered().setpoint) == ("torque", 0.0)
    np.testing.assert_array_equal(HandCommand().with_motor(2, squeeze(1.0)).servo_vectors()[0], [0, 0, 2, 0])


@pytest.mark.parametrize("make, bad, message", [
    (finger_joint2_to, 2.0, "joint 2 angle"), (finger_joint1_to, -1.0, "joint 1 angle"),
    (open_for_reset, 0.0, "reset torque must be > 0"), (open_for_reset, 1.0, "reset torque must be in"),
    (close_until_stall, -0.01, "closing motor torque"), (squeeze, -1.0, "tendon torque"),
    (close_at_speed, 2.0, "speed fraction"), (reset_torque_for, 5.0, "break torque"),
    (palm_to_mode, "fist", "mode must be one of pinch"),
])
def test_commands_reject_what_the_hand_cannot_do(make, bad, message):
    with pytest.raises(InputError, match=message):
        make(bad)


def test_open_for_reset_sets_the_promised_break_torque_and_close_until_stall_stalls():
    bench = HandBench(mode="tip", peg=PEG)
    palm = palm_to_mode("tip")
    egg = reset_torque_for(0.4)  # a gentle clutch
    bench.command(*command(thumb=open_for_reset(egg), palm=palm).servo_vectors())
    bench.advance(0.1)
    assert bench.output("hand.break_torque")[0] == pytest.approx(0.4, rel=0.005)
    bench.command(*command(thumb=close_until_stall(0.03), palm=palm).servo_vectors())
    bench.advance(bench.time + 0.5)
    assert bench.output("hand.clutch_state")[0] == 1, "joint 1 broke away at the new τ_break"
    assert abs(bench.drive_output("thumb", "motor_state")[1]) < 1.0, "stalled"
    assert bench.output("hand.tendon_torque_measured")[0] > 0.3, "joint 2 squeezes the peg"
