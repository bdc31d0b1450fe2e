"""``plan``: before the arm moves, the supervisor plans the approach for the object estimate
and the mode (:mod:`hand_drake.grasp.approach_planner`): the direction, the IK branch and
the hand's roll, checked for the whole grasp. With none feasible the grasp ends at once,
"object out of reach: …", the arm unmoved."""

from __future__ import annotations

from hand_drake.grasp.primitives.approach import DEFAULT_LIFT_M, approach_motion, plan_attempt
from hand_drake.grasp.primitives.base import Outcome, Primitive


class Plan(Primitive):
    """Plans the first attempt's approach (which fixes the base direction the program's
    approach angle turns); ``lift_m`` is the program's lift, which the plan checks too."""

    name = "plan"
    instant = True
    PARAMS = {"lift_m": (0.0, 0.5)}

    def step(self, seq, setup, params, memory, obs):
        motion = approach_motion(setup, lift_m=params.get("lift_m", DEFAULT_LIFT_M))
        planned = plan_attempt(seq, setup, obs, motion)
        if isinstance(planned, Outcome):
            return planned
        return Outcome(True, planned.describe())
