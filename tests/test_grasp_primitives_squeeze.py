"""closure and squeeze on synthetic observations: the verdict closure reports and the
torques squeeze commands with it."""

import math

import pytest

from hand_drake.control.hand_commands import MotorCommand
from tests.grasp_synthetic import Run, make_setup, observe


def test_closure_judges_a_lateral_pinch_from_the_palm_dof_and_keeps_its_verdict():
    run = Run("closure", setup=make_setup("pinch")).start(observe(1.0, palm_angle=math.radians(5.0)))
    outcome = run.step(observe(1.0, palm_angle=math.radians(5.0)))
    assert outcome.success and outcome.detail.startswith("lateral pinch at ψ = 5.0°")
    assert run.seq.closure["stable"] is True and run.seq.closure["reason"] == outcome.detail


def test_closure_rejects_a_pinch_that_closed_on_nothing():
    run = Run("closure", setup=make_setup("pinch")).start(observe(1.0))
    outcome = run.step(observe(1.0, palm_angle=math.radians(10.0)))
    assert not outcome.success and outcome.detail == "the pinch closed to ψ = 10.0° on nothing"
    assert run.seq.closure["stable"] is False


def test_closure_rejects_a_hook_whose_handle_is_not_on_link_2():
    run = Run("closure", setup=make_setup("hook")).start(observe(1.0))
    outcome = run.step(observe(1.0, link2_contact=[False, False, True]))
    assert not outcome.success and outcome.detail == "the handle does not rest on link 2 of finger_a"


def _squeeze(mode="cylindrical", closure=None, **params):
    run = Run("squeeze", setup=make_setup(mode), params=params)
    run.seq.closure = closure
    return run.start(observe(5.0))


def test_squeeze_drives_each_tendon_torque_to_what_closure_computed():
    run = _squeeze(closure={"stable": True, "tendon_torque_Nm": [1.0, 1.1, 1.3]})
    assert run.motors[:3] == tuple(MotorCommand("force", t) for t in (1.0, 1.1, 1.3))
    assert run.step(observe(5.2, tendon_torque=[1.0, 1.1, 1.3])) is None  # still settling
    outcome = run.step(observe(5.31, tendon_torque=[0.98, 1.1, 1.27]))
    assert outcome.success
    assert outcome.detail == ("tendon torques [0.98, 1.1, 1.27] N·m (targets [1.0, 1.1, 1.3]); "
                              "the worms hold the fingers there")


def test_squeeze_without_a_closure_torque_uses_the_default_and_a_parameter_overrides_both():
    run = _squeeze(closure={"stable": True, "tendon_torque_Nm": None})
    assert [m.mode for m in run.motors[:3]] == ["force"] * 3
    assert [m.setpoint for m in run.motors[:3]] == [pytest.approx(1.5 * 0.8)] * 3
    run = _squeeze(closure={"stable": True, "tendon_torque_Nm": [1.0, 1.1, 1.3]}, tendon_torque_Nm=0.5)
    assert run.motors[:3] == (MotorCommand("force", 0.5),) * 3


def test_a_fingertip_squeeze_leaves_the_thumb_alone_and_then_the_worms_hold_the_fingers():
    run = _squeeze("tip")
    thumb = run.setup.initial_hand_command().motors[0]
    assert run.motors[0] == thumb
    assert [m.mode for m in run.motors[1:3]] == ["force", "force"]
    outcome = run.step(observe(5.4, tendon_torque=[0.0, 1.2, 1.2], motor_angle=[0.0, 61.5, 62.25, 0.0]))
    assert outcome.detail == "tendon torques [1.2, 1.2] N·m (targets [1.2, 1.2]); the worms hold the fingers there"
    # Once settled, the squeezing motors stop where they are: position control at the
    # motor angle measured then, so the non-backdrivable drive holds like a vise.
    assert run.motors[:3] == (thumb, MotorCommand("position", 61.5), MotorCommand("position", 62.25))


def test_an_enveloping_squeeze_also_ends_with_the_worms_holding_every_finger():
    run = _squeeze(closure={"stable": True, "tendon_torque_Nm": [1.0, 1.1, 1.3]})
    run.step(observe(5.4, tendon_torque=[1.0, 1.1, 1.3], motor_angle=[40.0, 41.0, 42.0, 0.0]))
    assert run.motors[:3] == tuple(MotorCommand("position", a) for a in (40.0, 41.0, 42.0))


def test_the_pinch_squeezes_with_the_palm_motor():
    run = _squeeze("pinch")
    assert run.motors[3] == MotorCommand("force", run.setup.settings.pinch_motor_torque_Nm)
    assert run.motors[:3] == run.setup.initial_hand_command().motors[:3]
    outcome = run.step(observe(5.4))
    assert outcome.success and outcome.detail == "the palm motor presses the pinch with 0.03 N·m"


def test_a_passive_hook_squeezes_nothing():
    run = _squeeze("hook")
    assert run.seq.hand_command == run.setup.initial_hand_command()
    outcome = run.step(observe(5.4))
    assert outcome.success and outcome.detail == "a passive hook: nothing to squeeze"
