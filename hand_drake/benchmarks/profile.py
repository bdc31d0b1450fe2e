"""Where the station's time goes, per system:
``python -m hand_drake.benchmarks.profile [--duration 5] [--json PATH]``.

Every hand_drake LeafSystem does its work in Python callbacks named ``_update`` (the
periodic update; the PUMA controller's initialisation aside), ``_sample`` (a second
periodic update: the primary sensors' sampling in the hand's drives-and-sensors system),
``_calc`` (an output computed when its inputs change: the sensors' contact digest) or
``_output`` (the fingertips' torsional friction moments, in the grips that model them).
Before the station is built, each class's callbacks are wrapped in a ``time.perf_counter``
timer keyed by :func:`callback_name` (the system's name; `` sample`` appended for
``_sample``), so the table shows, per callback: calls, total wall time, mean per call and
the share of the run. What the callbacks do not account for is the C++ side — the MultibodyPlant's
discrete step (SAP), geometry queries, contact results, the Drake primitives (Multiplexer,
MatrixGain, ZeroOrderHold, loggers) and the framework's event dispatch. It is split in two
rows: the plant's own steps, timed by replaying the run's plant inputs to the plant alone
(:mod:`hand_drake.benchmarks.replayed_physics`, after the profiled run, bit for bit), and
the rest (the framework, port evaluation, Python bindings). A scenario whose plant takes
applied forces (the fingertip torsion of a tip grip) cannot be replayed: its C++ side stays
one row.
"""

from __future__ import annotations

import functools
import time
from collections import defaultdict
from contextlib import contextmanager

from hand_drake.benchmarks.common import benchmark_main, benchmark_parser, format_table, machine, machine_line, positive
from hand_drake.benchmarks.replayed_physics import replayed_physics_s_per_s
from hand_drake.control.hand_servo import HandServo
from hand_drake.control.puma_controller import PumaController
from hand_drake.errors import InputError
from hand_drake.grasp.supervisor import Supervisor
from hand_drake.hand.soft_fingertip_torsion import SoftFingertipTorsion
from hand_drake.sensors.contact_forces import ContactDigester
from hand_drake.sensors.fingertip_force_torque import FingertipForceTorque
from hand_drake.sensors.tactile_array import TactileArray
from hand_drake.station import hand_systems
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, load_scenario


def leaf_system_classes() -> list:
    """The hand_drake LeafSystem classes a station holds."""
    classes = [HandServo, PumaController, Supervisor, FingertipForceTorque, TactileArray, ContactDigester,
               SoftFingertipTorsion]
    classes += [c for c in vars(hand_systems).values()
                if isinstance(c, type) and hasattr(c, "_update") and c not in classes]
    return classes


CALLBACKS = {"_update": "", "_sample": " sample", "_calc": "", "_output": " output"}  # callback -> suffix of its name


def callback_name(system, callback) -> str:
    """The name a callback's calls are filed under: the system's name, with `` sample``
    for its ``_sample``."""
    return system.get_name() + CALLBACKS[callback.__name__]


@contextmanager
def wrapped_updates(wrap):
    """While active, every callback of :data:`CALLBACKS` of each of
    :func:`leaf_system_classes` is replaced by ``wrap(original)`` (a function of
    ``(self, context, *args)``; file its calls under ``callback_name(self, original)``);
    restored afterwards."""
    originals = {(cls, name): cls.__dict__[name] for cls in leaf_system_classes() for name in CALLBACKS
                 if name in cls.__dict__}
    for (cls, name), original in originals.items():
        setattr(cls, name, functools.wraps(original)(wrap(original)))
    try:
        yield
    finally:
        for (cls, name), original in originals.items():
            setattr(cls, name, original)


@contextmanager
def timed_updates():
    """While active, every callback of :func:`leaf_system_classes` adds its wall time to
    the yielded {callback_name: [calls, seconds]}."""
    totals = defaultdict(lambda: [0, 0.0])

    def wrap(original):
        def timed(self, *args, **kwargs):
            start = time.perf_counter()
            try:
                return original(self, *args, **kwargs)
            finally:
                entry = totals[callback_name(self, original)]
                entry[0] += 1
                entry[1] += time.perf_counter() - start
        return timed

    with wrapped_updates(wrap):
        yield totals


def _group(name: str) -> str:
    """Systems of one kind share a row: the 10 tactile arrays, the 3 fingertip sensors."""
    if name.endswith("_tactile"):
        return "tactile arrays"
    if name.endswith("_tip_ft"):
        return "fingertip force/moment"
    return name


def run_benchmark(duration_s: float = 5.0, scenario=None) -> dict:
    scenario = scenario or Scenario()
    with timed_updates() as totals:
        station = build_station(scenario)
        simulator = station.create_simulator()
        simulator.Initialize()
        for entry in totals.values():  # initialisation is not the run
            entry[0], entry[1] = 0, 0.0
        start = time.perf_counter()
        simulator.AdvanceTo(duration_s)
        wall = time.perf_counter() - start
    rows = defaultdict(lambda: {"systems": 0, "calls": 0, "seconds": 0.0})
    for name, (calls, seconds) in totals.items():
        row = rows[_group(name)]
        row["systems"] += 1
        row["calls"] += calls
        row["seconds"] += seconds
    python = sum(r["seconds"] for r in rows.values())
    systems = {name: dict(r, us_per_call=(r["seconds"] / r["calls"] * 1e6 if r["calls"] else 0.0),
                          share=r["seconds"] / wall, seconds_per_sim_s=r["seconds"] / duration_s)
               for name, r in sorted(rows.items(), key=lambda kv: -kv[1]["seconds"])}
    try:
        replay = replayed_physics_s_per_s(scenario, duration_s)
    except InputError:  # the plant takes applied forces: not replayable
        replay = None
    plant_step = None if replay is None else {"seconds": replay["wall_time_s"], "identical": replay["identical"]}
    return {"machine": machine(), "scenario": scenario.name, "sim_time_s": duration_s, "wall_time_s": wall,
            "wall_per_sim_s": wall / duration_s, "python_callbacks_s": python,
            "cpp_and_framework_s": wall - python, "plant_step_replayed": plant_step, "systems": systems}


def format_report(report: dict) -> str:
    rows = [(name, f"{r['systems']}", f"{r['calls']}", f"{r['us_per_call']:.1f}", f"{r['seconds']:.3f}",
             f"{100 * r['share']:.1f} %") for name, r in report["systems"].items()]
    rest, wall = report["cpp_and_framework_s"], report["wall_time_s"]
    plant = report["plant_step_replayed"]
    if plant is None:
        rows.append(("C++: plant step, geometry, primitives, dispatch", "", "", "", f"{rest:.3f}",
                     f"{100 * rest / wall:.1f} %"))
    else:
        rows.append(("C++: plant step (its inputs replayed alone)", "", "", "", f"{plant['seconds']:.3f}",
                     f"{100 * plant['seconds'] / wall:.1f} %"))
        rows.append(("C++ and bindings: framework, ports, primitives", "", "", "", f"{rest - plant['seconds']:.3f}",
                     f"{100 * (rest - plant['seconds']) / wall:.1f} %"))
    lines = [format_table(("system", "n", "calls", "µs/call", "s", "share"), rows),
             f"{report['sim_time_s']:g} s simulated in {report['wall_time_s']:.2f} s wall "
             f"({report['wall_per_sim_s']:.3f} s per simulated s); Python callbacks "
             f"{report['python_callbacks_s']:.2f} s",
             machine_line(report["machine"])]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("profile", __doc__)
    parser.add_argument("--duration", type=float, default=5.0, help="simulated seconds (default 5)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML path")

    def prepare(args):
        return positive("duration", args.duration), load_scenario(args.scenario)

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)

if __name__ == "__main__":
    raise SystemExit(main())
