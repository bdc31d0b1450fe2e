"""The default grasp with App. C's machines free-running (``rates: {free_running: true}``):
each controller on its own seeded phase and clock rate, the supervisor's commands reaching
the servo and the PUMA controller one buffer later. The grasp must hold as it does
phase-locked."""

import pytest

from hand_drake.episode.runner import LIFT_REQUIRED_M, SLIP_LIMIT_M, run_episode
from hand_drake.station.scenario import scenario_from_data

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("seed", [1])
def test_default_grasp_holds_with_free_running_machines(seed):
    result = run_episode(scenario_from_data({"seed": seed, "rates": {"free_running": True}}))
    clocks = result.station.clocks
    assert clocks.free_running and set(result.station.buffers) == {"arm_command", "servo_mode", "servo_setpoint"}
    # The machines really are out of step: no two share a phase.
    phases = [c.offset_s for c in (clocks.hand_sensors, clocks.puma_controller, clocks.supervisor,
                                   clocks.secondary_sensors)]
    assert len(set(phases)) == len(phases) and min(phases) > 0.0
    r = result.report
    assert r["success"], r["failure_reason"]
    assert r["lift_height_m"] >= LIFT_REQUIRED_M
    assert r["object_slip_m"] < SLIP_LIMIT_M
    assert r["closure"]["stable"]
    assert r["hold_s"] >= 1.0 - 0.03
