"""The single post a small object rests on resists a twist, as a flat-topped post does.

Point contact touches a cube's face on a flat cylinder top at one point, which resists no
twist about the vertical: in a tip-grasp campaign a cube let go on the post kept turning
at 4–5°/s for seconds, and the regrasp met it 20° further round. The post's top now
touches at twelve points on its rim (station_plant._single_post_collision): a spun
cube stops at once and stays on the post."""

import math

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialVelocity

from hand_drake.station.builder import build_station
from hand_drake.station.scenario import scenario_from_data

SPIN_RAD_PER_S = 1.0


def _yaw_rad(X_WO) -> float:
    return RollPitchYaw(X_WO.rotation()).yaw_angle()


def _cube_on_its_post():
    """The station with the small cube on its post: (station, simulator, plant, the
    cube's body, the plant's mutable context)."""
    station = build_station(scenario_from_data({"object": {"name": "small_cube"}}))
    simulator = station.create_simulator()
    plant = station.plant
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    return station, simulator, plant, station.object_body, plant_context


def test_a_cube_spun_on_its_post_stops_and_stays_on_it():
    _, simulator, plant, cube, plant_context = _cube_on_its_post()
    simulator.AdvanceTo(0.1)  # settled on the post
    rest = plant.EvalBodyPoseInWorld(plant_context, cube)
    plant.SetFreeBodySpatialVelocity(plant_context, cube,
                                     SpatialVelocity(w=[0.0, 0.0, SPIN_RAD_PER_S], v=[0.0, 0.0, 0.0]))
    simulator.AdvanceTo(0.3)
    X_WO = plant.EvalBodyPoseInWorld(plant_context, cube)
    w_z = plant.EvalBodySpatialVelocityInWorld(plant_context, cube).rotational()[2]
    # Torsional friction on the rim, μ·N·r, stops 1 rad/s within a few ms and under a
    # degree; on one contact point the cube would still turn at ≈ 1 rad/s (11° by now).
    assert abs(w_z) < 0.02
    assert abs(math.degrees(_yaw_rad(X_WO) - _yaw_rad(rest))) < 2.0
    assert np.linalg.norm(X_WO.translation() - rest.translation()) < 0.001


def test_the_post_supports_a_cube_off_its_centre_as_far_as_its_rim():
    station, simulator, plant, cube, plant_context = _cube_on_its_post()
    # 3 mm off the 4 mm post's axis: inside the rim's twelve points (3.86 mm to the sides
    # between them), which the cube's weight must not tip over.
    X_WO = station.X_WO_initial
    plant.SetFreeBodyPose(plant_context, cube, RigidTransform(X_WO.rotation(), X_WO.translation() + [0.003, 0.0, 0.0]))
    simulator.AdvanceTo(0.3)
    X_WO_end = plant.EvalBodyPoseInWorld(plant_context, cube)
    tilt_deg = math.degrees(math.acos(np.clip(X_WO_end.rotation().matrix()[2, 2], -1.0, 1.0)))
    assert tilt_deg < 1.0
    assert abs(X_WO_end.translation()[2] - X_WO.translation()[2]) < 0.001
