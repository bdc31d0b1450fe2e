"""PUMA 560 forward kinematics (standard DH, from
:mod:`hand_drake.puma.forward_kinematics`, re-exported here) and the closed-form inverse
kinematics of R. P. Paul, B. Shimano and G. E. Mayer, "Kinematic control equations for
simple manipulators", IEEE Trans. SMC 11(6), 1981, pp. 449–455.

Pure numpy (no pydrake), so that it can serve as an independent check of the Drake model.
Poses are 4×4 homogeneous transforms in frame A (``puma_base``, DH frame 0): ``X_AE`` is
the flange (``puma_flange``), ``X_AC`` the wrist centre (``puma_wrist``, DH frame 6).

Inverse kinematics. The wrist centre ``p_AC`` fixes θ1, θ2, θ3 (4 solutions), and the
wrist orientation θ4, θ5, θ6 (2 solutions each): 8 in all, each labelled

* ``shoulder``: ``"right"`` when the wrist centre lies on the +x1 side of the joint-1 axis
  (the horizontal reach ``a2 c2 + a3 c23 - d4 s23`` is >= 0; ``q = 0`` is a right arm, as
  in Paul's convention), ``"left"`` otherwise;
* ``elbow``: ``"up"`` when the elbow lies above the shoulder–wrist line (seen in the arm
  plane), ``"down"`` otherwise (``q = 0`` is elbow-down: the wrist is right above the
  elbow);
* ``wrist``: ``"noflip"`` for θ5 >= 0, ``"flip"`` for the other branch (θ4 + π, -θ5,
  θ6 + π).

Singular wrist (θ5 = 0 or π, i.e. ``|sin θ5| < SINGULAR_WRIST_TOL``): only θ4 ± θ6 is
determined. We keep θ4 at ``theta4_singular_rad`` (default 0; :func:`solve_nearest` passes
the reference configuration's θ4) and put the rest into θ6; the solution is flagged
``wrist_singular``. Never NaN.

Joint limits. Each angle is shifted by multiples of 2π into the joint's range where
possible (choosing the representation nearest 0, or nearest a reference configuration);
solutions that cannot be brought into range are returned with ``within_limits = False``
(they are still exact solutions of the kinematics). :func:`nearest_solution` ignores them
by default. :func:`solve_nearest` returns the solution the enumeration of all 8 would
pick, but solves only the branches that can be nearest (the PUMA controller calls it every
7 ms on a line).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560, Puma560Params
from hand_drake.puma.forward_kinematics import (_as_joint_vector, _frame_pose, _per_params, dh_frame_poses, dh_rows,
                                                dh_transform, flange_pose, tool_jacobian, tool_jacobians, wrist_pose)
from hand_drake.transforms import rigid_transform_matrix

__all__ = ["IkSolution", "SINGULAR_WRIST_TOL", "UnreachablePoseError", "arm_inverse_kinematics", "dh_frame_poses",
           "dh_rows", "dh_transform", "flange_pose", "inverse_kinematics", "inverse_kinematics_wrist",
           "nearest_solution", "solve_nearest", "solve_nearest_valid", "tool_jacobian", "tool_jacobians",
           "wrist_pose"]

# Below this |sin θ5| the wrist is treated as singular. The orientation error of keeping θ4
# arbitrary is at most π·|sin θ5|, far below the 1e-9 rad accuracy the tests ask for.
SINGULAR_WRIST_TOL = 1e-12
# Round-off allowance on the reachability tests (dimensionless cosine / m²).
_REACH_TOL = 1e-12


class UnreachablePoseError(InputError):
    """The target lies outside the arm's workspace (the message says why)."""


@dataclass(frozen=True)
class IkSolution:
    """One inverse-kinematics solution, joint angles in rad."""

    q: tuple
    shoulder: str  # "right" | "left"
    elbow: str  # "up" | "down"
    wrist: str  # "noflip" | "flip"
    within_limits: bool
    wrist_singular: bool

    @property
    def label(self) -> str:
        return f"{self.shoulder}/{self.elbow}/{self.wrist}"

    def as_array(self) -> np.ndarray:
        return np.array(self.q)


def inverse_kinematics(X_AE, params: Puma560Params = PUMA560, *,
                       theta4_singular_rad: float = 0.0, q_reference=None) -> list:
    """All 8 solutions for the flange pose ``X_AE`` (4×4, in frame A).

    Raises :class:`UnreachablePoseError` when the wrist centre is out of reach. The angles
    are brought into the joint ranges nearest ``q_reference`` (default: nearest 0).
    """
    X_AE = rigid_transform_matrix(X_AE, "X_AE")
    X_AC = X_AE.copy()
    X_AC[:3, 3] = X_AE[:3, 3] - params.flange_offset_m * X_AE[:3, 2]
    return _inverse_kinematics_wrist(X_AC, params, theta4_singular_rad, q_reference)


def inverse_kinematics_wrist(X_AC, params: Puma560Params = PUMA560, *,
                             theta4_singular_rad: float = 0.0, q_reference=None) -> list:
    """All 8 solutions for the wrist-centre pose ``X_AC`` (DH frame 6, 4×4, in frame A)."""
    return _inverse_kinematics_wrist(rigid_transform_matrix(X_AC, "X_AC"), params, theta4_singular_rad, q_reference)


def _inverse_kinematics_wrist(X_AC, params, theta4_singular_rad, q_reference) -> list:
    """:func:`inverse_kinematics_wrist` of an already validated pose."""
    theta4_singular_rad = float(theta4_singular_rad)
    if not math.isfinite(theta4_singular_rad):
        raise InputError(f"theta4_singular_rad must be finite, got {theta4_singular_rad!r}")
    reference = np.zeros(6) if q_reference is None else _as_joint_vector(q_reference, "q_reference")
    R_AC = X_AC[:3, :3]
    solutions = []
    for arm in arm_inverse_kinematics(X_AC[:3, 3], params):
        q123 = arm["q"]
        R_A3 = _frame_pose(q123, params, 3)[:3, :3]
        R_36 = R_A3.T @ R_AC
        for wrist, (q456, singular) in zip(("noflip", "flip"), _wrist_solutions(R_36, theta4_singular_rad)):
            q, within = _fit_to_limits(np.concatenate((q123, q456)), params, reference)
            solutions.append(IkSolution(tuple(float(x) for x in q), arm["shoulder"], arm["elbow"],
                                        wrist, within, singular))
    return solutions


def arm_inverse_kinematics(p_AoCo_A, params: Puma560Params = PUMA560) -> list:
    """The 4 (θ1, θ2, θ3) placing the wrist centre at ``p_AoCo_A`` (m, in frame A).

    Returns dicts ``{"q": array(3), "shoulder": ..., "elbow": ...}`` (angles wrapped into
    (-π, π]).
    """
    p = np.asarray(p_AoCo_A, dtype=float).reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise InputError(f"wrist-centre position must be 3 finite numbers (m), got {p.tolist()}")
    return [{"q": np.array(q123), "shoulder": shoulder, "elbow": elbow}
            for q123, shoulder, elbow in _arm_solutions(p.tolist(), params)]


def _arm_solutions(p: list, params: Puma560Params) -> list:
    """:func:`arm_inverse_kinematics` of a checked position (3 floats, m) in floats:
    [((θ1, θ2, θ3), shoulder, elbow), ...]."""
    d1, a2, d3, a3, d4 = _puma_geometry(params)
    px, py, pz = p
    pz -= d1

    # θ1: (px, py) = Rz(θ1) (X, -d3), X the signed horizontal reach along x1.
    radial_sq = px * px + py * py - d3 * d3
    if radial_sq < -_REACH_TOL:
        raise UnreachablePoseError(
            f"wrist centre {p} m is within {d3:.5f} m (the shoulder offset d3) of the "
            f"joint-1 axis: no shoulder angle reaches it")
    reach = math.sqrt(max(radial_sq, 0.0))

    # θ3: |(X, Z)|² = a2² + L3² + 2 a2 L3 cos(θ3 + φ), the forearm being (a3, d4) in frame 3.
    L3 = math.hypot(a3, d4)
    phi = math.atan2(d4, a3)
    distance_sq = reach * reach + pz * pz
    cos_elbow = (distance_sq - a2 * a2 - L3 * L3) / (2.0 * a2 * L3)
    if abs(cos_elbow) > 1.0 + _REACH_TOL:
        shoulder_to_wrist = math.sqrt(distance_sq)
        raise UnreachablePoseError(
            f"wrist centre {p} m is {shoulder_to_wrist:.4f} m from the shoulder; the arm "
            f"reaches only [{abs(a2 - L3):.4f}, {a2 + L3:.4f}] m")
    elbow_angle = math.acos(min(1.0, max(-1.0, cos_elbow)))

    solutions = []
    for shoulder, X in (("right", reach), ("left", -reach)):
        theta1 = math.atan2(py, px) - math.atan2(-d3, X)
        for sign in (1.0, -1.0):
            theta3 = sign * elbow_angle - phi
            A = a2 + L3 * math.cos(theta3 + phi)
            B = L3 * math.sin(theta3 + phi)
            theta2 = math.atan2(pz, X) - math.atan2(B, A)
            # The elbow is above the shoulder–wrist line when sin(θ3 + φ) < 0 on a right arm
            # (cross product of wrist and elbow vectors in the arm plane), mirrored on a left.
            up = (math.sin(theta3 + phi) < 0.0) == (shoulder == "right")
            solutions.append(((_wrap(theta1), _wrap(theta2), _wrap(theta3)), shoulder, "up" if up else "down"))
    return solutions


def nearest_solution(solutions, q_reference, params: Puma560Params = PUMA560, *,
                     within_limits_only: bool = True) -> IkSolution:
    """The solution closest to ``q_reference`` (Euclidean in joint space), with each angle
    re-expressed in the 2π representation within its range nearest the reference. Raises
    UnreachablePoseError when no solution qualifies."""
    return _nearest(solutions, _as_joint_vector(q_reference, "q_reference"), params,
                    within_limits_only=within_limits_only, refit=True)


def _nearest(solutions, reference, params, *, within_limits_only: bool, refit: bool) -> IkSolution:
    best, best_distance = None, math.inf
    for solution in solutions:
        if refit:
            q, within = _fit_to_limits(solution.as_array(), params, reference)
        else:
            q, within = solution.as_array(), solution.within_limits
        if within_limits_only and not within:
            continue
        distance = float(np.linalg.norm(q - reference))
        if distance < best_distance:
            best = dataclasses.replace(solution, q=tuple(float(x) for x in q), within_limits=within)
            best_distance = distance
    if best is None:
        raise UnreachablePoseError("no inverse-kinematics solution lies within the joint limits")
    return best


def solve_nearest(X_AE, q_reference, params: Puma560Params = PUMA560) -> IkSolution:
    """The within-limits solution for flange pose ``X_AE`` nearest ``q_reference``; a
    singular wrist keeps the reference's θ4."""
    return solve_nearest_valid(rigid_transform_matrix(X_AE, "X_AE"), _as_joint_vector(q_reference, "q_reference"),
                               params)


def solve_nearest_valid(X_AE: np.ndarray, reference: np.ndarray, params: Puma560Params = PUMA560) -> IkSolution:
    """:func:`solve_nearest` of an already checked flange pose (a 4×4 rigid transform)
    and reference (6 finite angles, rad), for callers that check them once (a line's
    every point has the same rotation).

    The result is the one :func:`nearest_solution` picks from all 8 solutions fitted
    nearest the reference, bit for bit, but only the branches that can win are solved:
    the joints are fitted one by one, and a branch whose distance over its first joints
    already exceeds the best full distance found (by a relative 1e-9, far above the
    round-off of either sum) is dropped. The branches nearest over joints 1–3 go first.
    """
    # The wrist centre, flange_offset_m behind the flange along its z (as inverse_kinematics).
    d6 = params.flange_offset_m
    (_, _, z0, p0), (_, _, z1, p1), (_, _, z2, p2), _ = X_AE.tolist()
    R_AC = X_AE[:3, :3]
    theta4_singular_rad = float(reference[3])
    targets, limits = reference.tolist(), _joint_limits(params)
    arms = []
    for order, (q123, shoulder, elbow) in enumerate(_arm_solutions([p0 - d6 * z0, p1 - d6 * z1, p2 - d6 * z2],
                                                                   params)):
        fitted = [_fit_angle(value, targets[i], *limits[i]) for i, value in enumerate(q123)]
        if None not in fitted:  # else no wrist branch of this arm solution is within the limits
            arms.append((_partial_distance(fitted, targets), order, q123, shoulder, elbow, fitted))
    arms.sort(key=lambda entry: entry[0])
    best_distance, candidates = math.inf, []
    for bound, order, q123, shoulder, elbow, fitted in arms:
        if bound > best_distance * _PRUNE:
            break
        R_36 = _frame_pose(q123, params, 3)[:3, :3].T @ R_AC
        theta4, theta5, singular = _wrist_angles(R_36, theta4_singular_rad)
        for branch, (wrist, (t4, t5)) in enumerate(zip(("noflip", "flip"), _wrist_branches(theta4, theta5))):
            q = fitted + [_fit_angle(_wrap(t4), targets[3], *limits[3]), _fit_angle(_wrap(t5), targets[4], *limits[4])]
            if None in q or _partial_distance(q, targets) > best_distance * _PRUNE:
                continue
            q.append(_fit_angle(_wrap(_theta6(t4, t5, R_36)), targets[5], *limits[5]))
            if q[5] is None:
                continue
            # As nearest_solution measures it (numpy's norm is sqrt(x·x)).
            difference = np.array(q) - reference
            distance = math.sqrt(difference.dot(difference))
            best_distance = min(best_distance, distance)
            candidates.append((distance, 2 * order + branch, q, shoulder, elbow, wrist, singular))
    if not candidates:
        raise UnreachablePoseError("no inverse-kinematics solution lies within the joint limits")
    # The nearest, the first of equals in the order inverse_kinematics lists them (the
    # orders differ, so the tuples compare on those two alone).
    _, _, q, shoulder, elbow, wrist, singular = min(candidates)
    return IkSolution(tuple(q), shoulder, elbow, wrist, True, singular)


# A branch is dropped when its partial distance exceeds the best full one by this factor.
_PRUNE = 1.0 + 1e-9


def _partial_distance(q: list, targets: list) -> float:
    """Euclidean distance (rad) over the first len(q) joints."""
    return math.sqrt(sum((value - target) ** 2 for value, target in zip(q, targets)))


def _wrist_angles(R_36: np.ndarray, theta4_singular_rad: float) -> tuple:
    """(θ4, θ5, singular) of the "noflip" branch of ``Rz(θ4) Ry(-θ5) Rz(θ6) = R_36``.

    For the PUMA wrist (α4 = 90°, α5 = -90°, α6 = 0): R_36[0,2] = -c4 s5,
    R_36[1,2] = -s4 s5, R_36[2,2] = c5.
    """
    sin5 = math.hypot(R_36[0, 2], R_36[1, 2])
    if sin5 < SINGULAR_WRIST_TOL:
        return theta4_singular_rad, (0.0 if R_36[2, 2] > 0.0 else math.pi), True
    return math.atan2(-R_36[1, 2], -R_36[0, 2]), math.atan2(sin5, R_36[2, 2]), False


def _wrist_branches(theta4: float, theta5: float) -> tuple:
    """(θ4, θ5) of the "noflip" and the "flip" branch."""
    return (theta4, theta5), (theta4 + math.pi, -theta5)


def _theta6(t4: float, t5: float, R_36: np.ndarray) -> float:
    """θ6 from the residual rotation (Rz(θ4) Ry(-θ5))ᵀ R_36, so that round-off in θ4, θ5 is
    absorbed by θ6."""
    c4, s4, c5, s5 = math.cos(t4), math.sin(t4), math.cos(-t5), math.sin(-t5)
    R_z, R_y = np.array((c4, -s4, 0.0, s4, c4, 0.0, 0.0, 0.0, 1.0, c5, 0.0, s5, 0.0, 1.0, 0.0, -s5, 0.0, c5)).reshape(2, 3, 3)
    M = (R_z @ R_y).T @ R_36
    return math.atan2(M[1, 0], M[0, 0])


def _wrist_solutions(R_36: np.ndarray, theta4_singular_rad: float):
    """The two (θ4, θ5, θ6) with ``Rz(θ4) Ry(-θ5) Rz(θ6) = R_36``, and whether singular."""
    theta4, theta5, singular = _wrist_angles(R_36, theta4_singular_rad)
    return [(np.array([_wrap(t4), _wrap(t5), _wrap(_theta6(t4, t5, R_36))]), singular)
            for t4, t5 in _wrist_branches(theta4, theta5)]


def _fit_to_limits(q: np.ndarray, params: Puma560Params, reference: np.ndarray):
    """Shifts each angle by multiples of 2π into its joint range, choosing the shift
    nearest ``reference``; returns (q, all within limits)."""
    values, targets = q.tolist(), reference.tolist()
    out = list(values)
    within = True
    for i, (lower, upper) in enumerate(_joint_limits(params)):
        fitted = _fit_angle(values[i], targets[i], lower, upper)
        if fitted is None:
            within = False
        else:
            out[i] = fitted
    return np.array(out), within


def _fit_angle(value: float, target: float, lower: float, upper: float) -> float | None:
    """``value`` shifted by the multiple of 2π that brings it into [lower, upper] nearest
    ``target`` (rad); None when no shift does."""
    if lower <= value <= upper and abs(value - target) < _NO_SHIFT_RAD:
        # The unshifted value is in range and nearer the target than any shift by 2π can
        # be: what the search below returns (value + 2π·0, clamped: the same float).
        return value + 0.0
    k_low = math.ceil((lower - value) / _TWO_PI - 1e-12)
    k_high = math.floor((upper - value) / _TWO_PI + 1e-12)
    best = None
    for k in range(k_low, k_high + 1):  # the first nearest, as min() would pick
        candidate = value + _TWO_PI * k
        if best is None or abs(candidate - target) < abs(best - target):
            best = candidate
    return None if best is None else min(max(best, lower), upper)


_TWO_PI = 2.0 * math.pi
# Below π (by far more than any round-off): an in-range angle this near its target is
# nearer than any of its 2π shifts.
_NO_SHIFT_RAD = 3.0


def _joint_limits(params: Puma560Params) -> tuple:
    """((lower, upper), ...) rad per joint."""
    return _per_params(params, "limits", lambda p: tuple(zip(p.position_lower_rad, p.position_upper_rad)))


def _puma_geometry(params: Puma560Params):
    """(d1, a2, d3, a3, d4) after checking the DH table has the PUMA's structure, which the
    closed-form solution assumes."""
    return _per_params(params, "geometry", _checked_geometry)


def _checked_geometry(params: Puma560Params):
    dh = params.dh
    alphas = [round(math.degrees(r.alpha_rad), 9) for r in dh]
    zero = [dh[0].a_m, dh[1].d_m, dh[3].a_m, dh[4].a_m, dh[4].d_m, dh[5].a_m, dh[5].d_m]
    if alphas != [90.0, 0.0, -90.0, 90.0, -90.0, 0.0] or any(abs(x) > 0.0 for x in zero):
        raise ValueError("closed-form PUMA inverse kinematics needs the PUMA 560 DH structure")
    return dh[0].d_m, dh[1].a_m, dh[2].d_m, dh[2].a_m, dh[3].d_m


def _wrap(angle_rad: float) -> float:
    """``angle_rad`` in (-π, π]."""
    a = math.remainder(angle_rad, 2.0 * math.pi)
    return math.pi if a == -math.pi else a
