"""``hand-drake campaign``: many grasp trials over sampled parameters, locally or on Dask.

Trial parameters are sampled from the ranges in the scenario's ``campaign`` section
(objects, modes, pose offsets, yaw, mass, friction, τ_break; see
:mod:`hand_drake.station.campaign_ranges`); trial ``i`` of seed ``S`` always gets the same values.
Each trial is a whole grasp episode in its own process. Writes ``--out`` (CSV, one row per
trial: parameters, seed, status, success, failure reason, report numbers), next to it
``<stem>.timing.csv`` (wall-clock times), ``<stem>.summary.json`` (success by mode and
object) and the summary plot (``--summary``, default ``<stem>.summary.png``), and
``<out>.meta.json`` (what ``--resume`` checks). When the campaign samples the object's x
or y, ``<stem>.map.png`` shows every trial's outcome where the object stood on the table.

Exit status: 0 when every trial has a row (whether or not it grasped); 130 when
interrupted (Ctrl-C: the finished rows are kept; ``--resume`` continues); 2 on bad input
(one line on stderr, nothing written).
"""

from __future__ import annotations

import re

from hand_drake.errors import InputError
from hand_drake.io import check_output_path

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.

DASK_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")
# run_campaign's messages name its arguments; the command line's name its flags.
_FLAG_WORDING = (
    (r"^resume: ", "--resume: "),
    (r"^out_path ", "--out "),
    (r"^dask_address: ", "--dask: "),
    (r"\bnum_trials (\S+ \(now )", r"--trials \1"),
    (r"\bpass resume=True\b", "pass --resume"),
    (r"\bthe same seed, num_trials and scenario\b", "the same --seed, --trials and --scenario"),
)


def add_arguments(parser):
    parser.add_argument("--trials", required=True, metavar="N", help="number of trials")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", metavar="K", help="local trial processes at a time (default 1)")
    where.add_argument("--dask", metavar="ADDRESS",
                       help="Dask scheduler address (e.g. tcp://10.0.0.5:8786) whose workers run the trials")
    parser.add_argument("--seed", default="0", metavar="S", help="campaign seed (integer, default 0)")
    parser.add_argument("--scenario", default="defaults",
                        help="shipped scenario name (defaults, everything) or a YAML file with a campaign section")
    parser.add_argument("--out", required=True, metavar="PATH.csv", help="rows, one per trial (CSV)")
    parser.add_argument("--resume", action="store_true", help="continue the interrupted campaign at --out")
    parser.add_argument("--summary", metavar="PATH.png", help="summary plot (default: <out stem>.summary.png)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def _integer(name, text, low, high):
    """``text`` as an integer in [low, high], or InputError naming ``name``."""
    try:
        value = int(str(text).strip())
    except ValueError:
        raise InputError(f"{name} must be an integer in [{low}, {high}], got {text!r}") from None
    if not low <= value <= high:
        raise InputError(f"{name} must be an integer in [{low}, {high}], got {value}")
    return value


def check_dask_address(address: str) -> str:
    """``scheme://host:port`` (scheme one of DASK_SCHEMES) or ``host:port``."""
    match = re.fullmatch(r"(?:([a-z]+)://)?([^\s/:]+|\[[0-9a-fA-F:]+\])(?::(\d{1,5}))?", address.strip())
    ok = match is not None and (match.group(1) in DASK_SCHEMES or (match.group(1) is None and match.group(3)))
    if not ok:
        raise InputError(f"--dask must be a scheduler address like tcp://host:8786 or host:8786 "
                         f"(schemes: {', '.join(DASK_SCHEMES)}), got {address!r}")
    return address.strip()


def in_flag_terms(error):
    """``error`` (an InputError of run_campaign) worded with the command line's flags
    instead of run_campaign's argument names."""
    message = str(error)
    for pattern, flag_wording in _FLAG_WORDING:
        message = re.sub(pattern, flag_wording, message)
    return InputError(message)


def summary_paths(out):
    """(summary JSON, default summary plot) beside ``out``."""
    from pathlib import Path

    out = Path(out)
    return out.with_name(out.stem + ".summary.json"), out.with_name(out.stem + ".summary.png")


def map_path(out):
    """The success map beside ``out``: ``<stem>.map.png``."""
    from pathlib import Path

    out = Path(out)
    return out.with_name(out.stem + ".map.png")


def run(args) -> int:
    from hand_drake.campaign.runner import MAX_TRIALS, MAX_WORKERS
    from hand_drake.station.scenario import load_scenario
    from hand_drake.station.typed_yaml import to_data

    # Every argument is checked before anything is written.
    num_trials = _integer("--trials", args.trials, 1, MAX_TRIALS)
    workers = 1 if args.workers is None else _integer("--workers", args.workers, 1, MAX_WORKERS)
    dask_address = None if args.dask is None else check_dask_address(args.dask)
    seed = _integer("--seed", args.seed, 0, 2**63 - 1)
    out = check_output_path("--out", args.out, (".csv",))
    summary_json, default_plot = summary_paths(out)
    plot = check_output_path("--summary", args.summary if args.summary else default_plot, (".png",))
    scenario = load_scenario(args.scenario)

    from hand_drake.campaign.runner import run_campaign, timing_path
    from hand_drake.campaign.summary import (plot_success_map, plot_summary, sampled_region, summarize,
                                             varies_position, write_summary_json)
    try:
        result = run_campaign(to_data(scenario), scenario.campaign, num_trials=num_trials, seed=seed, out_path=out,
                              workers=workers, dask_address=dask_address, resume=args.resume,
                              progress=not args.no_progress)
    except InputError as e:
        raise in_flag_terms(e) from None
    summary = summarize(result.rows, trials_planned=num_trials)
    summary.update(seed=seed, scenario=scenario.name)
    write_summary_json(summary, summary_json)
    plot_summary(summary, plot)
    written = [str(out) + " (rows)", str(summary_json), str(plot)]
    if varies_position(scenario.campaign):
        written.append(str(plot_success_map(result.rows, map_path(out), table=scenario.table,
                                            region=sampled_region(scenario),
                                            title=f"{scenario.name}: {summary['successes']}/{summary['trials']} "
                                                  f"grasps succeeded{'' if summary['complete'] else ' (interrupted)'}"
                                                  "; tick: object yaw")))
    where = f"Dask at {dask_address}" if dask_address else f"{workers} worker{'s' if workers > 1 else ''}"
    if result.interrupted:
        print(f"hand-drake campaign: interrupted after {len(result.rows)} of {num_trials} trials; their rows are "
              f"kept in {out}; run the same command with --resume to continue")
        return 130
    rate = 100.0 * summary["success_rate"]
    print(f"hand-drake campaign: {num_trials} trials (seed {seed}, {where}, {result.ran} run now, "
          f"{result.skipped} resumed): {summary['successes']} succeeded ({rate:.1f} %)")
    for kind, count in summary["failures"].items():
        print(f"  {count:5d} × {kind}")
    print(f"  wrote {', '.join(written)}; wall-clock timings in {timing_path(out)}")
    return 0
