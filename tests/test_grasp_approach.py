"""Pre-grasp poses: the palm faces the object, and the PUMA can reach them."""

import numpy as np
import pytest

from hand_drake.grasp.approach import X_EH, approach_kind, flange_target, grasp_centre_x_H, plan_approach
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.puma.kinematics import flange_pose, solve_nearest
from hand_drake.puma.named_poses import named_pose

CYLINDER = ObjectEstimate(center_W=(0.6, 0.0, 0.30), height_m=0.12, radius_m=0.03, grasp_height_m=0.06)
SPHERE = ObjectEstimate(center_W=(0.6, 0.0, 0.42), height_m=0.08, radius_m=0.04, grasp_height_m=0.04)


@pytest.mark.parametrize("angle", [-30.0, -5.0, 0.0, 5.0, 30.0])
def test_side_approach_faces_the_object_horizontally(angle):
    plan = plan_approach(CYLINDER, "cylindrical", angle)
    R, p = plan.X_WH[:3, :3], plan.X_WH[:3, 3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    assert abs(plan.direction_W[2]) < 1e-12 and R[2, 1] == pytest.approx(1.0)  # y_H up: flexion plane level
    axis = np.array([0.6, 0.0, 0.36])
    # The palm normal points at the object's axis once the palm is shifted by the
    # cylindrical grasp centre along x_H, the angle turned about W's z.
    to_axis = axis - (p + R[:, 0] * grasp_centre_x_H("cylindrical"))
    np.testing.assert_allclose(np.cross(plan.direction_W, to_axis), 0.0, atol=1e-12)
    assert np.degrees(np.arctan2(plan.direction_W[1], plan.direction_W[0])) == pytest.approx(angle)
    assert np.linalg.norm(to_axis) == pytest.approx(0.03 + 0.04)
    assert plan.max_distance_m > np.linalg.norm(to_axis) - 0.03


def test_top_approach_faces_down():
    plan = plan_approach(SPHERE, "spherical", 20.0)
    np.testing.assert_allclose(plan.direction_W, [0, 0, -1])
    assert plan.X_WH[2, 3] == pytest.approx(0.42 + 0.08 + 0.04)
    # The object's centre sits where the three flexion planes meet (x_H of the grasp centre).
    offset = np.array([0.6, 0.0]) - plan.X_WH[:2, 3]
    np.testing.assert_allclose(offset, plan.X_WH[:2, 0] * grasp_centre_x_H("spherical"), atol=1e-12)


@pytest.mark.parametrize("mode, estimate", [("cylindrical", CYLINDER), ("spherical", SPHERE), ("hook", SPHERE)])
@pytest.mark.parametrize("angle", [-20.0, 0.0, 20.0])
def test_the_puma_reaches_every_pre_grasp_pose(mode, estimate, angle):
    plan = plan_approach(estimate, mode, angle)
    X_AE = flange_target(plan.X_WH)
    q = solve_nearest(X_AE, named_pose("qr")).as_array()
    np.testing.assert_allclose(flange_pose(q) @ X_EH(), plan.X_WH, atol=1e-9)


def test_unknown_mode():
    from hand_drake.errors import InputError

    with pytest.raises(InputError, match="mode must be one of"):
        approach_kind("fist")


def test_a_depth_reach_starts_its_clearance_above_the_target():
    from hand_drake.grasp.approach import depth_reach_target_m
    from hand_drake.grasp.setup import MODE_BEHAVIOUR

    cube = ObjectEstimate(center_W=(0.6, 0.0, 0.42), height_m=0.02, radius_m=0.0141, grasp_height_m=0.01)
    target = depth_reach_target_m("tip", MODE_BEHAVIOUR["tip"], cube)
    plan = plan_approach(cube, "tip", 0.0, target_depth_m=target, clearance_m=0.04)
    assert plan.X_WH[2, 3] == pytest.approx(0.42 + 0.02 + target + 0.04)
    assert plan.depth_reach_m == pytest.approx(0.04)
    # The freely closing fingertips of the tip mode meet the cube 3 mm above its middle,
    # some 11 cm below the palm.
    from hand_drake.grasp.finger_sweep import fingertip_depth_m

    tips = fingertip_depth_m(0.035 - 0.0141)
    assert target + 0.01 == pytest.approx(tips + 0.003)
    assert 0.10 < tips < 0.117


def test_a_tall_object_is_met_near_its_top():
    from hand_drake.grasp.approach import FINGERTIP_PALM_ABOVE_TOP_MIN_M, depth_reach_target_m
    from hand_drake.grasp.setup import SPHERICAL_PRECISION

    hammer = ObjectEstimate(center_W=(0.6, 0.0, 0.3), height_m=0.274, radius_m=0.035, grasp_height_m=0.14)
    assert depth_reach_target_m("spherical", SPHERICAL_PRECISION, hammer) == FINGERTIP_PALM_ABOVE_TOP_MIN_M


def test_the_hook_slides_its_handle_from_beyond_the_fingertips_onto_their_arrays():
    import math

    from hand_drake.grasp.approach import HOOK_CLEARANCE_M, HOOK_HANDLE_DIAMETER_M, hook_entry
    from hand_drake.grasp.finger_sweep import free_closing_angles, link2_palmar_point
    from hand_drake.grasp.setup import HOOK_PRESHAPE_Q1_RAD
    from hand_drake.params.upenn_hand import UPennHandParams

    f, palm = UPennHandParams().finger, UPennHandParams().palm
    entry = hook_entry()
    q1, q2 = free_closing_angles(HOOK_PRESHAPE_Q1_RAD - f.joint1_open_rad)
    assert math.degrees(q1 + q2) == pytest.approx(95.0)  # link 2 rises gently to the tip
    knuckle_x = palm.movable_lobe_x_m - palm.movable_joint1_offset_m
    tip = link2_palmar_point(q1, q2, f.link2_length_m - f.tip_radius_m)
    # The handle starts clear of the fingertips, beyond and above them ...
    assert entry.start_x_H - HOOK_HANDLE_DIAMETER_M / 2 > knuckle_x + tip[0] + f.tip_radius_m
    bottom = entry.top_depth_m + HOOK_HANDLE_DIAMETER_M
    assert bottom == pytest.approx(palm.joint1_height_m + tip[1] - HOOK_CLEARANCE_M)
    # ... and slides back over link 2's fingertip array (from 2.65 cm along to the tip).
    flat_start = f.link2_length_m - f.tip_radius_m - f.fingertip_flat_length_m
    along = (entry.seat_x_H - knuckle_x - link2_palmar_point(q1, q2, 0.0)[0]) / math.sin(q1 + q2)
    assert flat_start < along < f.link2_length_m - f.tip_radius_m
    assert entry.slide_m > 0.0
