"""The station-versus-physics benchmark runs and reports well-formed figures (no timing
assertions)."""

import json

import pytest

from hand_drake.benchmarks.station_vs_physics import main


def test_a_tiny_station_vs_physics_benchmark_writes_a_well_formed_report(tmp_path, capsys):
    path = tmp_path / "svp.json"
    assert main(["--duration", "0.02", "--repeat", "1", "--json", str(path)]) == 0
    table = capsys.readouterr().out
    assert "full station" in table and "constant inputs" in table and "ratio" in table
    report = json.loads(path.read_text())
    station, floor = report["station"], report["physics_floor"]
    assert report["sim_time_s"] == 0.02 and floor["steps"] == round(0.02 / report["plant_time_step_s"])
    assert station["wall_per_sim_s"] > 0 and floor["wall_per_sim_s"] > 0
    assert report["ratio"] == pytest.approx(station["wall_per_sim_s"] / floor["wall_per_sim_s"])
    replayed = report["physics_replayed"]
    assert "inputs replayed" in table and "equals the station's bit for bit" in table
    assert replayed["identical"] and replayed["steps"] == floor["steps"]
    assert replayed["ratio"] == pytest.approx(station["wall_per_sim_s"] / replayed["wall_per_sim_s"])
    # The program starts by planning the approach (instant); the clutch reset follows on
    # the next supervisor tick, at 28 ms.
    assert station["primitive_at_end"] == "plan", "the program starts with the approach plan"


def test_the_whole_episode_against_the_floors_at_the_reference_step_and_the_step_in_use(tmp_path, capsys):
    # The episode's time limit cut short (0.05 s); a scenario with a 1.75 ms plant step
    # (the step in use), so that the 0.875 ms reference floor is measured too.
    scenario = tmp_path / "coarse.yaml"
    scenario.write_text("name: coarse\nplant: {time_step_s: 0.00175}\n")
    path = tmp_path / "svp.json"
    assert main(["--max-sim-time", "0.05", "--repeat", "1", "--scenario", str(scenario), "--json", str(path)]) == 0
    table = capsys.readouterr().out
    assert "0.875 ms (reference)" in table and "1.75 ms (in use)" in table and "the whole episode" in table
    report = json.loads(path.read_text())
    assert report["whole_episode"] and report["sim_time_s"] == pytest.approx(0.05)
    station, used, ref = report["station"], report["physics_floor"], report["physics_floor_reference"]
    assert (used["time_step_s"], ref["time_step_s"]) == (0.00175, 0.000875)
    assert (used["steps"], ref["steps"]) == (round(0.05 / 0.00175), round(0.05 / 0.000875))
    assert report["ratio_to_reference"] == pytest.approx(station["wall_per_sim_s"] / ref["wall_per_sim_s"])
    assert report["ratio"] == pytest.approx(station["wall_per_sim_s"] / used["wall_per_sim_s"])
    assert report["target_ratio"] == 1.5


def test_bad_station_vs_physics_arguments_exit_2(capsys):
    assert main(["--duration", "0"]) == 2
    assert main(["--repeat", "0"]) == 2
    assert main(["--json", "out.csv"]) == 2
    assert main(["--max-sim-time", "-1"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 4
    with pytest.raises(SystemExit) as exit_info:
        main(["--repeat", "1.5"])  # argparse: not an integer
    assert exit_info.value.code == 2
