"""What the benchmarks share: the command-line frame of their ``main`` (:func:`benchmark_main`),
the machine they ran on, a text table, the physics floor (the station's plant stepped with
constant inputs), and argument checks.

Public tools only: ``time.perf_counter`` for wall time, ``resource.getrusage`` for memory.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import sys
import time
from dataclasses import replace

from hand_drake.errors import InputError
from hand_drake.io import check_output_path, write_json_report
from hand_drake.params.rates import Rates
from hand_drake.station.builder import build_station
from hand_drake.station.station_plant import add_station_plant

#: The plant step the targets are stated against (the thesis station's, 0.875 ms).
REFERENCE_PLANT_STEP_S = Rates().plant_time_step_s


def cpu_model() -> str:
    """The CPU's model name (lscpu's "Model name"), or the platform's processor string."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict:
    """The CPU model (lscpu's "Model name"), its core count and the software versions."""
    import numpy as np

    info = {"cpu": cpu_model(), "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__}
    try:
        from importlib.metadata import version

        info["drake"] = version("drake")
        info["ruckig"] = version("ruckig")
    except Exception:  # an uninstalled source tree: versions unknown
        pass
    return info


def peak_rss_MB() -> float:
    """Peak resident memory of this process so far (MB; Linux reports ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def format_table(header, rows) -> str:
    """Rows of strings as a left/right aligned text table (first column left)."""
    table = [tuple(header)] + [tuple(r) for r in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(header))]
    lines = []
    for k, r in enumerate(table):
        cells = [r[0].ljust(widths[0])] + [c.rjust(w) for c, w in zip(r[1:], widths[1:])]
        lines.append("  ".join(cells).rstrip())
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def machine_line(info: dict) -> str:
    versions = ", ".join(f"{k} {info[k]}" for k in ("python", "drake", "ruckig") if k in info)
    return f"machine: {info['cpu']}, {info['cores']} cores; {versions}"


def physics_floor_s_per_s(scenario, duration_s: float) -> dict:
    """The station's plant alone (:func:`~hand_drake.station.station_plant.add_station_plant`:
    the same PUMA, hand, table and object, same step and contact model) stepped for
    ``duration_s`` with constant inputs: the arm's actuation and the hand's desired state
    are what the full station applies at t = 0 (the controller's gravity hold and the
    drives' wheel angles), so the arm holds still and the object rests on its support.
    Returns the wall and CPU (this process's) time per simulated second and the step
    count."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    station = build_station(scenario)
    context = station.diagram.CreateDefaultContext()
    station.set_initial_conditions(context)
    station.diagram.ExecuteInitializationEvents(context)
    plant, hand = station.plant, station.hand
    station_plant_context = plant.GetMyContextFromRoot(context)
    arm_torque = plant.get_actuation_input_port(station.puma).Eval(station_plant_context).copy()
    hand_desired = plant.get_desired_state_input_port(hand.model_instance).Eval(station_plant_context).copy()
    hand_feedforward = plant.get_actuation_input_port(hand.model_instance).Eval(station_plant_context).copy()

    builder = DiagramBuilder()
    physics = add_station_plant(builder, scenario, station.object_spec, station.mode)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    p = physics.plant
    plant_context = p.GetMyMutableContextFromRoot(root)
    p.SetPositionsAndVelocities(plant_context, plant.GetPositionsAndVelocities(station_plant_context))
    p.get_actuation_input_port(physics.puma).FixValue(plant_context, arm_torque)
    p.get_actuation_input_port(physics.hand.model_instance).FixValue(plant_context, hand_feedforward)
    p.get_desired_state_input_port(physics.hand.model_instance).FixValue(plant_context, hand_desired)
    simulator.Initialize()
    start, cpu_start = time.perf_counter(), time.process_time()
    simulator.AdvanceTo(duration_s)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    return {"sim_time_s": duration_s, "wall_time_s": wall, "wall_per_sim_s": wall / duration_s,
            "cpu_per_sim_s": cpu / duration_s, "steps": round(duration_s / scenario.plant.time_step_s)}


def physics_floors(scenario, duration_s: float) -> dict:
    """The physics floor (:func:`physics_floor_s_per_s`) over ``duration_s`` at the
    reference plant step (0.875 ms) and at ``scenario``'s own step, measured one after the
    other: {"reference": ..., "in_use": ...}, each with its ``time_step_s``. When the
    scenario's step is the reference, the two are one measurement."""
    step = scenario.plant.time_step_s
    floors = {}
    if step != REFERENCE_PLANT_STEP_S:
        reference = replace(scenario, plant=replace(scenario.plant, time_step_s=REFERENCE_PLANT_STEP_S))
        floors["reference"] = dict(physics_floor_s_per_s(reference, duration_s), time_step_s=REFERENCE_PLANT_STEP_S)
    floors["in_use"] = dict(physics_floor_s_per_s(scenario, duration_s), time_step_s=step)
    floors.setdefault("reference", floors["in_use"])
    return floors


def positive(name: str, value, *, integer: bool = False):
    """``value`` if it is > 0 (an integer when ``integer``), else InputError naming ``--name``."""
    if integer and (isinstance(value, bool) or int(value) != value):
        raise InputError(f"--{name} must be an integer >= 1, got {value!r}")
    if not (value > 0):
        raise InputError(f"--{name} must be > 0, got {value!r}")
    return value


def fail(prog: str, error: Exception) -> int:
    sys.stderr.write(f"{prog}: error: {error}\n")
    return 2


def benchmark_parser(name: str, doc: str) -> argparse.ArgumentParser:
    """The argument parser of ``python -m hand_drake.benchmarks.<name>``, described by the
    first line of ``doc`` (the module's docstring)."""
    return argparse.ArgumentParser(prog=f"python -m hand_drake.benchmarks.{name}", description=doc.splitlines()[0])


def benchmark_main(parser: argparse.ArgumentParser, argv, prepare, run, render) -> int:
    """A benchmark's ``main``: adds ``--json PATH`` to ``parser``, parses ``argv``, checks the
    arguments (``prepare(args)`` returns the arguments of ``run``), runs ``run(*inputs)``,
    prints ``render(report)`` and writes the report as JSON when asked. An InputError from
    the checks or the run is one ``prog: error: ...`` line on stderr and exit status 2."""
    parser.add_argument("--json", metavar="PATH", help="also write the figures as JSON")
    args = parser.parse_args(argv)
    try:
        inputs = prepare(args)
        path = check_output_path("--json", args.json, (".json",)) if args.json else None
        report = run(*inputs)
    except InputError as e:
        return fail(parser.prog, e)
    print(render(report))
    if path is not None:
        write_json_report(path, report)
    return 0
