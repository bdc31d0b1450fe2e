"""What the supervisor and the hand servo sense (App. C): only sensors, never the drive's
clutch state or τ_break; the slip inference (encoder against the joint potentiometers)
against the drive's true clutch state; the τ_break predicted at a reset."""

from __future__ import annotations

import math

import pytest
from pydrake.systems.framework import InputPortIndex, OutputPortIndex

from hand_drake.control.hand_servo import HandServo, ServoMode
from hand_drake.control.slip_inference import (
    TURNING_COUNTS, clutch_memory_rad, infer_clutch_state, slip_threshold_rad)
from hand_drake.hand.breakaway_clutch import BreakawayFingerDrive
from hand_drake.hand.clutch_state_machine import ENGAGED, REWINDING, SLIPPING
from hand_drake.hand.drives_and_sensors import HandDrivesAndSensors
from hand_drake.hand.palm_drive import PalmDrive
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.units import CM, DEG

P = UPennHandParams()
S = HandServoParams()
G1, G2 = P.gear_train.joint1_ratio, P.gear_train.joint2_ratio
COUNT = 2.0 * math.pi / P.motor.encoder_counts_per_rev
SERVO_PERIOD = S.period_s
# The peg breakaway of tests/test_hand_breakaway_clutch.py.
PEG = Peg(radius_m=1.5 * CM, p_HoPo_H=(-0.47 * CM, 0.0, 3.97 * CM))
DRIVE_TRUTH_PORTS = {"clutch_state", "break_torque", "slip_memory"}
# The outputs of the hand's drives-and-sensors system (one system for the four drives and the
# primary sensors) that are sensor readings; its other outputs are the drives' own state.
PRIMARY_SENSOR_PORTS = {"encoder_counts", "motor_position_measured", "joint_position_measured", "tendon_torque_measured"}
# Drake primitives a signal passes through unchanged in kind (the walk goes on to their inputs).
PASS_THROUGH = {"Multiplexer", "Demultiplexer", "MatrixGain", "PassThrough", "Gain"}


# --- walking a built diagram ---------------------------------------------------------------
def _parents(root):
    """{system: the diagram it is in} for every system under ``root``."""
    parents, stack = {}, [root]
    while stack:
        diagram = stack.pop()
        for child in diagram.GetSystems():
            parents[child] = diagram
            if hasattr(child, "connection_map"):
                stack.append(child)
    return parents


def _leaf_output(system, port_index):
    """The leaf system and output port an output port of ``system`` (maybe a diagram) is."""
    while hasattr(system, "get_output_port_locator"):
        system, port_index = system.get_output_port_locator(OutputPortIndex(port_index))
    return system, system.get_output_port(int(port_index))


def _sources(system, port_index, parents):
    """Every leaf output port that feeds input ``port_index`` of leaf ``system``, through
    diagram boundaries and pass-through primitives: [(leaf system, output port)]."""
    found = []
    pending = [(system, port_index)]
    while pending:
        sys_, index = pending.pop()
        parent = parents.get(sys_)
        source = None
        while parent is not None:
            connections = {(a, int(i)): (b, int(j)) for (a, i), (b, j) in parent.connection_map().items()}
            if (sys_, index) in connections:
                source = connections[(sys_, index)]
                break
            exported = [j for j in range(parent.num_input_ports())
                        if (sys_, index) in [(a, int(i)) for a, i in parent.GetInputPortLocators(InputPortIndex(j))]]
            if not exported:
                break  # not connected (an optional input)
            sys_, index, parent = parent, exported[0], parents.get(parent)
        if source is None:
            continue
        leaf, port = _leaf_output(*source)
        if type(leaf).__name__ in PASS_THROUGH:
            pending.extend((leaf, j) for j in range(leaf.num_input_ports()))
        else:
            found.append((leaf, port))
    return found


def _input_sources(system, parents):
    return {system.get_input_port(i).get_name(): _sources(system, i, parents) for i in range(system.num_input_ports())}


def test_the_supervisor_and_the_servo_read_no_drive_internal_state():
    from hand_drake.station.builder import build_station
    from hand_drake.station.scenario import scenario_from_data

    station = build_station(scenario_from_data({}))
    parents = _parents(station.diagram)
    sensors = ("hand_drake.sensors.", "hand_drake.hand.primary_sensors", "hand_drake.control.")
    supervisor = _input_sources(station.supervisor, parents)
    assert {"hand_clutch_state_inferred", "hand_break_torque_predicted"} <= set(supervisor)
    for name, sources in supervisor.items():
        assert sources, f"supervisor input {name} is connected"
        for leaf, port in sources:
            assert not isinstance(leaf, (BreakawayFingerDrive, PalmDrive)), f"{name} reads a drive's {port.get_name()}"
            if isinstance(leaf, HandDrivesAndSensors):
                assert port.get_name() in PRIMARY_SENSOR_PORTS, f"{name} reads the drives' {port.get_name()}"
                continue
            module = type(leaf).__module__
            if name in ("arm_state", "body_poses"):  # the arm's joint encoders; the hand's kinematics
                assert type(leaf).__name__ == "MultibodyPlant", name
            else:
                assert module.startswith(sensors), f"{name} comes from {type(leaf).__name__}.{port.get_name()}"
    for name in ("hand_clutch_state_inferred", "hand_break_torque_predicted"):
        assert [type(leaf) for leaf, _ in supervisor[name]] == [HandServo]
    servo = station.hand_systems.servo
    for name, sources in _input_sources(servo, parents).items():
        for leaf, port in sources:
            assert not isinstance(leaf, (BreakawayFingerDrive, PalmDrive)), f"servo {name} reads a drive"
            if isinstance(leaf, HandDrivesAndSensors):
                assert port.get_name() in PRIMARY_SENSOR_PORTS, f"servo {name} reads the drives' {port.get_name()}"
            assert port.get_name() not in DRIVE_TRUTH_PORTS
    delivered = _input_sources(servo, parents)["motor_torque_measured"]
    assert [(type(leaf), port.get_name()) for leaf, port in delivered] == [(HandServo, "torque_commanded")]


# --- the slip inference, pure ----------------------------------------------------------------
def _infer(previous, d_motor, d_q1, d_q2, memory=1.0):
    return infer_clutch_state(previous, d_motor, d_q1, d_q2, memory, joint1_ratio=G1, joint2_ratio=G2,
                              threshold1_rad=slip_threshold_rad(G1, 4000), threshold2_rad=slip_threshold_rad(G2, 4000),
                              turning_rad=TURNING_COUNTS * COUNT)


def test_the_threshold_is_what_the_sensors_resolution_explains():
    assert slip_threshold_rad(G1, 4000) == pytest.approx(1.5 * COUNT / G1)  # 3.7e-5 rad
    assert slip_threshold_rad(G1, 4000, 1e-4, 1e-5) == pytest.approx(1.5 * (COUNT / G1 + 1e-4 + 4 * math.sqrt(2) * 1e-5))
    assert clutch_memory_rad(6.4, P.finger.joint1_open_rad + 0.05, P.finger.joint1_open_rad, G1) == pytest.approx(0.05)


@pytest.mark.parametrize("previous", [ENGAGED, SLIPPING, REWINDING])
def test_slip_inference_cases(previous):
    d = 50 * COUNT  # the motor turned 50 counts closing in the period
    # Both joints follow: engaged (unless it was rewinding and the motor reversed: also engaged).
    assert _infer(previous, d, d / G1, d / G2) == ENGAGED
    # Joint 2 follows, joint 1 stays: slipping; a rewinding clutch re-grips as the motor closes.
    assert _infer(previous, d, 0.0, d / G2) == (ENGAGED if previous == REWINDING else SLIPPING)
    # Opening, joint 1 stays on its stop: rewinding, if there is memory; a slipping clutch re-grips.
    assert _infer(previous, -d, 0.0, -d / G2) == (ENGAGED if previous == SLIPPING else REWINDING)
    assert _infer(ENGAGED, -d, 0.0, -d / G2, memory=0.0) == ENGAGED
    # Neither joint follows (the motor winds up or lets go of a lock): nothing changes, but
    # for the reversal of a slipping or rewinding motor, which re-grips.
    assert _infer(previous, d, 0.0, 0.0) == (ENGAGED if previous == REWINDING else previous)
    assert _infer(previous, -d, 0.0, 0.0) == (ENGAGED if previous == SLIPPING else previous)
    # A still motor (one count: what a resting encoder can read) tells nothing.
    assert _infer(previous, COUNT, 0.0, 0.0) == previous
    # Resolution: joint 1 a count behind the motor is still following.
    assert _infer(ENGAGED, 2 * COUNT, 2 * COUNT / G1 - COUNT / G1, 2 * COUNT / G2) == ENGAGED


# --- the slip inference against the drive's clutch, on the hand bench -------------------------
def test_slip_inference_agrees_with_the_clutch_within_one_servo_period():
    """Close the thumb onto the peg (breakaway), open it briskly (the clutch grips, joint 1
    reaches its open stop and the pinion rewinds home), then hold it on the stops: at every
    servo period the inferred state is the clutch's true state now or one period ago (the
    servo infers from the samples it took then)."""
    bench = HandBench(mode="tip", peg=PEG)
    bench.set_finger("thumb", 15 * DEG)
    truth, inferred = [], []

    def run(mode, setpoint, duration):
        bench.command([mode, ServoMode.POSITION, ServoMode.POSITION, ServoMode.POSITION],
                      [setpoint, 0.0, 0.0, bench.palm_motor_angle(bench.palm_angle_rad)])
        end = bench.time + duration
        while bench.time < end - 1e-9:
            bench.advance(bench.time + SERVO_PERIOD)
            truth.append(int(bench.output("hand.clutch_state")[0]))
            inferred.append(int(bench.output("hand.clutch_state_inferred")[0]))

    run(ServoMode.VELOCITY, 200.0, 0.5)
    run(ServoMode.VELOCITY, -300.0, 0.5)
    run(ServoMode.TORQUE, -0.02, 0.05)
    changes = [k for k in range(1, len(truth)) if truth[k] != truth[k - 1]]
    assert [truth[k] for k in changes] == [SLIPPING, ENGAGED, REWINDING, ENGAGED], "breakaway, grip, rewind, home"
    for k in range(1, len(truth)):
        assert inferred[k] in (truth[k], truth[k - 1]), f"servo period {k}: inferred {inferred[k]}, true {truth[k]}"


# --- the reset's prediction --------------------------------------------------------------------
def _servo_on_the_stops(delivered_Nm):
    servo = HandServo(P.motor.peak_torque_Nm, P.motor.viscous_damping_Nm_s_per_rad)
    context = servo.CreateDefaultContext()
    f = P.finger
    servo.GetInputPort("mode").FixValue(context, [ServoMode.TORQUE] * 3 + [ServoMode.POSITION])
    servo.GetInputPort("setpoint").FixValue(context, [-0.02, -0.02, -0.02, 0.0])
    servo.GetInputPort("motor_position_measured").FixValue(context, [0.0] * 4)
    servo.GetInputPort("tendon_torque_measured").FixValue(context, [0.0] * 3)
    servo.GetInputPort("joint_position_measured").FixValue(context, [f.joint1_open_rad, f.joint2_open_rad] * 3 + [0.0])
    servo.GetInputPort("motor_torque_measured").FixValue(context, list(delivered_Nm) + [0.0])
    return servo, context


def test_the_servo_predicts_tau_break_from_the_torque_delivered_on_the_stops():
    from pydrake.systems.analysis import Simulator

    servo, context = _servo_on_the_stops([-0.02, -0.006, -0.03])
    before = servo.GetOutputPort("break_torque_predicted").Eval(context).copy()
    simulator = Simulator(servo, context)
    simulator.AdvanceTo(0.5 * S.reset_dwell_s)
    assert list(servo.GetOutputPort("break_torque_predicted").Eval(context)) == list(before), "not before the dwell"
    simulator.AdvanceTo(2.0 * S.reset_dwell_s)
    k = P.breakaway.calibration_k
    # Exactly k · the delivered torque (a weak motor's 0.006 N·m of 0.02 shows as such).
    assert list(servo.GetOutputPort("break_torque_predicted").Eval(context)) == [k * 0.02, k * 0.006, k * 0.03]
