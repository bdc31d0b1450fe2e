"""``await_operator``: the HCCL operator's turn (App. C: primitives issued one at a time from
the VAXstation). The step waits, holding whatever the last primitive commanded, until an
:class:`OperatorRequest` with a new serial number arrives in the observation; a request the
hand's state does not allow is refused (:func:`refusal`; the reason kept in
``seq.operator_message``, the step waits on), an allowed one jumps to the program step
labelled by the request's ``label`` with the request's parameters for that step
(:mod:`hand_drake.grasp.operator` builds the program)."""

from __future__ import annotations

from dataclasses import dataclass

from hand_drake.grasp.primitives.base import Outcome, Primitive


@dataclass(frozen=True)
class OperatorRequest:
    """One click: ``serial`` counts the requests (a new one is larger), ``label`` names the
    program step to run, ``params`` its parameters as ((name, value), ...), and
    ``approach_angle_deg`` (or None) sets the approach angle first."""

    serial: int = 0
    label: str = ""
    params: tuple = ()
    approach_angle_deg: float | None = None


# What an operator's primitive needs the hand to have done last (the last successful
# primitive, a retract up counted as "lift"), and why; labels absent here need nothing.
_HOLDING = ("flex", "closure", "squeeze", "lift", "hold")
_NEEDS = {
    "preshape": (("reset", "preshape", "approach", "unflex", "retract"), "a reset first (τ_break is set at the reset, App. B)"),
    "approach": (("reset", "preshape", "approach", "unflex", "retract", "next_approach"),
                 "a reset first (τ_break is set at the reset, App. B), and the hand open"),
    "reach": (("approach",), "the arm at the pre-grasp pose: approach first"),
    "flex": (("reach",), "a reach to the object first"),
    "closure": (("flex", "closure", "squeeze"), "the fingers closed on the object: flex first"),
    "squeeze": (("flex", "closure", "squeeze"), "the fingers closed on the object: flex first"),
    "lift": (("flex", "closure", "squeeze", "hold"), "a grasp to lift: flex (and squeeze) first"),
    "hold": (("squeeze", "lift", "hold"), "a squeezed or lifted grasp"),
    "unflex": (_HOLDING + ("unflex",), "closed fingers to open"),
    "retract": (("approach", "reach", "unflex", "retract", "flex", "closure", "squeeze", "lift", "hold"),
                "the arm at the object (approach first)"),
    "next_approach": (("reset", "preshape", "approach", "unflex", "retract", "next_approach"),
                      "the hand open and off the object (unflex, retract)"),
    "program": ((None, "reset", "preshape", "approach", "unflex", "retract", "next_approach"),
                "the hand open and off the object (unflex, retract)"),
}
_NOT_ACTIONS = ("await_operator", "goto", "plan", "finish")


def last_action(seq) -> str | None:
    """The last primitive that succeeded, "lift" for a retract up; None before any."""
    for record in reversed(seq.records):
        if record.outcome == "success" and record.name not in _NOT_ACTIONS:
            if record.name == "retract" and record.params.get("direction", "up") == "up":
                return "lift"
            return record.name
    return None


def refusal(label: str, seq) -> str | None:
    """Why the operator may not run ``label`` now (None: allowed)."""
    if label not in _NEEDS:
        return None
    allowed, need = _NEEDS[label]
    last = last_action(seq)
    if last in allowed:
        return None
    return f"{label} needs {need} (last: {last or 'nothing yet'})"


class AwaitOperator(Primitive):
    """Waits for the operator's next request and runs it, unless :func:`refusal` refuses it."""

    name = "await_operator"

    def step(self, seq, setup, params, memory, obs):
        request = obs.operator_request
        if request is None or request.serial <= seq.operator_serial:
            return None
        seq.operator_serial = request.serial
        reason = refusal(request.label, seq)
        if reason is not None:
            seq.operator_message = f"refused: {reason}"
            return None
        if request.approach_angle_deg is not None:
            seq.approach_angle_deg = float(request.approach_angle_deg)
        seq.step_params = dict(request.params)
        seq.operator_message = f"running {request.label}"
        return Outcome(True, f"operator: {request.label}", jump_to=request.label)
