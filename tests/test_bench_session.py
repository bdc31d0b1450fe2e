"""The lab bench's session in-process (issue 14, item 4), without a browser: the
visualizer's frames reach the Meshcat server as the session advances the simulation (what a
page is sent), and Ctrl-C in the middle of a primitive stops the session within one
supervisor period of simulation, then gives the signal's handler back.

The CLI's side (a process started with SIGINT ignored, exit status 0 and one line) is
checked here too; clicks through a real page in tests/test_bench_browser.py."""

import os
import re
import signal
import subprocess
import sys
import threading
from dataclasses import replace
from pathlib import Path

import msgpack
import numpy as np
import pytest

from hand_drake.episode.bench import PROGRAM_BUTTON, BenchSession
from hand_drake.station.builder import build_station
from hand_drake.station.scenario import load_scenario
from hand_drake.visualization import start_meshcat

ROOT = Path(__file__).resolve().parents[1]
PALM_PATH = "/drake/illustration/upenn_hand/hand_palm"


def _served_xyz(meshcat, path):
    """The translation (m, world) of the last transform Meshcat's server holds for ``path``."""
    message = msgpack.unpackb(bytes(meshcat._GetPackedTransform(path)), raw=False)
    matrix = message["matrix"]
    data = matrix.data if isinstance(matrix, msgpack.ExtType) else matrix
    return np.frombuffer(data, dtype=np.float32)[12:15].astype(float) if isinstance(data, bytes) else np.array(data[12:15])


@pytest.mark.slow
def test_frames_reach_meshcat_and_ctrl_c_mid_program_stops_within_one_period():
    # The session catches signals in the main thread only (pytest-xdist runs tests there too);
    # elsewhere the SIGINT below would interrupt the test runner itself.
    assert threading.current_thread() is threading.main_thread()
    scenario = load_scenario("defaults")
    scenario = replace(scenario, visualization=replace(scenario.visualization, show_hand_state=True))
    meshcat = start_meshcat()
    station = build_station(scenario, meshcat=meshcat, operator=True)
    lines, sent_at = [], []

    def out(line):
        lines.append(line)
        if "approach: success" in line and not sent_at:
            # Ctrl-C as the program's approach ends: its reach is then running.
            palm_served.append(_served_xyz(meshcat, PALM_PATH))
            sent_at.append(session.root.get_time())
            os.kill(os.getpid(), signal.SIGINT)

    palm_served = []
    session = BenchSession(station, meshcat, realtime_rate=0.0, out=out)
    palm_start = _served_xyz(meshcat, PALM_PATH)
    session.run(until_s=0.1)  # the plan
    session.click(PROGRAM_BUTTON)
    handler = signal.getsignal(signal.SIGINT)
    stopped_by = session.run(until_s=30.0)

    assert stopped_by == "SIGINT", lines
    assert sent_at, lines
    # The server holds the arm's new pose: the visualizer published while the session advanced.
    assert np.linalg.norm(palm_served[0] - palm_start) > 0.10, (palm_start, palm_served)
    assert session.sequencer_state.current_primitive not in ("await_operator", None), lines
    assert session.root.get_time() - sent_at[0] <= station.scenario.rates.supervisor_period_s + 1e-9
    assert signal.getsignal(signal.SIGINT) is handler  # given back


@pytest.mark.slow
def test_the_cli_stops_on_ctrl_c_even_when_started_with_sigint_ignored():
    # A job started in the background of a non-interactive shell inherits SIGINT ignored.
    process = subprocess.Popen([sys.executable, "-m", "hand_drake.cli", "bench", "--realtime-rate", "0"], cwd=ROOT,
                               text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        for line in process.stdout:
            if line.startswith("Bench ready"):
                break
        process.send_signal(signal.SIGINT)
        status = process.wait(timeout=60)
        rest = process.stdout.read().strip().splitlines()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert status == 0, rest
    assert re.match(r"^Bench stopped \(SIGINT\) at \d+\.\d\d s simulated\.$", rest[-1]), rest


@pytest.mark.slow
def test_put_the_object_back_returns_it_to_its_start_pose_in_the_plant_and_in_meshcat():
    from pydrake.math import RigidTransform

    from hand_drake.episode.bench import PUT_BACK_BUTTON

    scenario = load_scenario("defaults")
    meshcat = start_meshcat()
    station = build_station(scenario, meshcat=meshcat, operator=True)
    session = BenchSession(station, meshcat, realtime_rate=0.0, out=lambda line: None)
    session.run(until_s=0.1)
    plant, body = station.plant, station.object_body
    path = f"/drake/illustration/{plant.GetModelInstanceName(body.model_instance())}/{body.name()}"
    start_W = station.X_WO_initial.translation()
    # Knocked 15 cm along y and lifted 5 cm (it falls back onto the table).
    plant.SetFreeBodyPose(plant.GetMyMutableContextFromRoot(session.root), body,
                          RigidTransform(start_W + [0.0, 0.15, 0.05]))
    session.run(until_s=0.2)
    assert np.linalg.norm(_served_xyz(meshcat, path) - start_W) > 0.1
    session.click(PUT_BACK_BUTTON)
    session.run(until_s=0.4)
    X_WO = plant.EvalBodyPoseInWorld(plant.GetMyContextFromRoot(session.root), body)
    assert np.linalg.norm(X_WO.translation() - start_W) < 0.002  # at rest where it started (it drops 0.5 mm)
    assert np.linalg.norm(_served_xyz(meshcat, path) - start_W) < 0.002  # and Meshcat's server says so
