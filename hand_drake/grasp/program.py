"""Grasp programs: sequences of primitives with labels and failure branches (ch. 5, Fig. 20).

A program is a list of :class:`Step` s. Each step runs one primitive (reach, flex,
closure, squeeze, ...) with its parameters; when the primitive fails, the sequencer jumps
to the step's ``on_failure`` label, or ends the grasp as a failure (``"abort"``). Two
control primitives make the loops of Fig. 20: ``next_approach`` (approach angle += step;
a failure once the attempt limit is reached) and ``goto`` (jump to a label).

The default program is Fig. 20 ("An Algorithm for Grasping Unknown Objects"):

    plan ─ out of reach → end
    attempt:  reset → preshape → approach → reach → flex → closure? ─yes→ squeeze → lift → hold → finish
                                                    no / flex fails ↓
    regrasp:  unflex → retract → next_approach (+5°, Figs. 21–22) → goto attempt

(``plan`` and ``preshape`` are ours: before the arm moves the supervisor plans an approach
the arm can carry out, whose direction the approach angle then turns; the pinch curls its
movable fingers before the approach, for the other modes preshape does nothing.)
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.grasp.primitives import PRIMITIVES

ABORT = "abort"


@dataclass(frozen=True)
class Step:
    """One step of a grasp program.

    ``params`` are the primitive's keyword parameters (validated by the primitive);
    ``on_failure`` is a label or ``"abort"``.
    """

    primitive: str
    params: dict = field(default_factory=dict)
    label: str | None = None
    on_failure: str = ABORT


@dataclass(frozen=True)
class GraspProgram:
    steps: tuple = ()
    max_attempts: int = 8
    approach_angle_step_deg: float = 5.0  # Figs. 21–22: "a 5 degree change in approach angle"

    def __post_init__(self):
        if not self.steps:
            raise InputError("program.steps must list at least one step")
        if isinstance(self.max_attempts, bool) or not isinstance(self.max_attempts, int) or not 1 <= self.max_attempts <= 360:
            raise InputError(f"program.max_attempts must be an integer in [1, 360], got {self.max_attempts!r}")
        require_finite_in_range("program.approach_angle_step_deg", self.approach_angle_step_deg, -90.0, 90.0, unit="deg")
        labels = [s.label for s in self.steps if s.label]
        duplicate = {x for x in labels if labels.count(x) > 1}
        if duplicate:
            raise InputError(f"program label {sorted(duplicate)[0]!r} is used twice")
        if ABORT in labels:
            raise InputError(f"program label {ABORT!r} is reserved")
        for i, s in enumerate(self.steps):
            where = f"program.steps[{i}]"
            if s.primitive not in PRIMITIVES:
                raise InputError(f"{where}.primitive must be one of {', '.join(sorted(PRIMITIVES))}; got {s.primitive!r}")
            if s.on_failure != ABORT and s.on_failure not in labels:
                raise InputError(f"{where}.on_failure must be a step label or {ABORT!r}; got {s.on_failure!r}")
            for key in PRIMITIVES[s.primitive].LABEL_PARAMS:
                if s.params.get(key) not in labels:
                    raise InputError(f"{where}.params.{key} must name a step label; got {s.params.get(key)!r}")
            PRIMITIVES[s.primitive].validate(s.params, where=f"{where}.params")

    def index_of(self, label: str) -> int:
        for i, s in enumerate(self.steps):
            if s.label == label:
                return i
        raise KeyError(label)


def figure_20_program(*, lift_height_m: float = 0.12, hold_s: float = 1.0, max_attempts: int = 8,
                      approach_angle_step_deg: float = 5.0) -> GraspProgram:
    """The default program: Fig. 20 with a lift and a 1 s hold after the squeeze."""
    return GraspProgram(
        steps=(
            Step("plan", {"lift_m": lift_height_m}),
            Step("reset", label="attempt"),
            Step("preshape"),
            Step("approach"),
            Step("reach"),
            Step("flex", on_failure="regrasp"),
            Step("closure", on_failure="regrasp"),
            Step("squeeze"),
            Step("retract", {"direction": "up", "distance_m": lift_height_m}),
            Step("hold", {"duration_s": hold_s}),
            Step("finish"),
            Step("unflex", label="regrasp"),
            Step("retract", {"direction": "back", "distance_m": 0.06}),
            Step("next_approach"),
            Step("goto", {"label": "attempt"}),
        ),
        max_attempts=max_attempts,
        approach_angle_step_deg=approach_angle_step_deg,
    )
