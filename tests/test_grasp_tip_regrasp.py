"""The tip grip's regrasp turns the way the fingertip contacts say (Fig. 20's loop with what
the contacts taught; grasp/closure._squaring_turn_sign, program_flow.NextApproach).

The 2 cm cube 1.4 cm further out, 0.7 cm to the right and turned −7.3° (trial 3 of the
``mode_defaults_tip`` campaign of seed 0, with its seed): the fingertips first meet its
faces at the pads' opposite ends, the line between them 27° off their normals, and the
closure rejects it. The blind +5° of the thesis turned the palm the wrong way (the line
then 32° off) and the release flung the cube off its post; the contacts say which way the
faces are turned, and the second attempt at −5° holds it."""

import pytest

from hand_drake.episode.runner import LIFT_REQUIRED_M, SLIP_LIMIT_M, run_episode
from hand_drake.station.scenario import ObjectConfig, Scenario, with_overrides

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def turned_cube():
    x, y = ObjectConfig().xy_m
    scenario = with_overrides(Scenario(), object={"name": "small_cube", "xy_m": [x + 0.014416577470997501,
                                                                                y - 0.007145007106499466],
                                                  "yaw_deg": -7.3250156586928625}, seed=1081993679)
    return run_episode(scenario)


def test_a_rejected_tip_grasp_is_retried_turned_the_way_the_contacts_say(turned_cube):
    r = turned_cube.report
    assert r["success"], r["failure_reason"]
    assert r["attempts"] == 2
    first = [p for p in r["primitives"] if p["attempt"] == 1]
    closure = next(p for p in first if p["name"] == "closure")
    assert closure["outcome"] == "failure" and "outside the" in closure["detail"]
    turn = next(p for p in r["primitives"] if p["name"] == "next_approach")
    assert turn["detail"] == "attempt 2 at -5°, the way the fingertip contacts say the faces are turned"
    assert r["approach_angle_deg"] == -5.0
    # Squared up, the second closure passes the antipodal test, and the cube is lifted and held.
    assert r["closure"]["stable"] and r["closure"]["method"] == "antipodal"
    assert r["lift_height_m"] >= LIFT_REQUIRED_M and r["object_slip_m"] < SLIP_LIMIT_M
