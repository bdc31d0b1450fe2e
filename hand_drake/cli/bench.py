"""``hand-drake bench``: the station live in Meshcat, its primitives issued one at a time from
buttons in the viewer (:mod:`hand_drake.episode.bench`), what the hand senses drawn on it.

The URL is printed; the simulation advances in real time (``--realtime-rate``, 0 = as fast as
it can; ``--publish-period`` spaces the viewer's frames for a browser without a GPU) and the
viewer keeps serving until Ctrl-C (or SIGTERM): the bench then stops within one supervisor
period of simulation, even mid-primitive, prints one line and exits 0. Bad input is one line
on stderr and exit status 2.
"""

from __future__ import annotations

from hand_drake.cli.viewer_args import add_host_argument
from hand_drake.errors import require_finite_in_range

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser):
    parser.add_argument("--scenario", default="defaults",
                        help="shipped scenario name (defaults, everything) or a YAML file")
    parser.add_argument("--object", help="object on the table: a catalogue object or one of the scenario's own")
    parser.add_argument("--mode", help="grasp mode: pinch, cylindrical, spherical, tip, hook")
    parser.add_argument("--realtime-rate", type=str, default="1", metavar="R",
                        help="simulated seconds per wall second (default 1; 0: as fast as it can)")
    parser.add_argument("--publish-period", type=str, default=None, metavar="S",
                        help="simulated seconds between the viewer's frames (default: the scenario's, 1/64 s; "
                             "0.0625 lets a browser without a GPU keep up at real time)")
    add_host_argument(parser)


def run(args) -> int:
    from dataclasses import replace

    from hand_drake.cli.grasp import _check_object
    from hand_drake.station.scenario import check_publish_period_s, load_scenario, with_overrides

    rate = require_finite_in_range("--realtime-rate", args.realtime_rate, 0.0, 100.0)
    period = None if args.publish_period is None else check_publish_period_s("--publish-period", args.publish_period)
    scenario = load_scenario(args.scenario)
    hand, obj = {}, {}
    if args.mode is not None:
        hand["mode"] = args.mode
    if args.object is not None:
        obj["name"] = args.object
    scenario = with_overrides(scenario, **{k: v for k, v in (("hand", hand), ("object", obj)) if v})
    _check_object(scenario)
    viewer = replace(scenario.visualization, show_hand_state=True)
    if period is not None:
        viewer = replace(viewer, publish_period_s=period)
    scenario = replace(scenario, visualization=viewer)

    from hand_drake.episode.bench import BenchSession
    from hand_drake.station.builder import build_station
    from hand_drake.visualization import meshcat_for_cli

    meshcat = meshcat_for_cli(True, False, host=args.host, command="hand-drake bench")
    # The grasp CLI's view moved 30 cm along +y, so the table and labels stay clear of the controls panel.
    meshcat.SetCameraPose([1.15, -0.45, 0.8], [0.55, 0.3, 0.33])
    station = build_station(scenario, meshcat=meshcat, operator=True)
    session = BenchSession(station, meshcat, realtime_rate=rate, out=lambda line: print(line, flush=True))
    stopped_by = session.run(ready=lambda: print(
        "Bench ready: the buttons are in the viewer's controls panel; Ctrl-C to quit.", flush=True))
    print(f"Bench stopped ({stopped_by or 'done'}) at {session.root.get_time():.2f} s simulated.", flush=True)
    return 0
