"""``hand-drake grasp``: one coordinated PUMA 560 + UPenn Hand grasp (the Fig. 20 program).

Exit status: 0 when the object was grasped, lifted and held; 1 when the grasp failed (the
reason is printed and reported); 2 on bad input (one line on stderr, nothing written).
"""

from __future__ import annotations

from hand_drake.cli.viewer_args import add_host_argument
from hand_drake.episode.summary import summary_text
from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.io import check_output_path, write_json_report

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser):
    parser.add_argument("--scenario", default="defaults",
                        help="shipped scenario name (defaults, everything) or a YAML file")
    parser.add_argument("--object", help="object to grasp: a catalogue object or one of the scenario's own (hand-drake objects "
                             "lists them; default: the mode's own object)")
    parser.add_argument("--mode", help="grasp mode: pinch, cylindrical, spherical, tip, hook")
    parser.add_argument("--break-torque", type=str, metavar="N·m", help="breakaway torque τ_break")
    parser.add_argument("--approach-angle", type=str, metavar="DEG", help="first approach angle")
    parser.add_argument("--seed", type=str, help="scenario seed (integer)")
    parser.add_argument("--mass", type=str, metavar="KG", help="override the object's mass")
    parser.add_argument("--friction", type=str, help="override the object's friction coefficient")
    parser.add_argument("--force-overweight", action="store_true",
                        help="allow an object heavier than the payload left by the hand (0.5 kg)")
    parser.add_argument("--no-meshcat", action="store_true", help="run headless")
    add_host_argument(parser)
    parser.add_argument("--record", metavar="PATH.html", help="write a Meshcat recording (static HTML)")
    parser.add_argument("--report", metavar="PATH.json", help="write the JSON report")
    parser.add_argument("--plot", metavar="PATH.png", help="plot joint angles, torques, forces")
    parser.add_argument("--linger", type=str, metavar="S", default=None,
                        help="with Meshcat: keep serving this many seconds after the grasp (default: until Ctrl-C)")


def _number(name, text, low=None, high=None, unit=""):
    return require_finite_in_range(name, text, low, high, unit=unit)


def scenario_from_args(args):
    """The scenario the arguments describe (InputError on any bad value)."""
    from hand_drake.station.scenario import load_scenario, with_overrides

    scenario = load_scenario(args.scenario)
    obj, hand, program = {}, {}, {}
    if args.object is not None:
        obj["name"] = args.object
    if args.mass is not None:
        obj["mass_kg"] = _number("--mass", args.mass, 0.001, 50.0, "kg")
    if args.friction is not None:
        obj["friction"] = _number("--friction", args.friction, 0.0, 5.0)
    if args.force_overweight:
        obj["force_overweight"] = True
    if args.mode is not None:
        hand["mode"] = args.mode
    if args.break_torque is not None:
        hand["break_torque_Nm"] = _number("--break-torque", args.break_torque, 0.0, 100.0, "N·m")
    if args.approach_angle is not None:
        program["approach_angle_deg"] = _number("--approach-angle", args.approach_angle, -180.0, 180.0, "deg")
    if args.seed is not None:
        from dataclasses import replace

        try:
            seed = int(args.seed)
        except ValueError:
            raise InputError(f"--seed must be an integer, got {args.seed!r}") from None
        scenario = replace(scenario, seed=seed)
    scenario = with_overrides(scenario, **{k: v for k, v in (("object", obj), ("hand", hand), ("program", program)) if v})
    _check_object(scenario)
    return scenario


def _check_object(scenario):
    """Validates the object and mode choices before any simulation starts."""
    from hand_drake.params.upenn_hand import grasp_mode_palm_angle

    scenario.object_spec()
    if scenario.hand.mode is not None:
        grasp_mode_palm_angle(scenario.hand.mode)
    if scenario.hand.break_torque_Nm is not None:
        from hand_drake.hand.breakaway_clutch import check_break_torque
        from hand_drake.params.upenn_hand import UPennHandParams

        check_break_torque(UPennHandParams(), scenario.hand.break_torque_Nm)


def run(args) -> int:
    scenario = scenario_from_args(args)
    record = check_output_path("--record", args.record, (".html",)) if args.record else None
    report_path = check_output_path("--report", args.report, (".json",)) if args.report else None
    plot_path = check_output_path("--plot", args.plot, (".png",)) if args.plot else None
    linger = None if args.linger is None else _number("--linger", args.linger, 0.0, 86400.0, "s")

    from hand_drake.episode.runner import run_episode
    from hand_drake.visualization import meshcat_for_cli, write_static_html

    meshcat = meshcat_for_cli(not args.no_meshcat, record is not None, host=args.host, command="hand-drake grasp")
    if meshcat is not None:
        meshcat.SetCameraPose([1.15, -0.75, 0.8], [0.55, 0.0, 0.33])
    result = run_episode(scenario, meshcat=meshcat, record=record is not None or not args.no_meshcat,
                         realtime_rate=0.0 if args.no_meshcat else 1.0)
    report = result.report
    print(summary_text(report))
    if record is not None:
        write_static_html(result.station.visualizer, meshcat, record)
        print(f"  wrote {record} (Meshcat recording, opens offline)")
    elif meshcat is not None:
        result.station.visualizer.StopRecording()
        result.station.visualizer.PublishRecording()
    if report_path is not None:
        write_json_report(report_path, report)
        print(f"  wrote {report_path}")
    if plot_path is not None:
        from hand_drake.episode.plotting import plot_episode

        plot_episode(result, plot_path)
        print(f"  wrote {plot_path}")
    if not args.no_meshcat:
        _linger(linger)
    return 0 if report["success"] else 1


def _linger(seconds):
    import time

    try:
        if seconds is None:
            print("  Meshcat keeps serving; press Ctrl-C to quit.", flush=True)
            while True:
                time.sleep(1.0)
        time.sleep(seconds)
    except KeyboardInterrupt:
        pass

