"""Cost of one PUMA controller tick (the 7 ms update), by motion phase:
``python -m hand_drake.benchmarks.puma_tick [--duration 10] [--repeat 5] [--json PATH]``.

The default grasp (or ``--scenario``) runs on the station for ``--duration`` simulated
seconds while every tick of the PUMA controller is recorded: its time, its inputs
(measured state, the ArmCommand, the optional panic inputs), its discrete state before
and after, and the wall time of its update callback (``time.perf_counter``) as the
station ran it. The recorded ticks are then replayed on a context of their own (state
and inputs set back, the update callback timed again), in their recorded order,
``--repeat`` passes over all of them (so that what the controller keeps from one tick to
the next is what the previous tick left, as in the station); the fastest pass of each
tick counts, which takes out most of the noise of a shared machine. The table gives the
median, 90th percentile and largest µs per tick, as run and as replayed, per motion
phase after the tick:

* line: along a Cartesian line (``LINE``, ``STOP_LINE``): closed-form IK, tool Jacobians;
* joint: jerk-limited joint-space motion (``JOINT``, ``LINE_JOIN``);
* stop: braking or holding in joint space (``STOP_JOINT``).

Every replayed tick's new state is compared with the recorded one: ``identical`` says
the replay reproduced the station's ticks bit for bit (no state hidden outside the
Context changes a tick's result). The tick that starts a line also scans its reach (tens
of IK solutions), which shows in the largest figure of the line or joint row.
"""

from __future__ import annotations

import statistics
import time
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue

from hand_drake.benchmarks.common import benchmark_main, benchmark_parser, format_table, machine, machine_line, positive
from hand_drake.control.puma_controller import MotionPhase, PumaController
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, load_scenario

# Motion phase after the tick -> the row it is reported in.
PHASE_GROUPS = {MotionPhase.LINE: "line", MotionPhase.STOP_LINE: "line", MotionPhase.JOINT: "joint",
                MotionPhase.LINE_JOIN: "joint", MotionPhase.STOP_JOINT: "stop"}


@dataclass
class RecordedTick:
    """One controller update as the station ran it: time (s), the value of each input
    port (None when not connected; the ArmCommand object for ``arm_command``), and the
    discrete state groups before and after."""

    time_s: float
    inputs: list
    before: list
    after: list
    station_s: float  # wall time of the update as the station ran it


@contextmanager
def recorded_ticks():
    """While active, every PumaController update is recorded; yields (list of
    RecordedTick, list holding the controller)."""
    original = PumaController.__dict__["_update"]
    ticks, controllers = [], []

    def recording(self, context, discrete_state):
        if not controllers:
            controllers.append(self)
        inputs = []
        for i in range(self.num_input_ports()):
            port = self.get_input_port(i)
            if not port.HasValue(context):
                inputs.append(None)
            elif port.get_name() == "arm_command":
                inputs.append(port.Eval(context))
            else:
                inputs.append(np.array(port.Eval(context)))
        before = _groups(context.get_discrete_state())
        start = time.perf_counter()
        original(self, context, discrete_state)
        station_s = time.perf_counter() - start
        ticks.append(RecordedTick(context.get_time(), inputs, before, _groups(discrete_state), station_s))

    PumaController._update = recording
    try:
        yield ticks, controllers
    finally:
        PumaController._update = original


def _groups(discrete_state) -> list:
    return [discrete_state.get_vector(i).CopyToVector() for i in range(discrete_state.num_groups())]


def record(scenario, duration_s: float):
    """(controller, ticks) of the station running ``scenario`` for ``duration_s``."""
    with recorded_ticks() as (ticks, controllers):
        station = build_station(scenario)
        simulator = station.create_simulator()
        simulator.Initialize()
        simulator.AdvanceTo(duration_s)
    return controllers[0], ticks


def replay(controller, ticks, repeat: int):
    """(fastest seconds per tick, whether every replay reproduced the recorded state).

    The ticks are replayed in their recorded order ``repeat`` times over (not each tick
    ``repeat`` times in a row), so that what the controller keeps between ticks (its last
    line, the last point of it) is what the station's previous tick left, never the same
    tick's own result."""
    context = controller.CreateDefaultContext()
    seconds, identical = [float("inf")] * len(ticks), True
    for _ in range(repeat):
        for k, tick in enumerate(ticks):
            context.SetTime(tick.time_s)
            for i, value in enumerate(tick.inputs):
                if value is not None:
                    port = controller.get_input_port(i)
                    port.FixValue(context, AbstractValue.Make(value) if port.get_name() == "arm_command" else value)
            for i, value in enumerate(tick.before):
                context.get_mutable_discrete_state(i).SetFromVector(value)
            state = context.get_discrete_state().Clone()
            start = time.perf_counter()
            controller._update(context, state)
            seconds[k] = min(seconds[k], time.perf_counter() - start)
            identical = identical and all(np.array_equal(a, b) for a, b in zip(_groups(state), tick.after))
    return seconds, identical


def _summary(us: list) -> dict:
    us = sorted(us)
    if not us:
        return {"median_us": None, "p90_us": None, "max_us": None}
    return {"median_us": statistics.median(us), "p90_us": us[min(len(us) - 1, int(0.9 * len(us)))],
            "max_us": us[-1]}


def run_benchmark(duration_s: float = 10.0, repeat: int = 5, scenario=None) -> dict:
    scenario = scenario or Scenario()
    controller, ticks = record(scenario, duration_s)
    replayed, identical = replay(controller, ticks, repeat)
    phase_index = controller._groups["phase"]
    groups = [PHASE_GROUPS[MotionPhase(int(tick.after[phase_index][0]))] for tick in ticks]
    phases = {}
    for name in ("line", "joint", "stop"):
        members = [k for k, group in enumerate(groups) if group == name]
        phases[name] = {"ticks": len(members),
                        "station": _summary([ticks[k].station_s * 1e6 for k in members]),
                        "replay": _summary([replayed[k] * 1e6 for k in members])}
    return {"machine": machine(), "scenario": scenario.name, "sim_time_s": duration_s, "repeat": repeat,
            "ticks": len(ticks), "identical": identical, "phases": phases,
            "station_mean_us": 1e6 * sum(t.station_s for t in ticks) / len(ticks)}


def format_report(report: dict) -> str:
    def cells(r):
        return tuple("-" if r[k] is None else f"{r[k]:.0f}" for k in ("median_us", "p90_us", "max_us"))

    rows = [(name, f"{r['ticks']}", *cells(r["station"]), *cells(r["replay"]))
            for name, r in report["phases"].items()]
    header = ("phase", "ticks", "station median µs", "p90", "max", "replay median µs", "p90", "max")
    lines = [format_table(header, rows),
             f"{report['ticks']} ticks in {report['sim_time_s']:g} s of scenario {report['scenario']!r} (station: "
             f"as it ran, mean {report['station_mean_us']:.0f} µs; replay: fastest of {report['repeat']} each); "
             f"replay identical to the station's ticks: {'yes' if report['identical'] else 'NO'}",
             machine_line(report["machine"])]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("puma_tick", __doc__)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated seconds recorded (default 10)")
    parser.add_argument("--repeat", type=int, default=5, help="replay passes over the ticks, each tick's fastest counts (default 5)")
    parser.add_argument("--scenario", default="defaults", help="shipped scenario name or YAML path")

    def prepare(args):
        return (positive("duration", args.duration), positive("repeat", args.repeat, integer=True),
                load_scenario(args.scenario))

    return benchmark_main(parser, argv, prepare, run_benchmark, format_report)


if __name__ == "__main__":
    raise SystemExit(main())
