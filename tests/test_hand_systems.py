"""add_hand_systems: the exported ports, the wheel-to-actuator wiring, the rates."""

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.station.hand_bench import HandBench
from hand_drake.hand.hand_model import finger_joint_names
from hand_drake.units import DEG

PORTS = {
    "hand.servo_mode": 4, "hand.servo_setpoint": 4, "hand.motor_position_measured": 4, "hand.encoder_counts": 4,
    "hand.motor_velocity_estimated": 4, "hand.motor_torque_commanded": 4, "hand.joint_position_measured": 7,
    "hand.joint_torque": 7, "hand.tendon_torque_measured": 3, "hand.clutch_state": 3, "hand.break_torque": 3,
    "hand.slip_memory": 3,
}


@pytest.fixture(scope="module")
def bench():
    return HandBench(mode="spherical")


def test_every_documented_port_is_exported_with_its_size(bench):
    diagram = bench.diagram
    for name, size in PORTS.items():
        if diagram.HasInputPort(name):
            assert diagram.GetInputPort(name).size() == size
        else:
            assert diagram.GetOutputPort(name).size() == size, name


def test_the_wheels_reach_the_plant_in_actuator_order(bench):
    plant, model = bench.plant, bench.model
    desired = plant.get_desired_state_input_port(model.model_instance).Eval(bench.plant_context)
    n = model.num_actuators
    for finger in ("thumb", "finger_a", "finger_b"):
        w1, w2, wd1, wd2 = bench.drive_output(finger, "desired_state")
        j1, j2 = finger_joint_names(finger)
        assert desired[model.actuator_index(j1)] == w1 and desired[model.actuator_index(j2)] == w2
        assert desired[n + model.actuator_index(j1)] == wd1 and desired[n + model.actuator_index(j2)] == wd2
    psi, psi_dot = bench.drive_output("palm", "desired_state")
    assert desired[model.actuator_index("hand_palm_joint_a")] == pytest.approx(bench.palm_angle_rad)
    assert psi == pytest.approx(bench.palm_angle_rad) and psi_dot == 0.0


def test_servo_commands_change_only_at_its_own_rate():
    bench = HandBench(mode="tip")
    bench.command([1, 0, 0, 0], [300.0, 0.0, 0.0, bench.palm_motor_angle(bench.palm_angle_rad)])
    step = bench.plant.time_step()
    last = bench.output("hand.motor_torque_commanded")[0]
    changes = []
    for k in range(1, 60):
        bench.advance(k * step + 0.25 * step)  # between events
        now = bench.output("hand.motor_torque_commanded")[0]
        if now != last:
            changes.append(k)
        last = now
    # The servo updates every 1.75 ms, half a period after t = 0 (one 0.875 ms plant step:
    # after steps 1, 3, 5...): the command changes only in a sample interval holding one.
    period = bench.servo_params.period_s
    servo_instants = [0.5 * period + n * period for n in range(int(61 * step / period) + 1)]
    allowed = {k for k in range(1, 60) if any((k - 0.75) * step < t <= (k + 0.25) * step for t in servo_instants)}
    assert changes and set(changes) <= allowed


def test_matching_the_drives_to_an_unreachable_pose_is_refused():
    bench = HandBench()
    bench.model.joint("hand_thumb_joint_1").set_angle(bench.plant_context, 40 * DEG)  # q2 still 0
    with pytest.raises(InputError, match="not reachable"):
        bench.systems.match_plant(bench.model, bench.context)


def test_potentiometers_and_encoders_agree_with_the_plant_and_the_drives(bench):
    np.testing.assert_allclose(bench.output("hand.joint_position_measured"), bench.joint_angles(), atol=1e-12)
    thetas = [bench.drive_output(m, "motor_state")[0] for m in ("thumb", "finger_a", "finger_b", "palm")]
    np.testing.assert_allclose(bench.output("hand.motor_position_measured"), thetas, atol=2 * np.pi / 4000)
