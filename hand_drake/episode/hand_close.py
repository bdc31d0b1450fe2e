"""The breakaway demo run on the full station (``hand-drake hand --scenario``).

The station of the scenario runs the first half of Fig. 20 — ``reset`` (τ_break =
k·τ_reset, App. B), ``preshape``, ``approach``, ``reach`` (to palm contact), ``flex`` —
and stops with the fingers wrapped round the object: the same supervisor, PUMA
controller, hand servo, drives and sensors as a grasp, without the lift. The report says,
per finger, when its clutch broke away (first logged sample in SLIPPING) with joint 1's
angle then, the final clutch state and the tendon torque about joint 2.
"""

from __future__ import annotations

import numpy as np

from hand_drake.episode.runner import run_episode
from hand_drake.errors import InputError
from hand_drake.hand.breakaway_clutch import CLUTCH_STATE_NAMES, SLIPPING
from hand_drake.params.upenn_hand import FINGERS
from hand_drake.station.scenario import with_overrides

STEPS = ("reset", "preshape", "approach", "reach", "flex", "finish")


def hand_close_scenario(scenario):
    """``scenario`` with its program replaced by reset → … → flex (one attempt)."""
    return with_overrides(scenario, program={"steps": [{"primitive": p} for p in STEPS], "max_attempts": 1})


def run_hand_close_on_station(scenario, *, meshcat=None, record: bool = False, realtime_rate: float = 0.0):
    """Runs the program; returns ``(report dict, EpisodeResult)``. Needs the scenario's
    logging on (the breakaway instants come from the clutch-state log)."""
    if not scenario.logging.enabled:
        raise InputError("scenario.logging.enabled must be true for the hand demo on the station "
                         "(the breakaway times come from the clutch-state log)")
    episode = run_episode(hand_close_scenario(scenario), meshcat=meshcat, record=record, realtime_rate=realtime_rate)
    station, context = episode.station, episode.simulator.get_context()
    clutch = station.loggers["hand.clutch_state"].FindLog(context)
    joints = station.loggers["hand.joint_position_measured"].FindLog(context)
    t, states, q = clutch.sample_times(), clutch.data(), joints.data()
    break_torque = station.diagram.GetOutputPort("hand.break_torque").Eval(context)
    final_state = station.diagram.GetOutputPort("hand.clutch_state").Eval(context)
    tendon = station.diagram.GetOutputPort("hand.tendon_torque_measured").Eval(context)
    flex = [p for p in episode.report["primitives"] if p["name"] == "flex"]
    fingers = {}
    for i, finger in enumerate(FINGERS):
        slipping = np.flatnonzero(states[i] == SLIPPING)
        breakaway = None
        if slipping.size:
            k = int(slipping[0])
            breakaway = {"time_s": float(t[k]), "joint_1_rad": float(q[2 * i, k])}
        fingers[finger] = {"break_torque_Nm": float(break_torque[i]), "breakaway": breakaway,
                           "final_clutch_state": CLUTCH_STATE_NAMES[int(final_state[i])],
                           "tendon_torque_Nm": float(tendon[i])}
    report = {"command": "hand", "scenario": scenario.name, "mode": station.mode,
              "object": episode.report.get("object"), "flex_outcome": flex[0]["outcome"] if flex else None,
              "flex_detail": flex[0]["detail"] if flex else "the program ended before flex",
              "fingers": fingers, "primitives": episode.report["primitives"],
              "sim_time_s": episode.report["sim_time_s"], "wall_time_s": episode.report["wall_time_s"]}
    return report, episode
