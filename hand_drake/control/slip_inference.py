"""The breakaway clutch's state inferred from the hand's own sensors (App. C, ch. 4).

No sensor of the UPenn Hand reads the clutch. What the PC/AT does read, every 1.75 ms, is
the motor encoder (θ̂, 4000 counts/rev) and the joint-1 potentiometer (q̂1). While the
clutch grips, the joint-1 wheel turns with the motor, so joint 1 turns θ/G1 for every θ of
the motor (G1 = 64); when it slips (breakaway, ch. 4) the motor turns on and joint 1
stays; when it rewinds (opening with clutch memory, App. B) the motor turns back and
joint 1 stays on its open stop. So over one servo period the *lag*

    lag = Δθ̂/G1 − Δq̂1   (joint-1 rad)

is ≈ 0 while engaged, ≈ Δθ̂/G1 > 0 while slipping, ≈ Δθ̂/G1 < 0 while rewinding. Joint 2
is geared rigidly to the motor (G2 = 96), so in all three it follows: Δq̂2 ≈ Δθ̂/G2. A motor
that turns while *neither* joint follows is winding up or letting go of the joints' lock
(the transmission's stiffness: pressing on the stops, or coming off them), not slipping,
and the last state holds.

Threshold (:func:`slip_threshold_rad`). With the clutch gripping, the lag reads non-zero
only through the sensors' resolution and the lock's deflection: the encoder counts
floor(θ / count), so each reading is off by [0, 1) count and a difference of two by less
than one count, 1/G1 of a count of joint 1 (2.45e-5 rad); a potentiometer that rounds to
a resolution r is off by ±r/2 per reading, < r per difference; its noise of σ gives
differences of σ√2, 4σ√2 covering 99.99 %. The threshold (joint 2 likewise with G2) is
1.5× their sum (a reading
that exceeds it is more than the sensors can explain), and the motor counts as turning
only when it moved at least two counts in the period (one count is what a resting motor's
reading can change by). The lock's deflection, τ1/Kp1 (Kp1 = 4000 N·m/rad), changes by
at most 0.13 N·m / 4000 = 3e-5 rad while the servo accelerates a free finger: a few
percent of the motor's Δθ/G1 then, so a slip also needs the lag to be at least half of
the motor's turn (joint 1 followed less than half of it). A breakaway within a period
shows in that period's lag when it happened in its first half, else in the next period's:
the inference trails the clutch by at most one servo period. While the motor is still
(stalled on the object, the tendon at its setpoint), nothing tells: the last state holds.
A rewind needs clutch memory: the memory the sensors show, θ̂/G1 − (q̂1 − q1_open), ends it
as it reaches zero (within the threshold). As in the clutch itself (:mod:`hand_drake.hand.clutch_state_machine`), a motor that
reverses re-grips a slipping or rewinding clutch.
"""

from __future__ import annotations

import math

from hand_drake.hand.clutch_state_machine import ENGAGED, REWINDING, SLIPPING

# A slip needs joint 1 to have followed less than this fraction of the motor's turn.
FOLLOW_FRACTION = 0.5
# The motor counts as turning only when it moved at least this many counts in a period.
TURNING_COUNTS = 2


def slip_threshold_rad(joint_ratio: float, encoder_counts_per_rev: int, potentiometer_resolution_rad: float = 0.0,
                       potentiometer_noise_std_rad: float = 0.0) -> float:
    """The lag of a joint geared to the motor at ``joint_ratio`` (joint rad per servo
    period) beyond what the sensors explain (module docstring): 1.5 · (one encoder count /
    G + r + 4√2 σ)."""
    count = 2.0 * math.pi / encoder_counts_per_rev
    return 1.5 * (count / joint_ratio + potentiometer_resolution_rad + 4.0 * math.sqrt(2.0) * potentiometer_noise_std_rad)


def _follows(d_motor_rad, d_joint_rad, ratio, threshold_rad) -> bool:
    """The joint turned with the motor (to within the threshold or half its share)."""
    share = d_motor_rad / ratio
    return abs(share - d_joint_rad) <= max(threshold_rad, FOLLOW_FRACTION * abs(share))


def clutch_memory_rad(motor_rad: float, joint1_rad: float, joint1_open_rad: float, joint1_ratio: float) -> float:
    """The clutch memory s the sensors show, joint-1 rad: θ̂/G1 − (q̂1 − q1_open) (the
    motor angle is 0 with the finger open and no memory)."""
    return motor_rad / joint1_ratio - (joint1_rad - joint1_open_rad)


def infer_clutch_state(previous: int, d_motor_rad: float, d_joint1_rad: float, d_joint2_rad: float,
                       memory_rad: float, *, joint1_ratio: float, joint2_ratio: float, threshold1_rad: float,
                       threshold2_rad: float, turning_rad: float) -> int:
    """The clutch state (ENGAGED / SLIPPING / REWINDING = 0 / 1 / 2) after a servo period in
    which the encoder angle changed by ``d_motor_rad`` (motor rad) and the joint-1 and
    joint-2 potentiometers by ``d_joint1_rad``, ``d_joint2_rad`` (rad); ``memory_rad`` is
    :func:`clutch_memory_rad` at its end and ``previous`` the state inferred before.
    ``threshold1_rad``, ``threshold2_rad``: :func:`slip_threshold_rad` for G1, G2;
    ``turning_rad``: the motor turn (motor rad) below which the motor counts as still
    (``TURNING_COUNTS`` counts). Pure."""
    if memory_rad <= threshold1_rad and previous == REWINDING:
        return ENGAGED  # the pinion is home: nothing is left to rewind
    if abs(d_motor_rad) < turning_rad - 1e-12:
        return previous  # the motor is still: nothing tells
    closing = d_motor_rad > 0.0
    if previous == (REWINDING if closing else SLIPPING):
        # The motor reverses: the clutch grips (and joint 1 backs off with the motor once
        # the lock's deflection, up to τ_break / Kp1, has unwound, which a first period of
        # reversal would otherwise read as a rewind).
        return ENGAGED
    if not _follows(d_motor_rad, d_joint2_rad, joint2_ratio, threshold2_rad):
        return previous  # joint 2 did not turn either: the motor wound up or let go of a lock
    if _follows(d_motor_rad, d_joint1_rad, joint1_ratio, threshold1_rad):
        return ENGAGED
    lag = d_motor_rad / joint1_ratio - d_joint1_rad
    if closing and lag > 0.0:
        return SLIPPING
    if not closing and lag < 0.0 and memory_rad > threshold1_rad:
        return REWINDING
    return previous
