"""One finger's motor, worms and rotary breakaway clutch, as a pure function of one step.

Ulrich 1988, ch. 4 ("A Two-Jointed Compliantly Coupled Finger", "Function", Eq. 1, Fig. 13)
and App. B (Fig. 26). :func:`step_clutch_drive` advances a :class:`ClutchState` by one
update period from the joint state the plant reached and the motor torque command, and
returns the worm torques of the last plant step; the Drake system
(:class:`~hand_drake.hand.breakaway_clutch.BreakawayFingerDrive`) only moves those values in
and out of its Context. Plain Python floats throughout (this runs every
plant step for each finger, and numpy scalars would cost several times as much).

Frames and signs: joint angles q1, q2 (rad) and their rates are the finger's joint
coordinates, positive closing; joint torques are about the joint axes, positive closing.
The wheel angles w1, w2 are in joint coordinates too (the angle the plant's PD lock holds
each joint to). The motor angle θ (motor rad) is 0 with the finger open and no clutch
memory, positive closing.

Drive model
===========
The joint-2 wheel is rigid to the motor, w2 = q2_open + θ/G2. The joint-1 wheel follows it,
w1 = q1_open + θ/G1 − s, while the clutch grips; s (joint-1 rad) is the slip since the last
reset, the clutch's *memory* (ch. 4: it "causes the joints to always return to the same
relative position when fully open"). The joint torques are what the plant's PD lock applied
over the last plant step (:func:`~hand_drake.hand.worm_drive.worm_torque`); τ2 is the
tendon-tension reading. The motor integrates Eq. (2) of :mod:`hand_drake.hand.worm_drive`
with the rigidly driven links in its inertia (:class:`FingerInertia`) and the rest of each
worm torque as its load, measured over the last step, with joint 2's contact stiffness
implicit (:func:`~hand_drake.hand.worm_drive.contact_load`) and the stops implicit
(:func:`~hand_drake.hand.worm_drive.stop_load`); a stall within a step is located by the
rotor's energy (:func:`~hand_drake.hand.worm_drive.stall_advance`).

Clutch states (``ClutchState.mode``)
------------------------------------
``ENGAGED`` (0)
    w1 turns with the motor; s is constant. Before breakaway τ1/G1 + τ2/G2 = τ_motor (η = 1).
    → ``SLIPPING`` when τ1 exceeds τ_break while the motor is turning the wheel closed (the
    first joint meets a resisting torque above τ_break, ch. 4). A load on a wheel the motor
    is not turning never reaches the clutch: the worm holds it.
    → ``REWINDING`` when, opening with memory left (s > 0), τ1 passes −``rewind_torque_Nm``
    with joint 1 on its open stop (the pinion screws back into the worm, App. B), or
    −τ_break anywhere else.
``SLIPPING`` (1)
    Closing with τ1 held at τ_break: w1 passes on only as much of the motor's turn as that
    takes (never any while τ1 is above τ_break, never backwards), so joint 2 keeps closing
    until it too makes contact. The motor feels the clutch friction τ_break/(G1 η), and
    after breakaway Eq. 1 holds: τ2 = G2 (η τ_motor − τ_break/G1).
    → ``ENGAGED`` (re-coupling) when τ1 has fallen below ``recouple_fraction`` · τ_break
    and holding it takes the wheel's whole advance: the slip speed has come to zero, the
    joint keeping up with the motor (the object shifted or was removed; the set screw's
    friction gives the small hysteresis, App. B), or when the motor reverses. A joint that
    the clutch cannot accelerate as fast as the motor turns slips until it has caught up.
``REWINDING`` (2)
    The mirror image while opening: w1 holds, s shrinks as the motor turns back.
    → ``ENGAGED`` when s reaches 0 (the pinion is home) or the motor closes again.

Locating the breakaway
----------------------
A plant step is too coarse to resolve the instant the clutch lets go: at full speed the
wheel turns 0.65° per step, and point contact is only detected once a pad has sunk in (up
to one step of travel), so the step that meets an object overshoots τ_break, possibly up to
the static limit. The drive therefore puts the wheel back: at once to where it holds
τ_break with the joint where the step left it, then, for up to ``breakaway_settle_updates``
steps (when the object, not the joint's own inertia, broke it away), it brings τ1 to
τ_break: first by a secant iteration on τ1(w1) (stiffness kept within [Kp/4, Kp], so no
step is more than four times the always-safe one), then, while the contact relaxes (the
pad's friction lets go over tens of ms), by the safe step, error / Kp, until τ1 has stayed
within 0.5 % of τ_break with the joint at rest for ten updates. The settling may undo only
the wheel's own last two steps, and never goes behind the last joint angle known to be
free of the object, so no load can back-drive a wheel through it.

Reset (App. B)
--------------
When the motor holds the finger on its open stops (both joints within
``open_stop_tolerance_rad`` of open, s = 0, opening torque, motor stalled) for
``reset_dwell_s``, τ_break := k · τ_reset · (1 + ε), τ_reset the mean motor torque (the
limited torque the amplifier actually delivers) over the stay (a running mean, so that a
constant torque gives exactly that torque); it keeps updating while the motor holds.
Pressing open screws the pinion back into the worm until the spring balances the torque
(App. B), so once a reset has ended a later stay can only screw it further in, τ_break :=
max(τ_break, k · τ · (1 + ε)), until the pinion unscrews again (s > 0, a breakaway): a
position servo holding the finger on its stops with a residual 10⁻⁵ N·m once set a
finger's τ_break from 0.8 to 0.001 N·m after a regrasp's reset.
App. B "predicts" τ_break from the reset current "to within 0.5 %": ε is that calibration
error, drawn once per reset (per stay on the stops that reaches the dwell) from
N(0, σ²) by :func:`reset_calibration_error`, deterministically from the drive's seed,
the finger and the reset's index; σ = 0 (the default) gives ε = 0, the exact k · τ_reset.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from hand_drake.hand.finger_inertia import FingerInertia
from hand_drake.hand.worm_drive import (
    WormMotor, contact_load, contact_stiffness, stall_advance, stop_load, worm_torque)

ENGAGED, SLIPPING, REWINDING = 0, 1, 2
CLUTCH_STATE_NAMES = ("engaged", "slipping", "rewinding")
# Slip memory (joint-1 rad) below which the pinion counts as home.
SLIP_EPS = 1e-9
# Breakaway settling: secant updates at its start, and settled updates in a row that end it.
_SECANT_UPDATES = 20
_SETTLED_RUN = 10
# Keeps the calibration draws apart from other streams drawn from the same seed.
_CALIBRATION_STREAM = 0xB2EA


class ClutchState(NamedTuple):
    """Everything one finger drive remembers between updates (immutable).

    A NamedTuple rather than a dataclass: it is built once per plant step per finger, and
    a tuple is the cheapest named record Python has. The field order is the order of the
    drive system's discrete-state groups (``breakaway_clutch``), so slices of it are the
    groups. Counts (``settle_left``, ``settled_run``) are floats because they live in the
    Context's float vectors. The worm torques are outputs of a step, not memory: see
    :func:`step_clutch_drive`.
    """

    # desired_state group: the wheel command to the plant's PD lock.
    w1: float  #: joint-1 wheel angle, rad (joint coordinates).
    w2: float  #: joint-2 wheel angle, rad.
    w1_dot: float  #: joint-1 wheel rate over the next step, rad/s.
    w2_dot: float  #: joint-2 wheel rate over the next step, rad/s.
    # motor_state group.
    theta: float  #: motor angle, motor rad (0 = open with no memory).
    omega: float  #: motor speed over the next step, motor rad/s.
    mode: int  #: ENGAGED, SLIPPING or REWINDING.
    tau_break: float  #: breakaway torque, joint-1 N·m.
    slip: float  #: clutch memory s, joint-1 rad (≥ 0).
    # The drive's memory (its "memo" group).
    q1_prev: float  #: joint-1 angle at the last update, rad.
    q1_prev2: float  #: joint-1 angle two updates back, rad.
    v1_prev: float  #: joint-1 rate at the last update, rad/s.
    v2_prev: float  #: joint-2 rate at the last update, rad/s.
    reset_dwell: float  #: time held on the open stops so far, s.
    reset_torque_mean: float  #: mean |τ_m| over that stay, N·m.
    settle_left: float  #: breakaway-settling updates left (0: not settling).
    settle_floor: float  #: joint-1 wheel angle the settling may not pass, rad.
    secant_tau1: float  #: the secant's last iterate: τ1, N·m ...
    secant_w1: float  #: ... and w1, rad.
    load_prev: float  #: the motor's resisting load at the last update, motor N·m (≥ 0).
    settled_run: float  #: settled updates in a row during the settling.
    reset_count: float = 0.0  #: resets so far (stays on the stops that reached the dwell).
    reset_error: float = 0.0  #: the calibration error ε of the current (last) reset.
    #: 1.0 while the next reset sets the spring's preload anew (before the first reset, and
    #: once the pinion has unscrewed since the last one: s > 0); 0.0 while a press can only
    #: screw the pinion further in.
    preload_free: float = 1.0
    #: The external part of the joint-2 worm torque (contact, gravity: the torque less
    #: what the links' measured acceleration took) at the last update, N·m, and the
    #: contact stiffness the joint-2 wheel last met, N·m/rad
    #: (:func:`~hand_drake.hand.worm_drive.contact_stiffness`).
    external2_prev: float = 0.0
    stiffness2: float = 0.0


# ClutchState's fields from here on are the drive's memory (a drive system's "memo" group).
MEMO_START = ClutchState._fields.index("q1_prev")


def clutch_state_at_rest(q1: float, q2: float, theta: float, slip: float, tau_break: float) -> ClutchState:
    """The drive at rest, engaged, with its wheels at joint angles (q1, q2) rad, the motor at
    ``theta`` (motor rad), memory ``slip`` (joint-1 rad) and τ_break (N·m)."""
    return ClutchState(q1, q2, 0.0, 0.0, theta, 0.0, ENGAGED, tau_break, slip,
                       q1, q1, 0.0, 0.0, 0.0, 0.0, 0.0, q1, 0.0, q1, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True)
class ClutchDriveConstants:
    """The constants of one finger drive. Units: s, N·m/rad, N·m·s/rad, N·m, rad, rad/s.

    Build with :meth:`from_params`; the Drake system validates the parameters first.
    """

    period: float  #: update period h, s (the plant step).
    g1: float  #: G1, motor rad per joint-1 rad (64).
    g2: float  #: G2, motor rad per joint-2 rad (96).
    motor: WormMotor  #: the motor and worm efficiency η.
    kp1: float  #: joint-1 PD-lock stiffness, N·m/rad.
    kd1: float  #: joint-1 PD-lock damping, N·m·s/rad.
    kp2: float  #: joint-2 PD-lock stiffness, N·m/rad.
    kd2: float  #: joint-2 PD-lock damping, N·m·s/rad.
    limit1: float  #: joint-1 static strength (the lock's effort limit), N·m.
    limit2: float  #: joint-2 static strength, N·m.
    q1_open: float  #: joint-1 open stop, rad.
    q1_closed: float  #: joint-1 closed stop, rad.
    q2_open: float  #: joint-2 open stop, rad.
    q2_closed: float  #: joint-2 closed stop, rad.
    inertia: FingerInertia  #: the finger's mass matrix.
    calibration_k: float  #: k of τ_break = k · τ_reset (joint-1 N·m per motor N·m).
    recouple_fraction: float  #: τ1 / τ_break below which a slipping clutch may re-couple.
    rewind_torque: float  #: opening τ1 (N·m) that screws the pinion home on the open stop.
    reset_dwell: float  #: time on the open stops that sets τ_break, s.
    open_stop_tolerance: float  #: how near open both joints must be for the reset, rad.
    stall_speed: float  #: motor speed below which it counts as stalled for the reset, rad/s.
    settle_updates: int  #: breakaway-settling updates at most.
    settled_speed: float  #: joint-1 speed below which the settling counts the joint at rest, rad/s.
    calibration_error_std: float = 0.0  #: σ of the reset's calibration error ε (a fraction).
    calibration_seed: tuple = ()  #: entropy of the ε draws (the scenario seed, the finger).

    @classmethod
    def from_params(cls, params, period_s: float, worm_efficiency: float, calibration_k: float,
                    calibration_error_std: float = 0.0, calibration_seed: tuple = ()):
        """From ``UPennHandParams`` for update period ``period_s`` (s), worm efficiency η,
        breakaway calibration k and the σ and seed of its per-reset error (already
        validated)."""
        p = params
        lock, f, clutch = p.lock, p.finger, p.breakaway
        return cls(
            period=period_s, g1=p.gear_train.joint1_ratio, g2=p.gear_train.joint2_ratio,
            motor=WormMotor(p.motor.rotor_inertia_kg_m2, p.motor.viscous_damping_Nm_s_per_rad,
                            p.motor.peak_torque_Nm, worm_efficiency, period_s),
            kp1=lock.joint1_stiffness_Nm_per_rad, kd1=lock.joint1_damping_Nm_s_per_rad,
            kp2=lock.joint2_stiffness_Nm_per_rad, kd2=lock.joint2_damping_Nm_s_per_rad,
            limit1=p.joint1_static_limit_Nm, limit2=p.joint2_static_limit_Nm,
            q1_open=f.joint1_open_rad, q1_closed=f.joint1_closed_rad,
            q2_open=f.joint2_open_rad, q2_closed=f.joint2_closed_rad,
            inertia=FingerInertia(f), calibration_k=calibration_k,
            recouple_fraction=clutch.recouple_fraction, rewind_torque=clutch.rewind_torque_Nm,
            reset_dwell=clutch.reset_dwell_s, open_stop_tolerance=clutch.open_stop_tolerance_rad,
            stall_speed=clutch.stall_speed_rad_per_s, settle_updates=clutch.breakaway_settle_updates,
            settled_speed=clutch.settled_speed_rad_per_s,
            calibration_error_std=float(calibration_error_std), calibration_seed=tuple(calibration_seed))


def reset_calibration_error(std: float, seed: tuple, reset_index: int) -> float:
    """ε of reset number ``reset_index`` (1, 2, ...): a draw from N(0, ``std``²) that
    depends only on (``seed``, ``reset_index``), so the same seed gives the same errors in
    any process; exactly 0.0 when ``std`` is 0 (App. B's "to within 0.5 %": σ = 0.005)."""
    if std == 0.0:
        return 0.0
    return float(std * np.random.default_rng([*seed, _CALIBRATION_STREAM, int(reset_index)]).standard_normal())


def reset_break_torque(calibration_k: float, reset_torque_mean: float, error: float) -> float:
    """τ_break a reset sets from the mean reset torque (motor N·m) with calibration error
    ε: k · τ_reset · (1 + ε); k · τ_reset exactly when ε = 0."""
    tau = calibration_k * reset_torque_mean
    return tau * (1.0 + error) if error != 0.0 else tau


def step_clutch_drive(c: ClutchDriveConstants, s: ClutchState, q1: float, q2: float, v1: float, v2: float,
                      torque_command: float) -> tuple[ClutchState, float, float]:
    """The drive's state after one update (module docstring).

    Args:
        c: the drive's constants.
        s: its state after the previous update (the wheel command the plant step just used).
        q1, q2: joint angles at the end of that plant step, rad.
        v1, v2: joint rates then, rad/s.
        torque_command: motor torque command, N·m (clipped to the motor's peak; NaN → 0).

    Returns:
        ``(state, tau1, tau2)``: the new state (the wheel command for the next plant step,
        the motor, the clutch mode, τ_break, the memory s and the drive's bookkeeping) and
        the joint-1 and joint-2 worm torques (N·m, positive closing) the PD lock applied
        over the last plant step; τ2 is the tendon-tension torque about joint 2 (App. C).
    """
    w1, w2, wd1, wd2 = s.w1, s.w2, s.w1_dot, s.w2_dot
    theta, omega = s.theta, s.omega
    mode = s.mode
    tau_break = s.tau_break
    q1_before, q1_before2, v1_before, v2_before = s.q1_prev, s.q1_prev2, s.v1_prev, s.v2_prev
    dwell, torque_mean = s.reset_dwell, s.reset_torque_mean
    reset_count, reset_error, preload_free = s.reset_count, s.reset_error, s.preload_free
    settle, floor1, tau1_iter, w1_iter = s.settle_left, s.settle_floor, s.secant_tau1, s.secant_w1
    load_before, settled_run = s.load_prev, s.settled_run
    h, g1, g2 = c.period, c.g1, c.g2
    inertia = c.inertia.matrix(q2)

    # Worm torques over the plant step that just ended.
    tau1 = worm_torque(c.kp1, c.kd1, c.limit1, w1, wd1, q1, v1)
    tau2 = worm_torque(c.kp2, c.kd2, c.limit2, w2, wd2, q2, v2)
    slip = theta / g1 - (w1 - c.q1_open)
    # Opening, the clutch screws home against a small drag once joint 1 is on its open
    # stop (App. B), and otherwise only past τ_break.
    rewind = c.rewind_torque if q1 <= c.q1_open + c.open_stop_tolerance else tau_break

    # Breakaway (or rewind) within the last step, located as the module docstring says;
    # the settling is for an object (the external torque), not for a joint that the
    # clutch could not accelerate as fast as the motor turned.
    a1, a2 = (v1 - v1_before) / h, (v2 - v2_before) / h
    # Each worm torque's external part (contact, gravity): less what the links' measured
    # acceleration took.
    m11, m12, m22 = inertia
    external1, external2 = tau1 - (m11 * a1 + m12 * a2), tau2 - (m12 * a1 + m22 * a2)
    if mode == ENGAGED and ((tau1 > tau_break and wd1 > 0.0)
                            or (tau1 < -rewind and wd1 < 0.0 and slip > SLIP_EPS)):
        sign = 1.0 if tau1 > 0.0 else -1.0
        mode = SLIPPING if sign > 0.0 else REWINDING
        settle = float(c.settle_updates) if sign * external1 > 0.5 * (tau_break if sign > 0.0 else rewind) else 0.0
        settled_run = 0.0
        # Undo at most the wheel's own last two steps, never behind the last joint angle
        # known to be free of the object.
        own = w1 - 2.0 * h * wd1
        floor1 = max(q1_before2, own) if sign > 0.0 else min(q1_before2, own)
        hold = q1 + (tau_break if sign > 0.0 else -rewind) / c.kp1
        w1 = max(floor1, min(w1, hold)) if sign > 0.0 else min(floor1, max(w1, hold))
        tau1_iter, w1_iter = tau1, w1

    # A stall within the last step (worm_drive.stall_advance): the motor, and the
    # wheels it turns, back to where it stopped.
    torque = c.motor.limited_torque(torque_command)
    load = _resisting_load(c, mode, omega, external1, external2, tau_break, rewind)
    if omega != 0.0:
        sign = 1.0 if omega > 0.0 else -1.0
        advance = h * abs(omega)
        stopped = stall_advance(advance, abs(omega), c.motor.rotor_inertia, sign * torque, load_before, load)
        if stopped < advance:
            back = sign * (advance - stopped)
            theta -= back
            w2 -= back / g2
            if mode == ENGAGED:
                w1 -= back / g1
            omega = 0.0

    # Motor speed over the next step.
    stiffness2 = contact_stiffness(s.stiffness2, external2, s.external2_prev, h * s.w2_dot, c.kp2)
    omega_new = _motor_speed(c, mode, omega, torque, q1, q2, v1, v2, w1, w2, external1, external2,
                             stiffness2, tau_break, rewind, slip, inertia)
    d_theta = h * omega_new
    theta += d_theta
    w2 += d_theta / g2
    wd2 = omega_new / g2

    # The joint-1 wheel.
    motor_advance = d_theta / g1
    w1_before = w1
    if (mode == SLIPPING and motor_advance < 0.0) or (mode == REWINDING and motor_advance > 0.0):
        mode = ENGAGED  # the motor reverses: the clutch grips and the finger follows
    if mode == ENGAGED:
        w1 += motor_advance
        settle = 0.0
    else:
        sign = 1.0 if mode == SLIPPING else -1.0
        limit = tau_break if mode == SLIPPING else rewind
        error = sign * limit - tau1
        if settle > 0.0:
            # A secant for the first steps (the gross overshoot), then the safe step
            # while the contact relaxes; done after ten settled updates in a row.
            step = error / c.kp1
            if settle > c.settle_updates - _SECANT_UPDATES and abs(w1 - w1_iter) > 1e-9:
                secant = (tau1 - tau1_iter) / (w1 - w1_iter)
                if 0.25 * c.kp1 <= secant <= c.kp1:
                    step = error / secant
                elif 0.0 < secant < 0.25 * c.kp1:
                    step = 4.0 * error / c.kp1
            tau1_iter, w1_iter = tau1, w1
            settled_run = settled_run + 1.0 if (abs(error) < 0.005 * limit
                                                and abs(v1) < c.settled_speed) else 0.0
            settle = 0.0 if settled_run >= _SETTLED_RUN else settle - 1.0
            low, high = ((floor1, w1 + max(0.0, motor_advance)) if sign > 0.0
                         else (w1 + min(0.0, motor_advance), floor1))
            w1 = min(high, max(low, w1 + step))
        else:
            # Hold ±limit: follow the joint while it speeds up the way the motor turns (a
            # slipping clutch still passes its torque, which accelerates a free joint),
            # plus the torque error over the lock stiffness (the stiffest the joint can
            # be, so this never overshoots); only the way the motor turns, at most as far.
            step = error / c.kp1 + (h * v1 if sign * v1 > 0.0 and sign * a1 >= 0.0 else 0.0)
            passed = min(motor_advance, max(0.0, step)) if sign > 0.0 else max(motor_advance, min(0.0, step))
            w1 += passed
            if sign * motor_advance > 0.0 and passed == motor_advance and sign * tau1 < c.recouple_fraction * limit:
                mode = ENGAGED  # re-coupling: the joint keeps up with the motor (no slip)
    slip = theta / g1 - (w1 - c.q1_open)
    if slip < SLIP_EPS:  # the pinion is home: the wheel turns with the motor
        w1 = c.q1_open + theta / g1
        slip = 0.0
        if mode == REWINDING:
            mode = ENGAGED
    wd1 = (w1 - w1_before) / h

    # Reset on the open stops (App. B).
    if slip > 0.0:
        preload_free = 1.0  # the pinion has unscrewed: screwing home, it sets the preload anew
    if (q1 <= c.q1_open + c.open_stop_tolerance and q2 <= c.q2_open + c.open_stop_tolerance and slip == 0.0
            and torque < 0.0 and abs(omega_new) <= c.stall_speed):
        was_reset = dwell >= c.reset_dwell - 1e-12
        dwell += h
        torque_mean += (-torque - torque_mean) * (h / dwell)  # a running mean: exact for a constant torque
        if dwell >= c.reset_dwell - 1e-12:
            if not was_reset:  # this stay has just become a reset: its calibration error
                reset_count += 1.0
                reset_error = reset_calibration_error(c.calibration_error_std, c.calibration_seed, int(reset_count))
            pressed = reset_break_torque(c.calibration_k, torque_mean, reset_error)
            tau_break = pressed if preload_free else max(tau_break, pressed)
    else:
        if dwell >= c.reset_dwell - 1e-12:
            preload_free = 0.0  # a reset has ended: a lighter press cannot unscrew the pinion
        dwell = torque_mean = 0.0

    return (ClutchState(w1, w2, wd1, wd2, theta, omega_new, mode, tau_break, slip, q1, q1_before, v1, v2,
                        dwell, torque_mean, settle, floor1, tau1_iter, w1_iter, load, settled_run,
                        reset_count, reset_error, preload_free, external2, stiffness2),
            tau1, tau2)


def _resisting_load(c, mode, omega, external1, external2, tau_break, rewind) -> float:
    """The load (motor N·m, ≥ 0) opposing the motor's motion over the last step: the
    external part of each worm torque (``external1``, ``external2``, N·m) through its
    worm, or the clutch's friction."""
    if omega == 0.0:
        return 0.0
    sign = 1.0 if omega > 0.0 else -1.0
    eta = c.motor.efficiency
    load = max(0.0, sign * external2) / (c.g2 * eta)
    if mode == ENGAGED:
        load += max(0.0, sign * external1) / (c.g1 * eta)
    elif (mode == SLIPPING and sign > 0.0) or (mode == REWINDING and sign < 0.0):
        load += (tau_break if mode == SLIPPING else rewind) / (c.g1 * eta)
    return load


def _motor_speed(c, mode, omega, torque, q1, q2, v1, v2, w1, w2, external1, external2, stiffness2,
                 tau_break, rewind, slip, inertia) -> float:
    """ω' from worm_drive Eq. (2): the links driven rigidly are in the inertia, the rest
    of each worm torque (``external1``, ``external2``, N·m: contact, gravity) is the load;
    for joint 2, the rise the next step's wheel advance makes in it against the contact
    stiffness it meets (``stiffness2``, N·m/rad) is implicit (a squeeze's force loop runs
    through it; joint 1 meets a contact only up to τ_break, and an estimated stiffness
    there set the clutch gripping and slipping by turns as a squeeze eased); a joint on
    its stop, or that the stop will brake within the step, is implicit (Eq. 3,
    :func:`~hand_drake.hand.worm_drive.stop_load`). ``inertia`` is the finger's (M11, M12,
    M22) now."""
    h, g1, g2, eta = c.period, c.g1, c.g2, c.motor.efficiency
    m11, m12, m22 = inertia
    direction = omega if omega != 0.0 else torque
    explicit, stops = [], []
    link_inertia = 0.0
    wheel_speed = abs(omega)  # motor rad/s; each joint's wheel turns at it over its ratio
    stop2 = stop_load(q2, v2, w2, direction, wheel_speed / g2, h, c.q2_open, c.q2_closed, c.kp2, c.kd2)
    if stop2 is not None:
        stops.append((stop2, c.kp2 * h + c.kd2, g2))
    else:
        contact_load(explicit, stops, external2, stiffness2, direction, h, g2)
        link_inertia = m22 / (g2 * g2 * eta)
    # The last bit of a rewind turns the wheel with the motor (the pinion comes home
    # within the step), so joint 1 counts as driven from there.
    if mode == ENGAGED or (mode == REWINDING and slip <= h * abs(omega) / g1):
        stop1 = stop_load(q1, v1, w1, direction, wheel_speed / g1, h, c.q1_open, c.q1_closed, c.kp1, c.kd1)
        if stop1 is not None:
            stops.append((stop1, c.kp1 * h + c.kd1, g1))
        else:
            explicit.append((external1, g1))
            link_inertia += (m11 / (g1 * g1) + 2.0 * m12 / (g1 * g2)) / eta
    elif mode == SLIPPING and direction > 0.0:
        explicit.append((tau_break, g1))  # the clutch's friction
    elif mode == REWINDING and direction < 0.0:
        explicit.append((-rewind, g1))
    return c.motor.next_speed(omega, torque, explicit, stops, link_inertia)
