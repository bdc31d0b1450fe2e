"""The grasp primitives of ch. 5 ("A Simple Grasp Planning Algorithm") as supervisor-level
operations with explicit outcomes, plus the bookkeeping steps that make Fig. 20's loop.

    reach    the arm moves along the palm normal until the palm's tactile array senses
             contact (the arm is then stopped); a reach that meets nothing within its
             range fails. Grips that do not rest the object on the palm reach instead
             to where they want it (fingertip grips, the pinch), or slide the hooks
             under a handle and rise onto it (the hook)
    retract  the arm moves the palm along a direction (``up`` = lift, ``back`` = away
             from the object along the palm normal) by a distance
    flex     the fingers close until they stall on the object (breakaway does the
             wrapping) while the arm moves to equalise opposing fingers' joint-1
             angles; the pinch closes the palm DOF instead, the hook stays as it is
    unflex   the fingers open
    squeeze  the motor torques are raised: force control of the tendon torques τ2
    closure  from the sensed contacts and joint angles, is a stable grasp possible, and
             with which torques (ch. 5, Eq. 6; :mod:`hand_drake.planar`;
             :mod:`hand_drake.grasp.closure` for the other modes)

and ``plan`` (before the arm moves: the approach direction, IK branch and roll that the
arm can carry out for the whole grasp, or "object out of reach"), ``reset`` (open fully against the stops with τ_reset: sets τ_break = k·τ_reset,
App. B), ``preshape`` (the mode's pre-grasp finger shape), ``approach`` (joint move to the
pre-grasp pose of the current approach angle), ``hold`` (keep the grasp for a while,
watching for slip), ``next_approach`` (approach angle += step, Figs. 21–22), ``move_arm``
(an RCCL-level joint move to a named pose or joint vector), ``goto``, ``finish`` and
``await_operator`` (the bench's operator issues the next primitive).

:data:`PRIMITIVES` maps each name to its primitive (:class:`~.base.Primitive`).
"""

from hand_drake.grasp.primitives.approach import Approach
from hand_drake.grasp.primitives.await_operator import AwaitOperator
from hand_drake.grasp.primitives.base import Outcome, Primitive
from hand_drake.grasp.primitives.flex import Flex
from hand_drake.grasp.primitives.hand import Preshape, Reset, Unflex
from hand_drake.grasp.primitives.move_arm import MoveArm
from hand_drake.grasp.primitives.plan import Plan
from hand_drake.grasp.primitives.program_flow import Finish, Goto, NextApproach
from hand_drake.grasp.primitives.reach import Reach
from hand_drake.grasp.primitives.retract import Hold, Retract
from hand_drake.grasp.primitives.squeeze import Closure, Squeeze

PRIMITIVES = {p.name: p() for p in (Plan, Reset, Preshape, Approach, Reach, Flex, Unflex, Closure, Squeeze, Retract, Hold,
                                     NextApproach, MoveArm, Goto, Finish, AwaitOperator)}

__all__ = ["PRIMITIVES", "Outcome", "Primitive"]
