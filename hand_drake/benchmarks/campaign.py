"""Campaign throughput on 1 and 2 local workers: ``python -m hand_drake.benchmarks.campaign``.

Runs the same campaign (``--trials`` trials sampled from the scenario's ``campaign``
section, seed 0) once with one worker and once with two, and reports trials per minute
of wall time and the ratio (target: 2 workers ≥ 1.7× 1 worker), with the mean
wall time per trial process (interpreter start, imports, station build, simulation).
By default trials are short (``--sim-time`` 2 s of simulated time, the reset and the
start of the approach), so that the benchmark takes a minute; ``--full`` runs the
scenario's whole episodes instead. Also checks that both runs wrote identical rows.
The machine's load average is recorded before and after, and the CPU time the trial
processes used: other jobs on the same cores lower the ratio, which then shows as fewer
than two cores busy with the same CPU time per trial.
"""

from __future__ import annotations

import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from hand_drake.benchmarks.common import benchmark_main, benchmark_parser, cpu_model
from hand_drake.campaign.runner import read_rows, run_campaign, timing_path
from hand_drake.campaign.trial import TIMING_FIELDS
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.station.scenario import load_scenario
from hand_drake.station.typed_yaml import to_data


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _campaign(scenario, num_trials: int, workers: int, out: Path) -> dict:
    """Runs the campaign; its wall time, rows, mean trial-process wall time and the CPU
    time of its trial processes."""
    cpu_start, start = _children_cpu_s(), time.perf_counter()
    result = run_campaign(to_data(scenario), scenario.campaign, num_trials=num_trials, seed=0, out_path=out,
                          workers=workers, progress=False)
    wall, cpu = time.perf_counter() - start, _children_cpu_s() - cpu_start
    timings = read_rows(timing_path(out), TIMING_FIELDS)
    process_wall = [float(t["process_wall_s"]) for t in timings if t["process_wall_s"]]
    return {"workers": workers, "wall_s": wall, "trials_per_minute": 60.0 * num_trials / wall,
            "mean_trial_process_s": sum(process_wall) / max(1, len(process_wall)),
            "cpu_s_per_trial": cpu / num_trials, "cores_used": cpu / wall, "rows": result.rows}


def run_benchmark(num_trials: int = 12, sim_time_s: float | None = 2.0, scenario_name: str = "defaults") -> dict:
    """The figures as a dict (see the module docstring); ``sim_time_s=None`` keeps the
    scenario's ``max_sim_time_s``."""
    from dataclasses import replace

    scenario = load_scenario(scenario_name)
    if sim_time_s is not None:
        scenario = replace(scenario, max_sim_time_s=sim_time_s)
    load_before = os.getloadavg()
    runs = {}
    with tempfile.TemporaryDirectory(prefix="hand_drake_campaign_bench_") as tmp:
        for workers in (1, 2):
            runs[workers] = _campaign(scenario, num_trials, workers, Path(tmp) / f"w{workers}.csv")
    one, two = runs[1], runs[2]
    return {
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(), "python": sys.version.split()[0],
                    "load_average_before": list(load_before), "load_average_after": list(os.getloadavg())},
        "trials": num_trials,
        "scenario": scenario.name,
        "sim_time_per_trial_s": scenario.max_sim_time_s,
        "one_worker": {k: v for k, v in one.items() if k != "rows"},
        "two_workers": {k: v for k, v in two.items() if k != "rows"},
        "speedup": two["trials_per_minute"] / one["trials_per_minute"],
        "target_speedup": 1.7,
        "rows_identical": one["rows"] == two["rows"],
    }


def format_table(report: dict) -> str:
    lines = [f"campaign of {report['trials']} trials ({report['scenario']}, "
             f"≤ {report['sim_time_per_trial_s']:g} s simulated each)"]
    for key in ("one_worker", "two_workers"):
        r = report[key]
        lines.append(f"  {r['workers']} worker{'s' if r['workers'] > 1 else ' '}: {r['wall_s']:7.1f} s wall, "
                     f"{r['trials_per_minute']:6.1f} trials/min, {r['mean_trial_process_s']:.2f} s wall and "
                     f"{r['cpu_s_per_trial']:.2f} s CPU per trial process, {r['cores_used']:.2f} cores busy")
    lines.append(f"  speedup {report['speedup']:.2f}× (target ≥ {report['target_speedup']:g}×); rows identical: "
                 f"{report['rows_identical']}")
    m = report["machine"]
    before, after = (", ".join(f"{x:.2f}" for x in m[k]) for k in ("load_average_before", "load_average_after"))
    lines.append(f"machine: {m['cpu']}, {m['cores']} cores, Python {m['python']}; load average {before} before, "
                 f"{after} after")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("campaign", __doc__)
    parser.add_argument("--trials", type=int, default=12, help="trials per campaign (default 12)")
    length = parser.add_mutually_exclusive_group()
    length.add_argument("--sim-time", type=float, default=2.0, metavar="S",
                        help="simulated seconds per trial (default 2: short trials)")
    length.add_argument("--full", action="store_true", help="whole episodes (the scenario's max_sim_time_s)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML file")

    def prepare(args):
        if not 1 <= args.trials <= 10_000:
            raise InputError(f"--trials must be an integer in [1, 10000], got {args.trials}")
        sim_time = None if args.full else require_finite_in_range("--sim-time", args.sim_time, 0.01, 3600.0, unit="s")
        return args.trials, sim_time, args.scenario

    return benchmark_main(parser, argv, prepare, run_benchmark, format_table)

if __name__ == "__main__":
    raise SystemExit(main())
