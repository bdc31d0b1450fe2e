"""One grasp primitive end to end on the full station (Drake simulation, not marked slow):
reset → preshape → approach → reach → flex of the default scenario (the cylindrical mode
round the can) through the supervisor, the PUMA controller, the hand servo, the drives
and the sensors. What is asserted is measured: the tactile arrays, the clutches and the worm
torques of the drives, and where the object ended up."""

import numpy as np
import pytest

from hand_drake.params.upenn_hand import FINGERS
from hand_drake.hand.breakaway_clutch import SLIPPING
from hand_drake.episode.hand_close import STEPS, run_hand_close_on_station
from hand_drake.station.scenario import load_scenario

BREAK_TORQUE_NM = 0.8  # the default scenario's τ_break for the can


@pytest.fixture(scope="module")
def flexed():
    scenario = load_scenario("defaults")
    report, episode = run_hand_close_on_station(scenario)
    return scenario, report, episode


def test_the_flex_wraps_every_finger_round_the_can(flexed):
    _, report, episode = flexed
    assert [p["name"] for p in report["primitives"]] == list(STEPS)
    assert all(p["outcome"] == "success" for p in report["primitives"])
    station, context = episode.station, episode.simulator.get_context()
    # The tactile arrays sense the can on both links of every finger, and on the palm.
    obs = station.supervisor.observe(station.supervisor.GetMyContextFromRoot(context))
    assert obs.finger_contacts.all(), obs.finger_contacts
    assert obs.palm_contact


def test_each_clutch_broke_away_during_the_flex_and_joint_1_holds_tau_break(flexed):
    _, report, episode = flexed
    station, context = episode.station, episode.simulator.get_context()
    flex = report["primitives"][STEPS.index("flex")]
    clutch = station.loggers["hand.clutch_state"].FindLog(context)
    t, states = clutch.sample_times(), clutch.data()
    # The reset set every clutch's breakaway torque (App. B: τ_break = k·τ_reset).
    np.testing.assert_allclose(station.diagram.GetOutputPort("hand.break_torque").Eval(context),
                               BREAK_TORQUE_NM, rtol=0.05)
    worm = station.diagram.GetOutputPort("hand.joint_torque").Eval(context)
    for i, finger in enumerate(FINGERS):
        slipping = np.flatnonzero(states[i] == SLIPPING)
        assert slipping.size, f"{finger} never broke away"
        assert flex["t_start"] <= t[int(slipping[0])] <= flex["t_end"], finger
        assert states[i, -1] == SLIPPING, finger
        # After breakaway joint 1 is pressed on with τ_break; the non-backdrivable worm
        # takes whatever more the wrapped object pushes back with (ch. 4).
        assert worm[2 * i] >= 0.95 * BREAK_TORQUE_NM, finger
        # ... and the tendon pulls link 2 on (Eq. 1).
        assert worm[2 * i + 1] > 0.3, finger


def test_the_can_stays_where_it_stood(flexed):
    scenario, _, episode = flexed
    station, context = episode.station, episode.simulator.get_context()
    X_WO = station.plant.EvalBodyPoseInWorld(station.plant.GetMyContextFromRoot(context), station.object_body)
    moved = np.linalg.norm(X_WO.translation()[:2] - np.asarray(scenario.object.xy_m))
    assert moved < 0.010  # co-control centres it; nothing pushes it away
    z = np.asarray(episode.truth.object_z)
    assert np.ptp(z[10:]) < 1e-3  # still standing on the table
