"""The episode benchmark runs and reports well-formed figures (no timing assertions)."""

import json

from hand_drake.benchmarks.episode import main


def test_a_tiny_episode_benchmark_writes_a_well_formed_report(tmp_path, capsys):
    path = tmp_path / "episode.json"
    assert main(["--runs", "1", "--max-sim-time", "0.05", "--json", str(path)]) == 0
    table = capsys.readouterr().out
    assert "real time" in table and "peak memory" in table and "machine:" in table
    report = json.loads(path.read_text())
    (run,) = report["runs"]
    assert run["sim_time_s"] == 0.05 and not run["success"], "stopped by the time limit, as asked"
    assert run["wall_time_s"] > 0 and run["build_time_s"] > 0 and run["cpu_time_s"] > 0
    assert report["median_realtime_factor"] == run["realtime_factor"] > 0
    assert 50 < report["peak_rss_MB"] == run["peak_rss_MB"], "a Drake process holds tens of MB at least"
    assert report["machine"]["cores"] >= 1 and report["target_realtime_factor"] == 2.0
    # The physics floor over the same simulated time, at 0.875 ms (the default step: the
    # reference and the step in use are one measurement).
    floor, ref = report["physics_floor"], report["physics_floor_reference"]
    assert floor == ref and floor["time_step_s"] == 0.000875 and floor["wall_per_sim_s"] > 0
    assert floor["ratio"] == report["median_wall_per_sim_s"] / floor["wall_per_sim_s"]
    assert "physics floor" in table and "ratio" in table


def test_bad_episode_benchmark_arguments_exit_2(capsys):
    assert main(["--runs", "0"]) == 2
    assert main(["--max-sim-time", "-1"]) == 2
    assert main(["--scenario", "no_such_scenario"]) == 2
    assert main(["--json", "report.txt"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 4
