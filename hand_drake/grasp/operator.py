"""The operator's program: primitives issued one at a time (App. C: HCCL on the VAXstation,
"reach", "flex", "squeeze" ... from the operator), run by the same sequencer and supervisor
as a grasp program.

:func:`operator_program` is an ordinary :class:`~hand_drake.grasp.program.GraspProgram`:

    plan → operator: await_operator ─ request "flex" → flex → goto operator
                                    ─ request "reach" → reach → goto operator
                                    ─ ...
                                    ─ request "program" → Fig. 20 (its finish and its last
                                      failure → goto operator)

Each primitive's step is labelled by its button name (``BENCH_LABELS``), fails back to
``operator``, and is followed by ``goto operator``; what each needs done before it is
:func:`~hand_drake.grasp.primitives.await_operator.refusal`.
"""

from __future__ import annotations

from dataclasses import replace

from hand_drake.grasp.program import GraspProgram, Step, figure_20_program

OPERATOR = "operator"
PROGRAM = "program"
LIFT_M = 0.12  # the lift, as the default program's (m)
BACK_M = 0.06  # the retract away from the object, as the regrasp's (m)

# Button name → the step it runs (primitive, params).
BENCH_STEPS = {
    "reset": ("reset", {}),
    "preshape": ("preshape", {}),
    "approach": ("approach", {}),
    "reach": ("reach", {}),
    "flex": ("flex", {}),
    "closure": ("closure", {}),
    "squeeze": ("squeeze", {}),
    "lift": ("retract", {"direction": "up", "distance_m": LIFT_M}),
    "hold": ("hold", {"duration_s": 1.0}),
    "unflex": ("unflex", {}),
    "retract": ("retract", {"direction": "back", "distance_m": BACK_M}),
    "next_approach": ("next_approach", {}),
}
BENCH_LABELS = tuple(BENCH_STEPS) + (PROGRAM,)


def operator_program(program: GraspProgram | None = None) -> GraspProgram:
    """The operator's program around ``program`` (default Fig. 20; its first step after
    ``plan`` becomes the ``program`` button's, its finish and its aborts return to the
    operator)."""
    program = figure_20_program() if program is None else program
    steps = [Step("plan", {"lift_m": LIFT_M}), Step("await_operator", label=OPERATOR)]
    for label, (primitive, params) in BENCH_STEPS.items():
        steps += [Step(primitive, params, label=label, on_failure=OPERATOR), Step("goto", {"label": OPERATOR})]
    inner = [s for s in program.steps if s.primitive != "plan"]
    for i, step in enumerate(inner):
        if step.primitive == "finish":
            step = Step("goto", {"label": OPERATOR}, label=step.label)
        elif step.on_failure == "abort":
            step = replace(step, on_failure=OPERATOR)
        if i == 0:
            # The button's label; a label of its own moves to a goto placed before it.
            if step.label is not None:
                steps.append(Step("goto", {"label": step.label}, label=PROGRAM))
            else:
                step = replace(step, label=PROGRAM)
        steps.append(step)
    return GraspProgram(steps=tuple(steps), max_attempts=program.max_attempts,
                        approach_angle_step_deg=program.approach_angle_step_deg)
