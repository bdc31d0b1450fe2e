"""One grasp episode: build the station, run the program to its end, measure and report.

The supervisor decides from its sensors alone; the report judges the outcome from the
simulator's ground truth, by this criterion: the object lifted at least 10 cm
and held for the hold time with less than 5 mm and 5° of motion relative to the palm. A
program that ends "successfully" but drops or lets slip the object is a failure, with that
reason.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario

LIFT_REQUIRED_M = 0.10
SLIP_LIMIT_M = 0.005
SLIP_LIMIT_RAD = math.radians(5.0)


@dataclass
class GroundTruth:
    """Samples of the object relative to the palm, and contact forces, every supervisor
    period: times s, p_HO_H (m), rotation angle of R_HO from its value at the first lift
    sample (rad), object height (m), largest single contact force of the hand on the object (N)."""

    times: list = field(default_factory=list)
    p_HO_H: list = field(default_factory=list)
    R_HO: list = field(default_factory=list)
    object_z: list = field(default_factory=list)
    max_contact_force: list = field(default_factory=list)

    def slip_and_turn_since(self, t_start_s: float) -> tuple | None:
        """``(slip m, turn rad)``: the largest displacement and rotation of the object
        relative to the palm from the first sample at or after ``t_start_s`` on (None
        without such a sample)."""
        window = [i for i, t in enumerate(self.times) if t >= t_start_s]
        if not window:
            return None
        p0, R0 = self.p_HO_H[window[0]], self.R_HO[window[0]]
        slip = max(float(np.linalg.norm(self.p_HO_H[i] - p0)) for i in window)
        turn = max(_angle(R0.T @ self.R_HO[i]) for i in window)
        return slip, turn


@dataclass
class EpisodeResult:
    report: dict
    station: object
    simulator: object
    truth: GroundTruth


def _object_contact_force(station, plant_context, hand_bodies) -> float:
    """Largest contact force magnitude (N) that the hand applies to the object at one
    point contact (the support's reaction is not counted)."""
    results = station.plant.get_contact_results_output_port().Eval(plant_context)
    body = station.object_body.index()
    largest = 0.0
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        pair = {info.bodyA_index(), info.bodyB_index()}
        if body in pair and pair & hand_bodies:
            largest = max(largest, float(np.linalg.norm(info.contact_force())))
    return largest


# The episode runs on this long after its program has finished (s): the object's last
# samples show whether it stays held.
AFTER_FINISH_S = 0.1


def advance_episode(station, simulator, *, on_period=None) -> tuple:
    """Advances ``simulator`` (initialized) one supervisor period at a time until the grasp
    program has finished, plus ``AFTER_FINISH_S``, or the scenario's ``max_sim_time_s``;
    ``on_period(t, sequencer_state)`` is called after each period. Returns the simulated
    time reached (s), the sequencer state then, and whether the program finished."""
    scenario = station.scenario
    supervisor_context = station.supervisor.GetMyContextFromRoot(simulator.get_context())
    period = scenario.rates.supervisor_period_s
    t, finished_at = 0.0, None
    seq = station.supervisor.sequencer_state(supervisor_context)
    while t < scenario.max_sim_time_s - 1e-9:
        t = min(t + period, scenario.max_sim_time_s)
        simulator.AdvanceTo(t)
        seq = station.supervisor.sequencer_state(supervisor_context)
        if on_period is not None:
            on_period(t, seq)
        if seq.finished and finished_at is None:
            finished_at = t
        if finished_at is not None and t >= finished_at + AFTER_FINISH_S:
            break
    return t, seq, finished_at is not None


def run_episode(scenario: Scenario, *, meshcat=None, record: bool = False, realtime_rate: float = 0.0,
                progress=None) -> EpisodeResult:
    """Runs ``scenario``'s grasp program until it finishes (plus 0.1 s) or
    ``scenario.max_sim_time_s``. With ``meshcat``, ``record`` keeps a recording for
    :func:`hand_drake.visualization.write_static_html`. ``progress(t, primitive)`` is
    called every supervisor period."""
    build_start = time.perf_counter()
    station = build_station(scenario, meshcat=meshcat)
    simulator = station.create_simulator()
    simulator.set_target_realtime_rate(realtime_rate)
    root = simulator.get_mutable_context()
    plant_context = station.plant.GetMyContextFromRoot(root)
    if record and station.visualizer is not None:
        station.visualizer.StartRecording()
    truth = GroundTruth()
    palm = station.hand.frames["hand_palm"]
    hand_bodies = set(station.plant.GetBodyIndices(station.hand.model_instance))
    simulator.Initialize()
    build_time = time.perf_counter() - build_start

    def sample_truth(t, seq):
        if station.object_body is not None:
            X_WH = palm.CalcPoseInWorld(plant_context)
            X_WO = station.plant.EvalBodyPoseInWorld(plant_context, station.object_body)
            X_HO = X_WH.InvertAndCompose(X_WO)
            truth.times.append(t)
            truth.p_HO_H.append(X_HO.translation().copy())
            truth.R_HO.append(X_HO.rotation().matrix().copy())
            truth.object_z.append(float(X_WO.translation()[2]))
            truth.max_contact_force.append(_object_contact_force(station, plant_context, hand_bodies))
        if progress is not None:
            progress(t, seq.current_primitive)

    wall_start = time.perf_counter()
    t, seq, finished = advance_episode(station, simulator, on_period=sample_truth)
    wall = time.perf_counter() - wall_start
    report = _report(station, seq, truth, t, wall, finished=finished)
    report.update(_break_torques(station, root))
    report["build_time_s"] = build_time
    return EpisodeResult(report=report, station=station, simulator=simulator, truth=truth)


def _report(station, seq, truth: GroundTruth, sim_time: float, wall: float, *, finished: bool) -> dict:
    records = [r.as_dict() for r in seq.records]
    lift = _last(records, "retract", lambda r: r["params"].get("direction", "up") == "up")
    hold = _last(records, "hold")
    lift_height = slip = 0.0
    success, reason = bool(seq.success), seq.reason
    if not finished:
        success, reason = False, f"the program did not finish within {station.scenario.max_sim_time_s:g} s"
    if truth.times:
        z = np.array(truth.object_z)
        lift_height = float(z[-1] - z[0])
        moved = None if lift is None else truth.slip_and_turn_since(lift["t_start"])
        if moved is not None:
            slip, turn = moved
            if success and slip > SLIP_LIMIT_M:
                success, reason = False, f"object slipped {slip * 1e3:.1f} mm relative to the palm"
            elif success and turn > SLIP_LIMIT_RAD:
                success, reason = False, f"object turned {math.degrees(turn):.1f}° relative to the palm"
        if success and lift_height < LIFT_REQUIRED_M:
            success, reason = False, f"object lifted only {lift_height * 100:.1f} cm"
    elif success:
        success, reason = False, "there is no object"
    max_force = max(truth.max_contact_force) if truth.max_contact_force else 0.0
    crush = station.object_spec.crush_force_limit_N if station.object_spec is not None else None
    if success and crush is not None and max_force > crush:
        success, reason = False, f"object crushed: a contact force reached {max_force:.1f} N > {crush:g} N"
    closure = seq.closure or {}
    return {
        "success": success,
        "failure_reason": "" if success else reason,
        "mode": station.mode,
        "object": station.object_spec.name,
        "object_present": station.object_body is not None,
        "attempts": seq.attempt,
        "approach_angle_deg": seq.approach_angle_deg,
        # The planned approach of the last attempt: its direction is the base turned by
        # approach_angle_deg (None when the program planned none).
        "approach_plan": None if seq.planned is None else {**seq.planned.as_dict(),
                                                           "base_deg": seq.approach_base_deg},
        "primitives": records,
        "closure": {"stable": closure.get("stable"), "reason": closure.get("reason"),
                    "method": closure.get("method"), "tau": closure.get("tendon_torque_Nm"),
                    "forces_N": closure.get("forces_N")},
        "break_torque": station.break_torque_Nm,  # the target: the scenario's or the object's τ_break
        "lift_height_m": lift_height,
        "object_slip_m": slip,
        "max_contact_force_N": max_force,
        "crush_force_limit_N": crush,
        "hold_s": None if hold is None else hold["t_end"] - hold["t_start"],
        "sim_time_s": sim_time,
        "wall_time_s": wall,  # simulation only; the build is build_time_s
        "realtime_factor": sim_time / wall if wall > 0 else 0.0,
        "seed": station.scenario.seed,
    }


def _break_torques(station, root_context) -> dict:
    """Each finger's τ_break at the end (thumb, finger_a, finger_b; N·m): as the servo
    predicted it at the last reset (what the grasp logic used) and the clutch's own (the
    drive's truth, off by the reset's calibration error)."""
    port = station.diagram.GetOutputPort
    return {"break_torque_predicted_Nm": [float(x) for x in port("hand.break_torque_predicted").Eval(root_context)],
            "break_torque_actual_Nm": [float(x) for x in port("hand.break_torque").Eval(root_context)]}


def _last(records, name, predicate=lambda r: True):
    for r in reversed(records):
        if r["name"] == name and predicate(r):
            return r
    return None


def _angle(R) -> float:
    return float(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))))
