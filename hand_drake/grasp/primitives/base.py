"""What every primitive shares: the :class:`Outcome` it reports, the :class:`Primitive`
interface the sequencer drives, and the tests of whether an arm motion has ended.

A primitive is a stateless object: ``start`` returns its memory (a small dataclass of
the primitive's own, deep-copyable: the sequencer keeps it in the supervisor's Drake
context), ``step`` reads the observation, sets the commands in the SequencerState and
returns an :class:`Outcome` when it is done.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.control.arm_command import ArmCommand
from hand_drake.errors import InputError, require_finite_in_range


@dataclass(frozen=True)
class Outcome:
    """How a primitive ended, and why (``detail``, recorded in the episode report).

    A control primitive can also redirect the program: ``jump_to`` names the step label
    to continue at, ``ends_program`` ends the grasp here (with ``success``) instead of
    moving on."""

    success: bool
    detail: str = ""
    jump_to: str | None = None
    ends_program: bool = False


@dataclass(frozen=True)
class MotionSettings:
    """When an arm motion counts as ended, for the primitives that move the arm."""

    # Every joint slower than this (rad/s) is an arm at rest.
    at_rest_speed_rad_per_s: float = 0.01
    # A line whose reference is within this (m) of its distance has arrived.
    line_arrival_tolerance_m: float = 1e-4
    # A joint move at rest within this (rad, every joint) of its target has arrived: a
    # payload the controller's model lacks (pre-curled fingers) leaves the joints a few
    # mrad off their reference.
    joint_arrival_tolerance_rad: float = 0.01
    # A motion is not judged ended before it has run this long (s): until the controller
    # has taken the new command, ``arm_done`` still tells of the previous one.
    min_motion_time_s: float = 0.1


MOTION = MotionSettings()


@dataclass
class NoMemory:
    """The memory of a primitive that needs none (the sequencer's "started" mark)."""


class Primitive:
    name = ""
    instant = False  # completes in the tick it starts
    # Allowed params: name -> (low, high) for numbers or a tuple of allowed strings.
    PARAMS: dict = {}
    # Params that name a step label of the program (the program checks they exist).
    LABEL_PARAMS: tuple = ()
    # The dataclass of the primitive's own thresholds (None: it has none).
    Settings: type | None = None

    def __init__(self, settings=None):
        self.settings = settings if settings is not None or self.Settings is None else self.Settings()

    @classmethod
    def validate(cls, params: dict, *, where: str) -> None:
        if not isinstance(params, dict):
            raise InputError(f"{where} must be a mapping, got {params!r}")
        for key, value in params.items():
            if key not in cls.PARAMS:
                allowed = ", ".join(sorted(cls.PARAMS)) or "none"
                raise InputError(f"{where}.{key} is not a parameter of {cls.name}; allowed: {allowed}")
            spec = cls.PARAMS[key]
            if isinstance(spec[0], str):
                if value not in spec:
                    raise InputError(f"{where}.{key} must be one of {', '.join(spec)}; got {value!r}")
            else:
                require_finite_in_range(f"{where}.{key}", value, spec[0], spec[1])

    def start(self, seq, setup, params, obs):
        return NoMemory()

    def step(self, seq, setup, params, memory, obs):
        raise NotImplementedError


def elapsed(seq, obs) -> float:
    """Time (s) since the running primitive started."""
    return obs.time_s - seq.t_start


def R_AW(setup) -> np.ndarray:
    """The rotation from W to the arm's base frame A."""
    return np.asarray(setup.X_WA)[:3, :3].T


def arm_at_rest(obs, speed_rad_per_s: float = MOTION.at_rest_speed_rad_per_s) -> bool:
    return bool(np.all(np.abs(obs.arm_v) < speed_rad_per_s))


def line_done(obs, distance_m: float, motion: MotionSettings = MOTION) -> bool:
    """A line motion has ended: the controller says so, or its reference has arrived
    and the arm is at rest (with a payload the controller's model lacks, the joints may
    sit a few mrad off their reference for good)."""
    at_rest = arm_at_rest(obs, motion.at_rest_speed_rad_per_s)
    return obs.arm_done or (obs.line_progress_m >= distance_m - motion.line_arrival_tolerance_m and at_rest)


def joint_done(obs, q_target, motion: MotionSettings = MOTION) -> bool:
    """A joint move has ended: the controller says so, or the arm is at rest on the target."""
    at_rest = arm_at_rest(obs, motion.at_rest_speed_rad_per_s)
    return obs.arm_done or (at_rest and bool(np.all(np.abs(obs.arm_q - np.asarray(q_target))
                                                    < motion.joint_arrival_tolerance_rad)))


def line(obs, direction_A, distance_m, speed_m_per_s) -> ArmCommand:
    """A straight palm line from where the palm is now."""
    return ArmCommand.line(obs.X_AH, tuple(float(x) for x in direction_A), float(distance_m),
                           max_speed_m_per_s=speed_m_per_s)
