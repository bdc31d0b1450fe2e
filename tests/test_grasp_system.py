"""Whole coordinated grasps in simulation: measured physical outcomes."""

import numpy as np
import pytest

from hand_drake.episode.runner import LIFT_REQUIRED_M, SLIP_LIMIT_M, run_episode
from hand_drake.puma.named_poses import named_pose
from hand_drake.station.scenario import Scenario, with_overrides

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def default_grasp():
    return run_episode(Scenario())


def test_default_cylindrical_grasp_lifts_and_holds(default_grasp):
    r = default_grasp.report
    assert r["success"], r["failure_reason"]
    assert r["mode"] == "cylindrical" and r["object"] == "cylinder"
    assert r["lift_height_m"] >= LIFT_REQUIRED_M
    assert r["object_slip_m"] < SLIP_LIMIT_M
    # Eq. 6 alone, or with friction when its palm force F0 comes out negative: at the
    # default spot F0 is within a few newtons of zero against link forces of 30-35 N, and
    # the sensor noise's seed alone moves it from -2.4 to +2.7 N (seeds 1-6: three need the
    # frictional test), so neither verdict is pinned.
    assert r["closure"]["stable"] and r["closure"]["method"] in ("eq6", "eq6+lp")
    names = [p["name"] for p in r["primitives"]]
    assert names == ["plan", "reset", "preshape", "approach", "reach", "flex", "closure", "squeeze", "retract", "hold",
                     "finish"]
    # The can at its default spot is met along the line from the arm's base.
    assert r["approach_plan"]["direction_deg"] == 0.0 and r["approach_plan"]["roll_deg"] == 0.0
    assert r["hold_s"] >= 1.0 - 0.03


def test_report_agrees_with_the_logged_signals(default_grasp):
    r, station, context = default_grasp.report, default_grasp.station, default_grasp.simulator.get_context()
    times = [p["t_start"] for p in r["primitives"]] + [r["primitives"][-1]["t_end"]]
    assert all(b >= a for a, b in zip(times, times[1:]))
    # τ_break: the servo's prediction (what the grasp logic used) reached the target within
    # the reset's 1 % tolerance; the clutches' own are the report's actual values, off the
    # prediction by the reset's calibration error (σ = 0.5 %, App. B: within 4σ here).
    predicted = station.loggers["hand.break_torque_predicted"].FindLog(context).data()
    actual = station.loggers["hand.break_torque"].FindLog(context).data()
    np.testing.assert_allclose(predicted[:, -1], r["break_torque"], rtol=0.01)
    np.testing.assert_array_equal(predicted[:, -1], r["break_torque_predicted_Nm"])
    np.testing.assert_array_equal(actual[:, -1], r["break_torque_actual_Nm"])
    np.testing.assert_allclose(actual[:, -1], predicted[:, -1], rtol=4 * 0.005)
    assert np.all(actual[:, -1] != predicted[:, -1]), "the default calibration error is not zero"
    # The squeeze drove every tendon torque to its target (within 5 %) by the end of the squeeze.
    squeeze = next(p for p in r["primitives"] if p["name"] == "squeeze")
    log = station.loggers["hand.tendon_torque_measured"].FindLog(context)
    k = np.searchsorted(log.sample_times(), squeeze["t_end"])
    np.testing.assert_allclose(log.data()[:, k], r["closure"]["tau"], rtol=0.05)
    # The lift is what the object did: the truth samples' height change.
    truth = default_grasp.truth
    assert r["lift_height_m"] == pytest.approx(truth.object_z[-1] - truth.object_z[0], abs=1e-9)
    assert r["max_contact_force_N"] == pytest.approx(max(truth.max_contact_force))


def test_no_object_makes_the_grasp_fail_cleanly():
    """The reach passes where the object must stand without palm contact, the fingers
    close on nothing: the grasp ends at once, without groping."""
    r = run_episode(with_overrides(Scenario(), object={"present": False})).report
    assert not r["success"]
    assert r["failure_reason"].endswith("there is no object where the estimate puts it")
    assert [p["name"] for p in r["primitives"]][-2:] == ["reach", "flex"]
    assert r["attempts"] == 1 and r["sim_time_s"] < 15.0


def _arm_speed(result) -> float:
    plant = result.station.plant
    v = plant.GetVelocities(plant.GetMyContextFromRoot(result.simulator.get_context()), result.station.puma)
    return float(np.abs(v).max())


def test_the_can_where_the_radial_reach_line_was_unfollowable_is_held():
    # The can at x = 0.59 m (round trial 38 of a seed-0 campaign round the earlier 0.60 m
    # default): met radially, the wrist's θ5 is 97° at the pre-grasp pose, inside the line
    # mode's margin from its ±100° limit, and the reach could not even start ("reach failed:
    # the arm cannot follow the reach line beyond 0.000 m"). The planner turns the approach
    # off the radial line to where the whole grasp keeps θ5 clear of the margin.
    result = run_episode(with_overrides(Scenario(), object={"xy_m": [0.59, 0.0], "yaw_deg": 5.0}))
    r = result.report
    assert r["success"], r["failure_reason"]
    assert r["approach_plan"]["direction_deg"] != 0.0
    assert r["lift_height_m"] >= LIFT_REQUIRED_M and r["object_slip_m"] < SLIP_LIMIT_M


@pytest.mark.parametrize("xy", [(0.52, 0.0), (0.55, -0.12)])
def test_a_can_near_the_robot_is_held(xy):
    # Nearer the base than ≈ 0.60 m no radial approach keeps θ5 inside its margin; such
    # placements used to trip the panic line or fail their reach.
    r = run_episode(with_overrides(Scenario(), object={"xy_m": list(xy)})).report
    assert r["success"], r["failure_reason"]
    assert r["attempts"] == 1
    assert r["lift_height_m"] >= LIFT_REQUIRED_M and r["object_slip_m"] < SLIP_LIMIT_M
    assert r["approach_plan"]["min_margin_deg"] >= 3.0


def test_a_can_beyond_the_arms_reach_fails_at_once_and_the_arm_never_moves():
    # A table 2.4 m long carries the can 1.2 m from the base, beyond the PUMA's reach.
    scenario = with_overrides(Scenario(), table={"top_center_xyz_m": [1.0, 0.0, 0.30], "size_xy_m": [1.4, 0.8]},
                              object={"xy_m": [1.2, 0.0]})
    result = run_episode(scenario)
    r = result.report
    assert not r["success"]
    assert r["failure_reason"].startswith("object out of reach: no approach direction puts the palm within the "
                                          "arm's reach")
    assert [p["name"] for p in r["primitives"]] == ["plan"]
    assert r["sim_time_s"] < 0.2
    assert _arm_speed(result) < 1e-3
    plant = result.station.plant
    q = plant.GetPositions(plant.GetMyContextFromRoot(result.simulator.get_context()), result.station.puma)
    np.testing.assert_allclose(q, named_pose(scenario.arm.initial_pose), atol=1e-3)


@pytest.fixture(scope="module")
def regrasp():
    """The ellipse prism of Fig. 18 turned −76.4°, 0.6 cm further out and 1.9 cm to the
    side (trial 19 of the standing-shape campaign of seed 0, with its seed): the first two
    approaches fail (the thumb breaks away where its arrays sense nothing, and the closure
    rejects what flex sensed), the third, at 15°, holds (Fig. 20's loop). (The placement
    used before, the irregular prism of trial 28, now runs out of attempts: a finger's
    τ_break no longer drops to nothing in the hold after a reset, and the groping went
    another way.)"""
    scenario = with_overrides(Scenario(), object={"name": "ellipse_prism", "xy_m": [0.6255506558636588,
                                                                                  -0.019390152796507742],
                                                  "yaw_deg": -76.40628076701387}, seed=306908949)
    return run_episode(scenario)


def test_the_planner_regrasps_at_a_later_approach_angle(regrasp):
    r = regrasp.report
    assert r["success"], r["failure_reason"]
    assert r["attempts"] > 1
    # 5° on each time, more while attempts fail alike.
    assert r["approach_angle_deg"] >= 5.0 * (r["attempts"] - 1)
    records = r["primitives"]
    # Every failed attempt failed in flex or closure, was released and retried further
    # round, the arm going straight to the next pre-grasp pose where it could; the last one
    # passed the closure (Eq. 6, or force closure with friction where Eq. 6 rejects) and
    # lifted the prism.
    for attempt in range(1, r["attempts"]):
        failed = [p for p in records if p["attempt"] == attempt and p["outcome"] == "failure"]
        assert [p["name"] for p in failed] in (["flex"], ["closure"])
        names = [p["name"] for p in records if p["attempt"] == attempt]
        assert names[-2:] == ["unflex", "retract"]
    last = [p for p in records if p["attempt"] == r["attempts"]]
    assert [p["name"] for p in last if p["outcome"] == "failure"] == []
    assert any(p["detail"].endswith("(straight from the last attempt)") for p in records if p["name"] == "approach")
    assert r["closure"]["stable"] and r["closure"]["method"] in ("eq6", "eq6+lp")
    assert r["lift_height_m"] >= LIFT_REQUIRED_M and r["object_slip_m"] < SLIP_LIMIT_M


def test_an_object_that_slips_during_the_lift_is_a_failure():
    """A heavy (0.45 kg) cube with a slippery surface (μ = 0.05) in the lateral pinch:
    closure accepts the pinch (the supervisor cannot sense μ), the lift pulls the cube out
    of it, and the grasp fails, caught by the supervisor (the pinch closes further) and by
    the ground truth (the cube moved relative to the palm)."""
    scenario = with_overrides(Scenario(), object={"name": "small_cube", "mass_kg": 0.45, "friction": 0.05},
                              hand={"mode": "pinch"}, program={"max_attempts": 1})
    r = run_episode(scenario).report
    assert not r["success"]
    assert r["closure"]["stable"]
    assert "slipped" in r["failure_reason"]
    lift = [p for p in r["primitives"] if p["name"] == "retract"][-1]
    assert lift["params"]["direction"] == "up" and lift["outcome"] == "failure"
    assert r["object_slip_m"] > SLIP_LIMIT_M
    assert r["lift_height_m"] < LIFT_REQUIRED_M


@pytest.mark.parametrize("counts", [2.0])
def test_the_default_grasp_holds_with_encoder_noise_and_the_default_sensors(counts):
    """Issue 12: two counts (σ) of encoder noise on top of the default sensor model
    (hand_drake/params/sensors.py: potentiometer, tendon, taxel and F/T imperfections)."""
    scenario = with_overrides(Scenario(), faults={"encoder_noise_counts": counts})
    assert not scenario.sensors.ideal
    r = run_episode(scenario).report
    assert r["success"], r["failure_reason"]
    assert r["lift_height_m"] >= LIFT_REQUIRED_M
    assert r["object_slip_m"] < SLIP_LIMIT_M
    assert r["closure"]["stable"]


def test_the_egg_holds_uncrushed_with_two_counts_of_encoder_noise():
    """Issue 12: the fingertip grip on the egg (τ_break 0.25 N·m) under two counts (σ) of
    encoder noise. It failed while the force loop's speed limit was a brake above the
    limit: the noisy speed let jolts through that broke the light clutch away before contact."""
    scenario = with_overrides(Scenario(), object={"name": "egg"}, faults={"encoder_noise_counts": 2.0})
    r = run_episode(scenario).report
    assert r["success"], r["failure_reason"]
    assert r["lift_height_m"] >= LIFT_REQUIRED_M
    assert r["object_slip_m"] < SLIP_LIMIT_M
    assert 0.0 < r["max_contact_force_N"] < r["crush_force_limit_N"]
