"""next_approach, goto and finish: what they do to the program's state, through their outcome."""

from tests.grasp_synthetic import Run, make_setup, observe


def test_next_approach_turns_the_approach_angle_by_the_program_step():
    run = Run("next_approach", setup=make_setup(approach_angle_step_deg=5.0)).start(observe(3.0))
    outcome = run.step(observe(3.0))
    assert outcome.success and outcome.detail == "attempt 2 at 5°"
    assert (run.seq.attempt, run.seq.approach_angle_deg) == (2, 5.0)
    assert run.step(observe(3.0)).detail == "attempt 3 at 10°"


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
