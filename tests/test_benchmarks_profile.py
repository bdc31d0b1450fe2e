"""The per-system profile runs and reports well-formed figures (no timing assertions)."""

import json

import pytest

from hand_drake.benchmarks.profile import main, timed_updates


def test_a_tiny_profile_accounts_for_every_system_and_the_rest(tmp_path, capsys):
    path = tmp_path / "profile.json"
    assert main(["--duration", "0.0175", "--json", str(path)]) == 0  # ten servo periods
    table = capsys.readouterr().out
    assert "hand_servo" in table and "C++" in table
    report = json.loads(path.read_text())
    systems = report["systems"]
    assert systems["hand_servo"]["calls"] == 10 and systems["hand_servo"]["systems"] == 1
    # The four drives: one callback every plant step; the primary sensors: every servo period.
    assert systems["hand_drives_and_sensors"]["calls"] == 20, "every plant step"
    assert systems["hand_drives_and_sensors sample"]["calls"] == 10, "every servo period"
    assert systems["tactile arrays"]["systems"] == 10 and systems["fingertip force/moment"]["systems"] == 3
    assert systems["contact_digester"]["calls"] == 1, "one read of the contact results for all 13 sensors"
    assert systems["puma_controller"]["calls"] == 3 and systems["supervisor"]["calls"] == 1
    python = sum(r["seconds"] for r in systems.values())
    assert python == pytest.approx(report["python_callbacks_s"])
    assert report["cpp_and_framework_s"] == pytest.approx(report["wall_time_s"] - python)
    assert "plant step (its inputs replayed alone)" in table and report["plant_step_replayed"]["identical"]
    assert 0.0 < report["plant_step_replayed"]["seconds"] < report["wall_time_s"]
    assert 0.0 < sum(r["share"] for r in systems.values()) < 1.0


def test_a_fingertip_grip_profiles_the_torsion_system_every_plant_step(tmp_path, capsys):
    scenario = tmp_path / "tip.yaml"
    scenario.write_text("hand: {mode: tip}\n")  # a fingertip grip: the torsion is modelled
    path = tmp_path / "profile.json"
    assert main(["--duration", "0.0175", "--scenario", str(scenario), "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    systems = report["systems"]
    assert report["plant_step_replayed"] is None, "its plant takes the torsion's applied forces"
    plant_steps = systems["hand_drives_and_sensors"]["calls"]
    assert plant_steps == 20
    assert systems["soft_fingertip_torsion"]["calls"] == plant_steps  # at the plant's own phase
    assert systems["soft_fingertip_torsion output"]["calls"] == plant_steps  # the plant's step reads it once


def test_the_timers_are_removed_afterwards():
    from hand_drake.control.hand_servo import HandServo

    original = HandServo._update
    with timed_updates():
        assert HandServo._update is not original
    assert HandServo._update is original


def test_bad_profile_arguments_exit_2(capsys):
    assert main(["--duration", "-1"]) == 2
    assert main(["--json", "p.txt"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 2
