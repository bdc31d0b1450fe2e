"""The full station against its physics floor:
``python -m hand_drake.benchmarks.station_vs_physics [--duration 5] [--repeat 3] [--json PATH]``.

* **station**: the whole diagram of :func:`~hand_drake.station.builder.build_station`
  (plant, drives, primary sensors, hand servo, PUMA controller, tactile arrays and
  fingertip sensors, supervisor, loggers; no Meshcat) running the scenario's grasp program
  — by default Fig. 20 on the can, whose first 5 s are the reset, the approach (the arm's
  joint move to the pre-grasp pose with the palm turning to the grasp mode) and the start
  of the reach along the palm normal;
* **physics floor**: the same plant (:func:`~hand_drake.station.builder.add_station_plant`)
  stepped over the same simulated time with constant inputs
  (:func:`~hand_drake.benchmarks.common.physics_floor_s_per_s`).

Both run in this process, alternately, ``--repeat`` times; the table gives the medians of
wall time per simulated second and their ratio (target: ≤ 1.25).
"""

from __future__ import annotations

import statistics
import time

from hand_drake.benchmarks.common import (benchmark_main, benchmark_parser, format_table, machine, machine_line,
                                          physics_floor_s_per_s, positive)
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, load_scenario

TARGET_RATIO = 1.25


def station_s_per_s(scenario, duration_s: float) -> dict:
    """Wall time of the full station simulating ``duration_s`` (s per simulated s)."""
    station = build_station(scenario)
    simulator = station.create_simulator()
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    wall = time.perf_counter() - start
    seq = station.supervisor.sequencer_state(station.supervisor.GetMyContextFromRoot(simulator.get_context()))
    return {"sim_time_s": duration_s, "wall_time_s": wall, "wall_per_sim_s": wall / duration_s,
            "primitive_at_end": seq.current_primitive}


def run_benchmark(duration_s: float = 5.0, repeat: int = 3, scenario=None) -> dict:
    scenario = scenario or Scenario()
    stations, floors = [], []
    for _ in range(repeat):
        floors.append(physics_floor_s_per_s(scenario, duration_s))
        stations.append(station_s_per_s(scenario, duration_s))
    station = statistics.median(r["wall_per_sim_s"] for r in stations)
    floor = statistics.median(r["wall_per_sim_s"] for r in floors)
    return {
        "machine": machine(),
        "scenario": scenario.name,
        "sim_time_s": duration_s,
        "repeat": repeat,
        "plant_time_step_s": scenario.plant.time_step_s,
        "station": {"wall_per_sim_s": station, "realtime_factor": 1.0 / station,
                    "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in stations],
                    "primitive_at_end": stations[-1]["primitive_at_end"]},
        "physics_floor": {"wall_per_sim_s": floor, "realtime_factor": 1.0 / floor,
                          "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in floors],
                          "steps": floors[-1]["steps"]},
        "ratio": station / floor,
        "target_ratio": TARGET_RATIO,
    }


def format_report(report: dict) -> str:
    s, f = report["station"], report["physics_floor"]
    rows = [("full station", f"{s['wall_per_sim_s']:.3f}", f"{s['realtime_factor']:.2f}×"),
            ("plant, constant inputs", f"{f['wall_per_sim_s']:.3f}", f"{f['realtime_factor']:.2f}×")]
    lines = [format_table(("what", "wall s per sim s", "real time"), rows),
             f"ratio station / physics: {report['ratio']:.2f} (target ≤ {report['target_ratio']:g}); "
             f"{report['sim_time_s']:g} s simulated, median of {report['repeat']}, "
             f"plant step {report['plant_time_step_s'] * 1e3:g} ms; the program was in "
             f"{s['primitive_at_end']!r} at the end",
             machine_line(report["machine"])]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("station_vs_physics", __doc__)
    parser.add_argument("--duration", type=float, default=5.0, help="simulated seconds (default 5)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each, the median is reported (default 3)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML path")

    def prepare(args):
        return positive("duration", args.duration), positive("repeat", args.repeat, integer=True), \
            load_scenario(args.scenario)

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)

if __name__ == "__main__":
    raise SystemExit(main())
