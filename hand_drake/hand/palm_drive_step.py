"""The palm DOF's motor and worm, as a pure function of one update (ch. 3, "One Special Set").

One motor turns both movable fingers about their lobe axes through a non-backdrivable worm
(the joint-1 parts, App. A) whose single wheel is rigid to the motor:
ψ_wheel = ψ_min + θ/G_palm. :func:`step_palm_drive` advances a :class:`PalmDriveState` by
one update period from the palm joint state the plant reached and the motor torque command,
and returns the worm torque of the last plant step; the Drake system
(:class:`~hand_drake.hand.palm_drive.PalmDrive`) only moves those values in and out of its
Context. Plain Python floats (this runs every plant step).

Frames and signs: ψ (rad) is ``hand_palm_joint_a``'s angle, the movable fingers' angle about
their lobe axes (0 and 180° the stops); the palm torque is about those axes, positive
turning the fingers' closing directions towards each other. θ (motor rad) is 0 at ψ = ψ_min.

The motor integrates :mod:`hand_drake.hand.worm_drive` Eq. (2). The two movable fingers'
inertia about the lobes rides with the motor, the rest of the measured palm torque
(contact: the pinch squeezes the fingers' side faces together) loads it as measured over the
last step, with the contact's stiffness implicit
(:func:`~hand_drake.hand.worm_drive.contact_load`), and the
stops at ψ = 0 and 180° enter implicitly (Eq. 3, also while braking onto them within a step:
:func:`~hand_drake.hand.worm_drive.stop_load`). A stall within a step is located by the
rotor's energy (:func:`~hand_drake.hand.worm_drive.stall_advance`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from hand_drake.hand.worm_drive import (
    WormMotor, contact_load, contact_stiffness, stall_advance, stop_load, worm_torque)


class PalmDriveState(NamedTuple):
    """Everything the palm drive remembers between updates (immutable; field order = the
    drive system's discrete-state groups, ``palm_drive``). The worm torque is an output of
    a step, not memory: see :func:`step_palm_drive`."""

    # desired_state group: the wheel command to the plant's PD lock.
    wheel: float  #: wheel angle ψ_wheel, rad.
    wheel_dot: float  #: wheel rate over the next step, rad/s.
    # motor_state group.
    theta: float  #: motor angle, motor rad (0 at ψ_min).
    omega: float  #: motor speed over the next step, motor rad/s.
    # The drive's memory (its "memo" group).
    psi_dot_prev: float  #: ψ̇ at the last update, rad/s.
    load_prev: float  #: the motor's resisting load at the last update, motor N·m (≥ 0).
    external_prev: float = 0.0  #: the external palm torque at the last update, N·m.
    #: The contact stiffness the wheel last met, N·m/rad (worm_drive.contact_stiffness).
    stiffness: float = 0.0


# PalmDriveState's fields from here on are the drive's memory (its "memo" group).
PALM_MEMO_START = PalmDriveState._fields.index("psi_dot_prev")


@dataclass(frozen=True, slots=True)
class PalmDriveConstants:
    """The palm drive's constants. Units: s, N·m/rad, N·m·s/rad, N·m, rad, kg·m²."""

    period: float  #: update period h, s (the plant step).
    ratio: float  #: G_palm, motor rad per palm rad.
    motor: WormMotor  #: the motor and worm efficiency η.
    kp: float  #: palm PD-lock stiffness, N·m/rad.
    kd: float  #: palm PD-lock damping, N·m·s/rad.
    limit: float  #: static strength (the lock's effort limit), N·m.
    psi_min: float  #: lower stop, rad.
    psi_max: float  #: upper stop, rad.
    inertia: float  #: the coupled palm DOF's inertia about the lobe axes, kg·m².

    @classmethod
    def from_params(cls, params, period_s: float, worm_efficiency: float, inertia_kg_m2: float):
        """From ``UPennHandParams`` for update period ``period_s`` (s), worm efficiency η and
        the palm DOF's inertia (kg·m²), already validated."""
        p = params
        return cls(
            period=period_s, ratio=p.palm_drive.gear_ratio,
            motor=WormMotor(p.motor.rotor_inertia_kg_m2, p.motor.viscous_damping_Nm_s_per_rad,
                            p.motor.peak_torque_Nm, worm_efficiency, period_s),
            kp=p.lock.palm_stiffness_Nm_per_rad, kd=p.lock.palm_damping_Nm_s_per_rad,
            limit=p.palm_drive.static_limit_Nm, psi_min=p.palm.palm_dof_min_rad, psi_max=p.palm.palm_dof_max_rad,
            inertia=inertia_kg_m2)


def palm_state_at_rest(c: PalmDriveConstants, s: PalmDriveState, psi: float) -> PalmDriveState:
    """``s`` with the wheel and motor at rest at ψ (rad); the drive's memory is kept."""
    return s._replace(wheel=psi, wheel_dot=0.0, theta=c.ratio * (psi - c.psi_min), omega=0.0)


def step_palm_drive(c: PalmDriveConstants, s: PalmDriveState, psi: float, psi_dot: float,
                    torque_command: float) -> tuple[PalmDriveState, float]:
    """The palm drive's state after one update (module docstring).

    Args:
        c: the drive's constants.
        s: its state after the previous update (the wheel command the plant step just used).
        psi, psi_dot: the palm angle (rad) and rate (rad/s) at the end of that plant step.
        torque_command: motor torque command, N·m (clipped to the motor's peak; NaN → 0).

    Returns:
        ``(state, tau)``: the new state and the worm torque about the lobe axes (N·m,
        positive turning the fingers' closing directions towards each other) the PD lock
        applied over the last plant step.
    """
    h, ratio, eta = c.period, c.ratio, c.motor.efficiency
    theta, omega = s.theta, s.omega

    tau = worm_torque(c.kp, c.kd, c.limit, s.wheel, s.wheel_dot, psi, psi_dot)
    # The part of the worm torque that did not go into accelerating the fingers.
    external = tau - c.inertia * (psi_dot - s.psi_dot_prev) / h
    stiffness = contact_stiffness(s.stiffness, external, s.external_prev, h * s.wheel_dot, c.kp)
    torque = c.motor.limited_torque(torque_command)
    # A stall within the last step (worm_drive.stall_advance): back to where it stopped.
    load = 0.0
    if omega != 0.0:
        sign = 1.0 if omega > 0.0 else -1.0
        load = max(0.0, sign * external) / (ratio * eta)
        advance = h * abs(omega)
        stopped = stall_advance(advance, abs(omega), c.motor.rotor_inertia, sign * torque, s.load_prev, load)
        if stopped < advance:
            theta -= sign * (advance - stopped)
            omega = 0.0
    direction = omega if omega != 0.0 else torque
    on_stop = stop_load(psi, psi_dot, c.psi_min + theta / ratio, direction, abs(omega) / ratio, h,
                        c.psi_min, c.psi_max, c.kp, c.kd)
    if on_stop is not None:
        # Pressed on a stop (or braked by it within the step) the load is the stiff lock
        # itself, implicit (worm_drive Eq. 3).
        stops = ((on_stop, c.kp * h + c.kd, ratio),)
        omega_new = c.motor.next_speed(omega, torque, (), stops)
    else:
        link_inertia = c.inertia / (ratio * ratio * eta)
        explicit, stops = [], []
        contact_load(explicit, stops, external, stiffness, direction, h, ratio)
        omega_new = c.motor.next_speed(omega, torque, explicit, stops, link_inertia)
    theta += h * omega_new
    return (PalmDriveState(c.psi_min + theta / ratio, omega_new / ratio, theta, omega_new, psi_dot, load, external,
                           stiffness), tau)
