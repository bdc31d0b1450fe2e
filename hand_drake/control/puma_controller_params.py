"""Gains and limits of the 7 ms PUMA controller (:mod:`hand_drake.control.puma_controller`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_drake.control.arm_panic import ArmPanicLimits
from hand_drake.control.trajectories import MotionLimits
from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560
from hand_drake.params.rates import Rates
from hand_drake.units import DEG

NUM_JOINTS = 6

# Choice: design inertias (kg·m²), the *smallest* diagonal of M(q) over the joint ranges
# (reflected rotor inertia included; sampled from the model, a test checks them). The gains
# are critically damped at ω = 25 rad/s about them, where the loop gain is highest: with
# the 7 ms hold and the plant-step delay (≈ 4.4 ms in all) that leaves ≈ 63° of phase
# margin at the ≈ 52 rad/s crossover. Heavier configurations are slower (joint 1 at full
# reach: ω ≈ 17 rad/s, ζ ≈ 0.7); the inertia feed-forward carries the planned motion.
DESIGN_INERTIA_KG_M2 = (2.34, 3.87, 0.933, 0.192, 0.171, 0.194)
DESIGN_BANDWIDTH_RAD_PER_S = 25.0


def _pd_gains(inertia, omega, zeta=1.0):
    return tuple(J * omega**2 for J in inertia), tuple(2.0 * zeta * J * omega for J in inertia)


_KP, _KD = _pd_gains(DESIGN_INERTIA_KG_M2, DESIGN_BANDWIDTH_RAD_PER_S)

# Choice: joint speed limits for planned motions. 1 rad/s on joints 1–3 keeps the tool
# below ≈ 1 m/s at full reach, the PUMA 560's rated maximum tool speed; the wrist is
# allowed twice that. Accelerations reach full speed in 0.5 s, jerk in 0.1 s more.
DEFAULT_MOTION_LIMITS = MotionLimits(
    max_velocity=(1.0, 1.0, 1.0, 2.0, 2.0, 2.0),
    max_acceleration=(2.0, 2.0, 2.0, 4.0, 4.0, 4.0),
    max_jerk=(20.0, 20.0, 20.0, 40.0, 40.0, 40.0),
)

# Line points keep this much more than the panic margin from the joint limits, so that the
# measured joints (within ≈ 1 mrad of the reference) never enter the trip band.
LINE_LIMIT_CLEARANCE_RAD = 1.0 * DEG


@dataclass(frozen=True)
class PumaControllerParams:
    """Gains and limits of the joint controller; tuples have one entry per joint."""

    kp_Nm_per_rad: tuple = _KP
    kd_Nm_s_per_rad: tuple = _KD
    # Clamp on the commanded joint torque; default the model's effort limits.
    torque_limit_Nm: tuple = PUMA560.effort_limits_Nm
    motion_limits: MotionLimits = DEFAULT_MOTION_LIMITS
    period_s: float = Rates().puma_controller_period_s  # App. C: 7 ms
    # `target_reached` needs the reference at the target and every joint this close.
    position_tolerance_rad: float = 1e-3
    velocity_tolerance_rad_per_s: float = 1e-2
    # When the arm pulls the panic line itself; None: only the fault input trips it.
    panic_limits: ArmPanicLimits | None = ArmPanicLimits()

    def __post_init__(self):
        for name, low in (("kp_Nm_per_rad", 0.0), ("kd_Nm_s_per_rad", 0.0), ("torque_limit_Nm", 0.0)):
            values = np.asarray(getattr(self, name), dtype=float)
            if values.shape != (NUM_JOINTS,):
                raise InputError(f"{name} must have {NUM_JOINTS} entries (one per joint), got {values.shape}")
            if not np.all(np.isfinite(values)) or np.any(values <= low):
                raise InputError(f"{name} must be finite and > {low:g} for every joint, got {values.tolist()}")
            object.__setattr__(self, name, tuple(float(v) for v in values))
        if not isinstance(self.motion_limits, MotionLimits) or self.motion_limits.num_dofs != NUM_JOINTS:
            raise InputError(f"motion_limits must be a MotionLimits with {NUM_JOINTS} degrees of freedom")
        for name in ("period_s", "position_tolerance_rad", "velocity_tolerance_rad_per_s"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise InputError(f"{name} must be finite and > 0, got {value!r}")
        if self.panic_limits is not None and not isinstance(self.panic_limits, ArmPanicLimits):
            raise InputError(f"panic_limits must be an ArmPanicLimits or None, got {self.panic_limits!r}")


def line_limit_margin_rad(params: PumaControllerParams) -> float:
    """How far (rad) inside every joint limit the line mode's followable points stay: the
    panic line's joint-limit band (none without panic limits) plus
    ``LINE_LIMIT_CLEARANCE_RAD``. A planner that keeps its poses this far inside never
    asks for a line the controller cuts short, nor a joint target the panic line trips on."""
    band = 0.0 if params.panic_limits is None else params.panic_limits.joint_limit_margin_rad
    return LINE_LIMIT_CLEARANCE_RAD + band
