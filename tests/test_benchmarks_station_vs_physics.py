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
    # The program starts by planning the approach (instant); the clutch reset follows on
    # the next supervisor tick, at 28 ms.
    assert station["primitive_at_end"] == "plan", "the program starts with the approach plan"


def test_bad_station_vs_physics_arguments_exit_2(capsys):
    assert main(["--duration", "0"]) == 2
    assert main(["--repeat", "0"]) == 2
    assert main(["--json", "out.csv"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 3
    with pytest.raises(SystemExit) as exit_info:
        main(["--repeat", "1.5"])  # argparse: not an integer
    assert exit_info.value.code == 2
