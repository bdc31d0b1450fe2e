"""``hand-drake hand``: close the UPenn Hand on a fixed peg (the breakaway demo).

Runs :func:`hand_drake.station.hand_demo.run_hand_demo`: Meshcat live by default (the URL is
printed), headless with ``--no-meshcat``; ``--record PATH.html`` writes the Meshcat
recording, ``--report PATH.json`` the sampled report. Bad input is one line on stderr and
exit status 2, and nothing is written.

``--scenario NAME|FILE`` runs it on the full station of that scenario instead of the hand
welded to the world: the arm brings the hand to the scenario's object and the fingers wrap
round it (reset → preshape → approach → reach → flex; :mod:`hand_drake.episode.hand_close`).
``--mode``, ``--break-torque`` and ``--object`` (a catalogue name) then override the
scenario.
"""

from __future__ import annotations

import argparse

from hand_drake.cli.viewer_args import add_host_argument
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.io import check_output_path, write_json_report

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser: argparse.ArgumentParser):
    parser.add_argument("--mode", default=None,
                        help="grasp mode of Fig. 7: pinch, cylindrical, spherical, tip or hook (default cylindrical; "
                             "with --scenario, the scenario's)")
    parser.add_argument("--break-torque", type=float, default=None, metavar="N·m",
                        help="breakaway torque of every finger, N·m (default: k · default reset torque)")
    parser.add_argument("--object", default=None,
                        help="peg (default) or none; with --scenario, an object of the catalogue")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="simulated time, s (default 1; with --scenario the program sets it)")
    parser.add_argument("--scenario", metavar="NAME|FILE",
                        help="run on the full station of this scenario (shipped name or YAML file)")
    parser.add_argument("--no-meshcat", action="store_true", help="run headless (no live viewer)")
    add_host_argument(parser)
    parser.add_argument("--record", default=None, metavar="PATH.html", help="write the Meshcat recording here")
    parser.add_argument("--report", default=None, metavar="PATH.json", help="write the JSON report here")


def run(args) -> int:
    from hand_drake.station.hand_demo import HandDemoConfig, run_hand_demo
    if args.scenario is not None:
        return _run_on_station(args)
    config = HandDemoConfig(mode=args.mode or "cylindrical", break_torque_Nm=args.break_torque,
                            object=args.object or "peg", duration_s=1.0 if args.duration is None else args.duration
                            ).validated()
    record = check_output_path("--record", args.record, (".html",)) if args.record else None
    report_path = check_output_path("--report", args.report, (".json",)) if args.report else None

    from hand_drake.visualization import meshcat_for_cli

    meshcat = meshcat_for_cli(not args.no_meshcat, record is not None, host=args.host, command="hand-drake hand")
    report = run_hand_demo(config, meshcat=meshcat, record_path=record,
                           realtime_rate=0.0 if args.no_meshcat else 1.0)

    _print_fingers(report["summary"]["fingers"])
    if record is not None:
        print(f"recording: {record}")
    if report_path is not None:
        write_json_report(report_path, report)
        print(f"report: {report_path}")
    return 0


def _print_fingers(fingers: dict):
    for finger, entry in fingers.items():
        breakaway = entry["breakaway"]
        when = (f"broke away at {breakaway['time_s']:.3f} s (joint 1 {breakaway['joint_1_rad']:.3f} rad)"
                if breakaway else "did not break away")
        line = f"{finger}: τ_break {entry['break_torque_Nm']:.3f} N·m, {when}, final clutch {entry['final_clutch_state']}"
        if "tendon_torque_Nm" in entry:
            line += f", tendon {entry['tendon_torque_Nm']:.3f} N·m"
        if "eq1_tendon_torque_Nm" in entry:
            line += f" (Eq. 1 at the final motor torque: {entry['eq1_tendon_torque_Nm']:.3f} N·m)"
        print(line)


def _run_on_station(args) -> int:
    from hand_drake.station.scenario import load_scenario, with_overrides

    if args.duration is not None:
        raise InputError("--duration cannot be combined with --scenario (the program runs until the fingers have "
                         "wrapped)")
    scenario = load_scenario(args.scenario)
    hand, obj = {}, {}
    if args.mode is not None:
        hand["mode"] = args.mode
    if args.break_torque is not None:
        hand["break_torque_Nm"] = require_finite_in_range("--break-torque", args.break_torque, 0.0, 100.0, unit="N·m")
    if args.object == "none":
        obj["present"] = False
    elif args.object is not None:
        obj["name"] = args.object
    scenario = with_overrides(scenario, **{k: v for k, v in (("hand", hand), ("object", obj)) if v})
    from hand_drake.cli.grasp import _check_object

    _check_object(scenario)
    record = check_output_path("--record", args.record, (".html",)) if args.record else None
    report_path = check_output_path("--report", args.report, (".json",)) if args.report else None

    from hand_drake.episode.hand_close import run_hand_close_on_station
    from hand_drake.visualization import meshcat_for_cli

    meshcat = meshcat_for_cli(not args.no_meshcat, record is not None, host=args.host, command="hand-drake hand")
    report, episode = run_hand_close_on_station(scenario, meshcat=meshcat, record=meshcat is not None,
                                                realtime_rate=0.0 if args.no_meshcat else 1.0)
    print(f"hand-drake hand on the station of scenario {scenario.name!r}: {report['mode']} mode on "
          f"{report['object']}; flex {report['flex_outcome']}: {report['flex_detail']}")
    _print_fingers(report["fingers"])
    if record is not None:
        from hand_drake.visualization import write_static_html

        write_static_html(episode.station.visualizer, meshcat, record)
        print(f"recording: {record}")
    if report_path is not None:
        write_json_report(report_path, report)
        print(f"report: {report_path}")
    return 0
