"""What the supervisor asks of the PUMA controller: :class:`ArmCommand`, the value carried
on :class:`~hand_drake.control.puma_controller.PumaController`'s abstract ``arm_command``
input port.

Three modes:

* ``"joint"``: go to ``q_target_rad`` (6 joint angles, rad) along a jerk-limited
  joint-space trajectory;
* ``"line"``: move a tool frame T (the controller's ``X_ET``, e.g. the UPenn Hand's palm H,
  8.0 cm along the flange's z, App. A) along the straight line that starts at
  ``X_AT_start`` (the pose of T in ``puma_base`` A when the line was commanded) and runs
  along the unit vector ``direction_A`` (in A), holding the start orientation, to the arc
  length ``distance_m``. The supervisor may change ``distance_m`` at any time (e.g. to
  stop early when the palm senses contact, the thesis' *reach*, ch. 5); the motion along
  the line follows it online, jerk-limited by the ``line_max_*`` limits. The limits are
  those of the command that started the line (how far the line can be followed depends
  on them); a command with the same ``X_AT_start`` and ``direction_A`` continues it;
* ``"stop"``: decelerate to rest as fast as the limits allow and hold there.

Every field is validated on construction (InputError naming the field), so a command that
reaches the controller is always well formed. Use the constructors :meth:`ArmCommand.joint`,
:meth:`ArmCommand.line` and :meth:`ArmCommand.stop`; :meth:`ArmCommand.with_distance`
changes a line's target. Arrays are stored as tuples, so commands are immutable and cheap
for Drake to copy.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.puma.joint_targets import validate_joint_target
from hand_drake.transforms import rigid_transform_rows

MODES = ("joint", "line", "stop")

# Choice: the approach speed. The thesis gives none; 10 cm/s crosses a 10–15 cm approach
# in about 1.5 s, and the brake from it along the line (0.3 s, 1.5 cm) is short enough
# for a palm that senses contact on its tactile array (App. C).
DEFAULT_LINE_MAX_SPEED_M_PER_S = 0.1
DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2 = 0.5
DEFAULT_LINE_MAX_JERK_M_PER_S3 = 5.0

# Upper bounds accepted for the line limits. About 1 m/s is the PUMA 560's rated maximum
# tool speed (also the joint controller's joint-speed choice); the acceleration and jerk
# bounds keep the reference well inside what the joint torque limits can follow.
MAX_LINE_SPEED_M_PER_S = 1.0
MAX_LINE_ACCELERATION_M_PER_S2 = 10.0
MAX_LINE_JERK_M_PER_S3 = 1000.0
# Longest line accepted, m: more than any straight segment inside the PUMA's ≈ 0.9 m reach.
MAX_LINE_LENGTH_M = 2.0
# ‖direction_A‖ must be 1 within this.
UNIT_VECTOR_TOLERANCE = 1e-6

# The fields each mode uses (all of them required); the others must be None.
_MODE_FIELDS = {
    "joint": ("q_target_rad",),
    "line": ("X_AT_start", "direction_A", "distance_m", "line_max_speed_m_per_s",
             "line_max_acceleration_m_per_s2", "line_max_jerk_m_per_s3"),
    "stop": (),
}


@dataclass(frozen=True)
class ArmCommand:
    """One command to the PUMA controller (module docstring). Fields that do not belong
    to ``mode`` must be left ``None``.

    - ``mode``: ``"joint"``, ``"line"`` or ``"stop"``.
    - ``q_target_rad`` (joint): 6 joint angles, rad, inside the PUMA 560's joint ranges.
    - ``X_AT_start`` (line): 4×4 pose of the tool frame T in A (a rigid transform; a
      pydrake RigidTransform is accepted), stored as 4 rows of 4.
    - ``direction_A`` (line): unit 3-vector in A, the direction of travel of T's origin.
    - ``distance_m`` (line): target arc length along the line, m, in [0, 2].
    - ``line_max_speed_m_per_s``, ``line_max_acceleration_m_per_s2``,
      ``line_max_jerk_m_per_s3`` (line): limits of the motion along the line, > 0 and at
      most 1 m/s, 10 m/s², 1000 m/s³.
    """

    mode: str = "stop"
    q_target_rad: tuple | None = None
    X_AT_start: tuple | None = None
    direction_A: tuple | None = None
    distance_m: float | None = None
    line_max_speed_m_per_s: float | None = None
    line_max_acceleration_m_per_s2: float | None = None
    line_max_jerk_m_per_s3: float | None = None

    @staticmethod
    def joint(q_target_rad) -> "ArmCommand":
        return ArmCommand(mode="joint", q_target_rad=q_target_rad)

    @staticmethod
    def line(X_AT_start, direction_A, distance_m, *,
             max_speed_m_per_s: float = DEFAULT_LINE_MAX_SPEED_M_PER_S,
             max_acceleration_m_per_s2: float = DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2,
             max_jerk_m_per_s3: float = DEFAULT_LINE_MAX_JERK_M_PER_S3) -> "ArmCommand":
        return ArmCommand(mode="line", X_AT_start=X_AT_start, direction_A=direction_A, distance_m=distance_m,
                          line_max_speed_m_per_s=max_speed_m_per_s,
                          line_max_acceleration_m_per_s2=max_acceleration_m_per_s2,
                          line_max_jerk_m_per_s3=max_jerk_m_per_s3)

    @staticmethod
    def stop() -> "ArmCommand":
        return ArmCommand(mode="stop")

    def with_distance(self, distance_m: float) -> "ArmCommand":
        """The same line with a new target arc length (m)."""
        if self.mode != "line":
            raise InputError(f"with_distance needs a mode='line' command, this one is mode={self.mode!r}")
        return dataclasses.replace(self, distance_m=distance_m)

    def __post_init__(self):
        if self.mode not in MODES:
            raise InputError(f"ArmCommand.mode must be one of {', '.join(MODES)}; got {self.mode!r}")
        for field in dataclasses.fields(self):
            if (field.name != "mode" and field.name not in _MODE_FIELDS[self.mode]
                    and getattr(self, field.name) is not None):
                raise InputError(f"ArmCommand.{field.name} does not apply to mode={self.mode!r}; leave it None")
        if self.mode == "joint":
            if self.q_target_rad is None:
                raise InputError("ArmCommand.q_target_rad (6 joint angles, rad) is required for mode='joint'")
            q = validate_joint_target(self.q_target_rad, name="ArmCommand.q_target_rad")
            object.__setattr__(self, "q_target_rad", tuple(float(x) for x in q))
        elif self.mode == "line":
            self._validate_line()

    def _validate_line(self):
        for name in _MODE_FIELDS["line"]:
            if getattr(self, name) is None:
                raise InputError(f"ArmCommand.{name} is required for mode='line'")
        object.__setattr__(self, "X_AT_start", rigid_transform_rows(self.X_AT_start, "ArmCommand.X_AT_start"))
        object.__setattr__(self, "direction_A", _unit_vector(self.direction_A, "ArmCommand.direction_A"))
        object.__setattr__(self, "distance_m", require_finite_in_range(
            "ArmCommand.distance_m", self.distance_m, 0.0, MAX_LINE_LENGTH_M, unit="m"))
        for name, high, unit in (("line_max_speed_m_per_s", MAX_LINE_SPEED_M_PER_S, "m/s"),
                                 ("line_max_acceleration_m_per_s2", MAX_LINE_ACCELERATION_M_PER_S2, "m/s²"),
                                 ("line_max_jerk_m_per_s3", MAX_LINE_JERK_M_PER_S3, "m/s³")):
            value = require_finite_in_range(f"ArmCommand.{name}", getattr(self, name), 0.0, high, unit=unit)
            if value <= 0.0:
                raise InputError(f"ArmCommand.{name} must be > 0 {unit}, got {value:g} {unit}")
            object.__setattr__(self, name, value)

    @property
    def X_AT_start_matrix(self) -> np.ndarray:
        """``X_AT_start`` as a 4×4 array (line mode)."""
        return np.array(self.X_AT_start)

    @property
    def line_limits(self) -> tuple:
        """(speed m/s, acceleration m/s², jerk m/s³) along the line (line mode)."""
        return (self.line_max_speed_m_per_s, self.line_max_acceleration_m_per_s2, self.line_max_jerk_m_per_s3)


def _unit_vector(d, name: str) -> tuple:
    try:
        d = np.asarray(d, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a unit 3-vector, got {d!r}") from None
    if d.shape != (3,) or not np.all(np.isfinite(d)):
        raise InputError(f"{name} must be 3 finite numbers (a unit vector in A), got {d.tolist()}")
    norm = float(np.linalg.norm(d))
    if abs(norm - 1.0) > UNIT_VECTOR_TOLERANCE:
        raise InputError(f"{name} must be a unit vector (norm 1 within {UNIT_VECTOR_TOLERANCE:g}), got norm {norm:g}")
    return tuple(float(x) for x in d / norm)
