"""``hand-drake campaign`` end to end: rows, timings, summary JSON and plot, the success map;
bad input exits 2.

(The table of bad inputs across every subcommand is tests/test_bad_inputs.py.)"""

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

import hand_drake.campaign.runner as runner
from hand_drake.cli import main

ROOT = Path(__file__).resolve().parents[1]
SHORT_YAML = """\
name: short_cli
max_sim_time_s: 0.3
campaign:
  objects: [cylinder, box]
"""


def test_campaign_writes_rows_timings_summary_and_plot(tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "runs" / "c.csv"
    done = subprocess.run([sys.executable, "-m", "hand_drake.cli", "campaign", "--trials", "3", "--workers", "2",
                           "--seed", "4", "--scenario", str(scenario), "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "3 trials (seed 4, 2 workers, 3 run now, 0 resumed): 0 succeeded (0.0 %)" in done.stdout
    assert "3 × the program did not finish within 0.3 s" in done.stdout
    assert "campaign: 100%" in done.stderr  # the progress bar
    rows = list(csv.DictReader(out.open()))
    assert [r["trial"] for r in rows] == ["0", "1", "2"] and {r["status"] for r in rows} == {"ok"}
    summary = json.loads((tmp_path / "runs" / "c.summary.json").read_text())
    assert summary["trials"] == 3 and summary["complete"] and summary["seed"] == 4
    assert sum(g["trials"] for g in summary["by_mode_object"]) == 3
    assert {g["mode"] for g in summary["by_mode_object"]} <= {"cylindrical"}
    assert summary["failures"] == {"the program did not finish within 0.3 s": 3}
    assert (tmp_path / "runs" / "c.summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The default campaign moves the can by up to ±1 cm: the map is drawn too.
    assert (tmp_path / "runs" / "c.map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    timing = list(csv.DictReader((tmp_path / "runs" / "c.timing.csv").open()))
    assert len(timing) == 3 and all(float(t["process_wall_s"]) > 0 for t in timing)


@pytest.mark.slow
def test_a_campaign_over_a_patch_of_the_table_draws_the_success_map(tmp_path):
    """Two whole grasps of the shipped can_patch scenario; the map is redrawn by --resume."""
    from hand_drake.station.scenario import load_scenario

    out = tmp_path / "patch.csv"
    argv = [sys.executable, "-m", "hand_drake.cli", "campaign", "--trials", "2", "--workers", "2", "--seed", "1",
            "--scenario", "can_patch", "--out", str(out), "--no-progress"]
    done = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    map_png = tmp_path / "patch.map.png"
    assert map_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and str(map_png) in done.stdout
    base_x, base_y = load_scenario("can_patch").object.xy_m
    for r in csv.DictReader(out.open()):
        assert float(r["object_x_m"]) == pytest.approx(base_x + float(r["x_offset_m"]), abs=1e-12)
        assert float(r["object_y_m"]) == pytest.approx(base_y + float(r["y_offset_m"]), abs=1e-12)
        assert 0.50 <= float(r["object_x_m"]) <= 0.72 and abs(float(r["object_y_m"])) <= 0.15
        assert float(r["object_yaw_deg"]) == pytest.approx(float(r["yaw_deg"]))
    map_png.unlink()
    again = subprocess.run(argv + ["--resume"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and "0 run now, 2 resumed" in again.stdout, again.stderr
    assert map_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_campaign_that_keeps_the_position_draws_no_map(tmp_path):
    scenario = tmp_path / "fixed.yaml"
    scenario.write_text("name: fixed\nmax_sim_time_s: 0.2\ncampaign:\n  x_offset_m: null\n  y_offset_m: null\n")
    out = tmp_path / "f.csv"
    status = main(["campaign", "--trials", "1", "--scenario", str(scenario), "--out", str(out), "--no-progress"])
    assert status == 0
    assert (tmp_path / "f.summary.png").is_file() and not (tmp_path / "f.map.png").exists()


def test_an_unreachable_dask_scheduler_is_one_line_and_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(runner, "DASK_CONNECT_TIMEOUT_S", 1.0)
    out = tmp_path / "d.csv"
    status = main(["campaign", "--trials", "2", "--dask", "tcp://127.0.0.1:9", "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1
    assert "--dask: cannot reach a Dask scheduler at 'tcp://127.0.0.1:9'" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv, message", [
    (["--trials", "0"], "--trials must be an integer in [1, 1000000], got 0"),
    (["--trials", "3", "--workers", "2", "--dask", "tcp://h:1"], "not allowed with argument"),
    (["--trials", "3", "--dask", "http://h:1"], "--dask must be a scheduler address"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, argv, message):
    out = tmp_path / "x.csv"
    done = subprocess.run([sys.executable, "-m", "hand_drake.cli", "campaign", *argv, "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and message in done.stderr, done.stderr
    assert not out.exists()
