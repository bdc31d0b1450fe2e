"""The soft fingertips' torsional friction (hand_drake.hand.soft_fingertip_torsion): the
patch's limit and stick-slip law, and a cube held by two fingertips that swung on the line
between them before the model existed."""

import math

import numpy as np
import pytest

from hand_drake.episode.runner import SLIP_LIMIT_RAD, run_episode
from hand_drake.hand.soft_fingertip_torsion import combined_friction, patch_twist, torsion_limit_Nm
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.station.scenario import ObjectConfig, scenario_from_data

PAD = UPennHandParams().contact.pad
TIP_RADIUS_M = UPennHandParams().finger.tip_radius_m


def _limit(normal_force_N, mu=0.9):
    return torsion_limit_Nm(normal_force_N, mu, tip_radius_m=TIP_RADIUS_M, pad_stiffness_N_per_m=PAD.stiffness_N_per_m)


def test_the_patch_resists_a_few_millinewton_metres_at_a_squeeze_and_grows_as_its_force_to_the_1_5():
    # 10 N into the 6 mm tip on a 2e5 N/m pad: δ = 50 µm, a = √(6 mm · 50 µm) = 0.55 mm,
    # M_max = (3π/16) · 0.9 · 0.55 mm · 10 N = 2.9 mN·m.
    assert _limit(10.0) == pytest.approx(2.90e-3, rel=0.01)
    assert _limit(40.0) / _limit(10.0) == pytest.approx(4.0**1.5, rel=1e-9)  # a grows as √N
    assert _limit(10.0, mu=0.45) == pytest.approx(_limit(10.0) / 2, rel=1e-9)
    assert _limit(0.0) == 0.0


def test_pairs_combine_their_friction_as_drake_does():
    assert combined_friction(1.0, 0.9) == pytest.approx(2 * 0.9 / 1.9)
    assert combined_friction(0.8, 0.8) == pytest.approx(0.8)
    assert combined_friction(0.0, 0.0) == 0.0


STIFF, DAMP, STEP = 0.05, 1e-4, 0.000875


def _twist(twist, w, limit):
    return patch_twist(twist, w, limit, stiffness_Nm_per_rad=STIFF, damping_Nm_s_per_rad=DAMP, step_s=STEP)


def test_below_its_limit_the_patch_sticks_as_a_spring_and_damper():
    phi, moment = _twist(1e-3, 0.2, limit=1e-3)
    assert phi == pytest.approx(1e-3 + 0.2 * STEP)
    assert moment == pytest.approx(-STIFF * phi - DAMP * 0.2)
    assert _twist(0.0, 0.0, limit=1e-3) == (0.0, 0.0)


def test_past_its_limit_the_patch_slides_at_the_limit_whichever_way_it_turns():
    for w in (50.0, -50.0):
        phi, moment = _twist(0.0, w, limit=1e-3)
        assert phi == pytest.approx(math.copysign(1e-3 / STIFF, w))  # held at the limit: no wind-up
        assert moment == pytest.approx(-math.copysign(1e-3, w))
    # Turning back from the limit, it sticks again at once.
    phi, moment = _twist(1e-3 / STIFF, -0.1, limit=1e-3)
    assert abs(moment) < 1e-3 and phi < 1e-3 / STIFF


def _yawed_cube(torsion: bool):
    """The tip grip of the 2 cm cube 1.5 cm further out, 1.2 cm to the left and yawed
    −13.4° (a campaign trial of ±2 cm and ±20°, with its seed)."""
    x, y = ObjectConfig().xy_m
    return run_episode(scenario_from_data({"seed": 6228730, "plant": {"soft_fingertip_torsion": torsion}, "object": {
        "name": "small_cube", "xy_m": [x + 0.0151, y + 0.0123], "yaw_deg": -13.4}}))


@pytest.fixture(scope="module")
def yawed_cube_grasp():
    return _yawed_cube(True)


def _turn_during_lift_rad(episode) -> float:
    """The largest rotation of the object relative to the palm from the lift's start on."""
    lift = next(r for r in episode.report["primitives"] if r["name"] == "retract" and r["params"].get("direction") == "up")
    return episode.truth.slip_and_turn_since(lift["t_start"])[1]


def test_a_cube_held_by_two_fingertips_does_not_swing_on_the_line_between_them(yawed_cube_grasp):
    report = yawed_cube_grasp.report
    assert report["success"], report["failure_reason"]
    assert report["closure"]["method"] == "antipodal"
    assert _turn_during_lift_rad(yawed_cube_grasp) < SLIP_LIMIT_RAD  # < 5° relative to the palm


@pytest.mark.slow
def test_with_point_contact_alone_the_same_cube_swings_on_the_fingertips():
    point_contact = _yawed_cube(False)
    assert point_contact.station.diagram.HasSubsystemNamed("soft_fingertip_torsion") is False
    assert _turn_during_lift_rad(point_contact) > math.radians(30.0)  # it swung 84° when measured


def test_the_torsion_acts_only_where_a_fingertip_touches_the_object(yawed_cube_grasp):
    station, simulator = yawed_cube_grasp.station, yawed_cube_grasp.simulator
    torsion = station.diagram.GetSubsystemByName("soft_fingertip_torsion")
    context = torsion.GetMyContextFromRoot(simulator.get_context())
    moments = context.get_discrete_state(1).get_value().reshape(3, 3)
    forces = torsion.GetOutputPort("applied_spatial_force").Eval(context)
    # Held at the end: the thumb (not in the tip grip) applies nothing, the two tips a
    # moment on the object and its reaction on their links, each within its limit.
    assert not moments[0].any() and moments[1:].any()
    assert len(forces) == 4
    assert all(np.linalg.norm(f.F_Bq_W.rotational()) < _limit(60.0, mu=1.0) for f in forces)
    assert all(not f.F_Bq_W.translational().any() for f in forces)


def test_a_knock_reaches_the_plant_through_the_torsion_model():
    from hand_drake.station.builder import build_station

    station = build_station(scenario_from_data({"plant": {"soft_fingertip_torsion": True},
                                                "faults": {"knock_object_at_s": 0.0035, "knock_impulse_Ns": [0.0, 0.02, 0.0]}}))
    simulator = station.create_simulator()
    simulator.AdvanceTo(0.005)  # inside the knock, long before a fingertip touches anything
    torsion = station.diagram.GetSubsystemByName("soft_fingertip_torsion")
    forces = torsion.GetOutputPort("applied_spatial_force").Eval(torsion.GetMyContextFromRoot(simulator.get_context()))
    assert [f.body_index for f in forces] == [station.object_body.index()]
    assert forces[0].F_Bq_W.translational()[1] > 0.0 and not forces[0].F_Bq_W.rotational().any()


def test_by_default_the_torsion_is_modelled_where_the_fingertips_alone_hold_the_object():
    from hand_drake.station.builder import build_station

    def modelled(data):
        return build_station(scenario_from_data(data)).diagram.HasSubsystemNamed("soft_fingertip_torsion")

    # "fingertip_grips": the tip mode's cube and the spherical mode's precision grip of the
    # egg, not the can's enveloping wrap nor the cube in the lateral pinch.
    assert modelled({"object": {"name": "small_cube"}}) and modelled({"object": {"name": "egg"}})
    assert not modelled({}) and not modelled({"hand": {"mode": "pinch"}})
    assert modelled({"plant": {"soft_fingertip_torsion": True}})
    assert not modelled({"object": {"name": "small_cube"}, "plant": {"soft_fingertip_torsion": False}})
