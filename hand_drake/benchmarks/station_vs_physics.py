"""The full station against its physics floor:
``python -m hand_drake.benchmarks.station_vs_physics [--duration S] [--repeat 3] [--json PATH]``.

* **station**: the whole diagram of :func:`~hand_drake.station.builder.build_station`
  (plant, drives and primary sensors, hand servo, PUMA controller, tactile arrays and
  fingertip sensors, supervisor, loggers; no Meshcat) running the scenario's grasp program.
  By default the whole episode, as ``hand-drake grasp`` runs it
  (:func:`~hand_drake.episode.runner.run_episode`: until the program finishes, + 0.1 s, or
  ``--max-sim-time``; Fig. 20 on the can: reset → approach → reach → flex → closure →
  squeeze → lift → hold); with ``--duration S``, only its first S seconds;
* **physics floor**: the same plant (:func:`~hand_drake.station.builder.add_station_plant`)
  stepped over the same simulated time with constant inputs
  (:func:`~hand_drake.benchmarks.common.physics_floor_s_per_s`), at the reference plant step
  (0.875 ms) and at the scenario's step (one measurement when they are the same).

All run in this process, alternately, ``--repeat`` times; the table gives the medians of
wall time per simulated second and the station's ratio to each floor (target: ≤ 1.5 against
the 0.875 ms floor).
"""

from __future__ import annotations

import statistics
import time
from dataclasses import replace

from hand_drake.benchmarks.common import (benchmark_main, benchmark_parser, format_table, machine, machine_line,
                                          physics_floors, positive)
from hand_drake.episode.runner import run_episode
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, load_scenario

TARGET_RATIO = 1.5


def station_s_per_s(scenario, duration_s: float) -> dict:
    """Wall time of the full station simulating its first ``duration_s`` (s per simulated s)."""
    station = build_station(scenario)
    simulator = station.create_simulator()
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    wall = time.perf_counter() - start
    seq = station.supervisor.sequencer_state(station.supervisor.GetMyContextFromRoot(simulator.get_context()))
    return {"sim_time_s": duration_s, "wall_time_s": wall, "wall_per_sim_s": wall / duration_s,
            "primitive_at_end": seq.current_primitive}


def station_episode_s_per_s(scenario) -> dict:
    """Wall time of the whole episode (:func:`run_episode`, build excluded), per simulated s."""
    report = run_episode(scenario).report
    return {"sim_time_s": report["sim_time_s"], "wall_time_s": report["wall_time_s"],
            "wall_per_sim_s": report["wall_time_s"] / report["sim_time_s"],
            "primitive_at_end": "finished" if report["success"] else report["failure_reason"],
            "success": report["success"]}


def run_benchmark(duration_s: float | None = None, repeat: int = 3, scenario=None) -> dict:
    """``duration_s`` None: the whole episode; else the station's first ``duration_s``."""
    scenario = scenario or Scenario()
    stations, floors = [], []
    for _ in range(repeat):
        run = station_episode_s_per_s(scenario) if duration_s is None else station_s_per_s(scenario, duration_s)
        stations.append(run)
        floors.append(physics_floors(scenario, run["sim_time_s"]))
    station = statistics.median(r["wall_per_sim_s"] for r in stations)

    def floor_of(key):
        runs = [f[key] for f in floors]
        median = statistics.median(r["wall_per_sim_s"] for r in runs)
        return {"time_step_s": runs[-1]["time_step_s"], "wall_per_sim_s": median, "realtime_factor": 1.0 / median,
                "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in runs], "steps": runs[-1]["steps"],
                "ratio": station / median}

    reference, in_use = floor_of("reference"), floor_of("in_use")
    return {
        "machine": machine(),
        "scenario": scenario.name,
        "whole_episode": duration_s is None,
        "sim_time_s": statistics.median(r["sim_time_s"] for r in stations),
        "repeat": repeat,
        "plant_time_step_s": scenario.plant.time_step_s,
        "station": {"wall_per_sim_s": station, "realtime_factor": 1.0 / station,
                    "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in stations],
                    "runs_sim_time_s": [r["sim_time_s"] for r in stations],
                    "primitive_at_end": stations[-1]["primitive_at_end"]},
        "physics_floor": in_use,  # at the step in use
        "physics_floor_reference": reference,  # at 0.875 ms
        "ratio": in_use["ratio"],
        "ratio_to_reference": reference["ratio"],
        "target_ratio": TARGET_RATIO,
    }


def format_report(report: dict) -> str:
    s, f, ref = report["station"], report["physics_floor"], report["physics_floor_reference"]

    def ms(step):
        return f"{step * 1e3:g} ms"

    rows = [("full station", f"{s['wall_per_sim_s']:.3f}", f"{s['realtime_factor']:.2f}×", "")]
    if ref["time_step_s"] != f["time_step_s"]:
        rows.append((f"plant, constant inputs, {ms(ref['time_step_s'])} (reference)", f"{ref['wall_per_sim_s']:.3f}",
                     f"{ref['realtime_factor']:.2f}×", f"{ref['ratio']:.2f}"))
    label = "reference and in use" if ref["time_step_s"] == f["time_step_s"] else "in use"
    rows.append((f"plant, constant inputs, {ms(f['time_step_s'])} ({label})", f"{f['wall_per_sim_s']:.3f}",
                 f"{f['realtime_factor']:.2f}×", f"{f['ratio']:.2f}"))
    what = "the whole episode" if report["whole_episode"] else "the first"
    lines = [format_table(("what", "wall s per sim s", "real time", "station / this"), rows),
             f"ratio station / physics at {ms(ref['time_step_s'])}: {report['ratio_to_reference']:.2f} (target ≤ "
             f"{report['target_ratio']:g}); {what} {report['sim_time_s']:g} s simulated, median of "
             f"{report['repeat']}, plant step in use {ms(report['plant_time_step_s'])}; the program was in "
             f"{s['primitive_at_end']!r} at the end",
             machine_line(report["machine"])]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("station_vs_physics", __doc__)
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="only the station's first S simulated seconds (default: the whole episode)")
    parser.add_argument("--max-sim-time", type=float, default=None, metavar="S",
                        help="end the whole episode after S simulated seconds (default: the scenario's)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each, the median is reported (default 3)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML path")

    def prepare(args):
        duration = None if args.duration is None else positive("duration", args.duration)
        repeat = positive("repeat", args.repeat, integer=True)
        scenario = load_scenario(args.scenario)
        if args.max_sim_time is not None:
            scenario = replace(scenario, max_sim_time_s=positive("max-sim-time", args.max_sim_time))
        return duration, repeat, scenario

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)

if __name__ == "__main__":
    raise SystemExit(main())
