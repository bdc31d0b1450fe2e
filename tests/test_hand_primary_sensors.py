"""Primary sensors with fixed inputs: encoder quantisation, potentiometer resolution and
noise, tendon tension, sampling period."""

import math

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.hand.primary_sensors import POTENTIOMETER_JOINTS, MotorEncoders, TendonTension
from hand_drake.params.upenn_hand import MOTORS

COUNT = 2 * math.pi / 4000


def encoder_context(angles):
    encoders = MotorEncoders(4000, period_s=1.75e-3)
    context = encoders.CreateDefaultContext()
    for motor, angle in zip(MOTORS, angles):
        encoders.GetInputPort(f"motor_state_{motor}").FixValue(context, [angle, 0.0])
    return encoders, context


def test_encoders_count_down_to_the_last_whole_count():
    angles = [0.0, 0.6 * COUNT, -0.1 * COUNT, 1234.7 * COUNT]
    encoders, context = encoder_context(angles)
    encoders.sample_now(context)
    counts = encoders.GetOutputPort("encoder_counts").Eval(context)
    np.testing.assert_array_equal(counts, [0, 0, -1, 1234])
    np.testing.assert_allclose(encoders.GetOutputPort("motor_position_measured").Eval(context), counts * COUNT)
    assert encoders.rad_per_count == pytest.approx(COUNT)


def test_encoders_sample_at_their_period_and_hold_between():
    from pydrake.systems.analysis import Simulator

    encoders, context = encoder_context([10 * COUNT] * 4)
    simulator = Simulator(encoders, context)
    simulator.AdvanceTo(1.0e-3)  # the sample at t = 0
    assert encoders.GetOutputPort("encoder_counts").Eval(context)[0] == 10
    encoders.GetInputPort("motor_state_thumb").FixValue(context, [20 * COUNT + 1e-9, 0.0])
    simulator.AdvanceTo(1.7e-3)
    assert encoders.GetOutputPort("encoder_counts").Eval(context)[0] == 10, "held until the next sample"
    simulator.AdvanceTo(1.8e-3)
    assert encoders.GetOutputPort("encoder_counts").Eval(context)[0] == 20


def test_encoder_counts_must_be_a_positive_integer():
    for bad in (0, -4000, 4000.5, True):
        with pytest.raises(InputError, match="counts per revolution"):
            MotorEncoders(bad, period_s=1.75e-3)


def potentiometer_reading(angles, **kwargs):
    from hand_drake.station.hand_bench import HandBench
    from hand_drake.hand.primary_sensors import JointPotentiometers

    bench = HandBench()
    sensor = JointPotentiometers(bench.model, period_s=1.75e-3, **kwargs)
    context = sensor.CreateDefaultContext()
    state = np.zeros(bench.model.num_states)
    for name, angle in zip(POTENTIOMETER_JOINTS, angles):
        state[bench.model.position_index(name)] = angle
    sensor.GetInputPort("hand_state").FixValue(context, state)
    sensor.sample_now(context)
    return sensor.GetOutputPort("joint_position_measured").Eval(context).copy()


def test_potentiometers_read_the_joint_angles_exactly_by_default():
    angles = np.linspace(-0.7, 1.5, len(POTENTIOMETER_JOINTS))
    np.testing.assert_array_equal(potentiometer_reading(angles), angles)


def test_potentiometer_resolution_and_seeded_noise():
    angles = np.linspace(-0.7, 1.5, len(POTENTIOMETER_JOINTS))
    coarse = potentiometer_reading(angles, resolution_rad=0.01)
    np.testing.assert_allclose(coarse, np.round(angles / 0.01) * 0.01)
    assert np.max(np.abs(coarse - angles)) <= 0.005 + 1e-12
    noisy = potentiometer_reading(angles, noise_std_rad=0.002, seed=7)
    again = potentiometer_reading(angles, noise_std_rad=0.002, seed=7)
    np.testing.assert_array_equal(noisy, again)  # deterministic for a seed
    assert 0 < np.max(np.abs(noisy - angles)) < 0.01
    with pytest.raises(InputError, match="potentiometer noise"):
        potentiometer_reading(angles, noise_std_rad=-1.0)


def test_tendon_tension_reads_joint_2_torque_of_each_finger():
    sensor = TendonTension(period_s=1.75e-3)
    context = sensor.CreateDefaultContext()
    for i, finger in enumerate(("thumb", "finger_a", "finger_b")):
        sensor.GetInputPort(f"joint_torque_{finger}").FixValue(context, [9.0, 0.5 * (i + 1)])
    sensor.sample_now(context)
    np.testing.assert_allclose(sensor.GetOutputPort("tendon_torque_measured").Eval(context), [0.5, 1.0, 1.5])
