"""``approach``: the arm brings the palm to the pre-grasp pose of the current approach angle."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from hand_drake.control.arm_command import ArmCommand
from hand_drake.grasp.approach import depth_reach_target_m, flange_target, plan_approach
from hand_drake.grasp.primitives.base import Outcome, Primitive, R_AW, elapsed, joint_done, line, line_done
from hand_drake.grasp.primitives.reach import REACH_STYLES
from hand_drake.puma.kinematics import UnreachablePoseError, solve_nearest


@dataclass(frozen=True)
class ApproachSettings:
    # A palm lower than this (m) under the safe height climbs straight up first.
    climb_margin_m: float = 0.01
    # Each leg runs at least this long (s) before it counts as ended: the controller
    # takes the next leg's command a tick later.
    leg_min_time_s: float = 0.1


class Leg(enum.Enum):
    CLIMB = "climb"      # straight up to the safe height
    JOINT = "joint"      # joint move to the pre-grasp pose raised by the safe height
    DESCEND = "descend"  # straight down onto the pre-grasp pose


@dataclass
class ApproachMemory:
    error: str | None  # why the approach cannot be made (the pose is out of reach)
    q_above: np.ndarray | None = None
    rise_m: float = 0.0
    leg: Leg = Leg.JOINT
    leg_start_s: float = 0.0
    line_m: float = 0.0  # length of the current straight leg


class Approach(Primitive):
    """Brings the palm to the pre-grasp pose of the current approach angle without
    sweeping through the object: up to a safe height first (when below it), a joint move to
    the pre-grasp pose raised by ``safe_height_m``, then straight down onto it."""

    name = "approach"
    PARAMS = {"safe_height_m": (0.0, 0.5)}
    Settings = ApproachSettings

    def start(self, seq, setup, params, obs):
        style = REACH_STYLES[setup.behaviour.reach_until]
        target_depth = None
        if style.approach_to_depth:
            target_depth = depth_reach_target_m(setup.mode, setup.behaviour, setup.estimate, setup.hand)
        clearance = 0.0 if style.approach_beside_object else setup.settings.approach_clearance_m
        plan = plan_approach(setup.estimate, setup.mode, seq.approach_angle_deg, X_WA=setup.X_WA,
                             clearance_m=clearance, target_depth_m=target_depth, hand=setup.hand)
        seq.plan = plan
        rise = float(params.get("safe_height_m", setup.settings.approach_safe_height_m))
        X_WH_above = plan.X_WH.copy()
        X_WH_above[2, 3] += rise
        try:
            above = solve_nearest(flange_target(X_WH_above, setup.X_WA, setup.hand), setup.q_arm_reference)
        except UnreachablePoseError as e:
            return ApproachMemory(f"pre-grasp pose at {seq.approach_angle_deg:g}° is out of reach: {e}")
        palm_z_W = (np.asarray(setup.X_WA) @ obs.X_AH)[2, 3]
        memory = ApproachMemory(None, q_above=above.q, rise_m=rise, leg_start_s=obs.time_s)
        if palm_z_W < X_WH_above[2, 3] - self.settings.climb_margin_m:
            # Below the safe height (e.g. just retracted from the object): straight up first.
            memory.leg, memory.line_m = Leg.CLIMB, X_WH_above[2, 3] - palm_z_W
            seq.set_arm(line(obs, R_AW(setup) @ np.array([0.0, 0.0, 1.0]), memory.line_m,
                             setup.settings.approach_speed_m_per_s))
        else:
            memory.leg = Leg.JOINT
            seq.set_arm(ArmCommand.joint(above.q))
        return memory

    def step(self, seq, setup, params, memory, obs):
        if memory.error:
            return Outcome(False, memory.error)
        if elapsed(seq, obs) > setup.settings.approach_timeout_s:
            return Outcome(False, f"the arm did not reach the pre-grasp pose in time ({memory.leg.value})")
        straight = memory.leg in (Leg.CLIMB, Leg.DESCEND)
        done = line_done(obs, memory.line_m) if straight else joint_done(obs, memory.q_above)
        if not done or obs.time_s - memory.leg_start_s < self.settings.leg_min_time_s:
            return None
        memory.leg_start_s = obs.time_s
        if memory.leg is Leg.CLIMB:
            memory.leg = Leg.JOINT
            seq.set_arm(ArmCommand.joint(memory.q_above))
            return None
        if memory.leg is Leg.JOINT:
            memory.leg, memory.line_m = Leg.DESCEND, memory.rise_m
            seq.set_arm(line(obs, R_AW(setup) @ np.array([0.0, 0.0, -1.0]), memory.rise_m,
                             setup.settings.approach_speed_m_per_s))
            return None
        return Outcome(True, f"at the pre-grasp pose for {seq.approach_angle_deg:g}°")
