"""The palm drive (ch. 3, "One Special Set"): one motor turns both movable fingers, the
coupling holds, the worm is non-backdrivable, and the pinch squeezes the side faces."""

import numpy as np
import pytest

from hand_drake.control.hand_servo import ServoMode
from hand_drake.errors import InputError
from hand_drake.station.hand_bench import HandBench
from hand_drake.hand.palm_drive import PalmDrive
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle
from hand_drake.units import DEG

P = UPennHandParams()
POS, TORQUE = ServoMode.POSITION, ServoMode.TORQUE


def advance_by(bench, dt):
    bench.advance(bench.time + dt)


def test_palm_moves_both_fingers_together_between_grasp_modes():
    bench = HandBench(mode="cylindrical")
    target = grasp_mode_palm_angle("tip")
    bench.command([POS] * 4, [0.0, 0.0, 0.0, bench.palm_motor_angle(target)])
    for _ in range(40):
        advance_by(bench, 0.01)
        psi_a, psi_b = bench.palm_angles()
        assert psi_a == pytest.approx(psi_b, abs=1e-3 * DEG), "the coupler keeps the movable fingers together"
    assert bench.palm_angles()[0] == pytest.approx(target, abs=0.05 * DEG)
    assert bench.output("hand.joint_position_measured")[6] == pytest.approx(target, abs=0.05 * DEG)


def test_unpowered_palm_holds_an_external_torque():
    bench = HandBench(mode="spherical")
    bench.command([POS, POS, POS, TORQUE], [0.0, 0.0, 0.0, 0.0])
    advance_by(bench, 0.02)
    psi_before = bench.palm_angles()[0]
    counts_before = bench.output("hand.encoder_counts")[3]
    bench.apply_joint_torques({"hand_palm_joint_a": -0.9 * P.palm_drive.static_limit_Nm})
    advance_by(bench, 0.08)
    assert abs(bench.palm_angles()[0] - psi_before) < 0.5 * DEG
    assert bench.output("hand.encoder_counts")[3] == counts_before
    # At rest (the palm DOF bears no gravity), the worm's reaction is the applied torque.
    assert bench.gravity_torque("hand_palm_joint_a") == pytest.approx(0.0, abs=1e-12)
    assert bench.output("hand.joint_torque")[6] == pytest.approx(0.9 * P.palm_drive.static_limit_Nm, rel=1e-4)


def test_pinch_squeezes_the_movable_fingers_side_faces_together():
    """Pinch (ch. 3, Fig. 8): with the movable fingers pre-curled, turning the palm DOF
    closes their sides onto each other; the palm motor then stalls against that contact."""
    bench = HandBench(mode="cylindrical")
    for finger in ("finger_a", "finger_b"):
        bench.set_finger(finger, 45 * DEG)
    bench.command([POS, POS, POS, TORQUE], [0.0] + [bench.drive_output(f, "motor_state")[0]
                                                     for f in ("finger_a", "finger_b")] + [0.03])
    advance_by(bench, 0.3)
    def finger_of(geometry):
        return next((f for f in ("thumb", "finger_a", "finger_b") if geometry.startswith(f"hand_{f}_")), geometry)

    pairs = {frozenset((finger_of(a), finger_of(b))) for a, b, _, _ in bench.contacts()}
    assert frozenset(("finger_a", "finger_b")) in pairs
    psi = bench.palm_angles()[0]
    assert 3 * DEG < psi < 20 * DEG, "stopped by the fingers meeting, near the pinch preset"
    squeeze = bench.output("hand.joint_torque")[6]
    static = 0.03 * P.palm_drive.gear_ratio * P.palm_drive.worm_efficiency
    # At least the static squeeze; more by the rotor's impact energy (it turns the fingers
    # ≈ 10° from rest before they meet), which the non-backdrivable worm then holds, but
    # well below the static limit.
    assert static < squeeze < 0.75 * P.palm_drive.static_limit_Nm
    speed = bench.drive_output("palm", "motor_state")[1]
    assert abs(speed) < 1.0, "stalled"


def test_palm_drive_rejects_bad_parameters():
    bench = HandBench()
    with pytest.raises(InputError, match="drive period"):
        PalmDrive(bench.model, period_s=0.0)
    with pytest.raises(InputError, match="palm angle"):
        bench.systems.palm_drive.set_palm_angle(bench.systems.palm_drive.GetMyMutableContextFromRoot(bench.context),
                                                np.radians(200))
