"""Each grasp mode of Fig. 7 grasps, lifts and holds its default object,
and the egg and the hammer are held by their breakaway settings (ch. 4, App. A).

Success is the episode's ground-truth judgement (lifted ≥ 10 cm, held 1 s with < 5 mm and
< 5° of motion relative to the palm); each test also checks that the grasp was the one the
mode stands for, from the logged joint angles and the measured contact forces. Each
episode runs once (module fixtures); the cylindrical mode is tests/test_grasp_system.py's
default grasp.
"""

import math

import numpy as np
import pytest

from hand_drake.episode.runner import LIFT_REQUIRED_M, SLIP_LIMIT_M, run_episode
from hand_drake.objects.catalogue import MODE_DEFAULT_OBJECT, get_object_spec
from hand_drake.params.upenn_hand import grasp_mode_palm_angle
from hand_drake.station.scenario import Scenario, with_overrides

pytestmark = pytest.mark.slow

# The closure test each mode's grip is judged by (hand_drake.grasp.closure).
CLOSURE_METHOD = {"spherical": "lp", "tip": "antipodal", "hook": "hook", "pinch": "pinch"}


@pytest.fixture(scope="module", params=sorted(CLOSURE_METHOD))
def mode_grasp(request):
    """(mode, episode) with only the mode named: the object is the mode's default."""
    return request.param, run_episode(with_overrides(Scenario(), hand={"mode": request.param}))


@pytest.fixture(scope="module")
def egg_grasp():
    return run_episode(with_overrides(Scenario(), object={"name": "egg"}))


@pytest.fixture(scope="module")
def hammer_grasp():
    return run_episode(with_overrides(Scenario(), object={"name": "hammer"}))


def _final_joints(episode):
    """Last logged hand joint angles (potentiometer order: thumb q1, q2, finger_a q1, q2,
    finger_b q1, q2, palm ψ), rad."""
    log = episode.station.loggers["hand.joint_position_measured"].FindLog(episode.simulator.get_context())
    return log.data()[:, -1]


def _assert_held(report):
    assert report["success"], report["failure_reason"]
    assert report["attempts"] == 1
    assert report["lift_height_m"] >= LIFT_REQUIRED_M
    assert report["object_slip_m"] < SLIP_LIMIT_M
    assert report["hold_s"] >= 1.0 - 0.03


def test_each_mode_lifts_and_holds_its_default_object(mode_grasp):
    mode, episode = mode_grasp
    r = episode.report
    assert r["mode"] == mode and r["object"] == MODE_DEFAULT_OBJECT[mode]
    _assert_held(r)
    assert r["closure"]["stable"] and r["closure"]["method"] == CLOSURE_METHOD[mode]


def test_each_mode_uses_its_own_fingers(mode_grasp):
    """Spherical: all three fingers close round the ball; tip, hook and pinch: the thumb
    stays open; hook: the movable fingers keep their pre-curled hook shape and carry the
    basket with forces of the order of its weight; pinch: the palm DOF closed from 0 onto
    the cube and stopped short of where the curled fingers' side faces meet (the preset)."""
    mode, episode = mode_grasp
    q = _final_joints(episode)
    thumb_q1, movable_q1 = q[0], q[[2, 4]]
    open_q1 = -math.radians(45.0)
    if mode == "spherical":
        assert thumb_q1 > open_q1 + math.radians(20.0) and np.all(movable_q1 > open_q1 + math.radians(20.0))
    else:
        assert thumb_q1 == pytest.approx(open_q1, abs=math.radians(1.0))
    if mode == "hook":
        np.testing.assert_allclose(movable_q1, math.radians(39.0), atol=math.radians(1.0))
        weight = get_object_spec("handle").mass_kg * 9.81
        assert episode.report["max_contact_force_N"] < weight
    if mode == "pinch":
        assert math.radians(2.0) < q[6] < grasp_mode_palm_angle("pinch") - math.radians(1.0)


def test_the_egg_is_held_under_its_crush_limit(egg_grasp):
    r = egg_grasp.report
    _assert_held(r)
    assert r["break_torque"] == pytest.approx(0.25)
    assert r["crush_force_limit_N"] == pytest.approx(25.0)
    # Every hand→object contact force, sampled every 28 ms, stayed under the limit.
    assert 0.0 < r["max_contact_force_N"] < r["crush_force_limit_N"]
    assert max(egg_grasp.truth.max_contact_force) == pytest.approx(r["max_contact_force_N"])


def test_the_hammer_is_held_by_a_firm_break_torque(hammer_grasp):
    r = hammer_grasp.report
    _assert_held(r)
    assert r["break_torque"] == pytest.approx(1.5)
    assert get_object_spec("hammer").mass_kg == pytest.approx(0.42, abs=0.01)
    # The breakaway clutches were reset to the firm setting before the grasp.
    log = hammer_grasp.station.loggers["hand.break_torque"].FindLog(hammer_grasp.simulator.get_context())
    np.testing.assert_allclose(log.data()[:, -1], 1.5, rtol=0.01)
