"""What the hand servo is commanded to do: one :class:`MotorCommand` (a servo mode and a
setpoint) per motor, gathered in :class:`HandCommand` in ``MOTORS`` order (thumb,
finger_a, finger_b, palm; :data:`hand_drake.params.upenn_hand.MOTORS`).

The modes are the hand servo's (:class:`~hand_drake.control.hand_servo.HandServo`):
``position`` (motor rad), ``velocity`` (motor rad/s), ``force`` (tendon torque about
joint 2, N·m) and ``torque`` (motor N·m, open loop).

The functions below make a motor's command in the terms of the hand (joints, grasp modes,
the clutch). A finger's joint 2 is rigid to its motor (θ = G2 · (q2 − q2_open)), so a
joint-2 angle is a motor position; joint 1 follows only while its clutch grips (ch. 4), so
:func:`finger_joint1_to` assumes a finger with no clutch memory (just reset). Example::

    command = HandCommand((close_until_stall(), unpowered(), unpowered(), palm_to_mode("spherical")))
    modes, setpoints = command.servo_vectors()
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.hand.breakaway_clutch import check_break_torque
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle

# The servo modes by name; a mode's index is its code on the servo's ``mode`` input
# (:class:`~hand_drake.control.hand_servo.ServoMode`).
MOTOR_MODES = ("position", "velocity", "force", "torque")

_P = UPennHandParams()


@dataclass(frozen=True)
class MotorCommand:
    """One hand motor's servo command (App. C: position, velocity and force control).

    ``mode``: ``position`` (``setpoint`` motor rad, jerk-limited move), ``velocity``
    (motor rad/s), ``force`` (tendon torque about joint 2, N·m; the palm motor has no
    tendon sensor, so for it ``force`` is motor torque), ``torque`` (motor N·m, open loop).
    """

    mode: str = "position"
    setpoint: float = 0.0

    def __post_init__(self):
        if self.mode not in MOTOR_MODES:
            raise InputError(f"motor mode must be one of {', '.join(MOTOR_MODES)}; got {self.mode!r}")
        if not np.isfinite(self.setpoint):
            raise InputError(f"motor setpoint must be finite, got {self.setpoint!r}")


@dataclass(frozen=True)
class HandCommand:
    """Commands for the four motors, in ``MOTORS`` order."""

    motors: tuple = (MotorCommand(), MotorCommand(), MotorCommand(), MotorCommand())

    def with_motor(self, index: int, command: MotorCommand) -> "HandCommand":
        motors = list(self.motors)
        motors[index] = command
        return HandCommand(tuple(motors))

    def with_fingers(self, commands) -> "HandCommand":
        """Replaces the three finger motors' commands (palm unchanged)."""
        return HandCommand(tuple(commands) + (self.motors[3],))

    def servo_vectors(self):
        """(modes, setpoints): the servo's ``mode`` (codes) and ``setpoint`` inputs, float arrays."""
        modes = np.array([MOTOR_MODES.index(m.mode) for m in self.motors], dtype=float)
        return modes, np.array([m.setpoint for m in self.motors], dtype=float)


def unpowered() -> MotorCommand:
    """Zero motor torque: the non-backdrivable worms hold the finger where it is."""
    return MotorCommand("torque", 0.0)


def finger_joint2_to(q2_rad: float) -> MotorCommand:
    """Position the motor so that joint 2 is at ``q2_rad`` (joint 1 goes where its clutch
    and any object let it)."""
    f = _P.finger
    q2 = require_finite_in_range("joint 2 angle", q2_rad, f.joint2_open_rad, f.joint2_closed_rad, unit="rad")
    return MotorCommand("position", _P.gear_train.joint2_ratio * (q2 - f.joint2_open_rad))


def finger_joint1_to(q1_rad: float) -> MotorCommand:
    """Position the motor so that joint 1 of a finger with no clutch memory reaches
    ``q1_rad`` in free closing."""
    f = _P.finger
    q1 = require_finite_in_range("joint 1 angle", q1_rad, f.joint1_open_rad, f.joint1_closed_rad, unit="rad")
    return MotorCommand("position", _P.gear_train.joint1_ratio * (q1 - f.joint1_open_rad))


def close_at_speed(fraction: float) -> MotorCommand:
    """Close (fraction > 0) or open (< 0) at ``fraction`` of the 0.20 s speed limit."""
    value = require_finite_in_range("speed fraction", fraction, -1.0, 1.0)
    return MotorCommand("velocity", value * HandServoParams().max_speed_rad_per_s)


def close_until_stall(motor_torque_Nm: float | None = None) -> MotorCommand:
    """Close with a constant motor torque (default the peak; speed-governed on the way):
    the finger wraps itself round what it meets (breakaway, then joint 2) and stalls,
    holding Eq. 1's torques."""
    torque = _P.motor.peak_torque_Nm if motor_torque_Nm is None else motor_torque_Nm
    torque = require_finite_in_range("closing motor torque", torque, 0.0, _P.motor.peak_torque_Nm, unit="N·m")
    return MotorCommand("torque", torque)


def squeeze(tendon_torque_Nm: float) -> MotorCommand:
    """Hold the tendon torque about joint 2 (force mode; meant after breakaway)."""
    limit = _P.joint2_static_limit_Nm
    return MotorCommand("force", require_finite_in_range("tendon torque", tendon_torque_Nm, 0.0, limit, unit="N·m"))


def open_for_reset(reset_torque_Nm: float) -> MotorCommand:
    """Open fully and hold the finger on its stops with τ_reset (App. B): the clutch screws
    home and τ_break becomes k · τ_reset (:func:`break_torque_after_reset`)."""
    torque = require_finite_in_range("reset torque", reset_torque_Nm, 0.0, _P.motor.peak_torque_Nm, unit="N·m")
    if torque <= 0.0:
        raise InputError(f"reset torque must be > 0 N·m (and at most {_P.motor.peak_torque_Nm:g} N·m), got {torque:g}")
    return MotorCommand("torque", -torque)


def break_torque_after_reset(reset_torque_Nm: float) -> float:
    """τ_break (N·m) that a reset with ``reset_torque_Nm`` sets: k · τ_reset."""
    return _P.breakaway.calibration_k * -open_for_reset(reset_torque_Nm).setpoint


def reset_torque_for(break_torque_Nm: float) -> float:
    """The τ_reset (motor N·m) that sets τ_break = ``break_torque_Nm`` ("eggs and
    hammers", ch. 4); InputError beyond what the motor can set."""
    return check_break_torque(_P, break_torque_Nm) / _P.breakaway.calibration_k


def palm_to(psi_rad: float) -> MotorCommand:
    """Position the palm DOF at ψ (rad)."""
    palm = _P.palm
    psi = require_finite_in_range("palm angle", psi_rad, palm.palm_dof_min_rad, palm.palm_dof_max_rad, unit="rad")
    return MotorCommand("position", _P.palm_drive.gear_ratio * (psi - palm.palm_dof_min_rad))


def palm_to_mode(mode: str) -> MotorCommand:
    """Position the palm DOF at a grasp mode's preset (Fig. 7); InputError lists the modes."""
    return palm_to(grasp_mode_palm_angle(mode))
