"""Mode behaviours and the torques the primitives derive from the breakaway setting."""

import math

import pytest

from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.setup import MODE_BEHAVIOUR, SPHERICAL_ENVELOP_MIN_RADIUS_M, GraspSetup
from hand_drake.objects.catalogue import get_object_spec
from hand_drake.params.upenn_hand import GRASP_MODES, UPennHandParams

P = UPennHandParams()


def make(mode="cylindrical", radius=0.045, break_torque=0.8):
    return GraspSetup(mode=mode, estimate=ObjectEstimate((0.6, 0.0, 0.3), 0.1, radius, 0.05),
                      break_torque_Nm=break_torque)


def test_every_grasp_mode_has_a_behaviour():
    assert set(MODE_BEHAVIOUR) == set(GRASP_MODES)
    assert MODE_BEHAVIOUR["tip"].flex_fingers == (False, True, True)
    assert MODE_BEHAVIOUR["pinch"].flex_fingers == (False, False, False)


@pytest.mark.parametrize("name, grip", [("sphere", "envelop"), ("egg", "fingertip"), ("hammer", "fingertip")])
def test_the_spherical_mode_grips_small_objects_by_the_fingertips(name, grip):
    spec = get_object_spec(name)
    assert (spec.bounding_radius_m >= SPHERICAL_ENVELOP_MIN_RADIUS_M) == (grip == "envelop")
    assert make("spherical", radius=spec.bounding_radius_m).behaviour.grip == grip


def test_flex_breaks_joint_1_away_and_then_holds_its_tendon_torque():
    # Eq. 1 with the worms' losses: τ_m η = τ_break/G1 + τ2/G2.
    s = make(break_torque=0.8)
    g = P.gear_train
    tau2 = s.flex_tendon_torque_Nm
    assert tau2 == pytest.approx(0.8 * 0.8)
    assert s.flex_motor_torque_Nm * g.worm_efficiency == pytest.approx(0.8 / g.joint1_ratio + tau2 / g.joint2_ratio)
    assert s.flex_motor_torque_Nm == pytest.approx(0.030, abs=0.001)
    # A firm setting asks for more than the motor has: it presses at peak torque.
    assert make(break_torque=1.5).flex_motor_torque_Nm == P.motor.peak_torque_Nm
    # A gentle one presses gently, and squeezes gently.
    gentle = make(break_torque=0.25)
    assert gentle.flex_motor_torque_Nm < 0.01 and gentle.squeeze_tendon_torque_Nm == pytest.approx(0.375)


@pytest.mark.parametrize("mode, q1_deg", [("pinch", 45.0), ("hook", 39.0)])
def test_pre_shapes_are_motor_angles_of_free_closing(mode, q1_deg):
    angles = make(mode).preshape_motor_angles()
    travel = math.radians(q1_deg) - P.finger.joint1_open_rad
    assert angles == (0.0, pytest.approx(P.gear_train.joint1_ratio * travel),
                      pytest.approx(P.gear_train.joint1_ratio * travel))
    assert make("cylindrical").preshape_motor_angles() == (0.0, 0.0, 0.0)


def test_the_pinch_approaches_with_the_palm_dof_open():
    assert make("pinch").approach_palm_angle_rad == 0.0
    assert make("tip").approach_palm_angle_rad == pytest.approx(math.pi / 2)
