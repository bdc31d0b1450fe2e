"""``flex``: the mode's fingers close on the object while the arm centres it (ch. 5)."""

from __future__ import annotations

from hand_drake.grasp.primitives.base import Primitive
from hand_drake.grasp.primitives.flex_grips import CENTRING_AXES, FLEX_BY_GRIP
from hand_drake.grasp.primitives.flex_state import Centring, FingerPhase, FingerState, FlexMemory, FlexSettings


class Flex(Primitive):
    """Closes the mode's fingers until each has stalled on the object; meanwhile the arm
    shifts the palm along the mode's centring axis to equalise the opposing fingers'
    joint-1 angles (ch. 5).

    How the fingers close and what the stalled fingers must sense depend on the grip
    (:data:`~hand_drake.grasp.primitives.flex_grips.FLEX_BY_GRIP`): an enveloping grip
    closes at speed and then presses, so that breakaway wraps link 2 on, and link 1 must
    touch; a fingertip grip closes in the force servo and the fingertip must touch; the
    passive hook stays as it is, with the handle resting on it; the lateral pinch closes
    the palm DOF instead of the fingers.
    """

    name = "flex"
    Settings = FlexSettings

    def start(self, seq, setup, params, obs):
        memory = FlexMemory([FingerState(FingerPhase.CLOSING if use else FingerPhase.IDLE, float(obs.motor_angle[i]))
                             for i, use in enumerate(setup.behaviour.flex_fingers)])
        FLEX_BY_GRIP[setup.behaviour.grip].start(seq, setup, obs, memory)
        axis = setup.behaviour.centering_axis
        if axis is not None:
            memory.centring = Centring(obs.X_AH.copy(), obs.X_AH[:3, CENTRING_AXES[axis].column].copy())
        return memory

    def step(self, seq, setup, params, memory, obs):
        return FLEX_BY_GRIP[setup.behaviour.grip].step(seq, setup, memory, obs, self.settings)
