"""The bookkeeping steps that make Fig. 20's loop: ``next_approach`` (approach angle +=
the program's step, Figs. 21–22), ``goto`` (continue at a label) and ``finish`` (the grasp
is done). They act through their :class:`~hand_drake.grasp.primitives.base.Outcome`."""

from __future__ import annotations

from hand_drake.errors import InputError
from hand_drake.grasp.primitives.base import Outcome, Primitive


class NextApproach(Primitive):
    """Approach angle += the program's step (Figs. 21–22: 5°); fails once the attempt limit
    is reached."""

    name = "next_approach"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        if seq.attempt >= setup.max_attempts:
            return Outcome(False, f"no stable grasp in {setup.max_attempts} attempts")
        seq.attempt += 1
        seq.approach_angle_deg += setup.approach_angle_step_deg
        return Outcome(True, f"attempt {seq.attempt} at {seq.approach_angle_deg:g}°")


class Goto(Primitive):
    """Continues the program at the step labelled ``label``."""

    name = "goto"
    instant = True
    PARAMS = {"label": ()}
    LABEL_PARAMS = ("label",)

    @classmethod
    def validate(cls, params, *, where):
        if set(params) - {"label"}:
            raise InputError(f"{where} allows only 'label'")

    def step(self, seq, setup, params, memory, obs):
        return Outcome(True, f"to {params['label']}", jump_to=params["label"])


class Finish(Primitive):
    """Ends the program: the grasp is held."""

    name = "finish"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        return Outcome(True, "grasp held", ends_program=True)
