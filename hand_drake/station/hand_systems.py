"""Wires the hand's drives, primary sensors and servo around a plant that holds the hand.

:func:`add_hand_systems` adds to a DiagramBuilder, for a plant and its
:class:`~hand_drake.hand.hand_model.UPennHandModel`, one sub-diagram (``hand`` by default;
the station names it after Fig. 27's PC/AT) holding:

* one :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors`
  (``hand_drives_and_sensors``): the three finger drives with their breakaway clutches and
  the palm drive, updating every plant step (half a step after the plant), whose wheel
  angles feed the plant's desired-state input for the hand straight from its state (one
  Python callback per plant step), and the primary sensors (encoders, potentiometers,
  tendon tension), sampling at the servo period (1.75 ms);
* the :class:`~hand_drake.control.hand_servo.HandServo`, at the servo period;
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
from hand_drake.hand.breakaway_clutch import FingerDriveModel
from hand_drake.hand.drives_and_sensors import HandDrivesAndSensors
from hand_drake.hand.hand_model import PALM_JOINTS, UPennHandModel, finger_joint_names
from hand_drake.hand.palm_drive import PalmDriveModel
from hand_drake.hand.primary_sensors import EncoderReading, PotentiometerReading, TendonReading
from hand_drake.hand.worm_drive import drive_phase_after_servo
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import FINGERS


@dataclass
class HandSystems:
    """The systems :func:`add_hand_systems` added and their ports by (unprefixed) name.

    The systems are the leaves inside ``diagram`` (reach their contexts with
    ``GetMyContextFromRoot``); ``inputs`` and ``outputs`` are ports of ``diagram`` itself,
    to connect in the builder it was added to. (While ``splice`` runs, inside the
    sub-diagram's own builder, they are the leaves' ports.) The drives and the primary
    sensors are one leaf, ``drives_and_sensors``; :meth:`drive` gives one drive in it, and
    ``encoders``, ``potentiometers`` and ``tendon_tension`` name that leaf too (it has
    their ports)."""

    drives_and_sensors: object
    servo: object
    inputs: dict = field(default_factory=dict)
    outputs: dict = field(default_factory=dict)
    diagram: object = None  # the hand sub-diagram
    spliced: dict = field(default_factory=dict)  # the systems ``splice`` inserted into it, by name

    @property
    def encoders(self):
        return self.drives_and_sensors

    @property
    def potentiometers(self):
        return self.drives_and_sensors

    @property
    def tendon_tension(self):
        return self.drives_and_sensors

    @property
    def finger_drives(self) -> dict:
        """{finger: its :class:`~hand_drake.hand.drives_and_sensors.DriveView`}."""
        return {f: self.drives_and_sensors.drive(f) for f in FINGERS}

    @property
    def palm_drive(self):
        return self.drives_and_sensors.drive("palm")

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
        """The drive of ``motor`` (a finger name or ``palm``): a
        :class:`~hand_drake.hand.drives_and_sensors.DriveView`."""
        return self.drives_and_sensors.drive(motor)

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
        system = self.drives_and_sensors
        system.sample_now(system.GetMyMutableContextFromRoot(root_context))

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
                     zero_feedforward: bool = False, splice=None, sensor_clock=None, servo_clock=None) -> HandSystems:
    """Adds the sub-diagram ``name`` of drives, primary sensors and servo for the hand in
    ``plant`` (finalised, in ``builder``) and connects it to the plant. Returns the
    :class:`HandSystems`.

    ``drive_period_s`` defaults to the plant's time step; the drives update half way between
    a servo update and the plant step after it (:func:`~hand_drake.hand.worm_drive.drive_phase_after_servo`:
    half a step at the 0.875 ms step). ``worm_efficiency`` (η, default
    the params') applies to all four drives. ``zero_feedforward`` also feeds zeros to the
    plant's actuation input for the hand, which is then driven through the in-plant PD
    only. ``break_torque_calibration_error`` (σ, a fraction) is the drives' per-reset
    calibration error of τ_break (App. B), drawn from ``noise_seed``. The primary sensors'
    imperfections (potentiometer and tendon resolution, noise, tendon offset σ) default to
    none; the servo's slip inference allows for the potentiometers'. ``splice(inner_builder, hand_systems)``, if given, is called once everything in
    the sub-diagram is connected and before its ports are exported, with the leaf-port
    :class:`HandSystems`: it may insert systems between the leaves (and replace entries of
    ``hand_systems.outputs`` by their outputs) and returns what it added by name
    (:attr:`HandSystems.spliced`). ``sensor_clock`` and ``servo_clock``
    (:class:`~hand_drake.params.rates.MachineClock`, the PC/AT's; default: the servo period
    from t = 0 and half a period later) set when the primary sensors sample and the servo
    computes.
    """
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    p = model.params
    period = plant.time_step() if drive_period_s is None else drive_period_s
    servo_params = servo_params or HandServoParams()
    outer, builder = builder, DiagramBuilder()  # everything below goes into the sub-diagram

    fingers = {finger: FingerDriveModel(
        model, finger, period_s=period, break_torque_Nm=break_torque_Nm, worm_efficiency=worm_efficiency,
        break_torque_calibration_error=break_torque_calibration_error, calibration_seed=noise_seed)
        for finger in FINGERS}
    palm = PalmDriveModel(model, period_s=period, worm_efficiency=worm_efficiency)
    sensor_period = servo_params.period_s
    drives = builder.AddNamedSystem("hand_drives_and_sensors", HandDrivesAndSensors(
        model, fingers, palm, EncoderReading(p.motor.encoder_counts_per_rev),
        PotentiometerReading(model, period_s=sensor_period, resolution_rad=potentiometer_resolution_rad,
                             noise_std_rad=potentiometer_noise_std_rad, seed=noise_seed, clock=sensor_clock),
        TendonReading(period_s=sensor_period, resolution_Nm=tendon_resolution_Nm, noise_std_Nm=tendon_noise_std_Nm,
                      offset_std_Nm=tendon_offset_std_Nm, seed=noise_seed + 1, clock=sensor_clock),
        sensor_period_s=sensor_period, sensor_clock=sensor_clock,
        drive_offset_s=drive_phase_after_servo(period, servo_params.period_s)))
    builder.ExportInput(drives.GetInputPort("hand_state"), "hand_state")
    # The wheels, already in the plant's actuator order.
    builder.ExportOutput(drives.GetOutputPort("desired_state"), "desired_state")
    if zero_feedforward:
        zero = builder.AddNamedSystem("hand_zero_feedforward", ConstantVectorSource(np.zeros(model.num_actuators)))
        builder.ExportOutput(zero.get_output_port(), "actuation")

    initial_break = p.breakaway.calibration_k * p.breakaway.default_reset_torque_Nm if break_torque_Nm is None \
        else break_torque_Nm
    servo = builder.AddNamedSystem("hand_servo", HandServo(
        p.motor.peak_torque_Nm, p.motor.viscous_damping_Nm_s_per_rad, servo_params, break_torque_Nm=initial_break,
        potentiometer_resolution_rad=potentiometer_resolution_rad,
        potentiometer_noise_std_rad=potentiometer_noise_std_rad, clock=servo_clock))
    for port_name in ("motor_position_measured", "tendon_torque_measured", "joint_position_measured"):
        builder.Connect(drives.GetOutputPort(port_name), servo.GetInputPort(port_name))
    # The amplifiers' current reading: the torque each motor is given (a fault spliced
    # after the command, e.g. a weak motor, shows in it).
    builder.Connect(servo.GetOutputPort("torque_commanded"), servo.GetInputPort("motor_torque_measured"))
    builder.Connect(servo.GetOutputPort("torque_commanded"), drives.GetInputPort("torque_commanded"))

    outputs = {
        "motor_position_measured": drives.GetOutputPort("motor_position_measured"),
        "encoder_counts": drives.GetOutputPort("encoder_counts"),
        "motor_velocity_estimated": servo.GetOutputPort("motor_velocity_estimated"),
        "motor_torque_commanded": servo.GetOutputPort("torque_commanded"),
    }
    for port_name in ("joint_position_measured", "joint_torque", "tendon_torque_measured", "clutch_state",
                      "break_torque", "slip_memory"):
        outputs[port_name] = drives.GetOutputPort(port_name)
    for port_name in ("clutch_state_inferred", "break_torque_predicted"):
        outputs[port_name] = servo.GetOutputPort(port_name)
    for port_name in ("panic_out", "panic_cause", "panic_trip_time_s"):
        outputs[port_name] = servo.GetOutputPort(port_name)
    inputs = {"servo_mode": servo.GetInputPort("mode"), "servo_setpoint": servo.GetInputPort("setpoint")}
    for port_name in ("panic_in", "fault", "panic_reset"):
        inputs[port_name] = servo.GetInputPort(port_name)
    systems = HandSystems(drives_and_sensors=drives, servo=servo, inputs=inputs, outputs=outputs)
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
