"""The operator's program and its ``await_operator`` step (hand_drake/grasp/operator.py,
primitives/await_operator.py): what a click may run when, and how it enters the program."""

import pytest

from hand_drake.grasp.observation import Observation
from hand_drake.grasp.operator import BENCH_LABELS, OPERATOR, PROGRAM, operator_program
from hand_drake.grasp.primitives import PRIMITIVES
from hand_drake.grasp.primitives.await_operator import OperatorRequest, last_action, refusal
from hand_drake.grasp.sequencer import PrimitiveRecord, SequencerState


def _state(*done, params=None):
    seq = SequencerState()
    for name in done:
        seq.records.append(PrimitiveRecord(name, 0.0, 0.0, "success", "", 1, 0.0, dict(params or {})))
    return seq


def test_every_button_is_a_step_that_returns_to_the_operator():
    program = operator_program()
    labels = {s.label: s for s in program.steps if s.label}
    assert set(BENCH_LABELS) <= set(labels) and OPERATOR in labels
    for label in BENCH_LABELS:
        i = program.index_of(label)
        step = program.steps[i]
        if label != PROGRAM:
            assert step.on_failure == OPERATOR
            assert program.steps[i + 1].primitive == "goto" and program.steps[i + 1].params == {"label": OPERATOR}
    # The whole program's finish returns to the operator instead of ending the bench.
    assert "finish" not in [s.primitive for s in program.steps]


@pytest.mark.parametrize("done, label, allowed", [
    ((), "flex", False), (("reset",), "flex", False), (("reset", "approach"), "flex", False),
    (("reset", "approach", "reach"), "flex", True), ((), "approach", False), (("reset",), "approach", True),
    (("reset", "approach"), "reach", True), (("reset",), "reach", False), ((), "reset", True),
    (("reset", "approach", "reach", "flex"), "squeeze", True), (("reset", "approach", "reach", "flex"), "unflex", True),
    (("reset", "approach", "reach", "flex"), "next_approach", False), (("reset",), "hold", False),
    (("reset", "approach", "reach", "flex"), PROGRAM, False), ((), PROGRAM, True),
])
def test_a_click_runs_only_after_what_it_needs(done, label, allowed):
    reason = refusal(label, _state(*done))
    assert (reason is None) == allowed, reason
    if not allowed:
        assert reason.startswith(f"{label} needs ") and "(last: " in reason


def test_a_retract_up_counts_as_the_lift():
    assert last_action(_state("reset", "retract", params={"direction": "up"})) == "lift"
    assert last_action(_state("reset", "retract", params={"direction": "back"})) == "retract"
    assert refusal("hold", _state("squeeze", "retract", params={"direction": "up"})) is None


def test_await_operator_takes_each_request_once_and_says_why_it_refuses():
    primitive = PRIMITIVES["await_operator"]
    seq = _state("reset")
    obs = Observation(operator_request=OperatorRequest(1, "flex"))
    assert primitive.step(seq, None, {}, None, obs) is None
    assert seq.operator_message.startswith("refused: flex needs a reach") and seq.operator_serial == 1
    obs = Observation(operator_request=OperatorRequest(2, "approach", (), 15.0))
    outcome = primitive.step(seq, None, {}, None, obs)
    assert outcome.success and outcome.jump_to == "approach" and seq.approach_angle_deg == 15.0
    assert primitive.step(seq, None, {}, None, obs) is None  # the same request is not run twice
    obs = Observation(operator_request=OperatorRequest(3, "reset", (("break_torque_Nm", 0.5),)))
    assert primitive.step(seq, None, {}, None, obs).jump_to == "reset" and seq.step_params == {"break_torque_Nm": 0.5}
    assert primitive.step(_state(), None, {}, None, Observation()) is None  # no request: waits
