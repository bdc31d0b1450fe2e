"""The "panic" line between the hand servo (PC/AT) and the PUMA controller (App. C).

"The PC/AT and the Puma controller are also connected by a "panic" line, which allows for
emergency communication between the two machines." (App. C, Fig. 27). The thesis says no
more; this module fixes the protocol both sides of the simulation follow.

Signal. A 1-vector carrying a :class:`PanicCause` code (0: no panic). Each side has

* an output ``panic_out``: the cause this side detected itself, latched, from discrete
  state (so it changes only at that side's updates). It never echoes the other side's
  cause, so the two lines form no loop and each side's log shows who tripped first;
* an input ``panic_in``: the other side's ``panic_out`` (optional; unconnected reads as 0).

Latch (:class:`PanicLatch`). At each update a side that is not tripped latches the first
of: its own cause (then ``panic_out`` = that cause), else a non-zero ``panic_in`` (then it
stops but its ``panic_out`` stays 0). The latched cause and the update time at which it
latched (``trip_time_s``) are outputs, so the station logs every trip with its cause.
Once tripped, a side ignores new commands until a reset: a rising edge (0 → 1) on its
``panic_reset`` input clears the latch, and at that same update any cause still present
(including a non-zero ``panic_in``) trips it again. A new simulation (re-initialisation)
also starts un-tripped.

Reaction. Once either side's ``panic_out`` is non-zero both stop: the arm decelerates to
rest as fast as its trajectory limits allow and holds there (the bound is stated by
:func:`hand_drake.control.arm_panic.arm_stop_time_bound_s`); the hand holds its motors.

Codes are grouped by the side that raises them: 1–9 arm, 11–19 hand, 21–29 outside both
servos (the supervisor or an operator's emergency stop). Pure Python (no pydrake), so
parameter files and the hand servo can import it freely.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import IntEnum

from hand_drake.errors import InputError


class PanicCause(IntEnum):
    """Why a side pulled the panic line; the value is the code carried on the signal."""

    NONE = 0
    ARM_TORQUE_SATURATED = 1
    ARM_TRACKING_ERROR = 2
    ARM_JOINT_LIMIT = 3
    ARM_FAULT = 4
    HAND_MOTOR_OVERLOAD = 11
    HAND_TRACKING_ERROR = 12
    HAND_FAULT = 13
    EXTERNAL = 21


_TEXT = {
    PanicCause.NONE: "no panic",
    PanicCause.ARM_TORQUE_SATURATED: "arm: a joint torque stayed at its limit too long",
    PanicCause.ARM_TRACKING_ERROR: "arm: a joint left its reference by more than the tracking bound",
    PanicCause.ARM_JOINT_LIMIT: "arm: a joint moved into the margin of its limit",
    PanicCause.ARM_FAULT: "arm: a fault was signalled to the PUMA controller",
    PanicCause.HAND_MOTOR_OVERLOAD: "hand: a finger or palm motor was overloaded",
    PanicCause.HAND_TRACKING_ERROR: "hand: a motor left its reference by more than the tracking bound",
    PanicCause.HAND_FAULT: "hand: a fault was signalled to the hand servo",
    PanicCause.EXTERNAL: "external: the supervisor or an operator stopped both servos",
}


_CODES = frozenset(cause.value for cause in PanicCause)


def panic_cause_text(code) -> str:
    """One line describing a cause code (a :class:`PanicCause` or its integer value)."""
    return _TEXT[panic_cause_from_signal(code)]


def panic_side(code) -> str:
    """``"none"``, ``"arm"``, ``"hand"`` or ``"external"``: who raises this cause."""
    cause = panic_cause_from_signal(code)
    if cause == PanicCause.NONE:
        return "none"
    return {0: "arm", 1: "hand"}.get(int(cause) // 10, "external")


def panic_cause_from_signal(value) -> PanicCause:
    """The cause a panic signal value carries. 0 is NONE; any other value that is not a
    known code (including NaN) reads as EXTERNAL, so that a garbled line still stops.
    Never raises: it runs inside simulations."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        return PanicCause.EXTERNAL
    if x == 0.0:
        return PanicCause.NONE
    if math.isfinite(x) and x == round(x) and int(x) in _CODES:
        return PanicCause(int(x))
    return PanicCause.EXTERNAL


# trip_time_s of a latch that has not tripped (a time no simulation reaches; not NaN, so
# logs and JSON reports stay valid).
NOT_TRIPPED_TIME_S = -1.0


@dataclass(frozen=True)
class PanicLatch:
    """The latched panic state of one side, in plain numbers so that it can live in a
    LeafSystem's discrete state.

    ``own_cause`` is what this side drives on ``panic_out``; ``cause`` is what stopped it
    (its own cause, or the one received on ``panic_in``); ``trip_time_s`` the update time
    at which it latched; ``reset_input`` the last value seen on ``panic_reset`` (for the
    rising-edge test).
    """

    own_cause: PanicCause = PanicCause.NONE
    cause: PanicCause = PanicCause.NONE
    trip_time_s: float = NOT_TRIPPED_TIME_S
    reset_input: float = 0.0

    @property
    def tripped(self) -> bool:
        return self.cause != PanicCause.NONE

    def update(self, time_s: float, *, own_cause=PanicCause.NONE, panic_in=0.0,
               reset_input=0.0) -> "PanicLatch":
        """The latch after one update at ``time_s`` (the protocol in the module docstring).

        ``own_cause``: what this side detected at this update (NONE if nothing);
        ``panic_in``: the other side's signal; ``reset_input``: this side's reset signal
        (a rising edge through 0.5 resets).
        """
        reset_value = float(reset_input) if math.isfinite(float(reset_input)) else 0.0
        rising = reset_value > 0.5 >= self.reset_input
        if rising:
            latch = PanicLatch(reset_input=reset_value)
        elif same_float(reset_value, self.reset_input):
            latch = self  # unchanged (the usual case, every update; the latch is immutable)
        else:
            latch = replace(self, reset_input=reset_value)
        if latch.tripped:
            return latch
        own = panic_cause_from_signal(own_cause)
        if own != PanicCause.NONE:
            return replace(latch, own_cause=own, cause=own, trip_time_s=float(time_s))
        received = panic_cause_from_signal(panic_in)
        if received != PanicCause.NONE:
            return replace(latch, cause=received, trip_time_s=float(time_s))
        return latch


def same_float(a: float, b: float) -> bool:
    """a and b are the same float, zeros of either sign told apart."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@dataclass(frozen=True)
class PanicEvent:
    """One trip: when (s), why, and which side raised the cause."""

    time_s: float
    cause: PanicCause

    @property
    def side(self) -> str:
        return panic_side(self.cause)

    @property
    def text(self) -> str:
        return panic_cause_text(self.cause)


def panic_events(cause_samples, trip_time_samples) -> list:
    """The trips recorded in logged samples of a side's ``panic_cause`` and
    ``panic_trip_time_s`` outputs (equal-length sequences, e.g. the rows of two
    VectorLogSink logs): one :class:`PanicEvent` per distinct (trip time, cause), in order."""
    if len(cause_samples) != len(trip_time_samples):
        raise InputError(f"panic_events needs as many cause samples as trip-time samples, got "
                         f"{len(cause_samples)} and {len(trip_time_samples)}")
    events, seen = [], set()
    for cause_value, time_value in zip(cause_samples, trip_time_samples):
        cause = panic_cause_from_signal(float(cause_value))
        key = (float(time_value), cause)
        if cause != PanicCause.NONE and key not in seen:
            seen.add(key)
            events.append(PanicEvent(float(time_value), cause))
    return events
