"""The breakaway clutch's state inferred from the hand's own sensors (App. C, ch. 4).

No sensor of the UPenn Hand reads the clutch. What the PC/AT does read, every 1.75 ms, is
the motor encoder (θ̂, 4000 counts/rev) and the joint-1 potentiometer (q̂1). While the
clutch grips, the joint-1 wheel turns with the motor, so joint 1 turns θ/G1 for every θ of
the motor (G1 = 64); when it slips (breakaway, ch. 4) the motor turns on and joint 1
stays; when it rewinds (opening with clutch memory, App. B) the motor turns back and
joint 1 stays on its open stop. So over one servo period the *lag*

    lag = Δθ̂/G1 − Δq̂1   (joint-1 rad)

is ≈ 0 while engaged, ≈ Δθ̂/G1 > 0 while slipping, ≈ Δθ̂/G1 < 0 while rewinding.

Threshold (:func:`slip_threshold_rad`). With the clutch gripping, the lag reads non-zero
only through the sensors' resolution and the lock's deflection: the encoder counts
floor(θ / count), so each reading is off by [0, 1) count and a difference of two by less
than one count, 1/G1 of a count of joint 1 (2.45e-5 rad); a potentiometer that rounds to
a resolution r is off by ±r/2 per reading, < r per difference; its noise of σ gives
differences of σ√2, 4σ√2 covering 99.99 %. The threshold is 1.5× their sum (a reading
that exceeds it is more than the sensors can explain), and the motor counts as turning
only when it moved at least two counts in the period (one count is what a resting motor's
reading can change by). The lock's deflection, τ1/Kp1 (Kp1 = 4000 N·m/rad), changes by
at most 0.13 N·m / 4000 = 3e-5 rad while the servo accelerates a free finger: a few
percent of the motor's Δθ/G1 then, so a slip also needs the lag to be at least half of
the motor's turn (joint 1 followed less than half of it). A breakaway within a period
shows in that period's lag when it happened in its first half, else in the next period's:
the inference trails the clutch by at most one servo period. While the motor is still
(stalled on the object, the tendon at its setpoint), nothing tells: the last state holds.
"""

from __future__ import annotations

import math

from hand_drake.hand.clutch_state_machine import ENGAGED, REWINDING, SLIPPING

# A slip needs joint 1 to have followed less than this fraction of the motor's turn.
FOLLOW_FRACTION = 0.5
# The motor counts as turning only when it moved at least this many counts in a period.
TURNING_COUNTS = 2


def slip_threshold_rad(joint1_ratio: float, encoder_counts_per_rev: int, potentiometer_resolution_rad: float = 0.0,
                       potentiometer_noise_std_rad: float = 0.0) -> float:
    """The lag (joint-1 rad per servo period) beyond what the sensors explain (module
    docstring): 1.5 · (one encoder count / G1 + r + 4√2 σ)."""
    count = 2.0 * math.pi / encoder_counts_per_rev
    return 1.5 * (count / joint1_ratio + potentiometer_resolution_rad + 4.0 * math.sqrt(2.0) * potentiometer_noise_std_rad)


def infer_clutch_state(previous: int, d_motor_rad: float, d_joint1_rad: float, *, joint1_ratio: float,
                       threshold_rad: float, turning_rad: float) -> int:
    """The clutch state (ENGAGED / SLIPPING / REWINDING = 0 / 1 / 2) after a servo period in
    which the encoder angle changed by ``d_motor_rad`` (motor rad) and the joint-1
    potentiometer by ``d_joint1_rad`` (rad); ``previous`` is the state inferred before.
    ``threshold_rad``: :func:`slip_threshold_rad`; ``turning_rad``: the motor turn (motor
    rad) below which the motor counts as still (``TURNING_COUNTS`` counts). Pure."""
    if abs(d_motor_rad) < turning_rad - 1e-12:
        return previous  # the motor is still: nothing tells
    wheel = d_motor_rad / joint1_ratio
    lag = wheel - d_joint1_rad
    limit = max(threshold_rad, FOLLOW_FRACTION * abs(wheel))
    if d_motor_rad > 0.0:
        return SLIPPING if lag > limit else ENGAGED
    return REWINDING if -lag > limit else ENGAGED
