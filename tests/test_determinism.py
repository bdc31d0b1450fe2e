"""Determinism: the same scenario and seed give bit-identical episode
reports, in separate processes, except the wall-clock fields."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WALL_CLOCK_FIELDS = ("wall_time_s", "realtime_factor", "build_time_s")
EPISODE = """
import json, sys
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import scenario_from_data
report = run_episode(scenario_from_data(json.loads(sys.argv[1]))).report
sys.stdout.write(json.dumps(report, allow_nan=False, default=lambda o: o.tolist()))
"""


def _reports_in_two_processes(scenario_data):
    """Runs the episode in two processes at once; returns both reports (parsed JSON,
    whose floats round-trip exactly)."""
    command = [sys.executable, "-c", EPISODE, json.dumps(scenario_data)]
    processes = [subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(2)]
    reports = []
    for process in processes:
        stdout, stderr = process.communicate(timeout=600)
        assert process.returncode == 0, stderr
        reports.append(json.loads(stdout))
    return reports


def _without_wall_clock(report):
    return {k: v for k, v in report.items() if k not in WALL_CLOCK_FIELDS}


def test_a_short_noisy_episode_repeats_bit_for_bit():
    # Encoder noise is drawn from the scenario seed, so it must repeat too.
    a, b = _reports_in_two_processes({"seed": 123, "max_sim_time_s": 1.5, "faults": {"encoder_noise_counts": 1.0},
                                      "object": {"xy_m": [0.61, 0.004], "yaw_deg": 7.0}})
    assert set(WALL_CLOCK_FIELDS) <= set(a)
    assert _without_wall_clock(a) == _without_wall_clock(b)
    assert a["seed"] == 123 and a["primitives"], "the episode ran primitives"


@pytest.mark.slow
def test_the_default_grasp_repeats_bit_for_bit():
    a, b = _reports_in_two_processes({"seed": 7})
    assert a["success"] is True
    assert _without_wall_clock(a) == _without_wall_clock(b)


def test_a_user_mesh_object_episode_repeats_bit_for_bit():
    """The shipped scenario's bottle (an OBJ mesh: mass properties and convex hull computed
    from the file in each process) settling on the table during the approach."""
    from hand_drake.station.scenario import load_scenario, with_overrides
    from hand_drake.station.typed_yaml import to_data

    scenario = with_overrides(load_scenario("user_objects"), object={"name": "bottle"})
    data = dict(to_data(scenario), max_sim_time_s=1.5)
    a, b = _reports_in_two_processes(data)
    assert a["object"] == "bottle" and a["primitives"]
    assert _without_wall_clock(a) == _without_wall_clock(b)
