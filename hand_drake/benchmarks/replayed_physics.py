"""The episode's own physics: the station's plant stepped alone, fed at every plant step with
the inputs the full station gave it (issue 13, item 5).

The physics floor of :func:`~hand_drake.benchmarks.common.physics_floor_s_per_s` steps the
plant with constant inputs, so the arm holds still and the hand touches nothing. A grasp has
contacts that the floor never solves: fingers on the object, the object on the table, links
against limits. Replaying the station's own inputs measures the plant's share of an episode
exactly:

1. The station runs its program. A monitor records the plant's connected vector inputs at
   every plant step: the PUMA's actuation, and the hand's actuation and desired state. These
   are the values the plant's step at that instant reads.
2. A plant-only diagram (:func:`~hand_drake.station.station_plant.add_station_plant`) starts
   from the station's initial plant state. It is fed the recorded inputs from
   ``TrajectorySource`` systems holding zero-order-hold samples, evaluated in C++, so no
   Python runs per step. It is stepped over the same simulated time and timed.
3. Its final state must equal the station's bit for bit (``identical``). If it does, the
   replay computed exactly the plant steps of the episode.

Scenarios that apply spatial forces to the plant (the fingertip torsion of the tip, egg and
hammer grasps) are refused: their abstract input cannot be replayed from a trajectory.
"""

from __future__ import annotations

import time

import numpy as np

from hand_drake.episode.runner import advance_episode
from hand_drake.errors import InputError
from hand_drake.station.builder import build_station
from hand_drake.station.station_plant import add_station_plant


def advance_like_an_episode(station, simulator, duration_s: float | None) -> tuple[float, str]:
    """Advances ``simulator`` as :func:`~hand_drake.episode.runner.run_episode` does
    (:func:`~hand_drake.episode.runner.advance_episode`); with ``duration_s``, exactly that
    long in one call instead. Returns the simulated time reached (s) and the primitive
    running at the end ("finished" once the program ended)."""
    if duration_s is None:
        t, seq, _ = advance_episode(station, simulator)
        return t, "finished" if seq.finished else seq.current_primitive
    simulator.AdvanceTo(duration_s)
    supervisor_context = station.supervisor.GetMyContextFromRoot(simulator.get_context())
    return duration_s, station.supervisor.sequencer_state(supervisor_context).current_primitive


def _replayable_inputs(plant, plant_context) -> list:
    """The plant's connected input ports the replay feeds: every vector input. The geometry
    query comes from the replay's own SceneGraph; any other connected abstract input is
    refused."""
    ports = []
    for i in range(plant.num_input_ports()):
        port = plant.get_input_port(i)
        if port.get_index() == plant.get_geometry_query_input_port().get_index() or not port.HasValue(plant_context):
            continue
        if port.get_data_type().name != "kVectorValued":
            raise InputError(f"replayed physics: the plant's input {port.get_name()!r} is abstract (applied forces), "
                             "which a trajectory cannot replay; use a scenario without fingertip torsion")
        ports.append(port)
    return ports


def replayed_physics_s_per_s(scenario, duration_s: float | None) -> dict:
    """Runs the station for ``duration_s`` (None: the whole episode, as
    :func:`advance_like_an_episode`), recording its plant's inputs at every plant step, then
    times the plant alone replaying them (module docstring). Returns the replay's wall and
    CPU (this process's) time per simulated second, its step count, and ``identical``:
    whether its final positions and velocities equal the station's bit for bit."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder, EventStatus
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    station = build_station(scenario)
    simulator = station.create_simulator()
    plant = station.plant
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    step_s = plant.time_step()
    ports = _replayable_inputs(plant, plant_context)
    samples = {}  # plant step index -> (time, the inputs' values)

    def record(context):
        t = context.get_time()
        k = round(t / step_s)
        if k not in samples and t == k * step_s:  # the plant's periodic events fall at exactly k·h
            samples[k] = (t, [port.Eval(plant_context).copy() for port in ports])
        return EventStatus.Succeeded()

    simulator.set_monitor(record)
    simulator.Initialize()
    x0 = plant.GetPositionsAndVelocities(plant_context).copy()
    record(simulator.get_context())
    t_end, _ = advance_like_an_episode(station, simulator, duration_s)
    x_end = plant.GetPositionsAndVelocities(plant_context).copy()
    steps = [k for k in sorted(samples) if samples[k][0] < t_end]  # the step at t_end, if any, is not taken
    if steps != list(range(len(steps))):
        raise RuntimeError("replayed physics: a plant step was not recorded")

    builder = DiagramBuilder()
    physics = add_station_plant(builder, scenario, station.object_spec, station.mode)
    times = np.array([samples[k][0] for k in steps] + [samples[steps[-1]][0] + step_s])
    for j, port in enumerate(ports):
        values = np.column_stack([samples[k][1][j] for k in steps] + [samples[steps[-1]][1][j]])
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, values)))
        builder.Connect(source.get_output_port(), physics.plant.GetInputPort(port.get_name()))
    replay = Simulator(builder.Build())
    replay_plant_context = physics.plant.GetMyMutableContextFromRoot(replay.get_mutable_context())
    physics.plant.SetPositionsAndVelocities(replay_plant_context, x0)
    replay.Initialize()
    start, cpu_start = time.perf_counter(), time.process_time()
    replay.AdvanceTo(t_end)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    identical = bool(np.array_equal(physics.plant.GetPositionsAndVelocities(replay_plant_context), x_end))
    return {"sim_time_s": t_end, "wall_time_s": wall, "wall_per_sim_s": wall / t_end, "cpu_per_sim_s": cpu / t_end,
            "steps": len(steps), "time_step_s": step_s, "identical": identical}
