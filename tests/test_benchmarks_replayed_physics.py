"""The replayed physics (hand_drake/benchmarks/replayed_physics.py): the station's plant,
stepped alone on the inputs the station gave it, ends where the station's plant ended, bit
for bit, through a grasp's contacts (no timing assertions)."""

import pytest

from hand_drake.benchmarks.replayed_physics import replayed_physics_s_per_s
from hand_drake.errors import InputError
from hand_drake.station.scenario import Scenario, load_scenario, with_overrides


@pytest.mark.slow
def test_the_whole_default_episode_replayed_ends_in_the_stations_plant_state_bit_for_bit():
    # The can grasped, lifted and held: the fingers, palm and table all in contact.
    replay = replayed_physics_s_per_s(Scenario(), None)
    assert replay["identical"]
    assert replay["sim_time_s"] > 5.0, "the episode ran its program to the end"
    assert replay["steps"] == pytest.approx(replay["sim_time_s"] / replay["time_step_s"], abs=1)
    assert replay["wall_per_sim_s"] > 0


def test_a_scenario_applying_spatial_forces_is_refused_naming_the_input():
    tip = with_overrides(load_scenario("defaults"), hand={"mode": "tip"})
    with pytest.raises(InputError, match="applied_spatial_force.*abstract"):
        replayed_physics_s_per_s(tip, 0.01)
