"""The bookkeeping steps that make Fig. 20's loop: ``next_approach`` (approach angle +=
the program's step, Figs. 21–22, growing while attempts fail alike), ``goto`` (continue at
a label) and ``finish`` (the grasp is done). They act through their
:class:`~hand_drake.grasp.primitives.base.Outcome`."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from hand_drake.errors import InputError
from hand_drake.grasp.primitives.base import Outcome, Primitive


@dataclass(frozen=True)
class NextApproachSettings:
    # The thesis' groping is blind: 5° more each time (Figs. 21–22), and it notes that "a
    # more appropriate approach angle based on learned knowledge" could replace it. What
    # one attempt teaches the next here: an attempt that failed just as the one before
    # it did (the same primitive, the same reason but for its numbers) met the object much
    # as that one did, so the step grows by this factor for each such repeat in a row ...
    repeat_growth: float = 2.0
    # ... up to this (deg).
    max_step_deg: float = 45.0


def failure_kind(seq, attempt: int) -> str | None:
    """How ``attempt`` failed: its failed primitive and reason with the numbers taken out
    (None if nothing in it failed)."""
    for record in reversed(seq.records):
        if record.attempt == attempt and record.outcome == "failure":
            return f"{record.name}: {re.sub(r'[-+]?[0-9][0-9.]*', '#', record.detail)}"
    return None


def repeats_in_a_row(seq, attempt: int) -> int:
    """How many attempts before ``attempt`` failed in a row the way it did."""
    kind, count = failure_kind(seq, attempt), 0
    while kind is not None and attempt - count > 1 and failure_kind(seq, attempt - count - 1) == kind:
        count += 1
    return count


def taught_turn_sign(seq) -> int | None:
    """The way (±1, about W's z) the current attempt's contacts say the palm should turn:
    its closure was rejected and said which way would square the faces with the
    fingertips (closure._squaring_turn_sign); None otherwise."""
    kind = failure_kind(seq, seq.attempt)
    if kind is None or not kind.startswith("closure:") or seq.closure is None:
        return None
    return seq.closure.get("squaring_turn_sign")


class NextApproach(Primitive):
    """Approach angle += the program's step (Figs. 21–22: 5°), times ``repeat_growth`` for
    each earlier attempt in a row that failed as this one did (at most ``max_step_deg``);
    fails once the attempt limit is reached.

    When the rejected closure said which way the palm should turn (:func:`taught_turn_sign`)
    the step goes that way instead of the program's; when that way reverses the last such
    step, the faces lie between the last two angles, and the step is half the last one
    back (a bisection on the sign the contacts give)."""

    name = "next_approach"
    instant = True
    Settings = NextApproachSettings

    def step(self, seq, setup, params, memory, obs):
        if seq.attempt >= setup.max_attempts:
            return Outcome(False, f"no stable grasp in {setup.max_attempts} attempts")
        base = setup.approach_angle_step_deg
        grown = base * self.settings.repeat_growth ** repeats_in_a_row(seq, seq.attempt)
        step = math.copysign(min(abs(grown), self.settings.max_step_deg), base) if base else 0.0
        taught = taught_turn_sign(seq) if step else None
        if taught is not None:
            last = seq.taught_turn_deg
            step = taught * (abs(last) / 2.0 if last is not None and last * taught < 0 else abs(step))
            seq.taught_turn_deg = step
        seq.attempt += 1
        seq.approach_angle_deg += step
        why = "" if taught is None else ", the way the fingertip contacts say the faces are turned"
        return Outcome(True, f"attempt {seq.attempt} at {seq.approach_angle_deg:g}°{why}")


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
