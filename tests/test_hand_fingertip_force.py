"""The fingertip force of a squeeze, measured with the fingertip force/moment sensor
against a fixed peg (App. A: "Maximum Fingertip Force: 50 N dynamically"; ch. 4, Eq. 1).

The thumb closes onto a frictionless 1 cm steel peg set where its fingertip pad meets it
with link 1 free, at a chosen distance along link 2 from joint 2; it is then squeezed at
the motor's peak torque. Joint 1 breaks away on the tip contact and the worm holds it, so
link 2 presses with τ2 = G2 (η τ_peak − τ_break/G1) (Eq. 1 with the worms' efficiency) and
the fingertip force is τ2 over the contact's distance from joint 2
(``UPennHandParams.squeeze_fingertip_force_N``; the README's "Fingertip force"). At the
default τ_break = 0.8 N·m that is App. A's 50 N 3.09 cm out along link 2 (near the base
of the fingertip piece, whose flat pad spans 2.65–4.9 cm) and 40.9 N at the pad's middle.
"""

import numpy as np
import pytest

from hand_drake.control.hand_servo import ServoMode
from hand_drake.hand.breakaway_clutch import SLIPPING
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.sensors.attachment import add_sensor
from hand_drake.sensors.fingertip_force_torque import FingertipForceTorque
from hand_drake.sensors.upenn_hand_sensors import tip_force_torque
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.units import CM, DEG

P = UPennHandParams()
PEG_RADIUS = 1.0 * CM
CONTACT_Q1 = 10.0 * DEG  # where on its free-closing path the thumb meets the peg
PAD_MIDDLE = 3.775 * CM  # the fingertip's flat pad spans 2.65–4.9 cm from joint 2
LEVER_50N = P.squeeze_joint2_torque_Nm(0.8) / P.fingertip_force_dynamic_N  # 3.09 cm
SERVO_PERIOD = 1.75e-3


@pytest.fixture(scope="module")
def X_HS_at_contact():
    """The fingertip sensor frame S in H with the thumb at CONTACT_Q1 (free closing)."""
    probe = HandBench(mode="tip")
    probe.set_finger("thumb", CONTACT_Q1)
    S = probe.plant.GetFrameByName("hand_thumb_tip_ft")
    X_HS = S.CalcPose(probe.plant_context, probe.model.frames["hand_palm"])
    J2 = probe.model.joint("hand_thumb_joint_2").frame_on_child()
    p_SJ2 = J2.CalcPose(probe.plant_context, S).translation()
    return X_HS, p_SJ2


def squeeze_on_peg(X_HS_and_J2, break_torque_Nm, lever_m):
    """Closes the thumb onto a peg touching its pad ``lever_m`` from joint 2, squeezes at
    peak torque; returns (bench, f_S N, lever measured m, contacts)."""
    X_HS, p_SJ2 = X_HS_and_J2
    R = X_HS.rotation().matrix()
    surface = P.finger.thickness_m / 2.0 + P.finger.pad_thickness_m  # the pad's face, from the link axis
    along = lever_m + p_SJ2[0]  # S's x runs along link 2, joint 2 behind S
    p_HoPo_H = X_HS.translation() + along * R[:, 0] + (surface + PEG_RADIUS) * R[:, 2]
    sensors = {}

    def add_ft(builder, bench):
        sensor = FingertipForceTorque(bench.plant, bench.scene_graph, tip_force_torque("thumb"), period_s=SERVO_PERIOD)
        sensors["ft"] = add_sensor(builder, bench.plant, sensor)

    bench = HandBench(mode="tip", peg=Peg(radius_m=PEG_RADIUS, p_HoPo_H=tuple(p_HoPo_H), friction_coefficient=0.0),
                      break_torque_Nm=break_torque_Nm, extra_systems=add_ft)
    palm = bench.palm_motor_angle(bench.palm_angle_rad)
    bench.set_finger("thumb", CONTACT_Q1 - 8.0 * DEG)
    bench.command([ServoMode.VELOCITY, 0, 0, 0], [60.0, 0.0, 0.0, palm])  # creep onto the peg
    while bench.time < 0.5 and not bench.contacts():
        bench.advance(bench.time + SERVO_PERIOD)
    assert bench.contacts(), "the thumb never reached the peg"
    bench.command([ServoMode.TORQUE, 0, 0, 0], [P.motor.peak_torque_Nm, 0.0, 0.0, palm])
    bench.advance(bench.time + 0.15)
    ft = sensors["ft"]
    ft_context = ft.GetMyContextFromRoot(bench.context)
    f_S = ft.GetOutputPort("force").Eval(ft_context).copy()
    m_S = ft.GetOutputPort("moment").Eval(ft_context).copy()
    m_J2 = m_S - np.cross(p_SJ2, f_S)  # the sensed wrench's moment about joint 2, in S
    lever = abs(m_J2[1]) / np.linalg.norm(f_S)
    return bench, f_S, lever, bench.contacts()


@pytest.mark.parametrize("break_torque_Nm, lever_m, expected_N", [
    (0.8, LEVER_50N, 50.0),  # App. A's 50 N, at the default τ_break
    (0.8, PAD_MIDDLE, 40.9),
    (0.25, PAD_MIDDLE, 62.8),  # the egg's τ_break
])
def test_a_peak_squeeze_gives_the_derived_fingertip_force(X_HS_at_contact, break_torque_Nm, lever_m, expected_N):
    derived = P.squeeze_fingertip_force_N(break_torque_Nm, lever_m)
    assert derived == pytest.approx(expected_N, abs=0.05)
    bench, f_S, lever, contacts = squeeze_on_peg(X_HS_at_contact, break_torque_Nm, lever_m)
    # Only the fingertip's flat pad touches the peg, and joint 1 has broken away on it.
    assert {a if b == "peg" else b for a, b, _, _ in contacts} == {"hand_thumb_tip_pad"}
    assert bench.output("hand.clutch_state")[0] == SLIPPING
    # The sensed force acts where the peg was set (the pad's crown moves it < 1.5 mm) ...
    assert lever == pytest.approx(lever_m, abs=1.5e-3)
    # ... is the derived figure within 5 %, and link 2's statics hold about joint 2 at the
    # sensed lever (its weight, 0.6 % of τ2, aside).
    force = np.linalg.norm(f_S)
    assert force == pytest.approx(derived, rel=0.05)
    assert force * lever == pytest.approx(P.squeeze_joint2_torque_Nm(break_torque_Nm), rel=0.01)
    assert bench.output("hand.tendon_torque_measured")[0] == pytest.approx(
        P.squeeze_joint2_torque_Nm(break_torque_Nm), rel=0.01)
