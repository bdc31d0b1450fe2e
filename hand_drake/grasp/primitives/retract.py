"""``retract`` (the arm moves the palm up = the lift, or back from the object) and ``hold``
(keep the grasp), both watching the grip for slip."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hand_drake.grasp.primitives.base import MOTION, Outcome, Primitive, R_AW, elapsed, line, line_done


@dataclass(frozen=True)
class SlipWatch:
    """What tells of slip besides the fingers' contacts."""

    # The palm DOF closing further (the lateral pinch, whose side faces carry no array).
    palm_closing: bool = False


SLIP_WATCH_BY_GRIP = {"envelop": SlipWatch(), "fingertip": SlipWatch(), "hook": SlipWatch(),
                      "lateral_pinch": SlipWatch(palm_closing=True)}


@dataclass
class GripReading:
    """What slip detection compares against: fingers sensing contact, and the palm DOF."""

    contacts: int
    palm_angle: float
    lost_ticks: int = 0  # ticks running with contacts lost

    @staticmethod
    def of(obs) -> "GripReading":
        return GripReading(int(obs.finger_contacts.any(axis=1).sum()), float(obs.palm_angle))


def slipped(setup, reading: GripReading, obs) -> str:
    """A finger that had contact and lost it for ``slip_ticks`` ticks running, or (where
    the grip watches it) the palm DOF closing further, means the object slipped ("" if
    it has not)."""
    st = setup.settings
    now = int(obs.finger_contacts.any(axis=1).sum())
    lost = reading.contacts - now
    reading.lost_ticks = reading.lost_ticks + 1 if lost >= st.slip_contacts_lost else 0
    if reading.contacts > 0 and reading.lost_ticks >= st.slip_ticks:
        return f"object slipped: {lost} finger(s) lost contact"
    if SLIP_WATCH_BY_GRIP[setup.behaviour.grip].palm_closing:
        closed_by = obs.palm_angle - reading.palm_angle
        if closed_by > st.slip_palm_closing_rad:
            return f"object slipped: the pinch closed {math.degrees(closed_by):.1f}° further"
    return ""


@dataclass(frozen=True)
class RetractSettings:
    # How far (m) a retract moves unless told.
    default_distance_m: float = 0.1


@dataclass
class RetractMemory:
    grip: GripReading
    distance_m: float


class Retract(Primitive):
    """Moves the palm ``distance_m`` along ``direction``: ``up`` (W's +z: the lift) or
    ``back`` (−palm normal: away from the object). During a lift, a finger that loses its
    contact means the object slipped: the lift fails."""

    name = "retract"
    PARAMS = {"direction": ("up", "back"), "distance_m": (0.0, 0.5)}
    Settings = RetractSettings

    def start(self, seq, setup, params, obs):
        if params.get("direction", "up") == "up":
            d_A = R_AW(setup) @ np.array([0.0, 0.0, 1.0])
        else:
            d_A = -obs.X_AH[:3, 2]
        distance = float(params.get("distance_m", self.settings.default_distance_m))
        seq.set_arm(line(obs, d_A, distance, setup.settings.retract_speed_m_per_s))
        return RetractMemory(GripReading.of(obs), distance)

    def step(self, seq, setup, params, memory, obs):
        if params.get("direction", "up") == "up":
            why = slipped(setup, memory.grip, obs)
            if why:
                return Outcome(False, why)
        if line_done(obs, memory.distance_m) and elapsed(seq, obs) > MOTION.min_motion_time_s:
            return Outcome(True, f"moved {obs.line_progress_m:.3f} m {params.get('direction', 'up')}")
        return None


@dataclass(frozen=True)
class HoldSettings:
    # How long (s) a hold keeps the grasp unless told.
    default_duration_s: float = 1.0


class Hold(Primitive):
    """Keeps the grasp (arm at rest, motors as squeezed) for ``duration_s``, watching for
    slip."""

    name = "hold"
    PARAMS = {"duration_s": (0.0, 60.0)}
    Settings = HoldSettings

    def start(self, seq, setup, params, obs):
        return GripReading.of(obs)

    def step(self, seq, setup, params, memory, obs):
        why = slipped(setup, memory, obs)
        if why:
            return Outcome(False, why)
        if elapsed(seq, obs) >= float(params.get("duration_s", self.settings.default_duration_s)):
            return Outcome(True, "held")
        return None
