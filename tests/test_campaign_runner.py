"""Campaign runner: reproducible rows (1 vs 2 workers, local vs Dask), failed rows for trials
that raise, hang or give NaN, interrupt + resume, and refused resumes.

Trials here are short: the episode stops at ``max_sim_time_s`` = 0.5 s (during the reset/
approach), which ends it as a "did not finish" failure: still a real, deterministic row
from a whole station build and simulation in its own process.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hand_drake.campaign.runner import meta_path, read_rows, run_campaign, scenario_digest, timing_path
from hand_drake.campaign.sampling import TrialParams, sample_trials
from hand_drake.campaign.trial import ROW_FIELDS, TIMING_FIELDS, run_trial_in_process
from hand_drake.errors import InputError
from hand_drake.objects.payload import PAYLOAD_LIMIT_KG
from hand_drake.station.scenario import load_scenario
from hand_drake.station.typed_yaml import to_data

ROOT = Path(__file__).resolve().parents[1]
SHORT_YAML = """\
name: short_trials
max_sim_time_s: 0.5
campaign:
  objects: [cylinder, box]
  modes: [cylindrical, spherical]
  trial_timeout_s: 120
"""
SEED, TRIALS = 11, 4


def _scenario(tmp_path, text=SHORT_YAML, name="short_trials.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path, load_scenario(path)


def _meta(scenario):
    """The record a campaign of the short scenario with SEED and TRIALS leaves."""
    return {"format": 1, "seed": SEED, "trials": TRIALS, "scenario_sha256": scenario_digest(to_data(scenario))}


def _run(scenario, out, **kwargs):
    kwargs.setdefault("num_trials", TRIALS)
    kwargs.setdefault("seed", SEED)
    return run_campaign(to_data(scenario), scenario.campaign, out_path=out, progress=False, **kwargs)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The short campaign run once on one local worker: (scenario file, CSV bytes)."""
    tmp = tmp_path_factory.mktemp("reference")
    path, scenario = _scenario(tmp)
    result = _run(scenario, tmp / "one.csv", workers=1)
    assert result.complete and result.ran == TRIALS
    return path, (tmp / "one.csv").read_bytes()


def test_rows_are_real_and_complete(reference):
    path, data = reference
    rows = read_rows_bytes(data)
    assert [int(r["trial"]) for r in rows] == list(range(TRIALS))
    expected = sample_trials(load_scenario(path).campaign, SEED, TRIALS)
    for row, params in zip(rows, expected):
        assert int(row["seed"]) == params.seed and row["object"] == params.object and row["mode"] == params.mode
        assert row["status"] == "ok" and row["success"] == "False"
        assert row["failure_reason"] == "the program did not finish within 0.5 s"
        assert float(row["sim_time_s"]) == pytest.approx(0.5)
        assert row["grasp_mode"] == params.mode


def read_rows_bytes(data: bytes):
    import csv
    import io

    return list(csv.DictReader(io.StringIO(data.decode())))


def test_two_workers_give_the_same_file_as_one(reference, tmp_path):
    path, data = reference
    result = _run(load_scenario(path), tmp_path / "two.csv", workers=2)
    assert result.complete
    assert (tmp_path / "two.csv").read_bytes() == data
    timings = read_rows(timing_path(tmp_path / "two.csv"), TIMING_FIELDS)
    assert [int(t["trial"]) for t in timings] == list(range(TRIALS))
    assert all(float(t["process_wall_s"]) > float(t["wall_time_s"]) > 0.0 for t in timings)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_rows(reference, tmp_path):
    from dask.distributed import LocalCluster

    path, data = reference
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        result = _run(load_scenario(path), tmp_path / "dask.csv", dask_address=cluster.scheduler_address)
    assert result.complete and result.ran == TRIALS
    assert (tmp_path / "dask.csv").read_bytes() == data


def test_a_trial_that_raises_is_a_failed_row_and_the_campaign_goes_on(tmp_path):
    # Masses straddle the 0.5 kg payload left by the hand (App. A): the trial refuses the
    # heavier ones when it builds its station.
    text = SHORT_YAML.replace("trial_timeout_s: 120", "trial_timeout_s: 120\n  mass_kg: [0.3, 0.8]")
    _, scenario = _scenario(tmp_path, text)
    heavy = [p.mass_kg > PAYLOAD_LIMIT_KG for p in sample_trials(scenario.campaign, 3, 3)]
    assert any(heavy) and not all(heavy)
    result = _run(scenario, tmp_path / "mass.csv", num_trials=3, seed=3, workers=2)
    assert result.complete and len(result.rows) == 3
    for row, too_heavy in zip(result.rows, heavy):
        if too_heavy:
            assert row["status"] == "error" and row["success"] == "False"
            assert row["failure_reason"].startswith("InputError: object mass_kg")
            assert "exceeds the payload" in row["failure_reason"]
        else:
            assert row["status"] == "ok" and "did not finish" in row["failure_reason"]


def test_a_trial_that_hangs_past_its_time_limit_is_a_timeout_row(tmp_path):
    text = SHORT_YAML.replace("max_sim_time_s: 0.5", "max_sim_time_s: 30").replace("trial_timeout_s: 120",
                                                                                   "trial_timeout_s: 1")
    _, scenario = _scenario(tmp_path, text)
    start = time.perf_counter()
    result = _run(scenario, tmp_path / "hang.csv", num_trials=2, workers=2)
    assert time.perf_counter() - start < 60.0  # killed, not run for 30 simulated seconds
    assert result.complete
    assert [r["status"] for r in result.rows] == ["timeout", "timeout"]
    assert all(r["failure_reason"] == "trial ran past its 1 s time limit (campaign.trial_timeout_s)"
               and r["success"] == "False" and r["sim_time_s"] == "" for r in result.rows)


def test_a_report_with_nan_is_a_failed_row(monkeypatch):
    # No real episode gives NaN on demand, so the episode is replaced by one whose report
    # holds a NaN in a nested field: the trial must not pass it on as numbers.
    import hand_drake.campaign.trial as trial  # the trial calls the run_episode it imported

    class Fake:
        report = {"success": True, "failure_reason": "", "lift_height_m": 0.12, "sim_time_s": 9.0,
                  "closure": {"forces_N": [1.0, float("nan")]}, "wall_time_s": 1.0}

    monkeypatch.setattr(trial, "run_episode", lambda scenario: Fake())
    params = sample_trials(load_scenario("defaults").campaign, 0, 1)[0]
    result = run_trial_in_process({}, params)
    row = result["row"]
    assert row["status"] == "nan" and row["success"] is False
    assert row["failure_reason"] == "non-finite report values: report.closure.forces_N[1]"
    assert row["lift_height_m"] is None and row["grasp_mode"] == "cylindrical"


def test_an_exception_inside_the_episode_is_a_failed_row(monkeypatch):
    import hand_drake.campaign.trial as trial  # the trial calls the run_episode it imported

    def explode(scenario):
        raise RuntimeError("MultibodyPlant: contact\nsolver failed")

    monkeypatch.setattr(trial, "run_episode", explode)
    params = TrialParams(0, 5, "box", None, 0.0, 0.0, 0.0, None, None, None)
    row = run_trial_in_process({"hand": {"mode": "hook"}}, params)["row"]
    assert row["status"] == "error" and row["grasp_mode"] == "hook"
    assert row["failure_reason"] == "RuntimeError: MultibodyPlant: contact solver failed"


def _cli(*args):
    return [sys.executable, "-m", "hand_drake.cli", "campaign", *map(str, args)]


def _data_rows(path: Path) -> int:
    if not path.is_file():
        return 0
    lines = path.read_text().splitlines()
    return max(0, len(lines) - 1)


@pytest.mark.slow
def test_ctrl_c_keeps_finished_rows_and_resume_completes_them_identically(reference, tmp_path):
    path, data = reference
    out = tmp_path / "interrupted.csv"
    # One worker: the trials end one at a time, seconds apart, so the interrupt after the
    # first row lands before the last (two workers on a loaded machine can finish together).
    command = _cli("--trials", TRIALS, "--seed", SEED, "--scenario", path, "--out", out, "--no-progress",
                   "--workers", 1)
    # A shell that runs this suite in the background (CI) ignores SIGINT, and the campaign
    # would inherit that: give it the default Ctrl-C disposition a terminal has.
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120.0
    while _data_rows(out) < 1 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    assert process.poll() is None, "the campaign ended before it could be interrupted"
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    assert "interrupted after" in stdout and "--resume" in stdout
    kept = read_rows(out, ROW_FIELDS)
    assert 1 <= len(kept) < TRIALS
    reference_rows = read_rows_bytes(data)
    for row in kept:
        assert row == reference_rows[int(row["trial"])]
    summary = json.loads(out.with_name("interrupted.summary.json").read_text())
    assert summary["complete"] is False and summary["trials"] == len(kept)

    done = subprocess.run(command + ["--resume"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"{TRIALS - len(kept)} run now, {len(kept)} resumed" in done.stdout
    assert out.read_bytes() == data


def test_resume_after_a_line_cut_short_reruns_that_trial(reference, tmp_path):
    path, data = reference
    scenario = load_scenario(path)
    out = tmp_path / "cut.csv"
    lines = data.decode().splitlines(keepends=True)
    # A campaign killed outright while writing trial 2's row: two rows and half a line.
    out.write_text("".join(lines[:3]) + lines[3][: len(lines[3]) // 2])
    meta_path(out).write_text(json.dumps(_meta(scenario)))
    result = _run(scenario, out, workers=2, resume=True)
    assert (result.ran, result.skipped, result.complete) == (2, 2, True)
    assert out.read_bytes() == data


def test_resume_with_other_settings_is_refused_and_changes_nothing(reference, tmp_path):
    path, data = reference
    scenario = load_scenario(path)
    out = tmp_path / "done.csv"
    out.write_bytes(data)
    meta_path(out).write_text(json.dumps(_meta(scenario)))
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    with pytest.raises(InputError, match=r"^resume: .* was started with seed 11 \(now 12\); resume it with the same seed, num_trials"):
        _run(scenario, out, seed=12, resume=True)
    with pytest.raises(InputError, match=r"num_trials 4 \(now 5\)"):
        _run(scenario, out, num_trials=5, resume=True)
    _, other = _scenario(tmp_path, SHORT_YAML.replace("0.5", "0.25"), "other.yaml")
    with pytest.raises(InputError, match="a different scenario"):
        _run(other, out, resume=True)
    with pytest.raises(InputError, match=r"out_path .*done.csv.* exists .* pass resume=True"):
        _run(scenario, out)
    with pytest.raises(InputError, match=r"^resume: there is no campaign to resume"):
        _run(scenario, tmp_path / "never.csv", resume=True)
    after = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.name != "other.yaml"}
    assert after == before
    assert not (tmp_path / "never.csv").exists()


def test_a_file_that_is_not_a_campaign_is_refused(tmp_path):
    bad = tmp_path / "x.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(InputError, match="does not have the columns of a hand_drake campaign file"):
        read_rows(bad, ROW_FIELDS)


def test_the_child_environment_finds_this_hand_drake():
    from hand_drake.campaign.trial import _child_environment

    env = _child_environment()
    assert env["PYTHONPATH"].split(os.pathsep)[0] == str(ROOT)
    assert env["OMP_NUM_THREADS"] == os.environ.get("OMP_NUM_THREADS", "1")
