"""One UPenn Hand finger's drive, as a Drake system: motor, worm gears and the rotary
breakaway clutch.

Ulrich 1988, ch. 4 ("A Two-Jointed Compliantly Coupled Finger", "Function", Eq. 1, Fig. 13)
and App. B (Fig. 26). One motor turns, through a 24T pinion and two 32T gears, two
single-start worms: one, *through the breakaway clutch*, drives a 48T wheel on joint 1
(G1 = 64); the other a 30T wheel on a pulley that pulls joint 2 by cable (40:1 to the
pulley, G2 = 96 to the joint). Both worms are non-backdrivable.

Model
=====
The plant holds each finger joint to its worm wheel with an implicit PD (``JointLock``:
stiff, with the static strength as effort limit). The wheel angles w1, w2 are the state of
this system, not of the plant, so a load can never turn a wheel: that *is*
non-backdrivability, and a closed, unpowered finger holds any load up to the static limit
with a deflection of τ / Kp.

The physics of one update (the motor, the worms, the clutch's states, locating the
breakaway, the reset on the open stops) is the pure function
:func:`~hand_drake.hand.clutch_state_machine.step_clutch_drive` over a
:class:`~hand_drake.hand.clutch_state_machine.ClutchState`; :class:`FingerDriveModel` holds
one finger's validated constants and calls it. Two Drake systems keep the state:
:class:`BreakawayFingerDrive`, this one finger as a system of its own (ports below), and
the station's :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors`, all four
drives and the primary sensors in one system (one Python callback per plant step). Both
only read the state and the inputs from their Context and write the new state and worm
torques back.

Ports
=====
Inputs:
    ``torque_commanded`` (1): motor torque command, N·m (clipped to the motor's peak).
    ``hand_state`` (16): the plant's hand-instance state [q; v] (rad, rad/s).
Outputs (all from state, updated every ``period_s``):
    ``desired_state`` (4): [w1, w2, ẇ1, ẇ2], rad and rad/s — to the plant's PD lock.
    ``motor_state`` (2): [θ, ω], motor rad (0 = open with no memory) and rad/s.
    ``joint_torque`` (2): [τ1, τ2], N·m, the worm torques over the last step (τ2 is the
        tendon-tension torque about joint 2, App. C).
    ``clutch_state`` (1): ENGAGED / SLIPPING / REWINDING as 0 / 1 / 2 (ground truth; the
        servo infers it from its sensors, :mod:`hand_drake.control.slip_inference`).
    ``break_torque`` (1): τ_break, joint-1 N·m (the drive's true one: no sensor reads it).
    ``slip_memory`` (1): s, joint-1 rad.

Timing: the update runs ``offset_s`` (default half a plant step) after each plant step, so
it reads the joint state its previous wheel command produced and its new command is used
by the very next plant step: the stiff wheel–joint loop has no extra step of delay.
"""

from __future__ import annotations

from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.hand.clutch_state_machine import (  # noqa: F401 (re-exported)
    CLUTCH_STATE_NAMES, ENGAGED, MEMO_START, REWINDING, SLIP_EPS, SLIPPING, ClutchDriveConstants, ClutchState,
    clutch_state_at_rest, step_clutch_drive)
from hand_drake.hand.hand_model import UPennHandModel, finger_joint_names
from hand_drake.hand.worm_drive import drive_offset
from hand_drake.params.upenn_hand import FINGERS


def max_break_torque_Nm(params) -> float:
    """The largest τ_break the motor can drive through the joint-1 worm: G1 · η · τ_peak."""
    return params.gear_train.joint1_ratio * params.gear_train.worm_efficiency * params.motor.peak_torque_Nm


def check_break_torque(params, break_torque_Nm) -> float:
    """τ_break (N·m) if it is finite, positive and within what the motor can give, else
    InputError naming the allowed range."""
    limit = max_break_torque_Nm(params)
    value = require_finite_in_range("break torque", break_torque_Nm, 0.0, limit, unit="N·m")
    if value <= 0.0:
        raise InputError(f"break torque must be > 0 N·m (and at most {limit:g} N·m), got {value:g} N·m")
    return value


class FingerDriveModel:
    """One finger's drive in plain Python: its validated constants, where its joints are in
    the hand state, its state at rest and its update (:func:`step_clutch_drive`). It holds
    no state: :class:`BreakawayFingerDrive` (this finger alone) and
    :class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors` (all four drives and
    the primary sensors in one system) keep the :class:`ClutchState` in their Context.

    Args:
        model: the hand in the plant (finalised).
        finger: ``thumb``, ``finger_a`` or ``finger_b``.
        period_s: update period (s); the plant step is the physical choice.
        break_torque_Nm: initial τ_break (N·m); default k · ``default_reset_torque_Nm``.
        worm_efficiency: η; default the gear train's (0.65); 1.0 is Eq. 1's ideal case.
        break_torque_calibration_error: σ of the reset's calibration error ε, a fraction
            (App. B: τ_break is predicted from the reset current "to within 0.5 %"); each
            reset sets τ_break = k · τ_reset · (1 + ε). Default 0: exactly k · τ_reset.
        calibration_seed: seed of the ε draws (with the finger's index), e.g. the scenario's.
    """

    def __init__(self, model: UPennHandModel, finger: str, *, period_s: float, break_torque_Nm: float | None = None,
                 worm_efficiency: float | None = None, break_torque_calibration_error: float = 0.0,
                 calibration_seed: int = 0):
        p = model.params
        self.finger = finger
        joint1, joint2 = finger_joint_names(finger)
        period = require_finite_in_range("drive period", period_s, 1e-6, 0.1, unit="s")
        eta = p.gear_train.worm_efficiency if worm_efficiency is None else require_finite_in_range(
            "worm efficiency", worm_efficiency, 0.05, 1.0)
        clutch = p.breakaway
        k = require_finite_in_range("breakaway calibration k", clutch.calibration_k, 0.0, None)
        if k * p.motor.peak_torque_Nm > max_break_torque_Nm(p) * (1 + 1e-12):
            raise InputError(f"breakaway calibration k must be at most G1·η = "
                             f"{max_break_torque_Nm(p) / p.motor.peak_torque_Nm:g} (a full-torque reset "
                             f"cannot set τ_break above what the motor can give), got {k:g}")
        reset = require_finite_in_range("default reset torque", clutch.default_reset_torque_Nm, 0.0,
                                        p.motor.peak_torque_Nm, unit="N·m")
        tau_break = check_break_torque(p, k * reset if break_torque_Nm is None else break_torque_Nm)

        self.params = p
        sigma = require_finite_in_range("break torque calibration error", break_torque_calibration_error, 0.0, 0.1)
        if isinstance(calibration_seed, bool) or int(calibration_seed) != calibration_seed or calibration_seed < 0:
            raise InputError(f"calibration seed must be an integer ≥ 0, got {calibration_seed!r}")
        self.constants = ClutchDriveConstants.from_params(
            p, period, eta, k, calibration_error_std=sigma,
            calibration_seed=(int(calibration_seed), FINGERS.index(finger)))
        f = p.finger
        self._q1_open, self._q1_closed = f.joint1_open_rad, f.joint1_closed_rad
        self._q2_open, self._q2_closed = f.joint2_open_rad, f.joint2_closed_rad
        self._g1, self._g2 = p.gear_train.joint1_ratio, p.gear_train.joint2_ratio
        #: Indices of (q1, q2, v1, v2) in the hand-instance state [q; v].
        self.state_indices = (model.position_index(joint1), model.position_index(joint2),
                              model.velocity_index(joint1), model.velocity_index(joint2))
        #: The drive at rest, open, with no memory and the initial τ_break.
        self.initial = clutch_state_at_rest(self._q1_open, self._q2_open, 0.0, 0.0, tau_break)

    @property
    def period(self) -> float:
        return self.constants.period

    def step(self, state: ClutchState, hand_state: list, torque_command: float) -> tuple[ClutchState, float, float]:
        """:func:`step_clutch_drive` from the plant's hand state [q; v] (a list of floats)."""
        iq1, iq2, iv1, iv2 = self.state_indices
        return step_clutch_drive(self.constants, state, hand_state[iq1], hand_state[iq2], hand_state[iv1],
                                 hand_state[iv2], torque_command)

    def check_break_torque(self, break_torque_Nm: float) -> float:
        """τ_break (N·m), or InputError outside (0, G1·η·τ_peak]."""
        return check_break_torque(self.params, break_torque_Nm)

    def at_joint_angles(self, state: ClutchState, q1: float, q2: float) -> ClutchState:
        """The drive at rest with its wheels at joint angles (q1, q2) rad: θ = G2 (q2 − q2_open)
        and s = θ/G1 − (q1 − q1_open); τ_break is ``state``'s. Raises InputError if the pose is
        out of range or needs s < 0 (joint 1 further closed than joint 2 allows: no slip of
        the clutch reaches it)."""
        q1 = require_finite_in_range("joint 1 angle", q1, self._q1_open, self._q1_closed, unit="rad")
        q2 = require_finite_in_range("joint 2 angle", q2, self._q2_open, self._q2_closed, unit="rad")
        theta = self._g2 * (q2 - self._q2_open)
        slip = theta / self._g1 - (q1 - self._q1_open)
        if slip < -SLIP_EPS:
            raise InputError(f"joint angles ({q1:g}, {q2:g}) rad are not reachable: joint 1 may be at most "
                             f"{self._q1_open + theta / self._g1:g} rad at joint 2 = {q2:g} rad")
        return clutch_state_at_rest(q1, q2, theta, max(0.0, slip), state.tau_break)


class BreakawayFingerDrive(LeafSystem):
    """The motor, worms and breakaway clutch of one finger, alone (module docstring); the
    station's hand holds all four drives in one system
    (:class:`~hand_drake.hand.drives_and_sensors.HandDrivesAndSensors`).

    Args:
        model: the hand in the plant (finalised).
        finger: ``thumb``, ``finger_a`` or ``finger_b``.
        period_s: update period (s); the plant step is the physical choice.
        offset_s: update phase (s); default half a period (after the plant's update).
        break_torque_Nm, worm_efficiency, break_torque_calibration_error, calibration_seed:
            as :class:`FingerDriveModel`.
    """

    def __init__(self, model: UPennHandModel, finger: str, *, period_s: float, offset_s: float | None = None,
                 break_torque_Nm: float | None = None, worm_efficiency: float | None = None,
                 break_torque_calibration_error: float = 0.0, calibration_seed: int = 0):
        super().__init__()
        self.finger = finger
        self._drive = FingerDriveModel(model, finger, period_s=period_s, break_torque_Nm=break_torque_Nm,
                                       worm_efficiency=worm_efficiency,
                                       break_torque_calibration_error=break_torque_calibration_error,
                                       calibration_seed=calibration_seed)
        period = self._drive.period
        offset = drive_offset(period, offset_s)

        # One discrete-state group per output port (ClutchState's fields in order, and the
        # worm torques a step returns), and one for the rest of ClutchState (its fields from
        # q1_prev on).
        initial = self._drive.initial
        self._torque_in = self.DeclareVectorInputPort("torque_commanded", 1)
        self._state_in = self.DeclareVectorInputPort("hand_state", model.num_states)
        self._desired = self.DeclareDiscreteState(BasicVector(initial[0:4]))
        self._motor_state = self.DeclareDiscreteState(BasicVector(initial[4:6]))
        self._joint_torque = self.DeclareDiscreteState(2)
        self._clutch_state = self.DeclareDiscreteState(BasicVector([float(initial.mode)]))
        self._break_torque = self.DeclareDiscreteState(BasicVector([initial.tau_break]))
        self._slip = self.DeclareDiscreteState(BasicVector([initial.slip]))
        self._memo = self.DeclareDiscreteState(BasicVector(initial[MEMO_START:]))
        self.DeclareStateOutputPort("desired_state", self._desired)
        self.DeclareStateOutputPort("motor_state", self._motor_state)
        self.DeclareStateOutputPort("joint_torque", self._joint_torque)
        self.DeclareStateOutputPort("clutch_state", self._clutch_state)
        self.DeclareStateOutputPort("break_torque", self._break_torque)
        self.DeclareStateOutputPort("slip_memory", self._slip)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)

    # --- setting up a context ----------------------------------------------------------
    def set_break_torque(self, context, break_torque_Nm: float):
        """Sets τ_break (N·m) in this system's ``context``, as if the finger had just been
        reset; raises InputError outside (0, G1·η·τ_peak]."""
        value = self._drive.check_break_torque(break_torque_Nm)
        context.get_mutable_discrete_state(self._break_torque).SetAtIndex(0, value)

    def set_joint_angles(self, context, q1: float, q2: float):
        """Puts the drive in this system's ``context`` at rest with its wheels at joint
        angles (q1, q2) rad (:meth:`FingerDriveModel.at_joint_angles`); τ_break, and the
        last step's worm torques, stay as they are."""
        new = self._drive.at_joint_angles(self.drive_state(context), q1, q2)
        self._write(context.get_mutable_discrete_state(), new, None)

    def drive_state(self, context) -> ClutchState:
        """The drive's :class:`ClutchState` in this system's ``context``."""
        state = context.get_discrete_state()
        return ClutchState(
            *state.get_value(self._desired).tolist(), *state.get_value(self._motor_state).tolist(),
            int(state.get_value(self._clutch_state)[0]),
            float(state.get_value(self._break_torque)[0]), float(state.get_value(self._slip)[0]),
            *state.get_value(self._memo).tolist())

    # --- the update ----------------------------------------------------------------------
    def _update(self, context, discrete_state):
        # Plain Python floats throughout: numpy scalars would cost several times as much.
        before = self.drive_state(context)
        after, tau1, tau2 = self._drive.step(before, self._state_in.Eval(context).tolist(),
                                             float(self._torque_in.Eval(context)[0]))
        discrete_state.set_value(self._joint_torque, [tau1, tau2])
        self._write(discrete_state, after, before)

    def _write(self, discrete_state, new: ClutchState, old: ClutchState | None):
        """Writes ``new`` into ``discrete_state``. The update starts from the current state
        (``old``), so the rarely changing groups are written only when they change."""
        discrete_state.set_value(self._desired, new[0:4])
        discrete_state.set_value(self._motor_state, new[4:6])
        if old is None or new.mode != old.mode:
            discrete_state.set_value(self._clutch_state, [float(new.mode)])
        if old is None or new.tau_break != old.tau_break:
            discrete_state.set_value(self._break_torque, [new.tau_break])
        if old is None or new.slip != old.slip:
            discrete_state.set_value(self._slip, [new.slip])
        discrete_state.set_value(self._memo, new[MEMO_START:])

