"""One campaign trial: a whole grasp episode in its own process.

``python -m hand_drake.campaign.trial`` reads ``{"scenario": {...}, "trial": {...},
"timeout_s": T}`` as JSON on stdin and writes one JSON line on stdout: the trial's row
(deterministic fields only) and its timing. Running each trial in a fresh process
isolates it: Drake objects are not picklable, a crash or hang cannot take the campaign
down, and the parent can kill a trial that runs past its time limit.

Whatever happens, a trial gives a row: ``status`` is ``ok`` (the episode ran; it may
still have failed to grasp, see ``success`` and ``failure_reason``), ``error`` (the trial
raised, e.g. a sampled value the scenario refuses, or its process died), ``nan`` (the
report held a non-finite number) or ``timeout`` (it ran past ``trial_timeout_s`` of wall
time and was killed).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from hand_drake.campaign.sampling import TrialParams
from hand_drake.episode.runner import run_episode
from hand_drake.errors import InputError
from hand_drake.objects.catalogue import get_object_spec
from hand_drake.station.scenario import ObjectConfig, scenario_from_data

# Row columns copied from the episode report (report key -> column). Wall-clock figures
# go to the timing record instead, so that re-running a campaign with the same seed
# reproduces every row exactly.
REPORT_COLUMNS = {
    "mode": "grasp_mode",
    "break_torque": "break_torque_used_Nm",
    "success": "success",
    "failure_reason": "failure_reason",
    "attempts": "attempts",
    "approach_angle_deg": "approach_angle_deg",
    "lift_height_m": "lift_height_m",
    "object_slip_m": "object_slip_m",
    "max_contact_force_N": "max_contact_force_N",
    "sim_time_s": "sim_time_s",
}
# The object's pose in W as the trial placed it (the scenario's object.xy_m and yaw_deg
# plus the sampled offsets), so that a success map can be drawn from the rows alone.
POSE_COLUMNS = ("object_x_m", "object_y_m", "object_yaw_deg")
ROW_FIELDS = tuple(TrialParams.__dataclass_fields__) + POSE_COLUMNS + ("status",) + tuple(REPORT_COLUMNS.values())
# Wall-clock seconds: the episode's simulation, its build, and the whole trial process
# (interpreter start, imports, build, simulation) as the campaign saw it.
TIMING_FIELDS = ("trial", "wall_time_s", "build_time_s", "realtime_factor", "process_wall_s")

# Trial processes running now, so that an interrupted campaign can stop them.
_RUNNING = set()
_RUNNING_LOCK = threading.Lock()


def object_pose(scenario_data: dict, params: TrialParams) -> tuple:
    """``(x_m, y_m, yaw_deg)``: where the trial puts the object in W, the scenario's
    ``object.xy_m`` and ``yaw_deg`` plus the sampled offsets."""
    obj = scenario_data.get("object") or {}
    base = ObjectConfig()
    base_xy = obj.get("xy_m") or base.xy_m
    yaw = obj.get("yaw_deg")
    return (float(base_xy[0]) + params.x_offset_m, float(base_xy[1]) + params.y_offset_m,
            float(base.yaw_deg if yaw is None else yaw) + params.yaw_deg)


def _pose_columns(scenario_data: dict, params: TrialParams) -> dict:
    try:
        return dict(zip(POSE_COLUMNS, object_pose(scenario_data, params)))
    except (TypeError, ValueError, IndexError):  # a malformed object section: the trial's error says why
        return dict.fromkeys(POSE_COLUMNS)


def scenario_for_trial(scenario_data: dict, params: TrialParams):
    """The scenario of one trial: the campaign scenario with the sampled values applied
    (InputError when the scenario refuses one)."""
    data = json.loads(json.dumps(scenario_data))
    data["seed"] = params.seed
    data.pop("campaign", None)
    x, y, yaw = object_pose(scenario_data, params)
    obj = data.setdefault("object", {})
    obj["name"] = params.object
    obj["xy_m"] = [x, y]
    obj["yaw_deg"] = yaw
    if params.mass_kg is not None:
        obj["mass_kg"] = params.mass_kg
    if params.friction is not None:
        obj["friction"] = params.friction
    hand = data.setdefault("hand", {})
    if params.mode is not None:
        hand["mode"] = params.mode
    if params.break_torque_Nm is not None:
        hand["break_torque_Nm"] = params.break_torque_Nm
    return scenario_from_data(data)


def _expected_mode(scenario_data: dict, params: TrialParams) -> str:
    """The grasp mode a trial uses (sampled, the scenario's, or the object's default)."""
    if params.mode is not None:
        return params.mode
    mode = (scenario_data.get("hand") or {}).get("mode")
    if mode:
        return mode
    base = {k: v for k, v in scenario_data.items() if k != "campaign"}
    try:
        return get_object_spec(params.object, extra=scenario_from_data(base).user_objects).default_mode
    except InputError:  # not a name the scenario knows: the row's reason says so
        return ""


def failed_row(scenario_data: dict, params: TrialParams, status: str, reason: str) -> dict:
    """The row of a trial that did not produce a report."""
    row = params.as_dict()
    row.update(_pose_columns(scenario_data, params))
    row["status"] = status
    for column in REPORT_COLUMNS.values():
        row[column] = None
    row["grasp_mode"] = _expected_mode(scenario_data, params)
    row["success"] = False
    row["failure_reason"] = reason
    return row


def report_row(scenario_data: dict, params: TrialParams, report: dict) -> dict:
    row = params.as_dict()
    row.update(_pose_columns(scenario_data, params))
    row["status"] = "ok"
    for key, column in REPORT_COLUMNS.items():
        row[column] = report.get(key)
    return row


def non_finite_fields(value, path: str = "report") -> list:
    """Paths of every non-finite number anywhere in ``value`` (nested dicts/lists)."""
    if isinstance(value, bool):
        return []
    if isinstance(value, float):
        return [] if math.isfinite(value) else [path]
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in non_finite_fields(v, f"{path}.{k}")]
    if isinstance(value, (list, tuple)):
        return [p for i, v in enumerate(value) for p in non_finite_fields(v, f"{path}[{i}]")]
    return []


def _timing(params: TrialParams, report: dict | None = None, **extra) -> dict:
    timing = {k: None for k in TIMING_FIELDS}
    timing["trial"] = params.trial
    if report is not None:
        timing.update({k: report.get(k) for k in ("wall_time_s", "build_time_s", "realtime_factor")})
    timing.update(extra)
    return timing


def run_trial_in_process(scenario_data: dict, params: TrialParams) -> dict:
    """Runs the trial in this process and returns ``{"row": ..., "timing": ...}``."""
    try:
        scenario = scenario_for_trial(scenario_data, params)
        report = run_episode(scenario).report
    except Exception as e:  # noqa: BLE001 - a trial's failure is data, not a crash
        message = " ".join(str(e).split()) or "(no message)"
        return {"row": failed_row(scenario_data, params, "error", f"{type(e).__name__}: {message}"),
                "timing": _timing(params)}
    bad = non_finite_fields(report)
    if bad:
        return {"row": failed_row(scenario_data, params, "nan", f"non-finite report values: {', '.join(bad)}"),
                "timing": _timing(params, report)}
    return {"row": report_row(scenario_data, params, report), "timing": _timing(params, report)}


def _child_environment() -> dict:
    """The trial process imports the same hand_drake as this one, and each trial is one
    single-threaded simulation (so that K workers use K cores, not K × BLAS threads)."""
    env = dict(os.environ)
    package_root = Path(__file__).resolve().parents[2]
    if package_root.name not in ("site-packages", "dist-packages"):  # a source tree, not an installed package
        paths = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
        env["PYTHONPATH"] = os.pathsep.join([str(package_root)] + paths)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(name, "1")
    return env


def run_trial_subprocess(scenario_data: dict, params_dict: dict, timeout_s: float, stop_event=None) -> dict:
    """Runs the trial in a fresh Python process; a timeout or crash becomes a failed row.

    This is the function campaign workers (local threads or Dask workers) execute. The
    process runs in its own session, so a Ctrl-C meant for the campaign does not reach it
    (the campaign stops it with :func:`stop_running_trials`, after setting ``stop_event``,
    a ``threading.Event`` that also stops a trial starting meanwhile)."""
    params = TrialParams(**params_dict)
    payload = json.dumps({"scenario": scenario_data, "trial": params_dict, "timeout_s": timeout_s})
    start = time.perf_counter()
    process = subprocess.Popen([sys.executable, "-m", "hand_drake.campaign.trial"], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               env=_child_environment(), start_new_session=True)
    with _RUNNING_LOCK:
        _RUNNING.add(process)
        if stop_event is not None and stop_event.is_set():
            process.kill()
    try:
        stdout, stderr = process.communicate(payload, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate()
        return {"row": failed_row(scenario_data, params, "timeout",
                                  f"trial ran past its {timeout_s:g} s time limit (campaign.trial_timeout_s)"),
                "timing": _timing(params, process_wall_s=time.perf_counter() - start)}
    finally:
        with _RUNNING_LOCK:
            _RUNNING.discard(process)
    elapsed = time.perf_counter() - start
    if process.returncode != 0:
        last = (stderr.strip().splitlines() or ["no output"])[-1]
        return {"row": failed_row(scenario_data, params, "error",
                                  f"trial process exited with status {process.returncode}: {last}"),
                "timing": _timing(params, process_wall_s=elapsed)}
    try:
        result = json.loads(stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        result = None
    if not isinstance(result, dict) or not {"row", "timing"} <= set(result):
        return {"row": failed_row(scenario_data, params, "error", "trial process wrote no result line"),
                "timing": _timing(params, process_wall_s=elapsed)}
    result["timing"]["process_wall_s"] = elapsed
    return result


def stop_running_trials() -> int:
    """Kills every trial process this process started that is still running; returns how
    many."""
    with _RUNNING_LOCK:
        running = [p for p in _RUNNING if p.poll() is None]
        for process in running:
            process.kill()
    return len(running)


def _jsonable(obj):
    import numpy as np

    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    raise TypeError(f"cannot write {type(obj).__name__} in a trial result")


def main() -> int:
    request = json.loads(sys.stdin.read())
    # Backstop for an orphaned trial (its campaign killed outright): end a little after
    # the campaign would have killed it.
    signal.alarm(int(math.ceil(float(request.get("timeout_s", 86400.0)))) + 10)
    result = run_trial_in_process(request["scenario"], TrialParams(**request["trial"]))
    sys.stdout.write(json.dumps(result, allow_nan=False, default=_jsonable) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
