"""Real-time factor and peak memory of a whole grasp episode:
``python -m hand_drake.benchmarks.episode [--runs 3] [--scenario defaults] [--json PATH]``.

Each run is :func:`~hand_drake.episode.runner.run_episode` on the scenario (by default the
Fig. 20 grasp of the can: reset → approach → reach → flex → closure → squeeze → lift →
hold), headless (no Meshcat), in a fresh Python process of its own, one after the other,
so that each has one core and starts cold, as ``hand-drake grasp`` does. Per run it
records the simulated time, the wall time of the simulation (the build is separate), the
CPU time of the episode (build and simulation), and the process's peak resident memory
(``resource.getrusage(RUSAGE_SELF).ru_maxrss``, build included), and then, in the same
process, the physics floor over the episode's simulated time: its plant stepped with
constant inputs (:func:`~hand_drake.benchmarks.common.physics_floors`) at the reference
step (0.875 ms) and at the scenario's (one measurement when they are the same). The table
gives the median real-time factor (simulated s per wall s; target ≥ 2), the median wall s
per simulated s of the episode and of each floor and their ratio (target ≤ 1.5 against the
0.875 ms floor), and the largest peak memory (target < 1 GB).
"""

from __future__ import annotations

import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from multiprocessing import get_context

from hand_drake.benchmarks.common import (benchmark_main, benchmark_parser, format_table, machine, machine_line,
                                          peak_rss_MB, physics_floors, positive)
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, load_scenario

TARGET_REALTIME_FACTOR = 2.0
TARGET_PEAK_MEMORY_MB = 1024.0
TARGET_FLOOR_RATIO = 1.5


def one_episode(scenario) -> dict:
    """Runs one episode in this process; its timings, outcome and peak memory."""
    cpu_start = time.process_time()
    report = run_episode(scenario).report
    run = {"success": report["success"], "failure_reason": report["failure_reason"],
           "sim_time_s": report["sim_time_s"], "wall_time_s": report["wall_time_s"],
           "build_time_s": report["build_time_s"], "realtime_factor": report["realtime_factor"],
           "cpu_time_s": time.process_time() - cpu_start, "peak_rss_MB": peak_rss_MB()}
    floors = physics_floors(scenario, report["sim_time_s"])
    run["floor_wall_per_sim_s"] = {key: f["wall_per_sim_s"] for key, f in floors.items()}
    run["floor_time_step_s"] = {key: f["time_step_s"] for key, f in floors.items()}
    return run


def run_benchmark(runs: int = 3, scenario=None) -> dict:
    scenario = scenario or Scenario()
    results = []
    for _ in range(runs):
        # A fresh process per run (spawned, so nothing is inherited from this one).
        with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool:
            results.append(pool.submit(one_episode, scenario).result())
    factors = [r["realtime_factor"] for r in results]
    station = statistics.median(r["wall_time_s"] / r["sim_time_s"] for r in results)
    floors = {key: {"time_step_s": results[-1]["floor_time_step_s"][key],
                    "wall_per_sim_s": statistics.median(r["floor_wall_per_sim_s"][key] for r in results)}
              for key in ("reference", "in_use")}
    for floor in floors.values():
        floor["ratio"] = station / floor["wall_per_sim_s"]
    return {
        "machine": machine(),
        "scenario": scenario.name,
        "runs": results,
        "median_realtime_factor": statistics.median(factors),
        "median_wall_per_sim_s": station,
        "plant_time_step_s": scenario.plant.time_step_s,
        "physics_floor_reference": floors["reference"],  # at 0.875 ms
        "physics_floor": floors["in_use"],  # at the step in use
        "target_floor_ratio": TARGET_FLOOR_RATIO,
        "median_cpu_time_s": statistics.median(r["cpu_time_s"] for r in results),
        "peak_rss_MB": max(r["peak_rss_MB"] for r in results),
        "target_realtime_factor": TARGET_REALTIME_FACTOR,
        "target_peak_rss_MB": TARGET_PEAK_MEMORY_MB,
    }


def format_report(report: dict) -> str:
    rows = [(f"run {i + 1}", "yes" if r["success"] else "no", f"{r['sim_time_s']:.2f}", f"{r['wall_time_s']:.2f}",
             f"{r['realtime_factor']:.2f}×", f"{r['build_time_s']:.2f}", f"{r['peak_rss_MB']:.0f}")
            for i, r in enumerate(report["runs"])]
    lines = [format_table(("episode", "success", "sim s", "wall s", "real time", "build s", "peak MB"), rows),
             f"median real-time factor {report['median_realtime_factor']:.2f}× (target ≥ "
             f"{report['target_realtime_factor']:g}×); peak memory {report['peak_rss_MB']:.0f} MB (target < "
             f"{report['target_peak_rss_MB']:.0f} MB); scenario {report['scenario']!r}",
             _floor_line(report),
             machine_line(report["machine"])]
    failures = {r["failure_reason"] for r in report["runs"] if not r["success"]}
    if failures:
        lines.insert(1, "failed: " + "; ".join(sorted(failures)))
    return "\n".join(lines)


def _floor_line(report: dict) -> str:
    ref, used = report["physics_floor_reference"], report["physics_floor"]
    text = (f"median wall s per simulated s {report['median_wall_per_sim_s']:.3f}; physics floor "
            f"{ref['wall_per_sim_s']:.3f} at {ref['time_step_s'] * 1e3:g} ms: ratio {ref['ratio']:.2f} (target ≤ "
            f"{report['target_floor_ratio']:g})")
    if used["time_step_s"] != ref["time_step_s"]:
        text += (f"; {used['wall_per_sim_s']:.3f} at the {used['time_step_s'] * 1e3:g} ms step in use: ratio "
                 f"{used['ratio']:.2f}")
    return text


def main(argv=None) -> int:
    parser = benchmark_parser("episode", __doc__)
    parser.add_argument("--runs", type=int, default=3, help="episodes, each in its own process (default 3)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML path")
    parser.add_argument("--max-sim-time", type=float, default=None, metavar="S",
                        help="end each episode after S simulated seconds (default: the scenario's)")

    def prepare(args):
        positive("runs", args.runs, integer=True)
        scenario = load_scenario(args.scenario)
        if args.max_sim_time is not None:
            scenario = replace(scenario, max_sim_time_s=positive("max-sim-time", args.max_sim_time))
        return args.runs, scenario

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)

if __name__ == "__main__":
    raise SystemExit(main())
