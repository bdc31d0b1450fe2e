"""The breakaway clutch and worm drives, measured in simulation (ch. 4 "Function", Eq. 1;
App. B): free closing, breakaway on a peg, Eq. 1 statics, non-backdrivability, re-coupling,
reset, and bad parameters.

Every test runs the real plant (SAP, 0.875 ms), drives, sensors and servo on the hand-only
bench; the thumb does the work, the palm is in the tip mode so the movable fingers are out
of its way. The peg is a 1.5 cm steel cylinder across the thumb's first link: the thumb's
link 1 meets it at q1 ≈ 20° (4 cm out along the link) and link 2 wraps onto it at
q2 ≈ 82°.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from hand_drake.control.hand_servo import ServoMode
from hand_drake.errors import InputError
from hand_drake.hand.breakaway_clutch import ENGAGED, SLIPPING, BreakawayFingerDrive, max_break_torque_Nm
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.units import CM, DEG

P = UPennHandParams()
G1, G2 = P.gear_train.joint1_ratio, P.gear_train.joint2_ratio
PEG = Peg(radius_m=1.5 * CM, p_HoPo_H=(-0.47 * CM, 0.0, 3.97 * CM))
SERVO_PERIOD = 1.75e-3
# A quarter of full speed (joint 1 meets the peg at ≈ 3 rad/s): slow enough for the pad's
# friction to have relaxed by the time link 2 arrives, so τ1 has settled at τ_break.
APPROACH_SPEED = 200.0
# How close to τ_break the settled τ1 is at that speed (the README's figure), and how far
# joint 1 moves on from where it first touched the peg.
SETTLED_TAU1 = 4e-4
HELD_Q1 = 0.04 * DEG
V, T = ServoMode.VELOCITY, ServoMode.TORQUE


def thumb_bench(**kwargs):
    return HandBench(mode="tip", **kwargs)


def command_thumb(bench, mode, setpoint):
    bench.command([mode, ServoMode.POSITION, ServoMode.POSITION, ServoMode.POSITION],
                  [setpoint, 0.0, 0.0, bench.palm_motor_angle(bench.palm_angle_rad)])


def run(bench, duration, until=None):
    """Advances in servo periods, returning per-period samples; stops early when
    ``until(sample)`` is true."""
    samples = []
    end = bench.time + duration
    while bench.time < end - 1e-9:
        bench.advance(bench.time + SERVO_PERIOD)
        contacts = bench.contacts()
        q1, q2 = bench.finger_angles("thumb")
        sample = {
            "t": bench.time, "q1": q1, "q2": q2,
            "clutch": bench.output("hand.clutch_state")[0],
            "tau": bench.output("hand.joint_torque")[:2],
            "tendon": bench.output("hand.tendon_torque_measured")[0],
            "counts": bench.output("hand.encoder_counts"),
            "link1_contact": any(a.startswith("hand_thumb_link1") or b.startswith("hand_thumb_link1")
                                 for a, b, _, _ in contacts),
            "link2_contact": any(a.startswith(("hand_thumb_link2", "hand_thumb_tip"))
                                 or b.startswith(("hand_thumb_link2", "hand_thumb_tip")) for a, b, _, _ in contacts),
        }
        samples.append(sample)
        if until is not None and until(sample):
            break
    return samples


@pytest.mark.parametrize("plant_step_s", [0.875e-3, 1.75e-3])
def test_free_closing_keeps_the_gear_ratio_until_a_joint_limit(plant_step_s):
    bench = thumb_bench(time_step_s=plant_step_s)
    command_thumb(bench, V, 0.9 * bench.servo_params.max_speed_rad_per_s)
    samples = run(bench, 0.35)
    f = P.finger
    checked = 0
    for s in samples:
        d1, d2 = s["q1"] - f.joint1_open_rad, s["q2"] - f.joint2_open_rad
        if d2 > 5 * DEG and s["q1"] < f.joint1_closed_rad - 1 * DEG and s["q2"] < f.joint2_closed_rad - 1 * DEG:
            assert d1 / d2 == pytest.approx(G2 / G1, rel=3e-4)  # the README's 0.022 %
            checked += 1
    assert checked > 50
    assert max(max(s["q1"] for s in samples) - f.joint1_closed_rad,
               max(s["q2"] for s in samples) - f.joint2_closed_rad) > -0.5 * DEG, "reached a joint limit"
    # The clutch grips all the way; only pressing on the closed stops breaks it away.
    before_limits = [s for s in samples if s["q1"] < f.joint1_closed_rad - 0.5 * DEG
                     and s["q2"] < f.joint2_closed_rad - 0.5 * DEG]
    assert all(s["clutch"] == ENGAGED for s in before_limits)


def test_peg_breakaway_holds_tau_break_and_joint_2_closes_on_to_contact():
    bench = thumb_bench(peg=PEG)
    bench.set_finger("thumb", 15 * DEG)
    command_thumb(bench, V, APPROACH_SPEED)
    samples = run(bench, 0.6, until=lambda s: s["link2_contact"])
    first = next(i for i, s in enumerate(samples) if s["link1_contact"])
    breakaway = next(i for i, s in enumerate(samples) if s["clutch"] == SLIPPING)
    assert breakaway - first <= 2, "joint 1 breaks away as it meets the peg"
    tau_break = bench.output("hand.break_torque")[0]
    # From the end of the breakaway settling until link 2 reaches the peg, joint 1 stands
    # where it first touched and the clutch slips, τ1 held at τ_break: within 1 % while the
    # pad's friction relaxes, and within SETTLED_TAU1 over the last 0.1 s before link 2
    # arrives.
    stay = [s for s in samples[breakaway:] if not s["link2_contact"]]
    settled = [s for s in stay if s["t"] > samples[breakaway]["t"] + 0.08]
    assert len(settled) > 50
    for s in settled:
        assert abs(s["q1"] - samples[first]["q1"]) < HELD_Q1
        assert s["clutch"] == SLIPPING
        assert s["tau"][0] == pytest.approx(tau_break, rel=0.01)
    last = [s for s in stay if s["t"] > stay[-1]["t"] - 0.1]
    assert len(last) > 50
    for s in last:
        assert s["tau"][0] == pytest.approx(tau_break, rel=SETTLED_TAU1)
    assert samples[-1]["link2_contact"], "joint 2 closed on until link 2 met the peg"
    assert samples[-1]["q2"] - samples[breakaway]["q2"] > 30 * DEG


def test_contact_force_on_link_1_is_tau_break_over_its_lever_arm():
    bench = thumb_bench(peg=PEG)
    bench.set_finger("thumb", 15 * DEG)
    tau_break = bench.output("hand.break_torque")[0]
    command_thumb(bench, V, APPROACH_SPEED)
    run(bench, 0.6, until=lambda s: s["clutch"] == SLIPPING)
    run(bench, 0.1)  # the breakaway settles
    on_link1 = [(a, b, f, p) for a, b, f, p in bench.contacts() if "hand_thumb_link1" in (a + b)]
    assert on_link1, "the peg touches link 1"
    force = sum((-f if a.startswith("hand_thumb") else f) for a, b, f, p in on_link1)
    moment = bench.contact_moment("hand_thumb_link1", "hand_thumb_joint_1")
    lever = abs(moment) / np.linalg.norm(force)
    assert 0.02 < lever < 0.06, "the contact is on link 1, 2–6 cm from joint 1"
    # Statics of link 1 + 2 about joint 1: τ_break + gravity + contact moment = 0.
    expected = (tau_break + bench.gravity_torque("hand_thumb_joint_1")) / lever
    assert np.linalg.norm(force) == pytest.approx(expected, rel=0.01)
    assert moment < 0, "the peg pushes the finger open"


def test_tendon_torque_follows_eq_1_after_breakaway():
    """Eq. 1 (ideal worms): after breakaway the clutch passes τ_break to joint 1 and
    τ2 = G2 (τ_motor − τ_break/G1).
    The thumb starts just short of the peg with clutch memory (its joint 2 is at 78°, as if
    it had already slipped), creeps on to both contacts and is then squeezed with rising
    motor torque (the worm is non-backdrivable, so the torque only rises). Joint 1's worm
    torque is then τ_break plus what link 2's contact adds about joint 1, which the
    non-backdrivable worm holds without the clutch: with gravity it balances the contacts'
    moment about joint 1."""
    bench = thumb_bench(peg=PEG, worm_efficiency=1.0)
    bench.set_finger("thumb", 19.5 * DEG, 78.0 * DEG)
    tau_break = bench.output("hand.break_torque")[0]
    command_thumb(bench, V, 60.0)
    run(bench, 0.5, until=lambda s: s["link2_contact"] and s["clutch"] == SLIPPING)
    for motor_torque in (0.02, 0.025, 0.03, 0.035, 0.04):
        command_thumb(bench, T, motor_torque)
        samples = run(bench, 0.06)
        expected = G2 * (motor_torque - tau_break / G1)
        assert samples[-1]["clutch"] == SLIPPING
        assert samples[-1]["tendon"] == pytest.approx(expected, rel=0.007)  # the README's 0.7 %
        tau1 = samples[-1]["tau"][0]
        assert tau1 > tau_break
        contacts = bench.contact_moment("hand_thumb", "hand_thumb_joint_1")
        assert tau1 == pytest.approx(-(contacts + bench.gravity_torque("hand_thumb_joint_1")), rel=0.005)


def test_before_breakaway_the_motor_torque_splits_as_tau1_over_g1_plus_tau2_over_g2():
    bench = thumb_bench(peg=PEG, worm_efficiency=1.0)
    bench.set_finger("thumb", 19.5 * DEG)
    tau_break = bench.output("hand.break_torque")[0]
    command_thumb(bench, V, 20.0)  # creep onto the peg (an impact would break away)
    run(bench, 0.3, until=lambda s: s["link1_contact"])
    motor_torque = 0.6 * tau_break / G1  # too little to break away
    command_thumb(bench, T, motor_torque)
    samples = run(bench, 0.15)
    tau1, tau2 = samples[-1]["tau"]
    assert samples[-1]["clutch"] == ENGAGED and samples[-1]["link1_contact"]
    assert not samples[-1]["link2_contact"]
    # Eq. 1 balances the motor against the torques it works against. Link 2 is free, and
    # its weight pulls it closed: the non-backdrivable worm holds that by itself (τ2 is
    # the gravity torque), so the whole motor torque reaches joint 1.
    assert tau2 == pytest.approx(-bench.gravity_torque("hand_thumb_joint_2"), rel=0.01)
    assert tau2 < 0.0
    assert tau1 / G1 + max(0.0, tau2) / G2 == pytest.approx(motor_torque, rel=1e-4)


def test_closed_unpowered_finger_holds_loads_below_the_static_limit():
    bench = thumb_bench()
    command_thumb(bench, V, 300.0)
    run(bench, 0.12)
    command_thumb(bench, T, 0.0)  # unpowered
    run(bench, 0.05)
    q_before, counts_before = bench.finger_angles("thumb"), bench.output("hand.encoder_counts")[0]
    limits = (P.joint1_static_limit_Nm, P.joint2_static_limit_Nm)
    for sign in (+1, -1):
        bench.apply_joint_torques({"hand_thumb_joint_1": sign * 0.9 * limits[0],
                                   "hand_thumb_joint_2": sign * 0.9 * limits[1]})
        run(bench, 0.08)
        q = bench.finger_angles("thumb")
        for angle, before in zip(q, q_before):
            assert abs(angle - before) < 0.5 * DEG
        assert bench.output("hand.encoder_counts")[0] == counts_before, "the load never turns the motor"


def test_removing_the_peg_recouples_joint_1_and_it_closes_further():
    bench = thumb_bench(peg=PEG)
    bench.set_finger("thumb", 15 * DEG)
    command_thumb(bench, V, APPROACH_SPEED)
    run(bench, 0.6, until=lambda s: s["clutch"] == SLIPPING)
    samples = run(bench, 0.12)
    q1_held = samples[-1]["q1"]
    assert samples[-1]["clutch"] == SLIPPING
    bench.move_peg(0.03)  # the object shifts away
    samples = run(bench, 0.2)
    recoupled = [s for s in samples if s["clutch"] == ENGAGED]
    assert recoupled, "joint 1 re-couples once its torque falls below τ_break"
    assert max(s["q1"] for s in samples) - q1_held > 5 * DEG


@pytest.mark.parametrize("reset_torque", [0.012, 0.025, 0.04])
def test_reset_on_the_open_stops_sets_tau_break_to_k_times_the_reset_torque(reset_torque):
    """Close onto the peg (breakaway: the clutch has memory), then open with τ_reset: the
    finger opens, joint 1 reaches its open stop first, the pinion screws home, and holding
    both joints on their stops sets τ_break = k · τ_reset (App. B); closing on the peg
    again, the clutch then lets go at that torque."""
    bench = thumb_bench(peg=PEG)
    bench.set_finger("thumb", 15 * DEG)
    command_thumb(bench, V, 400.0)
    run(bench, 0.6, until=lambda s: s["clutch"] == SLIPPING)
    run(bench, 0.1)
    assert bench.drive_output("thumb", "slip_memory")[0] > 10 * DEG
    command_thumb(bench, V, -300.0)  # open briskly, then press on the stops
    run(bench, 0.5, until=lambda s: s["q1"] < P.finger.joint1_open_rad + 1 * DEG
        and s["q2"] < P.finger.joint2_open_rad + 1 * DEG)
    command_thumb(bench, T, -reset_torque)
    run(bench, 0.1)
    q1, q2 = bench.finger_angles("thumb")
    assert q1 == pytest.approx(P.finger.joint1_open_rad, abs=0.5 * DEG)
    assert q2 == pytest.approx(P.finger.joint2_open_rad, abs=0.5 * DEG)
    assert bench.drive_output("thumb", "slip_memory")[0] == 0.0
    tau_break = P.breakaway.calibration_k * reset_torque
    assert bench.output("hand.break_torque")[0] == pytest.approx(tau_break, rel=1e-12)
    command_thumb(bench, V, APPROACH_SPEED)
    samples = run(bench, 0.8, until=lambda s: s["link2_contact"])
    first = next(i for i, s in enumerate(samples) if s["link1_contact"])
    breakaway = next(i for i, s in enumerate(samples) if s["clutch"] == SLIPPING)
    assert breakaway - first <= 2, "joint 1 breaks away as it meets the peg"
    stay = [s for s in samples[breakaway:] if not s["link2_contact"]]
    assert len(stay) > 100
    # The last 50 servo periods before link 2 arrives or the run ends (at the strongest
    # setting the clutch's friction, τ_break / (G1 η), takes nearly all of the motor's
    # torque, and joint 2 closes slowly).
    # The weakest setting settles least close, about 1 % off.
    for s in stay[-50:]:
        assert s["tau"][0] == pytest.approx(tau_break, rel=0.015)


def test_encoders_count_the_motor_that_moves_and_only_it():
    bench = thumb_bench()
    counts0 = bench.output("hand.encoder_counts")
    command_thumb(bench, V, 300.0)
    run(bench, 0.05)
    counts = bench.output("hand.encoder_counts")
    theta = bench.drive_output("thumb", "motor_state")[0]
    assert np.all(counts == np.round(counts)), "integer counts"
    assert counts[0] > counts0[0] + 1000
    # The others stand still (the palm sits exactly on a count edge, 64 · π/2 rad, so it
    # may flicker by one, as a real encoder on an edge does).
    np.testing.assert_allclose(counts[1:], counts0[1:], atol=1)
    rad_per_count = 2 * math.pi / P.motor.encoder_counts_per_rev
    # the sample lags the drive by at most one servo period of motion
    assert abs(counts[0] * rad_per_count - theta) < 300.0 * SERVO_PERIOD + rad_per_count
    np.testing.assert_allclose(bench.output("hand.motor_position_measured"), counts * rad_per_count)


def test_bad_parameters_raise_input_errors():
    bench = thumb_bench()
    model = bench.model
    with pytest.raises(InputError, match="break torque must be in"):
        BreakawayFingerDrive(model, "thumb", period_s=0.875e-3, break_torque_Nm=-0.5)
    with pytest.raises(InputError, match="break torque"):
        BreakawayFingerDrive(model, "thumb", period_s=0.875e-3, break_torque_Nm=max_break_torque_Nm(P) * 1.01)
    with pytest.raises(InputError, match="finger must be one of thumb, finger_a, finger_b"):
        BreakawayFingerDrive(model, "pinky", period_s=0.875e-3)
    with pytest.raises(InputError, match="drive period"):
        BreakawayFingerDrive(model, "thumb", period_s=-1.0)
    with pytest.raises(InputError, match="worm efficiency"):
        BreakawayFingerDrive(model, "thumb", period_s=0.875e-3, worm_efficiency=0.0)
    negative_reset = replace(model, params=replace(P, breakaway=replace(P.breakaway, default_reset_torque_Nm=-0.01)))
    with pytest.raises(InputError, match="default reset torque"):
        BreakawayFingerDrive(negative_reset, "thumb", period_s=0.875e-3)
    strong_clutch = replace(model, params=replace(P, breakaway=replace(P.breakaway, calibration_k=100.0)))
    with pytest.raises(InputError, match="calibration k must be at most"):
        BreakawayFingerDrive(strong_clutch, "thumb", period_s=0.875e-3)
    drive = bench.systems.drive("thumb")
    with pytest.raises(InputError, match="not reachable"):
        drive.set_joint_angles(drive.GetMyMutableContextFromRoot(bench.context), 30 * DEG, 10 * DEG)
    with pytest.raises(InputError, match="break torque"):
        bench.systems.set_break_torques(bench.context, 0.0)
