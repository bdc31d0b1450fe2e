"""The hand's drives and primary sensors in one system (HandDrivesAndSensors) against the
single-drive and single-sensor systems wired as separate Drake systems (three
BreakawayFingerDrive, a PalmDrive, MotorEncoders, JointPotentiometers, TendonTension, the
wheels through a Multiplexer and a permutation MatrixGain): on the same plant with the same
motor torques, every state and reading is equal bit for bit, through free closing onto the
stops (each clutch breaks away against joint 1's closed stop), opening and the reset on the
open stops, with noisy sensors; phase-locked, and with the sensors on a free-running
PC/AT clock (its own phase and tick period, ``rates: {free_running: true}``)."""

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.hand.breakaway_clutch import SLIPPING, BreakawayFingerDrive, FingerDriveModel
from hand_drake.hand.drives_and_sensors import HandDrivesAndSensors
from hand_drake.hand.hand_model import PALM_JOINTS, add_upenn_hand, finger_joint_names, set_default_grasp_mode
from hand_drake.hand.palm_drive import PalmDrive, PalmDriveModel
from hand_drake.hand.worm_drive import contact_load, contact_stiffness, drive_phase_after_servo, stop_load
from hand_drake.hand.primary_sensors import (
    EncoderReading, JointPotentiometers, MotorEncoders, PotentiometerReading, TendonReading, TendonTension)
from hand_drake.params.rates import MachineClock, Rates
from hand_drake.params.upenn_hand import FINGERS, MOTORS
from hand_drake.station.parts import add_discrete_plant
from hand_drake.units import DEG

SERVO = 1.75e-3
PEAK = 0.044
# (duration s, motor torques N·m): close hard (joint 1 reaches its stop, the clutch slips),
# open, hold open long enough for a reset (20 ms dwell).
SCHEDULE = [(0.12, [PEAK, 0.8 * PEAK, 0.6 * PEAK, 0.3 * PEAK]), (0.2, [-0.4 * PEAK] * 3 + [-0.3 * PEAK])]
SENSORS = {"potentiometer": dict(noise_std_rad=1e-4, resolution_rad=1e-5, seed=3),
           "tendon": dict(noise_std_Nm=1e-3, offset_std_Nm=2e-3, seed=4)}
# A free-running PC/AT clock: phase 0.6 ms, 80 ppm fast (station clocks allow +-100 ppm).
FREE_CLOCK = MachineClock(SERVO, offset_s=0.6e-3, rate_error=80e-6)


def _plant(builder):
    plant, _ = add_discrete_plant(builder, time_step_s=Rates().plant_time_step_s)
    model = add_upenn_hand(plant)
    psi = set_default_grasp_mode(model, "spherical")
    plant.Finalize()
    return plant, model, psi


def fused(clock=None):
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, model, psi = _plant(builder)
    h = plant.time_step()
    system = builder.AddSystem(HandDrivesAndSensors(
        model, {f: FingerDriveModel(model, f, period_s=h) for f in FINGERS}, PalmDriveModel(model, period_s=h),
        EncoderReading(4000), PotentiometerReading(model, period_s=SERVO, clock=clock, **SENSORS["potentiometer"]),
        TendonReading(period_s=SERVO, clock=clock, **SENSORS["tendon"]), sensor_period_s=SERVO, sensor_clock=clock))
    builder.Connect(plant.get_state_output_port(model.model_instance), system.GetInputPort("hand_state"))
    builder.Connect(system.GetOutputPort("desired_state"), plant.get_desired_state_input_port(model.model_instance))
    builder.ExportInput(system.GetInputPort("torque_commanded"), "torque")
    for name in ("motor_state", "joint_torque", "clutch_state", "break_torque", "slip_memory", "encoder_counts",
                 "motor_position_measured", "joint_position_measured", "tendon_torque_measured"):
        builder.ExportOutput(system.GetOutputPort(name), name)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    own = system.GetMyMutableContextFromRoot(context)
    system.set_palm_angle(own, psi)
    system.sample_now(own)
    return diagram, plant, context, lambda torques: diagram.GetInputPort("torque").FixValue(context, torques)


def separate(clock=None):
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import MatrixGain, Multiplexer

    builder = DiagramBuilder()
    plant, model, psi = _plant(builder)
    h = plant.time_step()
    drives = [builder.AddSystem(BreakawayFingerDrive(model, f, period_s=h)) for f in FINGERS]
    drives.append(builder.AddSystem(PalmDrive(model, period_s=h)))
    encoders = builder.AddSystem(MotorEncoders(4000, period_s=SERVO, clock=clock))
    pots = builder.AddSystem(JointPotentiometers(model, period_s=SERVO, clock=clock, **SENSORS["potentiometer"]))
    tendon = builder.AddSystem(TendonTension(period_s=SERVO, clock=clock, **SENSORS["tendon"]))
    state = plant.get_state_output_port(model.model_instance)
    wheels = builder.AddSystem(Multiplexer([4, 4, 4, 2]))
    n = model.num_actuators
    permutation = np.zeros((2 * n, 14))
    for i, finger in enumerate(FINGERS):
        for k, joint in enumerate(finger_joint_names(finger)):
            permutation[model.actuator_index(joint), 4 * i + k] = 1.0
            permutation[n + model.actuator_index(joint), 4 * i + 2 + k] = 1.0
    permutation[model.actuator_index(PALM_JOINTS[0]), 12] = permutation[n + model.actuator_index(PALM_JOINTS[0]), 13] = 1
    to_plant = builder.AddSystem(MatrixGain(permutation))
    for i, (motor, drive) in enumerate(zip(MOTORS, drives)):
        builder.Connect(state, drive.GetInputPort("hand_state"))
        builder.Connect(drive.GetOutputPort("desired_state"), wheels.get_input_port(i))
        builder.Connect(drive.GetOutputPort("motor_state"), encoders.GetInputPort(f"motor_state_{motor}"))
        builder.ExportInput(drive.GetInputPort("torque_commanded"), f"torque_{motor}")
    for finger, drive in zip(FINGERS, drives):
        builder.Connect(drive.GetOutputPort("joint_torque"), tendon.GetInputPort(f"joint_torque_{finger}"))
    builder.Connect(state, pots.GetInputPort("hand_state"))
    builder.Connect(wheels.get_output_port(), to_plant.get_input_port())
    builder.Connect(to_plant.get_output_port(), plant.get_desired_state_input_port(model.model_instance))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    drives[-1].set_palm_angle(drives[-1].GetMyMutableContextFromRoot(context), psi)
    for sensor in (encoders, pots, tendon):
        sensor.sample_now(sensor.GetMyMutableContextFromRoot(context))

    def fix(torques):
        for motor, torque in zip(MOTORS, torques):
            diagram.GetInputPort(f"torque_{motor}").FixValue(context, [torque])

    def read(name):
        def of(system, port):
            return system.GetOutputPort(port).Eval(system.GetMyContextFromRoot(context))
        if name in ("motor_state", "joint_torque"):
            return np.concatenate([of(d, name) for d in drives])
        if name in ("clutch_state", "break_torque", "slip_memory"):
            return np.concatenate([of(d, name) for d in drives[:3]])
        sensor = {"encoder_counts": encoders, "motor_position_measured": encoders, "joint_position_measured": pots,
                  "tendon_torque_measured": tendon}[name]
        return of(sensor, name)

    return diagram, plant, context, fix, read


@pytest.mark.parametrize("clock", [None, FREE_CLOCK], ids=["phase_locked", "free_running"])
def test_one_system_for_the_drives_and_sensors_is_bit_identical_to_separate_systems(clock):
    from pydrake.systems.analysis import Simulator

    a_diagram, a_plant, a_context, a_fix = fused(clock)
    b_diagram, b_plant, b_context, b_fix, b_read = separate(clock)
    a_sim, b_sim = Simulator(a_diagram, a_context), Simulator(b_diagram, b_context)
    names = [a_diagram.get_output_port(i).get_name() for i in range(a_diagram.num_output_ports())]
    t, modes, break_torques = 0.0, set(), set()
    for duration, torques in SCHEDULE:
        a_fix(torques)
        b_fix(torques)
        end = t + duration
        while t < end - 1e-9:
            t += 1e-3  # between and on the drives' and the sensors' events
            a_sim.AdvanceTo(t)
            b_sim.AdvanceTo(t)
            np.testing.assert_array_equal(
                a_plant.GetPositionsAndVelocities(a_plant.GetMyContextFromRoot(a_context)),
                b_plant.GetPositionsAndVelocities(b_plant.GetMyContextFromRoot(b_context)), err_msg=f"t = {t}")
            for name in names:
                np.testing.assert_array_equal(a_diagram.GetOutputPort(name).Eval(a_context), b_read(name),
                                              err_msg=f"{name} at t = {t}")
            modes.update(a_diagram.GetOutputPort("clutch_state").Eval(a_context))
            break_torques.update(a_diagram.GetOutputPort("break_torque").Eval(a_context))
    assert SLIPPING in modes, "the clutches broke away against the closed stops"
    assert len(break_torques) > 1, "a reset on the open stops set a new τ_break"


def test_the_drives_must_share_one_period():
    from pydrake.systems.framework import DiagramBuilder

    _, model, _ = _plant(DiagramBuilder())
    fingers = {f: FingerDriveModel(model, f, period_s=0.875e-3) for f in FINGERS}
    with pytest.raises(InputError, match="one update period"):
        HandDrivesAndSensors(model, fingers, PalmDriveModel(model, period_s=1.75e-3), EncoderReading(4000),
                             PotentiometerReading(model, period_s=SERVO), TendonReading(period_s=SERVO),
                             sensor_period_s=SERVO)


def test_the_sensors_share_the_system_s_clock():
    from pydrake.systems.framework import DiagramBuilder

    _, model, _ = _plant(DiagramBuilder())
    h = Rates().plant_time_step_s
    fingers = {f: FingerDriveModel(model, f, period_s=h) for f in FINGERS}
    with pytest.raises(InputError, match="must be the sensors' clock"):
        HandDrivesAndSensors(model, fingers, PalmDriveModel(model, period_s=h), EncoderReading(4000),
                             PotentiometerReading(model, period_s=SERVO), TendonReading(period_s=SERVO),
                             sensor_period_s=SERVO, sensor_clock=FREE_CLOCK)
    with pytest.raises(InputError, match="nominal period"):
        PotentiometerReading(model, period_s=2 * SERVO, clock=FREE_CLOCK)


@pytest.mark.parametrize("plant_step_s, phase_s", [(0.875e-3, 0.4375e-3), (1.75e-3, 1.3125e-3), (0.5e-3, 0.4375e-3)])
def test_the_drives_update_between_the_servo_and_the_next_plant_step(plant_step_s, phase_s, monkeypatch):
    """The servo updates at 0.875 ms + k·1.75 ms; the drives half way from there to the next
    plant step, so that the servo's new torque reaches the plant in that step (at the same
    instant as the servo they would read its torque of the period before)."""
    from hand_drake.station.hand_bench import HandBench

    assert drive_phase_after_servo(plant_step_s, SERVO) == pytest.approx(phase_s, rel=1e-12)
    times = []
    update = HandDrivesAndSensors._update

    def logged(self, context, discrete_state):
        times.append(context.get_time())
        return update(self, context, discrete_state)

    monkeypatch.setattr(HandDrivesAndSensors, "_update", logged)
    bench = HandBench(mode="tip", time_step_s=plant_step_s)
    bench.advance(8 * SERVO)
    assert len(times) >= 8
    assert times == pytest.approx([phase_s + k * plant_step_s for k in range(len(times))], abs=1e-12)
    servo_instants = [SERVO / 2.0 + k * SERVO for k in range(8)]
    assert min(abs(t - s) for t in times for s in servo_instants) > 0.1 * plant_step_s, "never at the servo's instant"


def test_at_the_station_step_the_drives_keep_half_a_step():
    h = Rates().plant_time_step_s
    assert drive_phase_after_servo(h, Rates().hand_servo_period_s) == 0.5 * h  # exactly: the default schedule


def test_a_joint_the_stop_will_brake_within_the_next_step_loads_the_motor_implicitly():
    """SAP's joint limit (dissipation time scale one step) lets a pushed joint close at most
    half its gap to the stop per step: once the wheel would outrun that, Eq. 3's load is the
    lock's with the joint ending the step half way to the stop; far from it, none."""
    kp, kd, h, closed, opened = 4000.0, 0.5, 1.75e-3, 90 * DEG, 0.0
    gap = 1.0 * DEG
    q, w, v = closed - gap, closed - gap + 0.1 * DEG, 10.0
    fast = 2.0 * (0.5 * gap) / h  # twice the speed the stop allows: rad/s at the joint
    assert stop_load(q, v, w, +1.0, 0.5 * fast, h, opened, closed, kp, kd) is None  # it keeps up
    braked = stop_load(q, v, w, +1.0, fast, h, opened, closed, kp, kd)
    assert braked == pytest.approx(kp * (w - q - 0.5 * gap) - kd * 0.5 * gap / h, rel=1e-12)
    # On the stop (as before the window): the joint stays put.
    assert stop_load(closed, 0.0, closed + 0.01, +1.0, fast, h, opened, closed, kp, kd) == pytest.approx(kp * 0.01)
    # Opening, the same on the open stop, mirrored; moving away from a stop, none.
    mirrored = stop_load(opened + gap, -v, opened + gap - 0.1 * DEG, -1.0, fast, h, opened, closed, kp, kd)
    assert mirrored == pytest.approx(-braked, rel=1e-12)
    assert stop_load(q, -v, w, -1.0, fast, h, opened, closed, kp, kd) is None


def test_the_contact_stiffness_is_the_load_s_rise_over_the_wheel_s_advance_and_loads_the_motor_implicitly():
    kp = 4000.0
    # Pressing on: 0.02 N·m more over 1e-4 rad of wheel is 200 N·m/rad; unloading, the same.
    assert contact_stiffness(0.0, 0.52, 0.50, 1e-4, kp) == pytest.approx(200.0)
    assert contact_stiffness(0.0, 0.50, 0.52, -1e-4, kp) == pytest.approx(200.0)
    # Never stiffer than the lock; a load that did not rise with the advance is no contact.
    assert contact_stiffness(0.0, 1.5, 0.5, 1e-4, kp) == kp
    assert contact_stiffness(300.0, 0.49, 0.50, 1e-4, kp) == 0.0
    # Too short an advance to measure one: the estimate is kept.
    assert contact_stiffness(300.0, 0.9, 0.5, 1e-9, kp) == 300.0
    # The motor sees it as Eq. 3 with A = 0 while the load resists the motion, else not at all.
    explicit, stops = [], []
    contact_load(explicit, stops, 0.5, 200.0, +1.0, 1.75e-3, 96.0)
    assert explicit == [(0.5, 96.0)] and stops == [(0.0, 200.0 * 1.75e-3, 96.0)]
    explicit, stops = [], []
    contact_load(explicit, stops, 0.5, 200.0, -1.0, 1.75e-3, 96.0)
    assert explicit == [(0.5, 96.0)] and stops == []
