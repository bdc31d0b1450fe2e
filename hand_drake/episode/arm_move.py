"""A joint-space arm move run on the full station (``hand-drake arm --scenario``).

The station of the scenario (PUMA with the hand on its flange, table, object, every
controller) runs a two-step supervisor program — ``move_arm`` to the target, ``finish`` —
so the move goes through the same 28 ms supervisor, 7 ms PUMA controller (gravity
compensation with the hand as payload) and hand servo (holding the fingers) as a grasp.
The arm starts at rest in the scenario's ``arm.initial_pose``.
"""

from __future__ import annotations

import time

import numpy as np

from hand_drake.episode.runner import run_episode
from hand_drake.puma.joint_targets import validate_joint_target
from hand_drake.puma.named_poses import named_pose
from hand_drake.station.arm_bench import SETTLE_MARGIN_S, ArmMoveResult, planned_duration_s, tracking_and_settle
from hand_drake.station.scenario import with_overrides


def arm_move_scenario(scenario, q_target_rad):
    """``scenario`` with its program replaced by the move to ``q_target_rad`` (6 angles)."""
    q = validate_joint_target(q_target_rad, name="target")
    steps = [{"primitive": "move_arm", "params": {"joints_deg": [float(x) for x in np.degrees(q)]}},
             {"primitive": "finish"}]
    return with_overrides(scenario, program={"steps": steps, "max_attempts": 1})


def run_arm_move_on_station(scenario, q_target_rad, *, meshcat=None, record: bool = False,
                            realtime_rate: float = 0.0):
    """Runs the move and ``SETTLE_MARGIN_S`` more; returns ``(ArmMoveResult,
    EpisodeResult)``. Tracking error is the largest |q − q_commanded| over the logged
    samples (logging on in the scenario); ``target_reached`` is the move's outcome;
    ``torque_saturated`` is the controller's clamp flag at the end."""
    move = arm_move_scenario(scenario, q_target_rad)
    q_target = np.asarray(validate_joint_target(q_target_rad, name="target"))
    q_initial = named_pose(scenario.arm.initial_pose)
    episode = run_episode(move, meshcat=meshcat, record=record, realtime_rate=realtime_rate)
    start = time.perf_counter()
    episode.simulator.AdvanceTo(episode.simulator.get_context().get_time() + SETTLE_MARGIN_S)
    wall = float(episode.report["wall_time_s"]) + time.perf_counter() - start
    station, context = episode.station, episode.simulator.get_context()
    plant = station.plant
    q_final = plant.GetPositions(plant.GetMyContextFromRoot(context), station.puma)
    tracking = (0.0, None)
    if "puma.state_measured" in station.loggers:
        states = station.loggers["puma.state_measured"].FindLog(context)
        commands = station.loggers["puma.position_commanded"].FindLog(context)
        tracking = tracking_and_settle(states.sample_times(), states.data()[:6].T, commands.data().T, q_target)
    saturated = station.diagram.GetOutputPort("puma.torque_saturated").Eval(context)
    report = episode.report
    result = ArmMoveResult.measured(
        q_initial, q_target, q_final, tracking,
        target_reached=any(p["name"] == "move_arm" and p["outcome"] == "success" for p in report["primitives"]),
        torque_saturated=bool(np.any(np.asarray(saturated) > 0.5)),
        planned_duration_s=float(planned_duration_s(q_initial, q_target)),
        sim_time_s=float(context.get_time()),
        wall_time_s=wall,
    )
    return result, episode

