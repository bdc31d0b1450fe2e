"""A DC motor driving joints through non-backdrivable worm gears (ch. 4, App. B).

Shared by the finger drives (:mod:`hand_drake.hand.breakaway_clutch`) and the palm drive
(:mod:`hand_drake.hand.palm_drive`). Plain floats only: this runs once per plant step per
motor, in Python.

The worm wheels are *drive state*: the plant never moves them. Each joint is held to its
wheel by the plant's implicit PD (``JointLock``), so the torque a worm applies to its joint
over a plant step is exactly what that PD applied::

    τ = clamp(Kp (w − q) + Kd (ẇ − q̇), ±effort_limit)                         (1)

with (w, ẇ) the wheel angle and rate the drive output for the step and (q, q̇) the joint
state at its end. :func:`worm_torque` evaluates (1).

The motor (rotor inertia J, back-EMF and drag b) integrates semi-implicitly::

    J (ω' − ω) / h = τ_m − b ω' − Σ R_i / (G_i η)                              (2)

``R_i`` is the part of joint i's worm torque that *resists* the motor's motion: a
non-backdrivable worm lets a load slow the motor, never drive it, so a torque that would
aid the motion is dropped and the load can bring the motor to rest but not reverse it
(a stalled motor under load stays put). Power flows motor → joint through the worm, so the
motor feels R_i / (G_i η).

Loads enter (2) as measured over the last step: free links are light and the tactile
pads compliant. A pad contact is still stiff enough (ω_n h ≈ 0.4 at a 0.875 ms step, ≈ 1
at 1.75 ms) that a load read a step late lets a squeeze overshoot and, at 1.75 ms, hunt;
so the rise the next step's wheel advance makes in a resisting contact's load, at the
stiffness the last steps measured, is implicit too (:func:`contact_stiffness`,
:func:`contact_load`; the finger drives use it for joint 2, the squeeze's joint). A joint
pressed onto its own mechanical stop is implicit in full: there the load is the stiff PD
itself, known exactly, with the joint frozen over the step::

    τ' = Kp (w + h ω'/G − q) + Kd (ω'/G − q̇)                                   (3)

which keeps the motor stable against the stops at any PD stiffness (resetting the clutch
means holding the finger on its open stops). A joint short of its stop that the plant's
limit will brake within the step (SAP lets a pushed joint close at most half its gap per
step) enters the same way, with the joint ending the step half way to the stop
(:func:`stop_load`): otherwise the wheel runs on while the limit holds
the joint back, and at a 1.75 ms step the lock's torque jumps past τ_break about a degree
short of the stop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hand_drake.errors import require_finite_in_range


# Joint angle (rad) within which a joint counts as on the stop the motor drives it to.
STOP_EPS = 1e-4
# Wheel advance (rad) below which a step tells nothing of a contact's stiffness.
MIN_STIFFNESS_ADVANCE = 1e-7
# Motor speed (rad/s) below which an unpowered motor counts as stopped (1e-3 rad/s of the
# motor is 1.6e-5 rad/s of joint 1).
STANDSTILL_SPEED = 1e-3


def drive_offset(period_s: float, offset_s: float | None) -> float:
    """A drive's update phase (s) for its (validated) period: half a period by default
    (after the plant's update), else ``offset_s`` if it is within [0, period]."""
    if offset_s is None:
        return 0.5 * period_s
    return require_finite_in_range("drive offset", offset_s, 0.0, period_s, unit="s")


def drive_phase_after_servo(period_s: float, servo_period_s: float) -> float:
    """The drives' update phase (s) in a station whose servo updates half its period
    (``servo_period_s``) after t = 0: half way between a servo update and the plant step
    after it, so that a drive applies the servo's new torque before that plant step.
    Simultaneous discrete updates read each other's old values, so a drive updating at the
    servo's own instant would apply the torque of the servo period before.

    With the servo updating on a plant step (the 0.875 ms plant step: the servo's 0.875 ms
    offset is one step) this is half a drive period, ``drive_offset``'s default; with a
    1.75 ms plant step it is 1.3125 ms (the servo at 0.875 ms, the plant at 1.75 ms)."""
    into_step = math.fmod(0.5 * servo_period_s, period_s)
    if into_step <= 1e-9 * period_s or period_s - into_step <= 1e-9 * period_s:
        return 0.5 * period_s
    return 0.5 * (into_step + period_s)


def worm_torque(stiffness, damping, effort_limit, w, w_dot, q, q_dot) -> float:
    """Eq. (1): the joint torque (N·m, positive closing) the plant's PD lock applied."""
    tau = stiffness * (w - q) + damping * (w_dot - q_dot)
    return effort_limit if tau > effort_limit else (-effort_limit if tau < -effort_limit else tau)


@dataclass(frozen=True)
class WormMotor:
    """Constants of Eq. (2). Units: kg·m², N·m·s/rad, N·m, s."""

    rotor_inertia: float
    damping: float
    peak_torque: float
    efficiency: float
    period: float

    def limited_torque(self, command: float) -> float:
        """The motor torque the amplifier can deliver (N·m): ``command`` clipped to the
        peak; NaN → 0."""
        if not math.isfinite(command):
            return 0.0
        return max(-self.peak_torque, min(self.peak_torque, command))

    def next_speed(self, omega, torque, explicit, stops, link_inertia=0.0) -> float:
        """ω' (rad/s) from Eq. (2).

        Args:
            omega: motor speed now (rad/s).
            torque: limited motor torque τ_m (N·m).
            explicit: ((τ_i, G_i), ...) measured joint torques with their ratios; only the
                part opposing the motion loads the motor. A slipping clutch's friction is
                passed here as ±τ_break.
            stops: ((A_i, B_i, G_i), ...) for joints pressed onto their stop in the
                direction of motion, Eq. (3): τ' = A_i + B_i ω'/G_i with
                A_i = Kp (w − q) − Kd q̇ and B_i = Kp h + Kd.
            link_inertia: the links the motor drives rigidly, reflected to the motor shaft
                (kg·m², already divided by η): they accelerate with the motor within the
                step, so their inertia is implicit and only the rest of each measured
                joint torque goes in ``explicit``.
        """
        direction = _sign(omega) or _sign(torque)
        if direction == 0:
            return 0.0
        inertia = self.rotor_inertia + link_inertia
        new = self._solve(omega, torque, explicit, stops, direction, inertia)
        if abs(new) < STANDSTILL_SPEED and abs(torque) < 1e-12:
            return 0.0  # a coasting motor's speed decays geometrically: call it stopped
        if new * direction >= 0.0:
            return new
        # The loads would reverse the motor: they can only stop it, unless the motor
        # itself is driving the other way.
        if torque * direction < 0.0:
            reverse = self._solve(omega, torque, explicit, stops, -direction, inertia)
            if reverse * direction <= 0.0:
                return reverse
        return 0.0

    def _solve(self, omega, torque, explicit, stops, direction, inertia):
        h, eta = self.period, self.efficiency
        rhs = inertia * omega / h + torque
        lhs = inertia / h + self.damping
        for tau, ratio in explicit:
            resisting = direction * tau
            if resisting > 0.0:
                rhs -= direction * resisting / (ratio * eta)
        for a, b, ratio in stops:
            lhs += b / (ratio * ratio * eta)
            rhs -= a / (ratio * eta)
        return rhs / lhs


def stop_load(q, v, w, direction, wheel_speed, h, q_low, q_high, kp, kd):
    """Eq. (3)'s A = τ' − B ω'/G (N·m, B = Kp h + Kd) for a joint (angle ``q`` rad, rate
    ``v`` rad/s, wheel ``w`` rad, lock ``kp``, ``kd``) that its stop at ``q_low`` or
    ``q_high`` (rad) holds back over the next step, or None if it is free to follow its
    wheel.

    On the stop the motor drives it towards (within ``STOP_EPS``) the joint stays put:
    A = Kp (w − q) − Kd q̇. Short of the stop, SAP's limit constraint (stiffness 10¹² and a
    dissipation time scale of one step h) lets a pushed joint close at most half its gap
    g per step: once the wheel would outrun that (h ω/G > g/2) the joint ends the step at
    q + g/2 moving at g/(2h), so A = Kp (w − q − g/2) − Kd g/(2h). ``wheel_speed`` is
    |ω|/G (rad/s), ``direction`` the sign of the motor's motion."""
    if direction > 0.0:
        gap = q_high - q
    elif direction < 0.0:
        gap = q - q_low
    else:
        return None
    if gap <= STOP_EPS:
        return kp * (w - q) - kd * v
    advance = 0.5 * gap
    if h * wheel_speed <= advance:
        return None
    advance = advance if direction > 0.0 else -advance
    return kp * (w - q - advance) - kd * advance / h


def contact_stiffness(before, external, external_before, wheel_advance, lock_stiffness) -> float:
    """The stiffness (N·m/rad, in [0, ``lock_stiffness``]) a joint's external torque met
    at its wheel over the last step: its change from ``external_before`` to ``external``
    (N·m) over the wheel's advance then (``wheel_advance``, rad), either way (a contact
    unloads as stiffly as it loads); 0 when it did not rise with the advance (a free link,
    a contact let go or sliding). The estimate ``before`` is kept over a step too short
    to measure one (below ``MIN_STIFFNESS_ADVANCE``). A contact is the lock in series
    with the object, never stiffer than the lock."""
    if abs(wheel_advance) < MIN_STIFFNESS_ADVANCE:
        return before
    secant = (external - external_before) / wheel_advance
    return min(lock_stiffness, secant) if secant > 0.0 else 0.0


def contact_load(explicit, stops, external, stiffness, direction, h, ratio):
    """Adds a joint's external torque (N·m) to a motor's loads for :meth:`WormMotor.next_speed`:
    measured over the last step (``explicit``), and, while it resists the motion
    (``direction``), the rise the next step's wheel advance h ω'/G makes in it against a
    contact of ``stiffness`` (N·m/rad), implicit as Eq. 3 with A = 0 (``stops``): at a
    1.75 ms step a pad's contact is stiff enough (ω_n h ≈ 1) for a load measured a step
    late to drive the motor–contact loop into a limit cycle."""
    explicit.append((external, ratio))
    if stiffness > 0.0 and direction * external > 0.0:
        stops.append((0.0, stiffness * h, ratio))


def stall_advance(advance, speed, rotor_inertia, torque, load_before, load_now) -> float:
    """Where, within its last step, a motor that hit a stiff load really stopped (rad).

    Contact is detected only once made, and a load that stiffens within one step reaches
    the motor a step late, so the step's whole ``advance`` (rad, motor, > 0 in the direction
    of motion) is taken although the motor should have stopped on the way. Taking the
    resisting load (motor N·m) to have risen linearly over the advance, from
    ``load_before`` to ``load_now``, the rotor (``rotor_inertia``, entering at ``speed``)
    stops where the work against it has used up its kinetic energy:

        ½ J ω² + (τ_m − L0) x − (L1 − L0) x² / (2 δ) = 0.

    Returns that x (≤ ``advance``); the advance itself when the motor could keep going.
    The driven links stop on their own in the plant; only the rotor's energy is the
    drive's. This makes a stalling impact leave the physical preload of the rotor's
    energy in the contact, not a plant step's worth of travel.
    """
    rise = load_now - load_before
    if advance <= 0.0 or load_now <= torque or rise <= 0.0:
        return advance
    stiffness = rise / advance
    surplus = torque - load_before
    energy = 0.5 * rotor_inertia * speed * speed
    stop = (surplus + math.sqrt(surplus * surplus + 2.0 * stiffness * energy)) / stiffness
    return min(advance, max(0.0, stop))


def _sign(x) -> int:
    return 1 if x > 0.0 else (-1 if x < 0.0 else 0)
