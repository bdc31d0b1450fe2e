"""``visualization.publish_period_s`` spaces every frame the viewer is sent: the bodies
(MeshcatVisualizer, and the frame rate of its recording), the contact arrows and the hand
state display's array and stripe poses. A browser drawing in software keeps up with the
bench at real time only with fewer frames (README, the bench section)."""

from dataclasses import replace

import pytest

from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario, VisualizationConfig


@pytest.fixture(scope="module")
def meshcat():
    from hand_drake.visualization import start_meshcat

    return start_meshcat()


def _publish_instants(meshcat, period_s, duration_s=0.25):
    """(recording frames per second, publish instants the simulator handled) of a station
    drawn in ``meshcat`` with the hand state shown, over ``duration_s``."""
    viewer = {"show_hand_state": True} if period_s is None else {"show_hand_state": True, "publish_period_s": period_s}
    station = build_station(replace(Scenario(), visualization=VisualizationConfig(**viewer)), meshcat=meshcat)
    simulator = station.create_simulator()
    station.visualizer.StartRecording()
    simulator.Initialize()
    simulator.AdvanceTo(duration_s)
    return station.visualizer.get_mutable_recording().frames_per_second(), simulator.get_num_publishes()


def test_the_default_is_drakes_64_hz():
    assert Scenario().visualization.publish_period_s == 1.0 / 64.0


def test_a_sixteenth_of_a_second_drops_the_viewers_other_instants(meshcat):
    fps_default, instants_default = _publish_instants(meshcat, None)
    fps, instants = _publish_instants(meshcat, 1.0 / 16.0)
    assert (fps_default, fps) == (64.0, 16.0)
    # In 0.25 s: 16 viewer instants at 64 Hz, 4 at 16 Hz (none falls on the loggers' 7 ms
    # or the arrays' 28 ms instants). Had the display or the arrows kept 64 Hz, the
    # simulator would still stop at every one of the 16.
    assert instants_default - instants == 16 - 4
