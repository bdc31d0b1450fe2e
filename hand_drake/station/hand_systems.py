"""Wires the hand's drives, primary sensors and servo around a plant that holds the hand.

:func:`add_hand_systems` adds to a DiagramBuilder, for a plant and its
:class:`~hand_drake.hand.hand_model.UPennHandModel`, one sub-diagram (``hand`` by default;
the station names it after Fig. 27's PC/AT) holding:

* three :class:`~hand_drake.hand.breakaway_clutch.BreakawayFingerDrive` and a
  :class:`~hand_drake.hand.palm_drive.PalmDrive`, updating every plant step (half a step
  after the plant), whose wheel angles feed the plant's desired-state input for the hand
  (through a Multiplexer and a permutation MatrixGain, both Drake primitives: nothing in
  Python runs per plant step but the drives' own updates);
* the primary sensors (:mod:`hand_drake.hand.primary_sensors`) and the
  :class:`~hand_drake.control.hand_servo.HandServo`, at the servo period (1.75 ms);
* whatever ``splice`` inserts between them (the station's encoder and motor faults,
  :func:`hand_drake.station.faults.apply_hand_faults`).

The sub-diagram's input ``hand_state`` and its outputs ``desired_state`` (and, with
``zero_feedforward``, ``actuation``: zeros) are wired to the plant. The returned
:class:`HandSystems` holds the leaf systems inside it and names its other ports, every
port the station exports; with ``prefix="hand."`` (:meth:`HandSystems.export`) they are:

=================================  ====  ==============================================
port                               size  meaning
=================================  ====  ==============================================
``hand.servo_mode``  (input)          4  ServoMode per motor (thumb, finger_a, finger_b, palm)
``hand.servo_setpoint`` (input)       4  setpoint per motor, in its mode's unit
``hand.motor_position_measured``      4  encoder angles, rad
``hand.encoder_counts``               4  encoder counts (4000 per revolution)
``hand.motor_velocity_estimated``     4  the servo's encoder speed, rad/s
``hand.motor_torque_commanded``       4  the servo's motor torques, N·m
``hand.joint_position_measured``      7  potentiometer angles, rad (``POTENTIOMETER_JOINTS``)
``hand.joint_torque``                 7  worm torques on the same joints, N·m
``hand.tendon_torque_measured``       3  torque about each finger's joint 2, N·m
``hand.clutch_state``                 3  ENGAGED / SLIPPING / REWINDING = 0 / 1 / 2 (the drives' truth)
``hand.break_torque``                 3  τ_break per finger, N·m (the drives' truth)
``hand.slip_memory``                  3  clutch memory per finger, joint-1 rad (the drives' truth)
``hand.clutch_state_inferred``        3  the servo's inference of the clutch state from its sensors
``hand.break_torque_predicted``       3  τ_break per finger as the servo predicted it at the last reset
``hand.panic_in``  (input)            1  the PUMA controller's ``panic_out`` (optional)
``hand.fault``  (input)               1  a non-zero value trips the hand (optional; faults)
``hand.panic_reset``  (input)         1  a rising edge through 0.5 clears a trip (optional)
``hand.panic_out``                    1  the PanicCause the hand tripped on itself, else 0
``hand.panic_cause``                  1  the PanicCause that stopped the hand, else 0
``hand.panic_trip_time_s``            1  the servo update time of the trip, s (-1: none)
=================================  ====  ==============================================

The three "drives' truth" ports are for tests, loggers and reports only: no sensor of the
hand gives them, and the servo (which reads only the encoders, potentiometers, tendon
sensors and its amplifiers' delivered torque) and the supervisor never read them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hand_drake.control.hand_servo import HandServo
from hand_drake.hand.breakaway_clutch import BreakawayFingerDrive
from hand_drake.hand.hand_model import PALM_JOINTS, UPennHandModel, finger_joint_names
from hand_drake.hand.palm_drive import PalmDrive
from hand_drake.hand.primary_sensors import JointPotentiometers, MotorEncoders, TendonTension
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import FINGERS, MOTORS


@dataclass
class HandSystems:
    """The systems :func:`add_hand_systems` added and their ports by (unprefixed) name.

    The systems are the leaves inside ``diagram`` (reach their contexts with
    ``GetMyContextFromRoot``); ``inputs`` and ``outputs`` are ports of ``diagram`` itself,
    to connect in the builder it was added to. (While ``splice`` runs, inside the
    sub-diagram's own builder, they are the leaves' ports.)"""

    finger_drives: dict
    palm_drive: object
    encoders: object
    potentiometers: object
    tendon_tension: object
    servo: object
    inputs: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)
    diagram: object = None  # the hand sub-diagram
    spliced: dict = field(default_factory=dict)  # the systems ``splice`` inserted into it, by name

    def export(self, builder, prefix: str = "hand.") -> dict:
        """Exports every input and output of the table above as ``prefix + name``; returns
        {exported name: port index}."""
        exported = {}
        for name, port in self.inputs.items():
            exported[prefix + name] = builder.ExportInput(port, prefix + name)
        for name, port in self.outputs.items():
            exported[prefix + name] = builder.ExportOutput(port, prefix + name)
        return exported

    def drive(self, motor: str):
        """The drive system of ``motor`` (a finger name or ``palm``)."""
        return self.palm_drive if motor == "palm" else self.finger_drives[motor]

    def match_plant(self, model: UPennHandModel, root_context):
        """Puts every drive's wheels where the plant's hand joints are in ``root_context``
        (call after setting the plant's initial joint angles) and has the sensors read
        them. Raises InputError for a pose the drives cannot reach (joint 1 further closed
        than joint 2 allows)."""
        plant_context = model.plant.GetMyContextFromRoot(root_context)
        for finger, drive in self.finger_drives.items():
            j1, j2 = (model.joint(name).get_angle(plant_context) for name in finger_joint_names(finger))
            drive.set_joint_angles(drive.GetMyMutableContextFromRoot(root_context), j1, j2)
        psi = model.joint(PALM_JOINTS[0]).get_angle(plant_context)
        self.palm_drive.set_palm_angle(self.palm_drive.GetMyMutableContextFromRoot(root_context), psi)
        for sensor in (self.encoders, self.potentiometers, self.tendon_tension):
            sensor.sample_now(sensor.GetMyMutableContextFromRoot(root_context))

    def set_break_torques(self, root_context, break_torque_Nm: float):
        """Sets τ_break (N·m) of all three fingers, and the servo's prediction of it, as if
        just reset (with no calibration error)."""
        for drive in self.finger_drives.values():
            drive.set_break_torque(drive.GetMyMutableContextFromRoot(root_context), break_torque_Nm)
        self.servo.set_break_torque_predicted(self.servo.GetMyMutableContextFromRoot(root_context), break_torque_Nm)


def add_hand_systems(builder, plant, model: UPennHandModel, *, drive_period_s: float | None = None,
                     servo_params: HandServoParams | None = None, break_torque_Nm: float | None = None,
                     worm_efficiency: float | None = None, potentiometer_resolution_rad: float = 0.0,
                     potentiometer_noise_std_rad: float = 0.0, tendon_resolution_Nm: float = 0.0,
                     tendon_noise_std_Nm: float = 0.0, tendon_offset_std_Nm: float = 0.0, noise_seed: int = 0,
                     break_torque_calibration_error: float = 0.0, name: str = "hand",
                     zero_feedforward: bool = False, splice=None) -> HandSystems:
    """Adds the sub-diagram ``name`` of drives, primary sensors and servo for the hand in
    ``plant`` (finalised, in ``builder``) and connects it to the plant. Returns the
    :class:`HandSystems`.

    ``drive_period_s`` defaults to the plant's time step; ``worm_efficiency`` (η, default
    the params') applies to all four drives. ``zero_feedforward`` also feeds zeros to the
    plant's actuation input for the hand, which is then driven through the in-plant PD
    only. ``break_torque_calibration_error`` (σ, a fraction) is the drives' per-reset
    calibration error of τ_break (App. B), drawn from ``noise_seed``. The primary sensors'
    imperfections (potentiometer and tendon resolution, noise, tendon offset σ) default to
    none; the servo's slip inference allows for the potentiometers'. ``splice(inner_builder, hand_systems)``, if given, is called once everything in
    the sub-diagram is connected and before its ports are exported, with the leaf-port
    :class:`HandSystems`: it may insert systems between the leaves (and replace entries of
    ``hand_systems.outputs`` by their outputs) and returns what it added by name
    (:attr:`HandSystems.spliced`).
    """
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer, MatrixGain, Multiplexer

    p = model.params
    period = plant.time_step() if drive_period_s is None else drive_period_s
    servo_params = servo_params or HandServoParams()
    outer, builder = builder, DiagramBuilder()  # everything below goes into the sub-diagram

    def hand_state(destination):
        """Feeds the sub-diagram's ``hand_state`` input (the plant's hand state) to ``destination``."""
        if builder.num_input_ports() == 0:
            builder.ExportInput(destination, "hand_state")
        else:
            builder.ConnectInput("hand_state", destination)

    finger_drives = {}
    for finger in FINGERS:
        drive = builder.AddNamedSystem(f"hand_drive_{finger}", BreakawayFingerDrive(
            model, finger, period_s=period, break_torque_Nm=break_torque_Nm, worm_efficiency=worm_efficiency,
            break_torque_calibration_error=break_torque_calibration_error, calibration_seed=noise_seed))
        hand_state(drive.GetInputPort("hand_state"))
        finger_drives[finger] = drive
    palm_drive = builder.AddNamedSystem("hand_drive_palm", PalmDrive(
        model, period_s=period, worm_efficiency=worm_efficiency))
    hand_state(palm_drive.GetInputPort("hand_state"))
    drives = [finger_drives[f] for f in FINGERS] + [palm_drive]

    # Wheel angles and rates → the plant's desired state [qd (7); vd (7)] in actuator order.
    wheels = builder.AddNamedSystem("hand_wheels", Multiplexer([4] * len(FINGERS) + [2]))
    permutation = np.zeros((2 * model.num_actuators, wheels.get_output_port().size()))
    for i, finger in enumerate(FINGERS):
        for k, joint in enumerate(finger_joint_names(finger)):
            a = model.actuator_index(joint)
            permutation[a, 4 * i + k] = 1.0
            permutation[model.num_actuators + a, 4 * i + 2 + k] = 1.0
    a = model.actuator_index(PALM_JOINTS[0])
    permutation[a, 4 * len(FINGERS)] = 1.0
    permutation[model.num_actuators + a, 4 * len(FINGERS) + 1] = 1.0
    to_plant = builder.AddNamedSystem("hand_desired_state", MatrixGain(permutation))
    for i, drive in enumerate(drives):
        builder.Connect(drive.GetOutputPort("desired_state"), wheels.get_input_port(i))
    builder.Connect(wheels.get_output_port(), to_plant.get_input_port())
    builder.ExportOutput(to_plant.get_output_port(), "desired_state")
    if zero_feedforward:
        zero = builder.AddNamedSystem("hand_zero_feedforward", ConstantVectorSource(np.zeros(model.num_actuators)))
        builder.ExportOutput(zero.get_output_port(), "actuation")

    encoders = builder.AddNamedSystem("hand_encoders", MotorEncoders(
        p.motor.encoder_counts_per_rev, period_s=servo_params.period_s))
    potentiometers = builder.AddNamedSystem("hand_potentiometers", JointPotentiometers(
        model, period_s=servo_params.period_s, resolution_rad=potentiometer_resolution_rad,
        noise_std_rad=potentiometer_noise_std_rad, seed=noise_seed))
    tendon = builder.AddNamedSystem("hand_tendon_tension", TendonTension(
        period_s=servo_params.period_s, resolution_Nm=tendon_resolution_Nm, noise_std_Nm=tendon_noise_std_Nm,
        offset_std_Nm=tendon_offset_std_Nm, seed=noise_seed + 1))
    hand_state(potentiometers.GetInputPort("hand_state"))
    for motor, drive in zip(MOTORS, drives):
        builder.Connect(drive.GetOutputPort("motor_state"), encoders.GetInputPort(f"motor_state_{motor}"))
    for finger in FINGERS:
        builder.Connect(finger_drives[finger].GetOutputPort("joint_torque"),
                        tendon.GetInputPort(f"joint_torque_{finger}"))

    initial_break = p.breakaway.calibration_k * p.breakaway.default_reset_torque_Nm if break_torque_Nm is None \
        else break_torque_Nm
    servo = builder.AddNamedSystem("hand_servo", HandServo(
        p.motor.peak_torque_Nm, p.motor.viscous_damping_Nm_s_per_rad, servo_params, break_torque_Nm=initial_break,
        potentiometer_resolution_rad=potentiometer_resolution_rad,
        potentiometer_noise_std_rad=potentiometer_noise_std_rad))
    builder.Connect(encoders.GetOutputPort("motor_position_measured"), servo.GetInputPort("motor_position_measured"))
    builder.Connect(tendon.GetOutputPort("tendon_torque_measured"), servo.GetInputPort("tendon_torque_measured"))
    builder.Connect(potentiometers.GetOutputPort("joint_position_measured"),
                    servo.GetInputPort("joint_position_measured"))
    # The amplifiers' current reading: the torque each motor is given (a fault spliced
    # after the command, e.g. a weak motor, shows in it).
    builder.Connect(servo.GetOutputPort("torque_commanded"), servo.GetInputPort("motor_torque_measured"))
    split = builder.AddNamedSystem("hand_motor_torques", Demultiplexer(len(MOTORS)))
    builder.Connect(servo.GetOutputPort("torque_commanded"), split.get_input_port())
    for i, drive in enumerate(drives):
        builder.Connect(split.get_output_port(i), drive.GetInputPort("torque_commanded"))

    def gather(name, port_name, systems, sizes):
        mux = builder.AddNamedSystem(f"hand_{name}", Multiplexer(sizes))
        for i, system in enumerate(systems):
            builder.Connect(system.GetOutputPort(port_name), mux.get_input_port(i))
        return mux.get_output_port()

    finger_list = [finger_drives[f] for f in FINGERS]
    outputs = {
        "motor_position_measured": encoders.GetOutputPort("motor_position_measured"),
        "encoder_counts": encoders.GetOutputPort("encoder_counts"),
        "motor_velocity_estimated": servo.GetOutputPort("motor_velocity_estimated"),
        "motor_torque_commanded": servo.GetOutputPort("torque_commanded"),
        "joint_position_measured": potentiometers.GetOutputPort("joint_position_measured"),
        "joint_torque": gather("joint_torque", "joint_torque", drives, [2] * len(FINGERS) + [1]),
        "tendon_torque_measured": tendon.GetOutputPort("tendon_torque_measured"),
        "clutch_state": gather("clutch_state", "clutch_state", finger_list, [1] * len(FINGERS)),
        "break_torque": gather("break_torque", "break_torque", finger_list, [1] * len(FINGERS)),
        "slip_memory": gather("slip_memory", "slip_memory", finger_list, [1] * len(FINGERS)),
        "clutch_state_inferred": servo.GetOutputPort("clutch_state_inferred"),
        "break_torque_predicted": servo.GetOutputPort("break_torque_predicted"),
    }
    for port_name in ("panic_out", "panic_cause", "panic_trip_time_s"):
        outputs[port_name] = servo.GetOutputPort(port_name)
    inputs = {"servo_mode": servo.GetInputPort("mode"), "servo_setpoint": servo.GetInputPort("setpoint")}
    for port_name in ("panic_in", "fault", "panic_reset"):
        inputs[port_name] = servo.GetInputPort(port_name)
    systems = HandSystems(finger_drives=finger_drives, palm_drive=palm_drive, encoders=encoders,
                          potentiometers=potentiometers, tendon_tension=tendon, servo=servo, inputs=inputs,
                          outputs=outputs)
    if splice is not None:
        systems.spliced = dict(splice(builder, systems))

    # Export, build, and wire the sub-diagram to the plant.
    for port_name, port in systems.inputs.items():
        builder.ExportInput(port, port_name)
    for port_name, port in systems.outputs.items():
        builder.ExportOutput(port, port_name)
    diagram = builder.Build()
    diagram.set_name(name)
    outer.AddSystem(diagram)
    outer.Connect(plant.get_state_output_port(model.model_instance), diagram.GetInputPort("hand_state"))
    outer.Connect(diagram.GetOutputPort("desired_state"), plant.get_desired_state_input_port(model.model_instance))
    if zero_feedforward:
        outer.Connect(diagram.GetOutputPort("actuation"), plant.get_actuation_input_port(model.model_instance))
    systems.diagram = diagram
    systems.inputs = {port_name: diagram.GetInputPort(port_name) for port_name in systems.inputs}
    systems.outputs = {port_name: diagram.GetOutputPort(port_name) for port_name in systems.outputs}
    return systems
