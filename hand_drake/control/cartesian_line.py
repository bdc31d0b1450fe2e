"""A straight line of a tool frame T in ``puma_base`` A, mapped to PUMA joint space.

The PUMA controller's ``"line"`` mode (:mod:`hand_drake.control.arm_command`) moves T's
origin along ``p_ATo_A(s) = p_start + s · direction_A`` with T's orientation held at the
start orientation, s the arc length (m). For a reference state (s, ṡ, s̈) along the line
this module gives the joint reference (q, q̇, q̈):

* q(s) from the closed-form inverse kinematics of Paul, Shimano and Mayer
  (:func:`hand_drake.puma.kinematics.solve_nearest`), the solution nearest the previous
  reference, so the arm stays on one branch;
* q' = dq/ds = J⁻¹ [0; d] from the tool Jacobian J (zero angular velocity, unit speed
  along d), and q'' = d²q/ds² = −J⁻¹ (dJ/ds) q' (differentiating J q' = [0; d] along the
  path; dJ/ds by a central difference of J along q');
* q̇ = q' ṡ and q̈ = q' s̈ + q'' ṡ².

Reachability. A point of the line is *followable* when

* it has an IK solution on the current branch (joint angles continuous from the previous
  point: no step larger than ``MAX_JOINT_STEP_RAD`` over ``REACH_SCAN_STEP_M``), with
  every joint at least a margin inside its limits;
* the joint rates per unit line speed stay bounded, ‖q'‖∞ <= ``MAX_JOINT_RATE_PER_LINE_RATE``
  (near the workspace boundary and the wrist singularity q' grows without bound);
* at the line's speed and acceleration limits (v_s, a_s) every joint stays within its own
  speed and acceleration limits: |q'_i| v_s <= v_max_i and |q'_i| a_s + |q''_i| v_s² <= a_max_i.

:func:`extend_reach` walks the line in ``REACH_SCAN_STEP_M`` steps and bisects the first
failure down to ``REACH_RESOLUTION_M``, so the controller can stop the reference at the
last followable point before it gets there.

Pure numpy (no pydrake); poses are 4×4 arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.linalg import _umath_linalg

from hand_drake.control.trajectories import MotionLimits
from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560
from hand_drake.puma.kinematics import UnreachablePoseError, solve_nearest_valid, tool_jacobians
from hand_drake.transforms import rigid_transform_matrix

# The LAPACK solve behind numpy.linalg.solve of a matrix and one right-hand side.
_solve = _umath_linalg.solve1

# Choice: scan step along the line (m).
REACH_SCAN_STEP_M = 5e-3
# Choice: the first unfollowable point is located to this (m), by bisection.
REACH_RESOLUTION_M = 1e-4
# Choice: largest ‖dq/ds‖∞ (rad per m of line) on a followable point, a guard against
# singularities whatever the line's speed (a 1 mm/s line would allow any rate).
MAX_JOINT_RATE_PER_LINE_RATE = 50.0
# Largest joint step between neighbouring followable points, rad: twice what the rate
# guard allows over a scan step, and far less than the π by which a wrist flip jumps
# (elbow and shoulder branches meet only on the workspace boundary, where the rate
# guard fails first).
MAX_JOINT_STEP_RAD = 2.0 * MAX_JOINT_RATE_PER_LINE_RATE * REACH_SCAN_STEP_M
# Joint-space step (rad) of the central difference that gives dJ/ds.
_JACOBIAN_DIFFERENCE_RAD = 1e-6


@dataclass(frozen=True)
class CartesianLine:
    """The line ``X_AT(s)``: T at ``X_AT_start`` moved by ``s · direction_A``.

    ``X_ET`` is the tool frame's pose in the flange frame E; ``lower_rad``/``upper_rad``
    the joint limits already shrunk by the margin the line must keep from them;
    ``joint_limits`` the joints' speed and acceleration limits; ``line_speed_m_per_s`` and
    ``line_acceleration_m_per_s2`` the limits of the motion along the line.
    """

    X_AT_start: np.ndarray
    direction_A: np.ndarray
    X_ET: np.ndarray
    lower_rad: np.ndarray
    upper_rad: np.ndarray
    joint_limits: MotionLimits
    line_speed_m_per_s: float
    line_acceleration_m_per_s2: float

    def X_AT(self, s_m: float) -> np.ndarray:
        X = np.array(self.X_AT_start, dtype=float)
        X[:3, 3] += s_m * self.direction_A
        return X

    def X_AE(self, s_m: float) -> np.ndarray:
        return self.X_AT(s_m) @ self._X_TE

    def _X_AE_fast(self, s_m: float) -> np.ndarray:
        """:meth:`X_AE` for a float ``s_m``: X_AT(s) built from one list (the translation
        p + s·d in floats, as numpy's element-wise product and sum), then the same product."""
        (r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2, *bottom), (d0, d1, d2) = self._start_entries
        return np.array((r00, r01, r02, p0 + s_m * d0, r10, r11, r12, p1 + s_m * d1, r20, r21, r22, p2 + s_m * d2,
                         *bottom)).reshape(4, 4) @ self._X_TE

    # What every point of the line shares, computed on first use (the controller keeps
    # one line for many updates).
    @cached_property
    def _X_TE(self) -> np.ndarray:
        return np.linalg.inv(self.X_ET)

    @cached_property
    def _checked_X_ET(self) -> np.ndarray:
        """X_ET, and the line's flange pose checked once: every X_AE(s) has the rotation
        of X_AE(0) (the translation only adds s · direction_A), so it is a rigid
        transform wherever X_AE(0) is and s is finite."""
        rigid_transform_matrix(self.X_AE(0.0), "X_AE")
        return rigid_transform_matrix(self.X_ET, "X_ET")

    @cached_property
    def _start_entries(self) -> tuple:
        """(the 16 entries of X_AT_start row by row, direction_A) as floats."""
        return (np.asarray(self.X_AT_start, dtype=float).ravel().tolist(),
                np.asarray(self.direction_A, dtype=float).tolist())

    @cached_property
    def _followable_memo(self) -> list:
        """[key, result] of the last :meth:`followable` call (a line held at rest asks
        for the same point every period)."""
        return [None, None]

    @cached_property
    def _twist(self) -> np.ndarray:
        """[ω; v] of T per unit line speed: no rotation, unit speed along the line."""
        return np.r_[0.0, 0.0, 0.0, self.direction_A]

    @cached_property
    def _limits(self) -> tuple:
        """(lower rad, upper rad, max joint speed rad/s, max joint acceleration rad/s²), each
        6 floats, zipped per joint."""
        return tuple(zip(np.asarray(self.lower_rad, dtype=float).tolist(),
                         np.asarray(self.upper_rad, dtype=float).tolist(), self.joint_limits.max_velocity,
                         self.joint_limits.max_acceleration))

    def joint_position(self, s_m: float, q_near) -> np.ndarray | None:
        """The IK solution at ``s_m`` nearest ``q_near`` inside the shrunk limits, or
        None where there is none."""
        self._checked_X_ET  # noqa: B018 (checks the line's pose on first use)
        reference = np.asarray(q_near, dtype=float).reshape(-1)
        if reference.shape != (6,) or not all(map(math.isfinite, reference.tolist())) or not math.isfinite(s_m):
            raise InputError(f"q_near must be 6 finite angles (rad) and s_m finite, got {reference.tolist()}, {s_m}")
        try:
            q = solve_nearest_valid(self._X_AE_fast(s_m), reference, PUMA560).q
        except UnreachablePoseError:
            return None
        if any(x < lower or x > upper for x, (lower, upper, _, _) in zip(q, self._limits)):
            return None
        return np.array(q)

    def joint_rates_per_metre(self, q) -> tuple | None:
        """(q', q'') = (dq/ds in rad/m, d²q/ds² in rad/m²) at ``q``, or None where the
        Jacobian is too ill-conditioned for the line to be followed
        (‖q'‖∞ > MAX_JOINT_RATE_PER_LINE_RATE) or where the line's limits would ask more
        than the joint speed and acceleration limits (module docstring)."""
        X_ET = self._checked_X_ET
        q_list = np.asarray(q, dtype=float).reshape(6).tolist()
        J = tool_jacobians([q_list], X_ET)[0]
        # numpy.linalg.solve's own LAPACK call, without its checks and wrapping (the same
        # bits); a singular J gives NaN here where solve raises LinAlgError.
        with np.errstate(all="ignore"):
            dq = _solve(J, self._twist, signature="dd->d")
        rates = dq.tolist()
        largest = max(abs(x) for x in rates)  # NaN never compares larger: checked first
        if not all(math.isfinite(x) for x in rates) or largest > MAX_JOINT_RATE_PER_LINE_RATE:
            return None
        # Element-wise in floats, as numpy's q ± h·q' would be.
        h = _JACOBIAN_DIFFERENCE_RAD / max(largest, 1e-12)
        J_plus, J_minus = tool_jacobians([[x + h * r for x, r in zip(q_list, rates)],
                                          [x - h * r for x, r in zip(q_list, rates)]], X_ET)
        dJ_ds = (J_plus - J_minus) / (2.0 * h)
        ddq = -_solve(J, dJ_ds @ dq, signature="dd->d")  # J is not singular: dq is finite
        v, a = self.line_speed_m_per_s, self.line_acceleration_m_per_s2
        for rate, curvature, (_, _, max_velocity, max_acceleration) in zip(rates, ddq.tolist(), self._limits):
            if abs(rate) * v > max_velocity or abs(rate) * a + abs(curvature) * v**2 > max_acceleration:
                return None
        return dq, ddq

    def followable(self, s_m: float, q_previous) -> tuple | None:
        """(q, q', q'') at ``s_m`` when that point is followable from the neighbouring
        point whose joint angles are ``q_previous`` (module docstring); else None."""
        q = self.joint_position(s_m, q_previous)
        if q is None or max(abs(a - b) for a, b in zip(q.tolist(), np.asarray(q_previous).tolist())) > MAX_JOINT_STEP_RAD:
            return None
        rates = self.joint_rates_per_metre(q)
        if rates is None:
            return None
        return (q, *rates)

    def _followable_memoized(self, s_m: float, q_previous) -> tuple | None:
        """:meth:`followable`, and the last result again (copies) when ``s_m`` and
        ``q_previous`` are the same floats as last time."""
        q_previous = np.asarray(q_previous, dtype=float)
        key = (s_m, math.copysign(1.0, s_m), q_previous.shape, q_previous.tobytes())
        memo = self._followable_memo
        if memo[0] != key:
            memo[1] = self.followable(s_m, q_previous)
            memo[0] = key
        point = memo[1]
        return None if point is None else tuple(x.copy() for x in point)


@dataclass(frozen=True)
class LineReach:
    """How far along a line is known to be followable.

    ``scanned_m``: the line is checked up to here; ``reachable_m``: followable from 0 up
    to here (< ``scanned_m`` only once the boundary is found); ``q_at_scanned_rad``: the
    joint angles at ``reachable_m`` (where a further scan continues from).
    """

    scanned_m: float
    reachable_m: float
    boundary_found: bool
    q_at_scanned_rad: np.ndarray


def extend_reach(line: CartesianLine, reach: LineReach, up_to_m: float) -> LineReach:
    """``reach`` extended to ``up_to_m`` (or to the first unfollowable point, bisected to
    REACH_RESOLUTION_M). Does nothing once the boundary is found."""
    if reach.boundary_found or up_to_m <= reach.scanned_m:
        return reach
    s, q = reach.scanned_m, reach.q_at_scanned_rad
    while s < up_to_m:
        s_next = min(s + REACH_SCAN_STEP_M, up_to_m)
        point = line.followable(s_next, q)
        if point is None:
            s, q = _bisect_boundary(line, s, q, s_next)
            return LineReach(s, s, True, q)
        s, q = s_next, point[0]
    return LineReach(s, s, False, q)


def _bisect_boundary(line: CartesianLine, s_good: float, q_good, s_bad: float):
    while s_bad - s_good > REACH_RESOLUTION_M:
        s_mid = 0.5 * (s_good + s_bad)
        point = line.followable(s_mid, q_good)
        if point is None:
            s_bad = s_mid
        else:
            s_good, q_good = s_mid, point[0]
    return s_good, q_good


def start_reach(line: CartesianLine, q_near) -> LineReach | None:
    """The reach of a new line from its start, or None when the start itself is not
    followable from ``q_near`` (the reference configuration)."""
    q0 = line.joint_position(0.0, q_near)
    if q0 is None or line.joint_rates_per_metre(q0) is None:
        return None
    return LineReach(0.0, 0.0, False, q0)


def joint_reference(line: CartesianLine, s_m: float, s_dot: float, s_ddot: float, q_near):
    """(q, q̇, q̈) of the line's reference state (s, ṡ, s̈), the IK branch nearest
    ``q_near``; None where the point is not followable."""
    point = line._followable_memoized(s_m, q_near)
    if point is None:
        return None
    q, dq, ddq = point
    # Element-wise in floats, as numpy's q' ṡ and q' s̈ + q'' ṡ² would be.
    velocity, acceleration = [], []
    for rate, curvature in zip(dq.tolist(), ddq.tolist()):
        velocity.append(rate * s_dot)
        acceleration.append(rate * s_ddot + curvature * s_dot**2)
    return q, np.array(velocity), np.array(acceleration)
