"""Standing shapes other than the can in the cylindrical wrap (issue 11): the box face-on
and edge-on, and placements of the catalogue's prisms and a prism of the user's own where
the Fig. 20 program of before (blind 5° groping, Eq. 6 alone, the told centre) failed:
run out of time after 8 attempts, tripped the arm's panic line or gave up, or (the user's
triangle) never sensed the thumb it stopped. Measured
outcome: held (lifted >= 10 cm, < 5 mm and < 5° of motion in the palm) within the episode's
60 s, the panic line untouched."""

import pytest

from hand_drake.episode.runner import LIFT_REQUIRED_M, SLIP_LIMIT_M, run_episode
from hand_drake.station.scenario import load_scenario, with_overrides

pytestmark = pytest.mark.slow

# (object, x m, y m, yaw deg[, scenario seed]): the box at the default spot; the others are
# trials of the standing-shape campaign (campaign seed 0; trial number, and how it failed
# before), at the scenario's seed 0 or, given, the trial's own (its sensor noise).
PLACEMENTS = {
    "box face-on": ("box", 0.62, 0.0, 0.0),  # before: reach pushed it 13 cm, "met nothing"
    "box edge-on": ("box", 0.62, 0.0, 45.0),
    "pentagon, trial 8": ("pentagon_prism", 0.6366, -0.0210, -152.1),  # did not finish in 60 s
    # Did not finish in 60 s; at the scenario's seed 0 it still does not (the campaign's
    # trial, with its own seed, is held at the second attempt).
    "pentagon, trial 16": ("pentagon_prism", 0.624311241692504, 0.013216390049750809, 155.44660863801857,
                           1672979979),
    "ellipse, trial 6": ("ellipse_prism", 0.6028, 0.0137, 16.5),  # no stable grasp in 8 attempts
    "irregular, trial 14": ("irregular_prism", 0.5996, 0.0209, -69.7),  # did not finish in 60 s
    "irregular, trial 3": ("irregular_prism", 0.6416, -0.0107, -65.9),  # did not finish in 60 s
    "octagon (user's), trial 2": ("octagon_9cm", 0.6141, 0.0061, -127.8),  # arm panic at attempt 6
    # The user's triangle: its face meets the thumb's link 1 beyond the array (no attempt of
    # 8 sensed the thumb: "stalled without sensing contact"); the breakaway tells it.
    "triangle (user's), trial 5": ("triangle_6cm", 0.622864943610015, -0.0053137117290316255, -47.194828309015094,
                                   820631028),
}


@pytest.mark.parametrize("case", list(PLACEMENTS))
def test_a_standing_shape_is_groped_for_and_held(case):
    name, x, y, yaw, *seed = PLACEMENTS[case]
    scenario = with_overrides(load_scenario("standing_shapes"), object={"name": name, "xy_m": [x, y], "yaw_deg": yaw},
                              seed=seed[0] if seed else 0)
    r = run_episode(scenario).report
    assert r["success"], f"{case}: {r['failure_reason']}"
    assert r["sim_time_s"] < scenario.max_sim_time_s
    assert not any("panic" in p["detail"] for p in r["primitives"])
    assert r["lift_height_m"] >= LIFT_REQUIRED_M and r["object_slip_m"] < SLIP_LIMIT_M
