"""The palm drive's update on its own (ch. 3, "One Special Set"): the wheel is rigid to the
motor, the worm is non-backdrivable, and a stop holds the motor; no Drake simulation."""

import pytest

from hand_drake.hand.palm_drive_step import (
    PalmDriveConstants, PalmDriveState, palm_state_at_rest, step_palm_drive)
from hand_drake.params.upenn_hand import UPennHandParams
from hand_drake.units import DEG

P = UPennHandParams()
H = 0.875e-3  # the plant step, s
INERTIA = 2e-5  # kg·m², the order of the two movable fingers' about their lobes


def constants():
    return PalmDriveConstants.from_params(P, H, P.palm_drive.worm_efficiency, INERTIA)


def resting(c, psi):
    return palm_state_at_rest(c, PalmDriveState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0), psi)


def follow(c, s, torque, steps):
    """The palm follows its wheel exactly (a stiff lock, the fingers free)."""
    psi = s.wheel
    for _ in range(steps):
        psi_dot = s.wheel_dot
        psi = s.wheel
        s, _ = step_palm_drive(c, s, psi, psi_dot, torque)
    return s


def test_the_wheel_turns_with_the_motor_at_the_palm_ratio():
    c = constants()
    s = follow(c, resting(c, 30 * DEG), 0.01, 100)
    assert s.omega > 0.0
    assert s.wheel == pytest.approx(c.psi_min + s.theta / c.ratio, rel=1e-12)
    assert s.wheel_dot == pytest.approx(s.omega / c.ratio, rel=1e-12)


def test_a_load_on_the_unpowered_palm_never_turns_the_motor():
    c = constants()
    s = resting(c, 60 * DEG)
    for deflection in (-0.2 * DEG, 0.2 * DEG):
        new, tau = step_palm_drive(c, s, s.wheel + deflection, 0.0, 0.0)
        assert (new.wheel, new.theta, new.omega) == (s.wheel, s.theta, 0.0)
        assert tau == pytest.approx(-c.kp * deflection, rel=1e-12), "the lock holds the load"


def test_the_motor_stalls_on_a_stop_with_the_lock_holding_its_torque():
    c = constants()
    s = resting(c, c.psi_max)
    for _ in range(400):  # the stop is rigid: the palm stays on it
        s, _ = step_palm_drive(c, s, c.psi_max, 0.0, P.motor.peak_torque_Nm)
    # Stalled, the lock's torque balances at least the motor's through the worm,
    # Kp (w − ψ) ≥ τ G η, and a little more: what the rotor's last steps pressed in, which
    # the non-backdrivable worm keeps.
    assert abs(s.omega) < 1e-6
    static = P.motor.peak_torque_Nm * c.ratio * c.motor.efficiency
    assert static <= c.kp * (s.wheel - c.psi_max) <= 1.05 * static
