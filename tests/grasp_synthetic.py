"""Synthetic supervisor ticks for testing grasp primitives and the sequencer without a
simulation: a grasp setup per mode, observations built from a few named readings, and a
driver that starts a primitive and steps it tick by tick."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hand_drake.grasp.approach import X_EH, ApproachPlan, ObjectEstimate, flange_target, plan_approach
from hand_drake.grasp.observation import Observation
from hand_drake.grasp.primitives import PRIMITIVES
from hand_drake.grasp.sequencer import SequencerState
from hand_drake.grasp.setup import GraspSetup
from hand_drake.puma.kinematics import flange_pose, solve_nearest
from hand_drake.puma.named_poses import named_pose

TICK_S = 0.028  # the supervisor period
TABLE_TOP_Z_M = 0.30

# The shipped objects' estimates by mode (footprint centre on the table, height, radius,
# side-grasp height), in front of the arm.
ESTIMATES = {
    "cylindrical": ObjectEstimate((0.62, 0.0, TABLE_TOP_Z_M), 0.12, 0.045, 0.06),
    "spherical": ObjectEstimate((0.62, 0.0, TABLE_TOP_Z_M), 0.10, 0.05, 0.05),
    "tip": ObjectEstimate((0.62, 0.0, TABLE_TOP_Z_M), 0.02, 0.0141, 0.01),
    "pinch": ObjectEstimate((0.62, 0.0, TABLE_TOP_Z_M), 0.02, 0.0141, 0.01),
    "hook": ObjectEstimate((0.62, 0.0, TABLE_TOP_Z_M), 0.134, 0.0806, 0.0416),
}

Q_READY = named_pose("qr")


def grasp_joints(mode: str = "cylindrical") -> np.ndarray:
    """The arm's joints at the pre-grasp pose of ``mode``'s object (approach angle 0)."""
    X_WH = plan_approach(ESTIMATES[mode], mode, 0.0, clearance_m=0.04).X_WH
    return solve_nearest(flange_target(X_WH), Q_READY).q


def make_setup(mode: str = "cylindrical", **overrides) -> GraspSetup:
    kwargs = dict(mode=mode, estimate=ESTIMATES[mode], break_torque_Nm=0.8, q_arm_reference=Q_READY)
    kwargs.update(overrides)
    return GraspSetup(**kwargs)


def palm_pose(q=Q_READY) -> np.ndarray:
    """X_AH of the arm at joint angles ``q``."""
    return flange_pose(q) @ X_EH()


def observe(t: float = 0.0, **readings) -> Observation:
    """An Observation at time ``t`` (s): every field at rest and untouched unless given.
    ``q=`` sets the arm's joints and the palm pose that goes with them."""
    q = np.asarray(readings.pop("q", Q_READY), dtype=float)
    readings.setdefault("arm_q", q)
    readings.setdefault("X_AH", palm_pose(q))
    for name, value in list(readings.items()):
        if isinstance(value, (list, tuple)) and name not in ("link_contacts_H", "unsensed_contacts_H"):
            readings[name] = np.asarray(value)
    return Observation(time_s=t, **readings)


def plan(X_AH=None, *, max_distance_m: float = 0.15, depth_reach_m: float | None = None) -> ApproachPlan:
    X = palm_pose() if X_AH is None else X_AH
    return ApproachPlan("side", 0.0, X, X[:3, 2], max_distance_m, depth_reach_m)


@dataclass
class Run:
    """One primitive driven tick by tick, as the sequencer would."""

    name: str
    setup: GraspSetup = field(default_factory=make_setup)
    params: dict = field(default_factory=dict)
    seq: SequencerState = field(default_factory=SequencerState)
    memory: object = None

    def __post_init__(self):
        self.primitive = PRIMITIVES[self.name]
        if self.seq.hand_command == SequencerState().hand_command:
            self.seq.hand_command = self.setup.initial_hand_command()

    def start(self, obs: Observation):
        self.seq.t_start = obs.time_s
        self.memory = self.primitive.start(self.seq, self.setup, self.params, obs)
        return self

    def step(self, obs: Observation):
        return self.primitive.step(self.seq, self.setup, self.params, self.memory, obs)

    def until_done(self, make_obs, *, t0: float = 0.0, max_s: float = 60.0):
        """Steps with ``make_obs(t)`` each tick from ``t0`` until an outcome; returns
        ``(outcome, t)``."""
        t = t0
        while t <= t0 + max_s:
            outcome = self.step(make_obs(t))
            if outcome is not None:
                return outcome, t
            t = round(t + TICK_S, 6)
        raise AssertionError(f"{self.name} gave no outcome within {max_s} s")

    @property
    def motors(self):
        return self.seq.hand_command.motors

    @property
    def arm(self):
        return self.seq.arm_command
