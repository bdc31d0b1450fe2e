"""Grasp programs: the Fig. 20 default and the validation of user programs."""

import pytest

from hand_drake.errors import InputError
from hand_drake.grasp.program import GraspProgram, Step, figure_20_program


def test_figure_20_structure():
    p = figure_20_program()
    names = [s.primitive for s in p.steps]
    assert names[:10] == ["plan", "reset", "preshape", "approach", "reach", "flex", "closure", "squeeze", "retract",
                          "hold"]
    # The plan checks the lift the program makes.
    assert p.steps[0].params == {"lift_m": p.steps[names.index("retract")].params["distance_m"]}
    closure = p.steps[names.index("closure")]
    assert p.steps[p.index_of(closure.on_failure)].primitive == "unflex"
    assert p.steps[-1].primitive == "goto" and p.steps[-1].params["label"] == "attempt"
    assert p.approach_angle_step_deg == 5.0


@pytest.mark.parametrize("steps, message", [
    ((), "at least one step"),
    ((Step("grab"),), r"primitive must be one of"),
    ((Step("reach", on_failure="nowhere"),), r"on_failure must be a step label"),
    ((Step("goto", {"label": "x"}),), r"params\.label must name a step label"),
    ((Step("reach", label="a"), Step("flex", label="a")), r"label 'a' is used twice"),
    ((Step("retract", {"direction": "sideways"}),), r"direction must be one of up, back"),
    ((Step("retract", {"distance_m": 2.0}),), r"distance_m must be in"),
    ((Step("hold", {"time": 1}),), r"time is not a parameter of hold"),
    ((Step("reach", label="abort"),), r"'abort' is reserved"),
])
def test_bad_programs_are_rejected(steps, message):
    with pytest.raises(InputError, match=message):
        GraspProgram(steps)


def test_bad_program_limits():
    with pytest.raises(InputError, match="max_attempts"):
        GraspProgram((Step("finish"),), max_attempts=0)
    with pytest.raises(InputError, match="approach_angle_step_deg"):
        GraspProgram((Step("finish"),), approach_angle_step_deg=float("nan"))
