"""``hand-drake arm``: the README's main command, and bad input."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hand_drake.cli import main

# The subprocesses run from a temporary directory; make this checkout importable there
# even when it is not pip-installed.
REPO_ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(REPO_ROOT), os.environ.get("PYTHONPATH")]))}


def run_cli(args, cwd, timeout):
    return subprocess.run([sys.executable, "-m", "hand_drake.cli", *args], cwd=cwd, env=ENV,
                          capture_output=True, text=True, timeout=timeout)


def test_headless_move_with_record_and_report(tmp_path):
    # The README main command, run from a fresh directory.
    completed = run_cli(["arm", "--pose", "qr", "--no-meshcat", "--record", "out/arm.html",
                         "--report", "out/arm.json"], tmp_path, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert "wrote out/arm.html" in completed.stdout and "wrote out/arm.json" in completed.stdout
    assert completed.stderr == ""
    report = json.loads((tmp_path / "out" / "arm.json").read_text())
    assert report["target_name"] == "qr"
    assert report["max_final_joint_error_rad"] < 1e-5
    assert report["max_tracking_error_rad"] < 2e-3
    assert report["target_reached"] is True
    assert len(report["final_joint_error_rad"]) == 6
    assert report["wall_time_s"] > 0 and report["real_time_factor"] > 0
    html = (tmp_path / "out" / "arm.html").read_text()
    assert "<title>Drake MeshCat</title>" in html
    assert len(html) > 100_000  # the recording and Meshcat's script are inlined


def test_joint_vector_target_in_process(tmp_path, capsys):
    report = tmp_path / "r.json"
    assert main(["arm", "--joints-deg", "10,60,-120,0,30,0", "--no-meshcat", "--report", str(report)]) == 0
    data = json.loads(report.read_text())
    assert data["target_name"] is None
    assert data["q_target_rad"][1] == pytest.approx(math.radians(60.0))
    assert data["max_final_joint_error_rad"] < 1e-5
    assert "10,60,-120,0,30,0" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["--pose", "home"], "pose must be one of qz, qr, qs, qn"),
    (["--joints-deg", "1,2,3"], "--joints-deg must be 6 comma-separated angles"),
    (["--joints-deg", "0,300,0,0,0,0"], r"--joints-deg: joint 2 must be in [-45, 225] deg"),
    (["--joints-deg", "0,x,0,0,0,0"], "--joints-deg: joint 2 must be a number"),
    (["--joints-deg", "0,0,0,0,nan,0"], "--joints-deg: joint 5 must be a finite angle"),
    (["--duration", "-2"], "--duration must be in [0.007, 600] s"),
    (["--duration", "soon"], "--duration must be a number"),
    (["--record", "out/arm.txt"], "--record must end in .html"),
    (["--report", "out/arm.yaml"], "--report must end in .json"),
    (["--linger", "inf"], "--linger must be a finite number"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert main(["arm", "--no-meshcat", "--report", "out/r.json", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not (tmp_path / "out").exists()


def test_report_under_a_file_is_rejected_before_simulating(tmp_path, capsys):
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    assert main(["arm", "--no-meshcat", "--report", str(blocker / "r.json")]) == 2
    assert "--report: cannot write under" in capsys.readouterr().err


def test_bad_input_from_the_command_line_has_no_traceback(tmp_path):
    for args in (["--pose", "qx"], ["--pose", "qr", "--joints-deg", "0,0,0,0,0,0"]):
        completed = run_cli(["arm", "--no-meshcat", *args], tmp_path, timeout=60)
        assert completed.returncode == 2
        assert completed.stderr.count("\n") == 1 and "Traceback" not in completed.stderr
        assert completed.stdout == ""


def test_live_meshcat_prints_its_url_and_stops_after_linger(tmp_path):
    # qz → qz: nothing to plan, 0.75 s of settling at real-time rate, then 0 s of lingering.
    completed = run_cli(["arm", "--pose", "qz", "--linger", "0"], tmp_path, timeout=60)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.startswith("Meshcat: http://")
    assert "target reached: True" in completed.stdout
