"""The full station against its physics floor:
``python -m hand_drake.benchmarks.station_vs_physics [--duration S] [--repeat 3] [--json PATH]``.

* **station**: the whole diagram of :func:`~hand_drake.station.builder.build_station`
  (plant, drives and primary sensors, hand servo, PUMA controller, tactile arrays and
  fingertip sensors, supervisor, loggers; no Meshcat) running the scenario's grasp program.
  By default the whole episode, as ``hand-drake grasp`` runs it
  (:func:`~hand_drake.episode.runner.run_episode`: until the program finishes, + 0.1 s, or
  ``--max-sim-time``; Fig. 20 on the can: reset → approach → reach → flex → closure →
  squeeze → lift → hold); with ``--duration S``, only its first S seconds;
  Wall time and this process's CPU time are both measured (on a shared machine the CPU
  time is the steadier figure);
* **physics floor**: the same plant (:func:`~hand_drake.station.station_plant.add_station_plant`)
  stepped over the same simulated time with constant inputs
  (:func:`~hand_drake.benchmarks.common.physics_floor_s_per_s`), at the reference plant step
  (0.875 ms) and at the scenario's step (one measurement when they are the same);
* **the episode's own physics**: the same plant at the scenario's step fed, step by step,
  the inputs the station gave it in a second, recorded run
  (:mod:`hand_drake.benchmarks.replayed_physics`; its final state must equal the station's
  bit for bit). It solves the episode's contacts, which the constant-input floor never
  meets.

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
from hand_drake.benchmarks.replayed_physics import advance_like_an_episode, replayed_physics_s_per_s
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, load_scenario

TARGET_RATIO = 1.5


def station_s_per_s(scenario, duration_s: float | None) -> dict:
    """Wall and CPU time of the full station per simulated second: its first ``duration_s``,
    or (None) the whole episode, advanced as :func:`~hand_drake.episode.runner.run_episode`
    advances it (:func:`~hand_drake.benchmarks.replayed_physics.advance_like_an_episode`)
    without the episode's ground-truth bookkeeping."""
    station = build_station(scenario)
    simulator = station.create_simulator()
    simulator.Initialize()
    start, cpu_start = time.perf_counter(), time.process_time()
    t, at_end = advance_like_an_episode(station, simulator, duration_s)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    return {"sim_time_s": t, "wall_time_s": wall, "wall_per_sim_s": wall / t, "cpu_per_sim_s": cpu / t,
            "primitive_at_end": at_end}


def run_benchmark(duration_s: float | None = None, repeat: int = 3, scenario=None) -> dict:
    """``duration_s`` None: the whole episode; else the station's first ``duration_s``."""
    scenario = scenario or Scenario()
    stations, floors, replays = [], [], []
    for _ in range(repeat):
        run = station_s_per_s(scenario, duration_s)
        stations.append(run)
        floors.append(physics_floors(scenario, run["sim_time_s"]))
        replays.append(replayed_physics_s_per_s(scenario, duration_s))
    station = statistics.median(r["wall_per_sim_s"] for r in stations)
    station_cpu = statistics.median(r["cpu_per_sim_s"] for r in stations)

    def floor_of(key):
        runs = [f[key] for f in floors]
        median = statistics.median(r["wall_per_sim_s"] for r in runs)
        cpu = statistics.median(r["cpu_per_sim_s"] for r in runs)
        return {"time_step_s": runs[-1]["time_step_s"], "wall_per_sim_s": median, "realtime_factor": 1.0 / median,
                "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in runs], "steps": runs[-1]["steps"],
                "ratio": station / median, "cpu_per_sim_s": cpu, "cpu_ratio": station_cpu / cpu}

    reference, in_use = floor_of("reference"), floor_of("in_use")
    replayed = statistics.median(r["wall_per_sim_s"] for r in replays)
    replayed_cpu = statistics.median(r["cpu_per_sim_s"] for r in replays)
    return {
        "machine": machine(),
        "scenario": scenario.name,
        "whole_episode": duration_s is None,
        "sim_time_s": statistics.median(r["sim_time_s"] for r in stations),
        "repeat": repeat,
        "plant_time_step_s": scenario.plant.time_step_s,
        "station": {"wall_per_sim_s": station, "realtime_factor": 1.0 / station, "cpu_per_sim_s": station_cpu,
                    "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in stations],
                    "runs_sim_time_s": [r["sim_time_s"] for r in stations],
                    "primitive_at_end": stations[-1]["primitive_at_end"]},
        "physics_floor": in_use,  # at the step in use
        "physics_floor_reference": reference,  # at 0.875 ms
        "physics_replayed": {"time_step_s": replays[-1]["time_step_s"], "wall_per_sim_s": replayed,
                             "realtime_factor": 1.0 / replayed, "cpu_per_sim_s": replayed_cpu,
                             "runs_wall_per_sim_s": [r["wall_per_sim_s"] for r in replays],
                             "steps": replays[-1]["steps"], "ratio": station / replayed,
                             "cpu_ratio": station_cpu / replayed_cpu,
                             "identical": all(r["identical"] for r in replays)},
        "ratio": in_use["ratio"],
        "ratio_to_reference": reference["ratio"],
        "target_ratio": TARGET_RATIO,
    }


def format_report(report: dict) -> str:
    s, f, ref = report["station"], report["physics_floor"], report["physics_floor_reference"]

    def ms(step):
        return f"{step * 1e3:g} ms"

    rows = [("full station", f"{s['wall_per_sim_s']:.3f}", f"{s['realtime_factor']:.2f}×", "",
             f"{s['cpu_per_sim_s']:.3f}", "")]

    def floor_row(floor, label):
        return (f"plant, constant inputs, {ms(floor['time_step_s'])} ({label})", f"{floor['wall_per_sim_s']:.3f}",
                f"{floor['realtime_factor']:.2f}×", f"{floor['ratio']:.2f}", f"{floor['cpu_per_sim_s']:.3f}",
                f"{floor['cpu_ratio']:.2f}")

    if ref["time_step_s"] != f["time_step_s"]:
        rows.append(floor_row(ref, "reference"))
    rows.append(floor_row(f, "reference and in use" if ref["time_step_s"] == f["time_step_s"] else "in use"))
    r = report["physics_replayed"]
    rows.append((f"plant, the episode's inputs replayed, {ms(r['time_step_s'])}", f"{r['wall_per_sim_s']:.3f}",
                 f"{r['realtime_factor']:.2f}×", f"{r['ratio']:.2f}", f"{r['cpu_per_sim_s']:.3f}",
                 f"{r['cpu_ratio']:.2f}"))
    what = "the whole episode" if report["whole_episode"] else "the first"
    lines = [format_table(("what", "wall s per sim s", "real time", "station / this", "CPU s per sim s",
                           "station / this (CPU)"), rows),
             f"ratio station / physics at {ms(ref['time_step_s'])}: {report['ratio_to_reference']:.2f} (target ≤ "
             f"{report['target_ratio']:g}); {what} {report['sim_time_s']:g} s simulated, median of "
             f"{report['repeat']}, plant step in use {ms(report['plant_time_step_s'])}; the program was in "
             f"{s['primitive_at_end']!r} at the end; the replay's final state "
             + ("equals the station's bit for bit" if r["identical"] else "DIFFERS from the station's"),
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
