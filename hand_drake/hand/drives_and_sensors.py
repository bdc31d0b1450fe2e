"""The hand's four drives and its primary sensors in one Drake system (App. B, App. C).

Every plant step (0.875 ms) the three finger drives (motor, worms, breakaway clutch:
:class:`~hand_drake.hand.breakaway_clutch.FingerDriveModel`) and the palm drive
(:class:`~hand_drake.hand.palm_drive.PalmDriveModel`) advance from the joint state the
plant reached; every servo period (1.75 ms) the encoders, potentiometers and tendon
sensors (:mod:`hand_drake.hand.primary_sensors`) sample. One system does both, so a plant
step costs one Python callback that reads the hand state and the motor torques once, and
the wheel angles reach the plant straight from its state (no Drake primitives in between).
The physics and the readings are those of the single-drive and single-sensor systems
(:class:`~hand_drake.hand.breakaway_clutch.BreakawayFingerDrive`,
:class:`~hand_drake.hand.palm_drive.PalmDrive`,
:class:`~hand_drake.hand.primary_sensors.MotorEncoders`, ...): the same plain classes do
the work, on the same values at the same times, so the results are bit for bit theirs.

Ports
=====
Inputs:
    ``torque_commanded`` (4): motor torque commands (thumb, finger_a, finger_b, palm), N·m.
    ``hand_state`` (16): the plant's hand-instance state [q; v] (rad, rad/s).
Outputs, the drives' (all from state, updated every ``drive_period_s``, ``drive_offset_s``
after each plant step):
    ``desired_state`` (14): the wheels [qd; vd] in the plant's actuator order (rad, rad/s),
        for the plant's desired-state input of the hand.
    ``motor_state`` (8): [θ, ω] per motor (``MOTORS`` order), motor rad and rad/s.
    ``joint_torque`` (7): the worm torques over the last step, [τ1, τ2] per finger and the
        palm's, N·m (τ2 is the tendon-tension torque about joint 2).
    ``clutch_state`` (3), ``break_torque`` (3, joint-1 N·m), ``slip_memory`` (3, joint-1
        rad): each finger's clutch (ground truth: no sensor reads these).
Outputs, the primary sensors' (from state, sampled every ``sensor_period_s`` at phase 0,
so they read the drives' update half a plant step earlier; or on ``sensor_clock``, the
PC/AT's :class:`~hand_drake.params.rates.MachineClock`, at its phase and tick period, as
with ``rates: {free_running: true}``):
    ``encoder_counts`` (4) and ``motor_position_measured`` (4, rad);
    ``joint_position_measured`` (7, rad; ``POTENTIOMETER_JOINTS``);
    ``tendon_torque_measured`` (3, N·m).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.errors import InputError
from hand_drake.hand.clutch_state_machine import MEMO_START, ClutchState
from hand_drake.hand.hand_model import PALM_JOINTS, UPennHandModel, finger_joint_names
from hand_drake.hand.palm_drive_step import PALM_MEMO_START, PalmDriveState
from hand_drake.hand.primary_sensors import POTENTIOMETER_JOINTS, sampling_clock
from hand_drake.hand.worm_drive import drive_offset
from hand_drake.params.rates import MachineClock
from hand_drake.params.upenn_hand import FINGERS, MOTORS

_FINGER_MEMO = len(ClutchState._fields) - MEMO_START  # memo floats per finger
_PALM_MEMO = len(PalmDriveState._fields) - PALM_MEMO_START  # memo floats of the palm
#: The outputs that are sensor readings (the rest is the drives' truth).
SENSOR_OUTPUTS = ("encoder_counts", "motor_position_measured", "joint_position_measured", "tendon_torque_measured")


class HandDrivesAndSensors(LeafSystem):
    """The four drives and the primary sensors of the hand (module docstring).

    Args:
        model: the hand in the plant (finalised).
        fingers: {finger: FingerDriveModel} for every finger of ``FINGERS``.
        palm: the PalmDriveModel.
        encoders, potentiometers, tendon: the EncoderReading, PotentiometerReading and
            TendonReading (their sample period is ``sensor_period_s``, on ``sensor_clock``).
        sensor_period_s: the sensors' nominal sample period (s), the servo's.
        sensor_clock: the PC/AT's MachineClock (nominal period ``sensor_period_s``) the
            sensors sample on; None: every ``sensor_period_s`` from t = 0.
        drive_offset_s: the drives' update phase (s); default half a drive period.
    """

    def __init__(self, model: UPennHandModel, fingers: dict, palm, encoders, potentiometers, tendon, *,
                 sensor_period_s: float, sensor_clock: MachineClock | None = None,
                 drive_offset_s: float | None = None):
        super().__init__()
        self._fingers = [fingers[f] for f in FINGERS]
        self._palm = palm
        period = palm.period
        if any(d.period != period for d in self._fingers):
            raise InputError(f"the four drives must share one update period, got "
                             f"{[d.period for d in self._fingers] + [period]} s")
        offset = drive_offset(period, drive_offset_s)
        clock = sampling_clock(sensor_period_s, sensor_clock)
        if potentiometers.clock != clock or tendon.clock != clock:
            raise InputError(f"the potentiometers' and tendon sensors' clocks ({potentiometers.clock!r}, "
                             f"{tendon.clock!r}) must be the sensors' clock {clock!r}")
        self._encoders, self._potentiometers, self._tendon = encoders, potentiometers, tendon
        self._sensor_clock = clock

        # Where each drive's wheels are in the plant's desired state [qd; vd].
        n = model.num_actuators
        self._wheel_slots = [tuple(model.actuator_index(j) for j in finger_joint_names(f)) for f in FINGERS]
        self._palm_slot = model.actuator_index(PALM_JOINTS[0])
        self._n = n
        desired = [0.0] * (2 * n)
        for drive, (a1, a2) in zip(self._fingers, self._wheel_slots):
            s = drive.initial
            desired[a1], desired[a2], desired[n + a1], desired[n + a2] = s.w1, s.w2, s.w1_dot, s.w2_dot
        desired[self._palm_slot], desired[n + self._palm_slot] = palm.initial_desired
        initial = [d.initial for d in self._fingers]
        memo = [x for s in initial for x in s[MEMO_START:]] + [0.0] * _PALM_MEMO

        self._torque_in = self.DeclareVectorInputPort("torque_commanded", len(MOTORS))
        self._state_in = self.DeclareVectorInputPort("hand_state", model.num_states)
        self._desired = self.DeclareDiscreteState(BasicVector(desired))
        self._motor_state = self.DeclareDiscreteState(BasicVector(
            [x for s in initial for x in (s.theta, s.omega)] + [0.0, 0.0]))
        self._joint_torque = self.DeclareDiscreteState(2 * len(FINGERS) + 1)
        self._clutch_state = self.DeclareDiscreteState(BasicVector([float(s.mode) for s in initial]))
        self._break_torque = self.DeclareDiscreteState(BasicVector([s.tau_break for s in initial]))
        self._slip = self.DeclareDiscreteState(BasicVector([s.slip for s in initial]))
        self._memo = self.DeclareDiscreteState(BasicVector(memo))
        self._counts = self.DeclareDiscreteState(len(MOTORS))
        self._angles = self.DeclareDiscreteState(len(MOTORS))
        self._joint_angles = self.DeclareDiscreteState(len(POTENTIOMETER_JOINTS))
        self._tendon_torques = self.DeclareDiscreteState(len(FINGERS))
        for name, group in (("desired_state", self._desired), ("motor_state", self._motor_state),
                            ("joint_torque", self._joint_torque), ("clutch_state", self._clutch_state),
                            ("break_torque", self._break_torque), ("slip_memory", self._slip),
                            ("encoder_counts", self._counts), ("motor_position_measured", self._angles),
                            ("joint_position_measured", self._joint_angles),
                            ("tendon_torque_measured", self._tendon_torques)):
            self.DeclareStateOutputPort(name, group)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)
        self.DeclarePeriodicDiscreteUpdateEvent(clock.tick_period_s, clock.offset_s, self._sample)

    @property
    def sensor_clock(self) -> MachineClock:
        """The clock the sensors sample on (its ``offset_s`` and ``tick_period_s`` are the
        sampling event's phase and period)."""
        return self._sensor_clock

    @property
    def rad_per_count(self) -> float:
        """The encoders' angle per count (rad)."""
        return self._encoders.rad_per_count

    def drive(self, motor: str) -> DriveView:
        """The drive of ``motor`` (a finger name or ``palm``) inside this system."""
        if motor not in MOTORS:
            raise InputError(f"motor must be one of {', '.join(MOTORS)}; got {motor!r}")
        return DriveView(self, motor)

    # --- the drives' state in a context ----------------------------------------------------
    def finger_state(self, context, finger: str) -> ClutchState:
        """The :class:`ClutchState` of ``finger``'s drive in this system's ``context``."""
        return self._states(context.get_discrete_state())[0][FINGERS.index(finger)]

    def palm_state(self, context) -> PalmDriveState:
        """The palm drive's :class:`PalmDriveState` in this system's ``context``."""
        return self._states(context.get_discrete_state())[1]

    def set_joint_angles(self, context, finger: str, q1: float, q2: float):
        """Puts ``finger``'s drive in ``context`` at rest with its wheels at joint angles
        (q1, q2) rad (:meth:`~hand_drake.hand.breakaway_clutch.FingerDriveModel.at_joint_angles`);
        τ_break and the last step's worm torques stay as they are."""
        i = FINGERS.index(finger)
        new = self._fingers[i].at_joint_angles(self.finger_state(context, finger), q1, q2)
        self._write_finger(context.get_mutable_discrete_state(), i, new)

    def set_break_torque(self, context, finger: str, break_torque_Nm: float):
        """Sets ``finger``'s τ_break (N·m) in ``context``, as if just reset."""
        i = FINGERS.index(finger)
        value = self._fingers[i].check_break_torque(break_torque_Nm)
        context.get_mutable_discrete_state(self._break_torque).SetAtIndex(i, value)

    def set_palm_angle(self, context, psi: float):
        """Puts the palm drive in ``context`` at rest with its wheel at ψ (rad)."""
        self._write_palm(context.get_mutable_discrete_state(), self._palm.at_palm_angle(self.palm_state(context), psi))

    def sample_now(self, context, *, tendon: bool = True):
        """Has the sensors sample into this system's ``context`` now (e.g. before simulating,
        so the first reading is not the state's initial zeros); the tendon sensors only if
        ``tendon``."""
        self._sample(context, context.get_mutable_discrete_state(), tendon=tendon)

    # --- the updates -----------------------------------------------------------------------
    def _states(self, state) -> tuple[list, PalmDriveState, list]:
        """([ClutchState per finger], PalmDriveState, the desired-state list) from the
        discrete ``state``, in plain Python floats."""
        desired = state.get_value(self._desired).tolist()
        motor = state.get_value(self._motor_state).tolist()
        modes = state.get_value(self._clutch_state).tolist()
        breaks = state.get_value(self._break_torque).tolist()
        slips = state.get_value(self._slip).tolist()
        memo = state.get_value(self._memo).tolist()
        n, m = self._n, _FINGER_MEMO
        fingers = [ClutchState(desired[a1], desired[a2], desired[n + a1], desired[n + a2], motor[2 * i],
                               motor[2 * i + 1], int(modes[i]), breaks[i], slips[i], *memo[m * i:m * (i + 1)])
                   for i, (a1, a2) in enumerate(self._wheel_slots)]
        a = self._palm_slot
        palm = PalmDriveState(desired[a], desired[n + a], motor[6], motor[7], *memo[-_PALM_MEMO:])
        return fingers, palm, desired

    def _update(self, context, discrete_state):
        # Every plant step: the four drives, in plain Python floats (numpy scalars would
        # cost several times as much), from one read of the hand state and the torques.
        x = self._state_in.Eval(context).tolist()
        torques = self._torque_in.Eval(context).tolist()
        fingers, palm, desired = self._states(context.get_discrete_state())
        n = self._n
        motor, joint_torque, memo, after = [], [], [], []
        for drive, s, (a1, a2), torque in zip(self._fingers, fingers, self._wheel_slots, torques):
            new, tau1, tau2 = drive.step(s, x, torque)
            desired[a1], desired[a2], desired[n + a1], desired[n + a2] = new.w1, new.w2, new.w1_dot, new.w2_dot
            motor += (new.theta, new.omega)
            joint_torque += (tau1, tau2)
            memo += new[MEMO_START:]
            after.append(new)
        new_palm, tau = self._palm.step(palm, x, torques[len(FINGERS)])
        a = self._palm_slot
        desired[a], desired[n + a] = new_palm.wheel, new_palm.wheel_dot
        motor += (new_palm.theta, new_palm.omega)
        joint_torque.append(tau)
        memo += new_palm[PALM_MEMO_START:]
        discrete_state.set_value(self._desired, desired)
        discrete_state.set_value(self._motor_state, motor)
        discrete_state.set_value(self._joint_torque, joint_torque)
        discrete_state.set_value(self._memo, memo)
        # The clutches' states change rarely: written only when they do.
        if any(new.mode != s.mode for s, new in zip(fingers, after)):
            discrete_state.set_value(self._clutch_state, [float(new.mode) for new in after])
        if any(new.tau_break != s.tau_break for s, new in zip(fingers, after)):
            discrete_state.set_value(self._break_torque, [new.tau_break for new in after])
        if any(new.slip != s.slip for s, new in zip(fingers, after)):
            discrete_state.set_value(self._slip, [new.slip for new in after])

    def _sample(self, context, discrete_state, *, tendon: bool = True):
        # Every servo period: the encoders, potentiometers and tendon sensors read the
        # drives' state and the hand state as they were before this instant's updates.
        state = context.get_discrete_state()
        counts = self._encoders.counts(state.get_value(self._motor_state)[0::2].tolist())
        discrete_state.set_value(self._counts, counts)
        discrete_state.set_value(self._angles, self._encoders.angles(counts))
        t = context.get_time()
        discrete_state.set_value(self._joint_angles, self._potentiometers.read(self._state_in.Eval(context), t))
        if tendon:
            torques = state.get_value(self._joint_torque)[1:2 * len(FINGERS):2]
            discrete_state.set_value(self._tendon_torques, self._tendon.read(list(torques), t))

    # --- writing one drive -----------------------------------------------------------------
    def _write_finger(self, discrete_state, i: int, new: ClutchState):
        (a1, a2), n = self._wheel_slots[i], self._n
        desired = discrete_state.get_mutable_vector(self._desired)
        for slot, value in ((a1, new.w1), (a2, new.w2), (n + a1, new.w1_dot), (n + a2, new.w2_dot)):
            desired.SetAtIndex(slot, value)
        motor = discrete_state.get_mutable_vector(self._motor_state)
        motor.SetAtIndex(2 * i, new.theta)
        motor.SetAtIndex(2 * i + 1, new.omega)
        discrete_state.get_mutable_vector(self._clutch_state).SetAtIndex(i, float(new.mode))
        discrete_state.get_mutable_vector(self._break_torque).SetAtIndex(i, new.tau_break)
        discrete_state.get_mutable_vector(self._slip).SetAtIndex(i, new.slip)
        memo = discrete_state.get_mutable_vector(self._memo)
        for k, value in enumerate(new[MEMO_START:]):
            memo.SetAtIndex(_FINGER_MEMO * i + k, value)

    def _write_palm(self, discrete_state, new: PalmDriveState):
        a, n = self._palm_slot, self._n
        desired = discrete_state.get_mutable_vector(self._desired)
        desired.SetAtIndex(a, new.wheel)
        desired.SetAtIndex(n + a, new.wheel_dot)
        motor = discrete_state.get_mutable_vector(self._motor_state)
        motor.SetAtIndex(6, new.theta)
        motor.SetAtIndex(7, new.omega)
        memo = discrete_state.get_mutable_vector(self._memo)
        for k, value in enumerate(new[PALM_MEMO_START:]):
            memo.SetAtIndex(memo.size() - _PALM_MEMO + k, value)


class DriveView:
    """One drive inside a :class:`HandDrivesAndSensors`, addressed like a system of its own:
    its context is the holder's, and its outputs are its slices of the holder's."""

    def __init__(self, system: HandDrivesAndSensors, motor: str):
        self.system, self.motor = system, motor
        self.finger = motor if motor != "palm" else None

    def GetMyContextFromRoot(self, root_context):  # noqa: N802 (Drake's name)
        return self.system.GetMyContextFromRoot(root_context)

    def GetMyMutableContextFromRoot(self, root_context):  # noqa: N802 (Drake's name)
        return self.system.GetMyMutableContextFromRoot(root_context)

    def set_joint_angles(self, context, q1: float, q2: float):
        self.system.set_joint_angles(context, self.motor, q1, q2)

    def set_break_torque(self, context, break_torque_Nm: float):
        self.system.set_break_torque(context, self.motor, break_torque_Nm)

    def drive_state(self, context) -> ClutchState:
        return self.system.finger_state(context, self.motor)

    def set_palm_angle(self, context, psi: float):
        self.system.set_palm_angle(context, psi)

    def palm_state(self, context) -> PalmDriveState:
        return self.system.palm_state(context)

    def output(self, context, port: str) -> np.ndarray:
        """This drive's part of the holder's output ``port`` in the holder's ``context``:
        as the single-drive system's port of that name (``desired_state`` [w1, w2, ẇ1, ẇ2]
        or [ψ, ψ̇], ``motor_state`` [θ, ω], ``joint_torque``, ``clutch_state``,
        ``break_torque``, ``slip_memory``)."""
        system = self.system
        value = system.GetOutputPort(port).Eval(context)
        i = MOTORS.index(self.motor)
        if port == "desired_state":
            n = system._n
            slots = [system._palm_slot] if self.finger is None else list(system._wheel_slots[i])
            return np.array([value[a] for a in slots] + [value[n + a] for a in slots])
        if port == "motor_state":
            return value[2 * i:2 * i + 2].copy()
        if port == "joint_torque":
            return value[2 * i:2 * i + (1 if self.finger is None else 2)].copy()
        if self.finger is None:
            raise InputError(f"the palm drive has no {port!r} output")
        return value[i:i + 1].copy()
