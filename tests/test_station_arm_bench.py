"""The arm demo: a whole qz → target move, measured."""

import json

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.puma.joint_targets import validate_joint_target
from hand_drake.station.arm_bench import SETTLE_TOLERANCE_RAD, run_arm_move
from hand_drake.puma.named_poses import named_pose


def test_move_to_ready_reaches_the_target_and_reports_it():
    result, arm = run_arm_move(named_pose("qr"))
    assert result.max_final_joint_error_rad < 1e-5
    assert result.max_tracking_error_rad < 2e-3
    assert result.target_reached and not result.torque_saturated
    # It settles around the end of the planned motion, not before it starts.
    assert 0.5 * result.planned_duration_s < result.settle_time_s <= result.sim_time_s
    assert result.sim_time_s == pytest.approx(result.planned_duration_s + 0.75)
    assert result.real_time_factor > 0
    report = result.as_report()
    json.dumps(report, allow_nan=False)
    assert report["settle_tolerance_rad"] == SETTLE_TOLERANCE_RAD
    assert arm.diagram.GetInputPort("puma.position_target") is not None


def test_too_short_a_run_does_not_settle():
    result, _ = run_arm_move(named_pose("qr"), duration_s=0.5)
    assert result.settle_time_s is None
    assert not result.target_reached
    assert result.max_final_joint_error_rad > 0.1


@pytest.mark.parametrize("q, match", [
    ([0, 0, 0], "6 joint angles"),
    ([0, 4.0, 0, 0, 0, 0], r"joint 2 must be in \[-45, 225\] deg"),
    ([0, 0, 0, 0, np.nan, 0], "joint 5 must be a finite angle"),
    ("abc", "6 joint angles"),
])
def test_bad_joint_targets_name_the_joint_and_its_range(q, match):
    with pytest.raises(InputError, match=match):
        validate_joint_target(q)


def test_example_01_runs_headless():
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")]))}
    completed = subprocess.run([sys.executable, str(root / "examples" / "01_arm_move.py")], env=env,
                               capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert "qz -> qr" in completed.stdout and "target reached: True" in completed.stdout
