"""What ``flex`` remembers between ticks, and its own thresholds."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FlexSettings:
    # A finger (or the pinch's palm motor) closing at speed is moving once faster than
    # this fraction of its closing speed ...
    moving_speed_fraction: float = 0.8
    # ... and has met the object once, having moved, it is slower than this fraction.
    slowed_speed_fraction: float = 0.5
    # A finger whose joint 1 is within this (rad, 2°) of its closed stop has closed fully.
    closed_margin_rad: float = 2 * math.pi / 180
    # Co-control re-commands the arm only when the palm shift changes by more than this
    # (m): smaller corrections are not worth a new joint move.
    centring_deadband_m: float = 2e-4


class FingerPhase(enum.Enum):
    IDLE = "idle"          # not flexing in this mode
    CLOSING = "closing"    # closing towards the object
    PRESSING = "pressing"  # on the object, pressing with the flex motor torque


@dataclass
class FingerState:
    phase: FingerPhase
    motor_start_rad: float  # the motor angle when flex started
    stalled_ticks: int = 0  # ticks running the motor has been slower than the stall speed
    moved: bool = False  # the finger has got going (a slow finger has stalled only then)


class PalmPhase(enum.Enum):
    CLOSING = "closing"    # the palm motor closes the movable fingers at speed
    PRESSING = "pressing"  # ... then presses with the pinch motor torque


@dataclass
class PalmState:
    phase: PalmPhase = PalmPhase.CLOSING
    stalled_ticks: int = 0
    moved: bool = False


@dataclass
class Centring:
    """Co-control's reference: the palm pose when flex started, the palm axis it shifts
    along (in A) and the shifts now commanded (m)."""

    X_AH0: np.ndarray
    axis_A: np.ndarray
    offset_m: float = 0.0  # along the centring axis
    follow_m: float = 0.0  # along the palm normal, after the object


@dataclass
class FlexMemory:
    fingers: list  # FingerState per finger
    centring: Centring | None = None
    palm: PalmState | None = None  # the pinch's palm motor
