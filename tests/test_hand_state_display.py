"""The Meshcat hand-state display (hand_drake/station/hand_state_display.py): its kPa colour
scale, and on the real station the scene it builds in a real Meshcat, publishing only."""

from dataclasses import replace

import numpy as np
import pytest

from hand_drake.hand.clutch_state_machine import ENGAGED, REWINDING, SLIPPING
from hand_drake.station.tactile_colour_scale import (CLUTCH_RGB, LEVEL_RGB, PRESSURE_EDGES_PA, clutch_state,
                                                     linear_rgb, pressure_levels)


def test_pressure_levels_follow_the_stated_kpa_edges():
    kPa = 1000.0
    pressures = np.array([0.0, 9.99, 10.0, 19.9, 20.0, 99.0, 150.0, 999.0, 1000.0, 3729.0, 3730.0, 5e4]) * kPa
    assert pressure_levels(pressures).tolist() == [0, 0, 1, 1, 2, 3, 4, 6, 7, 8, 9, 9]
    assert len(LEVEL_RGB) == len(PRESSURE_EDGES_PA) + 1
    # The image shape is kept (a rows × cols image gives rows × cols levels).
    assert pressure_levels(np.zeros((6, 12))).shape == (6, 12)


def test_colours_go_to_three_js_as_linear_rgb():
    # sRGB 0.5 is linear 0.214 (the sRGB transfer function); black and white are fixed points.
    assert linear_rgb([0.0, 0.5, 1.0]) == pytest.approx([0.0, 0.21404, 1.0], abs=1e-5)
    assert linear_rgb([0.04]) == pytest.approx([0.04 / 12.92])


def test_clutch_states_have_distinct_colours():
    assert clutch_state(0.0) == ENGAGED and clutch_state(1.0) == SLIPPING and clutch_state(2.0) == REWINDING
    assert len({CLUTCH_RGB[s] for s in (ENGAGED, SLIPPING, REWINDING)}) == 3


@pytest.fixture(scope="module")
def shown_station():
    from hand_drake.station.builder import build_station
    from hand_drake.station.scenario import Scenario, VisualizationConfig
    from hand_drake.visualization import start_meshcat

    meshcat = start_meshcat()
    scenario = replace(Scenario(), visualization=VisualizationConfig(show_hand_state=True))
    station = build_station(scenario, meshcat=meshcat)
    simulator = station.create_simulator()
    simulator.Initialize()
    return meshcat, station, simulator


def test_the_display_publishes_only(shown_station):
    _, station, simulator = shown_station
    display = station.hand_state_display
    assert display is not None and display.num_output_ports() == 0
    context = display.GetMyContextFromRoot(simulator.get_context())
    assert context.num_continuous_states() == 0
    assert context.num_discrete_state_groups() == 0 and context.num_abstract_states() == 0


def test_every_taxel_of_every_array_is_drawn_under_its_array(shown_station):
    meshcat, station, _ = shown_station
    display = station.hand_state_display
    arrays = {n: s for n, s in station.sensors.items() if hasattr(s, "grid")}
    assert sum(s.config.num_taxels for s in arrays.values()) == 630 + 3 * 72 + 3 * (165 + 54)
    for name, sensor in arrays.items():
        assert display.array_path(name) == f"/hand_drake/tactile/{name}"
        rows, cols = sensor.config.rows, sensor.config.cols
        missing = [(i, j) for i in range(rows) for j in range(cols) if not meshcat.HasPath(display.taxel_path(name, i, j))]
        assert not missing, (name, missing[:5])
        assert not meshcat.HasPath(display.taxel_path(name, rows, 0))
    for finger in ("thumb", "finger_a", "finger_b"):
        assert meshcat.HasPath(display.clutch_path(finger))
    assert meshcat.HasPath("/hand_drake/status/0")  # the label of the first step


def test_the_label_names_attempt_angle_and_primitive(shown_station):
    _, station, _ = shown_station
    display = station.hand_state_display
    program = station.scenario.program.grasp_program()
    flex = [i for i, s in enumerate(program.steps) if s.primitive == "flex"][0]
    assert display.status_text([flex, 2, -5.0, 0, 0]) == "attempt 2 · -5° · flex"
    assert display.status_text([0, 1, 0.0, 0, 0]) == "attempt 1 · +0° · plan"
    assert display.status_text([0, 0, 0.0, 0, 0]) == "starting"
    assert display.status_text([flex, 1, 0.0, 1, 1]) == "program done: success"
    assert display.status_text([flex, 1, 0.0, 1, 0]) == "program done: failure"


def test_no_display_unless_the_scenario_asks_and_there_is_a_meshcat():
    from hand_drake.station.builder import build_station
    from hand_drake.station.scenario import Scenario, VisualizationConfig, load_scenario

    assert Scenario().visualization.show_hand_state is False
    assert load_scenario("everything").visualization.show_hand_state is True
    asked = replace(Scenario(), visualization=VisualizationConfig(show_hand_state=True))
    assert build_station(asked, meshcat=None).hand_state_display is None


def test_a_dead_palm_array_shows_dead_in_the_viewer():
    from hand_drake.station.builder import build_station
    from hand_drake.station.scenario import scenario_from_data
    from hand_drake.visualization import start_meshcat

    scenario = scenario_from_data({"visualization": {"show_hand_state": True}, "faults": {"tactile_dead": True}})
    station = build_station(scenario, meshcat=start_meshcat())
    zero = station.faults["tactile_dead.pressure_image"]  # feeds the display, not the live array
    context = zero.CreateDefaultContext()
    assert zero.get_output_port().Eval(context).shape == (630,) and not zero.get_output_port().Eval(context).any()
