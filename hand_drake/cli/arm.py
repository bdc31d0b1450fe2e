"""``hand-drake arm``: move the simulated PUMA 560 to a named pose or a joint vector.

The arm starts at rest in ``qz`` and moves under its 7 ms joint controller (gravity
compensation, jerk-limited trajectory). Meshcat is live by default: the URL is printed, the
move runs in real time, and afterwards the server keeps serving (the move can be replayed
from the recording in the browser) until Ctrl-C or for ``--linger`` seconds.
``--no-meshcat`` runs headless and as fast as it can.

``--scenario NAME|FILE`` runs the move on the full station of that scenario instead of the
bare arm (hand on the flange, table, object, every controller; the supervisor's
``move_arm`` primitive): it starts from the scenario's ``arm.initial_pose``.
"""

from __future__ import annotations

import math
import sys

from hand_drake.cli.viewer_args import add_host_argument
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.io import check_output_path, write_json_report

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.

MAX_DURATION_S = 600.0


def add_arguments(parser):
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--pose", metavar="NAME", help="named target pose: qz, qr, qs, qn (default qr)")
    target.add_argument("--joints-deg", metavar="D1,...,D6", help="target joint angles in degrees")
    parser.add_argument("--duration", type=str, metavar="S",
                        help="simulated time in s (default: the planned move + 0.75 s to settle)")
    parser.add_argument("--scenario", metavar="NAME|FILE",
                        help="run on the full station of this scenario (shipped name or YAML file); "
                             "default: the bare arm on the floor")
    parser.add_argument("--no-meshcat", action="store_true", help="run headless (no live viewer)")
    add_host_argument(parser)
    parser.add_argument("--record", metavar="PATH.html", help="write a Meshcat recording (static HTML) here")
    parser.add_argument("--report", metavar="PATH.json", help="write final joint errors and timing here")
    parser.add_argument("--linger", type=str, metavar="S",
                        help="with live Meshcat: keep serving this long after the move (default: until Ctrl-C)")


def parse_joints_deg(text: str):
    """``"d1,...,d6"`` → 6 angles in rad; InputError on anything else."""
    from hand_drake.puma.joint_targets import validate_joint_target

    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 6:
        raise InputError(f"--joints-deg must be 6 comma-separated angles in degrees, got {len(parts)}: {text!r}")
    values = []
    for i, part in enumerate(parts, 1):
        try:
            values.append(float(part))
        except ValueError:
            raise InputError(f"--joints-deg: joint {i} must be a number (degrees), got {part!r}") from None
    return validate_joint_target([math.radians(v) for v in values], name="--joints-deg")


def run(args) -> int:
    from hand_drake.puma.named_poses import named_pose

    # Every argument is checked before any simulation starts, so nothing is half-written.
    if args.joints_deg is not None:
        q_target, target_name = parse_joints_deg(args.joints_deg), None
    else:
        target_name = args.pose or "qr"
        q_target = named_pose(target_name)
    duration = None if args.duration is None else require_finite_in_range(
        "--duration", args.duration, 0.007, MAX_DURATION_S, unit="s")
    linger = None if args.linger is None else require_finite_in_range("--linger", args.linger, 0.0, 1e6, unit="s")
    record = None if args.record is None else check_output_path("--record", args.record, (".html",))
    report = None if args.report is None else check_output_path("--report", args.report, (".json",))
    scenario = None
    if args.scenario is not None:
        from hand_drake.station.scenario import load_scenario

        scenario = load_scenario(args.scenario)
        if duration is not None:
            raise InputError("--duration cannot be combined with --scenario (the station's move runs until the arm "
                             "is at rest on its target)")

    from hand_drake.station.arm_bench import run_arm_move
    from hand_drake.visualization import meshcat_for_cli, write_static_html

    live = not args.no_meshcat
    meshcat = meshcat_for_cli(live, record is not None, host=args.host, command="hand-drake arm")
    if scenario is None:
        result, arm = run_arm_move(q_target, duration_s=duration, meshcat=meshcat, record=meshcat is not None,
                                   realtime_rate=1.0 if live else 0.0)
        visualizer, start_name, where = arm.visualizer, "qz", ""
    else:
        from hand_drake.episode.arm_move import run_arm_move_on_station

        result, episode = run_arm_move_on_station(scenario, q_target, meshcat=meshcat, record=meshcat is not None,
                                                  realtime_rate=1.0 if live else 0.0)
        visualizer, start_name = episode.station.visualizer, scenario.arm.initial_pose
        where = f" on the station of scenario {scenario.name!r}"
    label = target_name or f"[{args.joints_deg}] deg"
    settled = "never settled" if result.settle_time_s is None else f"settled at {result.settle_time_s:.3f} s"
    print(f"hand-drake arm{where}: {start_name} -> {label}: planned {result.planned_duration_s:.3f} s, simulated "
          f"{result.sim_time_s:.3f} s in {result.wall_time_s:.3f} s ({result.real_time_factor:.1f}x real time)")
    print(f"  final joint error max {result.max_final_joint_error_rad:.2e} rad, max tracking error "
          f"{result.max_tracking_error_rad:.2e} rad, {settled}, target reached: {result.target_reached}, "
          f"torque saturated: {result.torque_saturated}")
    if record is not None:
        write_static_html(visualizer, meshcat, record)
        print(f"  wrote {record} (Meshcat recording, opens offline)")
    elif meshcat is not None:
        visualizer.StopRecording()
        visualizer.PublishRecording()
    if report is not None:
        write_json_report(report, {"command": "arm", "target_name": target_name,
                                   "scenario": None if scenario is None else scenario.name, **result.as_report()})
        print(f"  wrote {report}")
    if live:
        _linger(meshcat, linger)
    return 0


def _linger(meshcat, seconds):
    import time

    if seconds is None:
        print(f"Meshcat keeps serving at {meshcat.web_url()} (replay the move there); Ctrl-C to exit", flush=True)
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            sys.stdout.write("\n")
        return
    time.sleep(seconds)
