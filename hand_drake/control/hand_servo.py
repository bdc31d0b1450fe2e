"""The 1.75 ms hand servo of the PC/AT (App. C, Fig. 27): four motor loops.

Each motor (``MOTORS``: thumb, finger_a, finger_b, palm) runs, switchable at run time, in
one of four modes (:class:`ServoMode`):

``POSITION`` (0)
    setpoint: motor angle (rad, 0 = fully open). A jerk-limited online trajectory
    (:mod:`hand_drake.control.trajectories`, ruckig) runs from the current state to the
    setpoint; a PD on the encoder angle tracks it with the trajectory's acceleration and
    speed fed forward: τ = J a_ref + b v_ref + Kp (p_ref − θ) + Kd (v_ref − ω̂).
``VELOCITY`` (1)
    setpoint: motor speed (rad/s). The reference slews at the acceleration limit; a PI on
    the encoder speed tracks it: τ = J v̇_ref + b v_ref + Kv (v_ref − ω̂) + Ki ∫(v_ref − ω̂).
``FORCE`` (2)
    setpoint: tendon torque about joint 2 (N·m, App. C's tendon-tension sensor). After
    breakaway Eq. 1 sets the tendon torque from the motor's, so that is fed forward,
    τ_m = (τ_break/G1 + τ2_ref/G2)/η (τ_break as predicted at the last reset, below), and a
    PI on the tendon error trims it (and the prediction's calibration error): the motor
    stalls where the tendon torque is the setpoint. The worm is non-backdrivable, so a
    tendon tighter than the setpoint (beyond a small band) is eased by turning the motor
    back: a speed reference proportional to the excess, through the velocity loop. Turning
    back re-grips the clutch, so joint 1 backs off with joint 2 and the tension dips below
    the new setpoint before the Eq. 1 law closes it back. In FORCE mode the motor is
    governed to ``force_max_speed_rad_per_s`` so that it closes onto the object gently. For
    the palm motor, which has no tendon sensor, FORCE is TORQUE.
``TORQUE`` (3)
    setpoint: motor torque (N·m), the amplifier's current mode (resetting a clutch holds a
    known torque against the stops).

Position and speed come from the quantised encoders only (ω̂ is the filtered one-period
difference of the count angle). A position
loop at rest on its setpoint commands nothing while the encoder reads within
``position_deadband_counts`` of it (the worms hold the finger; a loop hunting on the
open stops would reset the clutch to its hunting torque, App. B); a finger's position
setpoint below 0 (behind joint 2's open stop) is taken as 0. Every mode respects the
motor's peak torque and a speed governor at ``max_speed_rad_per_s`` (App. A: fully open to fully closed no faster than
0.20 s). Switching mode is bumpless: the new loop starts from the measured state.

Panic line (App. C, :mod:`hand_drake.control.hand_panic`): the servo trips itself on a
fault input, a position loop's tracking error, or a loop saturated at the peak torque for
too long, or on a non-zero ``panic_in``; every motor then holds at its measured angle and
the commands are ignored until a rising edge on ``panic_reset``.

Ports
=====
Inputs:
    ``mode`` (4): ServoMode per motor (0–3).
    ``setpoint`` (4): per motor, in the mode's unit (rad, rad/s, N·m tendon, N·m motor).
    ``motor_position_measured`` (4): encoder angles, rad.
    ``tendon_torque_measured`` (3): tendon torque about joint 2 of each finger, N·m.
    ``joint_position_measured`` (7): the potentiometers, rad (``POTENTIOMETER_JOINTS``).
    ``motor_torque_measured`` (4): the torque each motor's amplifier delivers, N·m (its
        current reading times the torque constant; the servo's own command unless a fault
        lies in between).
    ``panic_in`` (1, optional): the PUMA controller's ``panic_out`` (a PanicCause code).
    ``fault`` (1, optional): a non-zero value trips the hand (its code if a known hand
        PanicCause, else HAND_FAULT); for fault injection.
    ``panic_reset`` (1, optional): a rising edge through 0.5 clears a trip.
Outputs (from state, every ``period_s``):
    ``torque_commanded`` (4): motor torque, N·m.
    ``motor_velocity_estimated`` (4): ω̂, rad/s.
    ``position_reference`` (4): the position trajectory (rad; the measured angle outside
        POSITION mode).
    ``panic_out`` (1): the PanicCause this hand tripped on itself (latched), else 0.
    ``panic_cause`` (1): the PanicCause that stopped the hand (its own or the arm's), else 0.
    ``panic_trip_time_s`` (1, s): the update time of the trip; -1 when not tripped.
    ``break_torque_predicted`` (3): each finger's τ_break as predicted at its last reset,
        N·m (below).
    ``clutch_state_inferred`` (3): each finger's clutch state inferred from its encoder and
        joint-1 potentiometer, ENGAGED / SLIPPING / REWINDING = 0 / 1 / 2
        (:mod:`hand_drake.control.slip_inference`).

The reset and τ_break (App. B): no sensor reads τ_break; it is "predicted" from the motor
current at resetting. When a finger's potentiometers read both joints within
``open_stop_tolerance_rad`` of open, its amplifier delivers an opening torque and its
encoder stalled (within ``reset_stall_speed_rad_per_s`` · ``reset_dwell_s``, 13 counts,
of its angle when the stay began), for
``reset_dwell_s``, the servo
predicts τ_break = k · the mean delivered torque over the stay (a running mean, exact for a
constant torque), and keeps updating it while the finger is held there. The force loop's
Eq. 1 feed-forward uses that prediction; the drive's true τ_break differs from it by the
reset's calibration error (:mod:`hand_drake.hand.clutch_state_machine`).

Speed: the update works in plain Python floats and plans a motor's ruckig trajectory only
in POSITION mode while its reference is not already at rest on the setpoint (the plan
would return that very state).
"""

from __future__ import annotations

import atexit
import enum
import math
import weakref

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.control.hand_panic import HandPanicLimits, hand_trip_cause
from hand_drake.control.panic import NOT_TRIPPED_TIME_S, PanicCause, PanicLatch
from hand_drake.control.slip_inference import (SLIPPING, TURNING_COUNTS, clutch_memory_rad, infer_clutch_state,
                                               slip_threshold_rad)
from hand_drake.control.trajectories import MotionLimits, OnlineTrajectory
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.rates import MachineClock
from hand_drake.params.upenn_hand import MOTORS, UPennHandParams

NUM_FINGERS = len(MOTORS) - 1
# The joint-1 and joint-2 potentiometers of finger i are entries 2i and 2i + 1 of
# ``joint_position_measured`` (primary_sensors.POTENTIOMETER_JOINTS).
_POT_Q1 = tuple(2 * i for i in range(NUM_FINGERS))


# Drake keeps Python systems alive until the interpreter tears down, after ruckig's
# (nanobind's) leak check has run; releasing the planners at exit keeps that check quiet.
_LIVE_SERVOS = weakref.WeakSet()


@atexit.register
def _release_planners():
    for servo in list(_LIVE_SERVOS):
        servo._trajectories = []


class ServoMode(enum.IntEnum):
    POSITION = 0
    VELOCITY = 1
    FORCE = 2
    TORQUE = 3


# The update works on plain ints (an IntEnum costs a lookup per comparison).
_POSITION, _VELOCITY, _FORCE, _TORQUE = (int(m) for m in ServoMode)
_MODE_OF_VALUE = {float(m): int(m) for m in ServoMode}
_NO_MODE = -1.0  # "last mode" before the first update


def check_mode(value, motor: str = "motor") -> ServoMode:
    """The ServoMode for ``value`` (int or name), or InputError naming the modes."""
    names = ", ".join(f"{m.value} ({m.name.lower()})" for m in ServoMode)
    if isinstance(value, str):
        try:
            return ServoMode[value.upper()]
        except KeyError:
            raise InputError(f"servo mode of {motor} must be one of {names}; got {value!r}") from None
    if isinstance(value, (float, np.floating)) and not float(value).is_integer():
        raise InputError(f"servo mode of {motor} must be one of {names}; got {value!r}")
    try:
        return ServoMode(int(value))
    except (ValueError, TypeError):
        raise InputError(f"servo mode of {motor} must be one of {names}; got {value!r}") from None


class HandServo(LeafSystem):
    """The four motor loops of the hand servo and the hand side of the panic line
    (module docstring).

    Args:
        peak_torque_Nm: the motors' peak torque (the limit on every command).
        motor_damping_Nm_s_per_rad: the motors' back-EMF damping b (fed forward).
        params: loop gains and limits (default :class:`HandServoParams`).
        offset_s: update phase (s). The sensors sample at phase 0; the default, half a
            period (0.875 ms, one plant step), is the servo's computation delay: it uses the
            samples taken that period and its torques apply half a period later.
        clock: instead of ``offset_s``, the PC/AT's
            :class:`~hand_drake.params.rates.MachineClock` for the updates (its own phase
            and tick period; free-running machines, :mod:`hand_drake.station.clocks`). Its
            nominal period must be ``params.period_s``, which the loops compute with.
        panic_limits: when the servo pulls the panic line itself
            (:class:`~hand_drake.control.hand_panic.HandPanicLimits`); None: only the
            ``fault`` input trips it.
        break_torque_Nm: the τ_break prediction before the first reset, N·m (default
            k · the params' default reset torque); see :meth:`set_break_torque_predicted`.
        potentiometer_resolution_rad, potentiometer_noise_std_rad: what the slip inference's
            threshold allows for (the potentiometers' own settings).
    """

    def __init__(self, peak_torque_Nm: float, motor_damping_Nm_s_per_rad: float,
                 params: HandServoParams | None = None, *, offset_s: float | None = None,
                 clock: MachineClock | None = None,
                 panic_limits: HandPanicLimits | None = HandPanicLimits(), break_torque_Nm: float | None = None,
                 potentiometer_resolution_rad: float = 0.0, potentiometer_noise_std_rad: float = 0.0):
        super().__init__()
        p = params or HandServoParams()
        self._p = p
        self._period = require_finite_in_range("servo period", p.period_s, 1e-5, 0.1, unit="s")
        offset = 0.5 * self._period if offset_s is None else require_finite_in_range(
            "servo offset", offset_s, 0.0, self._period, unit="s")
        if clock is None:
            tick = self._period
        else:
            if offset_s is not None or clock.period_s != self._period:
                raise InputError(f"servo clock must replace offset_s and have the servo's nominal period "
                                 f"{self._period!r} s, got {clock!r}")
            offset = require_finite_in_range("servo clock offset", clock.offset_s, 0.0, None, unit="s")
            tick = require_finite_in_range("servo clock tick period", clock.tick_period_s, 1e-5, 0.1, unit="s")
        self._peak = require_finite_in_range("servo peak torque", peak_torque_Nm, 0.0, None, unit="N·m")
        self._b = require_finite_in_range("motor damping", motor_damping_Nm_s_per_rad, 0.0, None)
        self._saturated_Nm = (1.0 - 1e-9) * self._peak  # a command at the peak, to round-off
        for name in ("max_speed_rad_per_s", "max_acceleration_rad_per_s2", "max_jerk_rad_per_s3", "inertia_kg_m2",
                     "joint1_ratio", "joint2_ratio", "worm_efficiency"):
            require_finite_in_range(f"servo {name}", getattr(p, name), 1e-12, None)
        if panic_limits is not None and not isinstance(panic_limits, HandPanicLimits):
            raise InputError(f"panic_limits must be a HandPanicLimits or None, got {panic_limits!r}")
        self.panic_limits = panic_limits
        limits = MotionLimits((p.max_speed_rad_per_s,), (p.max_acceleration_rad_per_s2,), (p.max_jerk_rad_per_s3,))
        self._trajectories = [OnlineTrajectory(limits, self._period) for _ in MOTORS]
        _LIVE_SERVOS.add(self)
        n = len(MOTORS)
        self._mode_in = self.DeclareVectorInputPort("mode", n)
        self._setpoint_in = self.DeclareVectorInputPort("setpoint", n)
        self._position_in = self.DeclareVectorInputPort("motor_position_measured", n)
        self._tendon_in = self.DeclareVectorInputPort("tendon_torque_measured", NUM_FINGERS)
        self._joints_in = self.DeclareVectorInputPort("joint_position_measured", 2 * NUM_FINGERS + 1)
        self._delivered_in = self.DeclareVectorInputPort("motor_torque_measured", n)
        self._panic_in = self.DeclareVectorInputPort("panic_in", 1)
        self._fault_in = self.DeclareVectorInputPort("fault", 1)
        self._reset_in = self.DeclareVectorInputPort("panic_reset", 1)
        self._torque = self.DeclareDiscreteState(n)
        self._velocity = self.DeclareDiscreteState(n)
        # Per motor: 1 while its position loop rests in the deadband (below), else 0; and how
        # long (s) its trajectory has been at rest on the setpoint.
        self._resting = self.DeclareDiscreteState(2 * n)
        self._reference = self.DeclareDiscreteState(n)
        # Per motor: [mode last update (-1 = none yet), reference speed and acceleration
        # (rad/s, rad/s²), loop integral (N·m), encoder angle last update (rad), 1 while
        # FORCE mode is easing the tendon (else 0)].
        self._memo = self.DeclareDiscreteState(BasicVector(np.tile([_NO_MODE, 0.0, 0.0, 0.0, 0.0, 0.0], n)))
        self._panic_out = self.DeclareDiscreteState(1)
        self._panic_cause = self.DeclareDiscreteState(1)
        self._panic_time = self.DeclareDiscreteState(BasicVector([NOT_TRIPPED_TIME_S]))
        # [the latch: own cause, cause, trip time (s), last panic_reset input (as the three
        #  panic outputs, which are written only when they change); per motor, how long (s)
        #  its own loop has been at the peak torque in a row; per motor, the angle it holds
        #  once tripped (rad)]
        self._panic_memo = self.DeclareDiscreteState(BasicVector([0.0, 0.0, NOT_TRIPPED_TIME_S] + [0.0] * (1 + 2 * n)))
        self.DeclareStateOutputPort("torque_commanded", self._torque)
        self.DeclareStateOutputPort("motor_velocity_estimated", self._velocity)
        self.DeclareStateOutputPort("position_reference", self._reference)
        self.DeclareStateOutputPort("panic_out", self._panic_out)
        self.DeclareStateOutputPort("panic_cause", self._panic_cause)
        self.DeclareStateOutputPort("panic_trip_time_s", self._panic_time)
        for name in ("breakaway_calibration_k", "reset_dwell_s", "reset_stall_speed_rad_per_s"):
            require_finite_in_range(f"servo {name}", getattr(p, name), 1e-12, None)
        initial = (p.breakaway_calibration_k * UPennHandParams().breakaway.default_reset_torque_Nm
                   if break_torque_Nm is None
                   else require_finite_in_range("predicted break torque", break_torque_Nm, 0.0, None, unit="N·m"))
        self._slip_thresholds = tuple(slip_threshold_rad(g, p.encoder_counts_per_rev, potentiometer_resolution_rad,
                                                         potentiometer_noise_std_rad)
                                      for g in (p.joint1_ratio, p.joint2_ratio))
        self._count = 2.0 * math.pi / p.encoder_counts_per_rev
        self._deadband = require_finite_in_range("servo position_deadband_counts", p.position_deadband_counts,
                                                 0.0, 1000.0) * self._count
        self._turning = TURNING_COUNTS * self._count
        self._break_predicted = self.DeclareDiscreteState(BasicVector([initial] * NUM_FINGERS))
        self._clutch_inferred = self.DeclareDiscreteState(NUM_FINGERS)
        # Per finger: [time held on the open stops (s), mean delivered torque over the stay
        # (N·m, opening positive), joint-1 and joint-2 potentiometers at the last update
        # (rad), encoder angle when the stay began (rad)].
        self._reset_memo = self.DeclareDiscreteState(5 * NUM_FINGERS)
        self._stall_window = max(p.reset_stall_speed_rad_per_s * p.reset_dwell_s, 2.0 * self._count)
        self.DeclareStateOutputPort("break_torque_predicted", self._break_predicted)
        self.DeclareStateOutputPort("clutch_state_inferred", self._clutch_inferred)
        self.DeclarePeriodicDiscreteUpdateEvent(tick, offset, self._update)

    def set_break_torque_predicted(self, context, break_torque_Nm):
        """Sets the τ_break prediction (N·m, one value or one per finger) in this system's
        ``context``, as if the fingers had just been reset to it."""
        values = np.broadcast_to(np.asarray(break_torque_Nm, dtype=float), (NUM_FINGERS,))
        for i, v in enumerate(values):
            require_finite_in_range("predicted break torque", float(v), 0.0, None, unit="N·m")
        context.get_mutable_discrete_state(self._break_predicted).set_value(values.copy())

    def _optional_input(self, context, port) -> float:
        return port.Eval(context)[0] if port.HasValue(context) else 0.0

    def _update(self, context, discrete_state):
        p, T, n = self._p, self._period, len(MOTORS)
        angles = self._position_in.Eval(context).tolist()
        tendons = self._tendon_in.Eval(context).tolist()
        velocity = context.get_discrete_state(self._velocity).value().tolist()
        resting_now = context.get_discrete_state(self._resting).value().tolist()
        resting_before = list(resting_now)
        reference = context.get_discrete_state(self._reference).value().tolist()
        memo = context.get_discrete_state(self._memo).value().tolist()
        panic_memo = context.get_discrete_state(self._panic_memo).value().tolist()
        own_cause, cause, trip_time, reset_input = panic_memo[:4]
        saturated_times, holds = panic_memo[4:4 + n], panic_memo[4 + n:]

        # The panic line, from the period just over (hand_panic).
        was = PanicLatch(PanicCause(int(own_cause)), PanicCause(int(cause)), trip_time, reset_input)
        errors = [abs(reference[i] - angles[i]) if memo[6 * i] == _POSITION else 0.0 for i in range(n)]
        own = hand_trip_cause(self.panic_limits, fault=self._optional_input(context, self._fault_in),
                              tracking_errors_rad=errors, saturated_times_s=saturated_times)
        latch = was.update(context.get_time(), own_cause=own, panic_in=self._optional_input(context, self._panic_in),
                           reset_input=self._optional_input(context, self._reset_in))
        if latch.tripped:
            tripping = not was.tripped
            if tripping:
                holds = list(angles)
            modes, setpoints = [_POSITION] * n, holds
        else:
            tripping = False
            setpoints = self._setpoint_in.Eval(context).tolist()
            modes = []
            for i, value in enumerate(self._mode_in.Eval(context).tolist()):
                mode = _MODE_OF_VALUE.get(value)
                modes.append(int(check_mode(value, MOTORS[i])) if mode is None else mode)
        break_torques = context.get_discrete_state(self._break_predicted).value().tolist()
        slipping = self._sense_clutches(context, discrete_state, angles, velocity, memo, break_torques)

        torque = [0.0] * n
        for i in range(n):
            commanded = modes[i]
            # The palm drive has no tendon sensor: FORCE is TORQUE there.
            mode = _TORQUE if commanded == _FORCE and i == n - 1 else commanded
            setpoint = setpoints[i]
            if not math.isfinite(setpoint):
                raise InputError(f"servo setpoint of {MOTORS[i]} must be finite, got {setpoint!r}")
            last_mode, v_ref, a_ref, integral, last_angle, easing = memo[6 * i:6 * i + 6]
            angle, ref = angles[i], reference[i]
            if last_mode < 0.0:
                last_angle, ref = angle, angle
            speed = velocity[i]
            speed += p.velocity_filter_weight * ((angle - last_angle) / T - speed)
            if commanded != last_mode or tripping:  # bumpless: the new loop starts from the measured state
                ref, v_ref, a_ref, integral, easing = angle, speed, 0.0, 0.0, 0.0
            if mode == _FORCE:
                excess = tendons[i] - setpoint
                band = max(p.force_band_fraction * abs(setpoint), p.force_band_min_Nm)
                now_easing = 1.0 if excess > band or (easing and excess > 0.0) else 0.0
                if now_easing != easing:
                    v_ref, a_ref, integral, easing = speed, 0.0, 0.0, now_easing
            if mode == _POSITION:
                if i < NUM_FINGERS:
                    # θ < 0 is behind joint 2's open stop (θ = G2 (q2 − q2_open)), which the
                    # motor cannot reach: a setpoint there (a hold at a noisy reading taken on
                    # the stops) would press the finger into them and reset the clutch.
                    setpoint = max(setpoint, 0.0)
                arrived = ref == setpoint and v_ref == 0.0 and a_ref == 0.0
                if not arrived:
                    ref, v_ref, a_ref = self._trajectories[i].step_1d(ref, v_ref, a_ref, setpoint)
                # The loop comes to rest once the reading is within a count of a setpoint
                # reached (or within the deadband once it has had the settling time to get
                # there: a noisy reading may never come within a count), and wakes when it
                # leaves the deadband (hysteresis: it settles as closely as the encoder
                # resolves, and noise within the band does not wake it).
                error = abs(ref - angle)
                settled = resting_now[n + i] = resting_now[n + i] + T if arrived else 0.0
                resting_now[i] = 1.0 if arrived and (error <= self._count + 1e-12 or (
                    (resting_now[i] or settled >= p.position_settle_s - 1e-12) and error <= self._deadband)) else 0.0
                if resting_now[i]:
                    tau = 0.0  # the worm holds
                else:
                    tau = (p.inertia_kg_m2 * a_ref + self._b * v_ref + p.position_kp * (ref - angle)
                           + p.position_kd * (v_ref - speed))
            elif mode == _TORQUE:
                ref, v_ref, a_ref = angle, speed, 0.0
                tau = setpoint
            elif mode == _FORCE and not easing:
                ref, v_ref, a_ref = angle, speed, 0.0
                feedforward = (break_torques[i] / p.joint1_ratio + setpoint / p.joint2_ratio) / p.worm_efficiency
                error = setpoint - tendons[i]
                proportional = p.force_kp * error
                integral = max(-self._peak - feedforward - proportional,
                               min(self._peak - feedforward - proportional, integral + p.force_ki * T * error))
                # A slipping clutch takes τ_break / (G1 η) of the motor's torque (Eq. 1).
                slipping_i = i < NUM_FINGERS and slipping[i]
                slip = break_torques[i] / (p.joint1_ratio * p.worm_efficiency) if slipping_i else 0.0
                # The force loop's own speed limit acts from half its governed speed: a brake only
                # above it leaves a finger closing freely switching each period between the full
                # command and the brake, and a noisy ω̂ dipping under the limit lets the full
                # command through more often, whose jolts break a light clutch away before
                # contact (the egg's 0.25 N·m with two counts of encoder noise).
                tau = self._govern(feedforward + proportional + integral, speed, p.force_max_speed_rad_per_s,
                                   from_fraction=0.5, allowance_Nm=slip)
            else:
                if mode == _VELOCITY:
                    target = setpoint
                else:  # FORCE, easing a tight tendon: turn back
                    target = max(-p.force_backoff_max_speed_rad_per_s,
                                 -p.force_backoff_rad_per_s_per_Nm * (tendons[i] - setpoint))
                target = max(-p.max_speed_rad_per_s, min(p.max_speed_rad_per_s, target))
                step = max(-p.max_acceleration_rad_per_s2 * T, min(p.max_acceleration_rad_per_s2 * T, target - v_ref))
                a_ref, v_ref = step / T, v_ref + step
                ref = angle
                error = v_ref - speed
                feedforward = p.inertia_kg_m2 * a_ref + self._b * v_ref
                proportional = p.velocity_kv * error
                # The integral stops where the command saturates (anti-windup).
                integral = max(-self._peak, min(self._peak, integral + p.velocity_ki * T * error))
                integral = max(-self._peak - feedforward - proportional,
                               min(self._peak - feedforward - proportional, integral))
                tau = feedforward + proportional + integral
            if mode != _POSITION:
                resting_now[i] = resting_now[n + i] = 0.0
            torque[i] = max(-self._peak, min(self._peak, self._govern(tau, speed, p.max_speed_rad_per_s)))
            # Overload: the motor's own loop (not an outright torque or a force stall) at
            # the peak (the velocity loop's anti-windup stops it there, the PD is clamped).
            saturated = abs(torque[i]) >= self._saturated_Nm and (mode == _POSITION or mode == _VELOCITY)
            saturated_times[i] = saturated_times[i] + T if saturated else 0.0
            velocity[i], reference[i] = speed, ref
            memo[6 * i:6 * i + 6] = (float(commanded), v_ref, a_ref, integral, angle, easing)
        discrete_state.set_value(self._torque, torque)
        discrete_state.set_value(self._velocity, velocity)
        if resting_now != resting_before:
            discrete_state.set_value(self._resting, resting_now)
        discrete_state.set_value(self._reference, reference)
        discrete_state.set_value(self._memo, memo)
        # The update starts from the current state: only what changed is written.
        latch_now = [float(latch.own_cause), float(latch.cause), latch.trip_time_s, latch.reset_input]
        memo_now = latch_now + saturated_times + holds
        if memo_now != panic_memo:
            discrete_state.set_value(self._panic_memo, memo_now)
            if latch_now[:3] != panic_memo[:3]:
                discrete_state.set_value(self._panic_out, latch_now[0:1])
                discrete_state.set_value(self._panic_cause, latch_now[1:2])
                discrete_state.set_value(self._panic_time, latch_now[2:3])

    def _sense_clutches(self, context, discrete_state, angles, velocity, memo, break_torques):
        """The slip inference and the reset's τ_break prediction (module docstring), from
        this period's samples; updates ``break_torques`` (the predictions the force loop
        uses from this update on) and writes what changed. Returns, per finger, whether its
        clutch is inferred slipping."""
        p, T = self._p, self._period
        joints = self._joints_in.Eval(context).tolist()
        delivered = self._delivered_in.Eval(context).tolist()
        inferred = context.get_discrete_state(self._clutch_inferred).value().tolist()
        reset_memo = context.get_discrete_state(self._reset_memo).value().tolist()
        before = list(break_torques), list(inferred), list(reset_memo)
        q1_open, q2_open, tolerance = p.joint1_open_rad, p.joint2_open_rad, p.open_stop_tolerance_rad
        for i in range(NUM_FINGERS):
            q1, q2 = joints[_POT_Q1[i]], joints[_POT_Q1[i] + 1]
            dwell, mean, q1_last, q2_last, stay_start = reset_memo[5 * i:5 * i + 5]
            first = memo[6 * i] < 0.0
            turned = 0.0 if first else angles[i] - memo[6 * i + 4]  # this period's encoder change
            if not first:
                inferred[i] = float(infer_clutch_state(
                    int(inferred[i]), turned, q1 - q1_last, q2 - q2_last,
                    clutch_memory_rad(angles[i], q1, q1_open, p.joint1_ratio), joint1_ratio=p.joint1_ratio,
                    joint2_ratio=p.joint2_ratio, threshold1_rad=self._slip_thresholds[0],
                    threshold2_rad=self._slip_thresholds[1], turning_rad=self._turning))
            opening = -delivered[i]
            on_stops = q1 <= q1_open + tolerance and q2 <= q2_open + tolerance and opening > 0.0 and not first
            # Stalled: the encoder has stayed within the stall window of where the stay began
            # (the stall speed over the dwell). A one-period test (at most a count per
            # period) would rarely pass with a count or two of reading noise.
            if on_stops and dwell > 0.0 and abs(angles[i] - stay_start) <= self._stall_window:
                dwell += T
                mean += (opening - mean) * (T / dwell)  # a running mean: exact for a constant torque
                if dwell >= p.reset_dwell_s - 1e-12:
                    break_torques[i] = p.breakaway_calibration_k * mean
            elif on_stops:  # a stay begins (or begins again: the motor moved on)
                dwell, mean, stay_start = T, opening, angles[i]
            else:
                dwell = mean = stay_start = 0.0
            reset_memo[5 * i:5 * i + 5] = (dwell, mean, q1, q2, stay_start)
        if break_torques != before[0]:
            discrete_state.set_value(self._break_predicted, break_torques)
        if inferred != before[1]:
            discrete_state.set_value(self._clutch_inferred, inferred)
        if reset_memo != before[2]:
            discrete_state.set_value(self._reset_memo, reset_memo)
        return [state == SLIPPING for state in inferred]

    def _govern(self, tau, speed, limit, *, from_fraction=1.0, allowance_Nm=0.0):
        """Near ``limit`` the command may not push faster: above ``from_fraction`` of the
        governed speed (a margin below the limit) it may not exceed a velocity loop's torque
        for the governed speed, b·v + Kv·(v − ω̂), which brakes in proportion to any excess,
        plus ``allowance_Nm`` (motor N·m: what a slipping clutch takes as a finger wraps on)."""
        p = self._p
        governed = (1.0 - p.governor_margin) * limit
        excess = abs(speed) - governed
        if abs(speed) > from_fraction * governed:
            cap = self._b * governed - p.velocity_kv * excess + allowance_Nm
            tau = min(tau, cap) if speed > 0.0 else max(tau, -cap)
        return tau
