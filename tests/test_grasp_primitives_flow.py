"""next_approach, goto and finish: what they do to the program's state, through their outcome."""

from hand_drake.grasp.sequencer import PrimitiveRecord
from tests.grasp_synthetic import Run, make_setup, observe


def failed(attempt: int, name: str, detail: str) -> PrimitiveRecord:
    return PrimitiveRecord(name, 0.0, 0.0, "failure", detail, attempt, 0.0)


def test_next_approach_turns_the_approach_angle_by_the_program_step():
    run = Run("next_approach", setup=make_setup(approach_angle_step_deg=5.0)).start(observe(3.0))
    outcome = run.step(observe(3.0))
    assert outcome.success and outcome.detail == "attempt 2 at 5°"
    assert (run.seq.attempt, run.seq.approach_angle_deg) == (2, 5.0)
    assert run.step(observe(3.0)).detail == "attempt 3 at 10°"


def test_next_approach_grows_its_step_while_attempts_fail_alike():
    run = Run("next_approach", setup=make_setup(approach_angle_step_deg=5.0, max_attempts=20)).start(observe(0.0))
    link2 = "only link 2 of finger_a touched: the object is too far or too small for an enveloping grasp"
    run.seq.records += [failed(1, "flex", link2)]
    assert run.step(observe(0.0)).detail == "attempt 2 at 5°"
    # The same failure again (its numbers aside): twice the step, then four times.
    run.seq.records += [failed(2, "flex", link2)]
    assert run.step(observe(0.0)).detail == "attempt 3 at 15°"
    run.seq.records += [failed(3, "flex", link2)]
    assert run.step(observe(0.0)).detail == "attempt 4 at 35°"
    # A different failure starts again at the program's step; the growth stops at 45°.
    run.seq.records += [failed(4, "closure", "F0 = -12.5 N is not positive")]
    assert run.step(observe(0.0)).detail == "attempt 5 at 40°"
    for attempt in (5, 6, 7):
        run.seq.records += [failed(attempt, "closure", f"F0 = -{attempt}.1 N is not positive")]
        run.step(observe(0.0))
    assert run.seq.approach_angle_deg == 40.0 + 10.0 + 20.0 + 40.0
    run.seq.records += [failed(8, "closure", "F0 = -3 N is not positive")]
    run.step(observe(0.0))
    assert run.seq.approach_angle_deg == 40.0 + 10.0 + 20.0 + 40.0 + 45.0


def test_next_approach_turns_the_way_a_rejected_closure_says_and_bisects_when_it_reverses():
    run = Run("next_approach", setup=make_setup("tip", approach_angle_step_deg=5.0)).start(observe(0.0))
    off = "antipodal soft fingertips: the line between them is {:.1f}° off the normals"

    def rejected(attempt, sign):
        run.seq.records += [failed(attempt, "closure", off.format(25.0 + attempt))]
        run.seq.closure = {"stable": False, "squaring_turn_sign": sign}

    rejected(1, -1)
    assert run.step(observe(0.0)).detail == "attempt 2 at -5°, the way the fingertip contacts say the faces are turned"
    rejected(2, -1)  # the same way again: the step grows as for any repeated failure
    run.step(observe(0.0))
    assert run.seq.approach_angle_deg == -15.0
    rejected(3, 1)  # reversed: the faces lie between -5° and -15°
    run.step(observe(0.0))
    assert run.seq.approach_angle_deg == -10.0
    rejected(4, -1)
    run.step(observe(0.0))
    assert run.seq.approach_angle_deg == -12.5
    # A failure that is not a rejected closure turns by the program's step again.
    run.seq.records += [failed(5, "flex", "the fingertips of finger_a and finger_b met each other")]
    assert run.step(observe(0.0)).detail == "attempt 6 at -7.5°"


def test_next_approach_fails_once_the_attempts_are_used_up():
    run = Run("next_approach", setup=make_setup(max_attempts=2))
    run.seq.attempt = 2
    outcome = run.start(observe(0.0)).step(observe(0.0))
    assert not outcome.success and outcome.detail == "no stable grasp in 2 attempts"
    assert (run.seq.attempt, run.seq.approach_angle_deg) == (2, 0.0)


def test_goto_asks_to_continue_at_its_label():
    run = Run("goto", params={"label": "attempt"})
    outcome = run.start(observe(0.0)).step(observe(0.0))
    assert outcome.success and outcome.jump_to == "attempt" and not outcome.ends_program
    assert outcome.detail == "to attempt"


def test_finish_ends_the_program_as_a_success():
    run = Run("finish")
    outcome = run.start(observe(0.0)).step(observe(0.0))
    assert outcome.success and outcome.ends_program and outcome.jump_to is None
    assert outcome.detail == "grasp held"
