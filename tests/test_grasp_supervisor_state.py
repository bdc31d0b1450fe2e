"""The supervisor ticks the sequencer on the copy of its state Drake hands an unrestricted
update (hand_drake/grasp/supervisor.py), never on the context's own: a tick leaves the
state a context held untouched."""

import copy
import pickle

from hand_drake.station.builder import build_station
from hand_drake.station.scenario import Scenario


def test_a_tick_leaves_the_state_the_context_held_untouched():
    station = build_station(Scenario(), meshcat=None)
    simulator = station.create_simulator()
    supervisor_context = station.supervisor.GetMyContextFromRoot(simulator.get_context())
    simulator.AdvanceTo(0.1)  # in the reset
    held = station.supervisor.sequencer_state(supervisor_context)
    snapshot = copy.deepcopy(held)
    simulator.AdvanceTo(0.2)  # 4 supervisor ticks: the reset ends, the approach begins
    now = station.supervisor.sequencer_state(supervisor_context)
    assert now is not held
    # Compared as pickles: the state holds numpy arrays, whose == is elementwise.
    assert pickle.dumps(now) != pickle.dumps(snapshot)  # the ticks did change the program's state ...
    assert pickle.dumps(held) == pickle.dumps(snapshot)  # ... in Drake's copy, not in the context's
