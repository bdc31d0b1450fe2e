"""PUMA 560 forward kinematics (standard DH) and the tool Jacobian.

Pure numpy (no pydrake), so that it can serve as an independent check of the Drake model.
Poses are 4×4 homogeneous transforms in frame A (``puma_base``, DH frame 0): ``X_AE`` is
the flange (``puma_flange``), ``X_AC`` the wrist centre (``puma_wrist``, DH frame 6).
:mod:`hand_drake.puma.kinematics` re-exports these beside the inverse kinematics.

The products are numpy's (BLAS) 4×4 products, in one fixed order; code that must give
the same bits (the PUMA controller's line, the IK) builds on these functions rather than
re-deriving them in floats.
"""

from __future__ import annotations

import math

import numpy as np

from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560, Puma560Params
from hand_drake.transforms import rigid_transform_matrix


def dh_transform(theta_rad: float, d_m: float, a_m: float, alpha_rad: float) -> np.ndarray:
    """``Rz(θ) Tz(d) Tx(a) Rx(α)`` as a 4×4 transform (standard DH)."""
    return _dh_matrix(math.cos(theta_rad), math.sin(theta_rad), d_m, a_m, math.cos(alpha_rad), math.sin(alpha_rad))


def _dh_matrix(ct: float, st: float, d_m: float, a_m: float, ca: float, sa: float) -> np.ndarray:
    # One flat list is converted faster than nested rows; the entries are the same floats.
    return np.array((ct, -st * ca, st * sa, a_m * ct,
                     st, ct * ca, -ct * sa, a_m * st,
                     0.0, sa, ca, d_m,
                     0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def dh_frame_poses(q, params: Puma560Params = PUMA560) -> list:
    """Poses ``X_A{i}`` of DH frames 0..6 in frame A (7 transforms; frame 0 is identity)."""
    q = _as_joint_vector(q, "q")
    X = np.eye(4)
    poses = [X]
    for theta, (d, a, ca, sa) in zip(q.tolist(), dh_rows(params)):
        X = X @ _dh_matrix(math.cos(theta), math.sin(theta), d, a, ca, sa)
        poses.append(X)
    return poses


def _frame_pose(q_first, params: Puma560Params, frame: int) -> np.ndarray:
    """X_A{frame} from the first ``frame`` joint angles: the same products as
    :func:`dh_frame_poses`, without the frames beyond (the transforms built in one array)."""
    entries = []
    for theta, (d, a, ca, sa) in zip(list(q_first[:frame]), dh_rows(params)[:frame]):
        ct, st = math.cos(theta), math.sin(theta)
        entries += (ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0.0, sa, ca, d, 0.0, 0.0, 0.0, 1.0)
    X = _EYE4
    for T in np.array(entries).reshape(frame, 4, 4):
        X = X @ T
    return X if frame else np.eye(4)


_EYE4 = np.eye(4)
_EYE4.flags.writeable = False


def wrist_pose(q, params: Puma560Params = PUMA560) -> np.ndarray:
    """``X_AC``: the wrist centre, DH frame 6."""
    return dh_frame_poses(q, params)[-1]


def flange_pose(q, params: Puma560Params = PUMA560) -> np.ndarray:
    """``X_AE``: the tool flange, ``flange_offset_m`` beyond the wrist centre along z6."""
    X_CE = np.eye(4)
    X_CE[2, 3] = params.flange_offset_m
    return wrist_pose(q, params) @ X_CE


def tool_jacobian(q, X_ET=None, params: Puma560Params = PUMA560) -> np.ndarray:
    """Geometric Jacobian (6×6) of a tool frame T fixed to the flange at ``X_ET`` (4×4;
    default identity): rows [ω_AT_A; v_ATo_A] = J q̇, the angular velocity of T and the
    velocity of its origin To, both in A, per joint rate (rad/s)."""
    X_ET = np.eye(4) if X_ET is None else rigid_transform_matrix(X_ET, "X_ET")
    return tool_jacobians(_as_joint_vector(q, "q").reshape(1, 6), X_ET, params)[0]


def tool_jacobians(qs, X_ET: np.ndarray, params: Puma560Params = PUMA560) -> np.ndarray:
    """:func:`tool_jacobian` at each of the configurations ``qs`` (n rows of 6 finite
    angles, rad: an n×6 array or a list of lists) for an already checked ``X_ET`` (4×4
    array): an n×6×6 array.

    The DH products of all n configurations are stacked (numpy multiplies each 4×4 pair
    of a stack as it multiplies one pair, so every pose is the one :func:`dh_frame_poses`
    gives), and the cross products are element-wise, as in scalar floats: each Jacobian
    is the one the single-configuration product would give, bit for bit.
    """
    rows = qs.tolist() if isinstance(qs, np.ndarray) else qs
    n = len(rows)
    entries = []
    cos, sin = math.cos, math.sin
    for joint, (d, a, ca, sa) in enumerate(dh_rows(params)):
        for row in rows:
            theta = row[joint]
            ct, st = cos(theta), sin(theta)
            entries += (ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0.0, sa, ca, d, 0.0, 0.0, 0.0, 1.0)
    T = np.array(entries).reshape(6, n, 4, 4)
    # poses[i]: X_A{i} of the n configurations, DH frames 0..6.
    poses = np.empty((7, n, 4, 4))
    poses[0] = _EYE4
    matmul = np.matmul
    for i in range(6):
        matmul(poses[i], T[i], out=poses[i + 1])
    p_AT = (poses[6] @ _flange_offset(params) @ X_ET)[:, :3, 3].tolist()
    # z and origin of DH frames 0..5: [configuration][frame][z0, z1, z2, o0, o1, o2].
    axes = poses[:6, :, :3, 2:].transpose(1, 0, 3, 2).reshape(n, 6, 6).tolist()
    J = []
    for (p0, p1, p2), frames in zip(p_AT, axes):
        columns = []
        for z0, z1, z2, o0, o1, o2 in frames:
            # Joint i+1 turns about z of DH frame i, through its origin o:
            # ω = z, v = z × (p_AT − o), in floats (as element-wise numpy would).
            r0, r1, r2 = p0 - o0, p1 - o1, p2 - o2
            columns.append((z0, z1, z2, z1 * r2 - z2 * r1, z2 * r0 - z0 * r2, z0 * r1 - z1 * r0))
        J.append(list(zip(*columns)))  # rows
    return np.array(J)


def _flange_offset(params: Puma560Params) -> np.ndarray:
    """X_CE: the flange ``flange_offset_m`` along z6 of the wrist centre (read-only)."""
    def compute(p):
        X_CE = np.eye(4)
        X_CE[2, 3] = p.flange_offset_m
        X_CE.flags.writeable = False
        return X_CE
    return _per_params(params, "X_CE", compute)


def _per_params(params: Puma560Params, name: str, compute):
    """``compute(params)``, cached per params object and ``name`` (the params' properties
    build new tuples, and hashing the dataclass costs more than that)."""
    entry = _PER_PARAMS.get((id(params), name))
    if entry is None or entry[0] is not params:
        entry = _PER_PARAMS[(id(params), name)] = (params, compute(params))
    return entry[1]


_PER_PARAMS = {}


def dh_rows(params: Puma560Params = PUMA560) -> tuple:
    """((d, a, cos α, sin α), ...) per joint (m, m, -, -): the constant half of every DH
    transform."""
    return _per_params(params, "dh", lambda p: tuple((r.d_m, r.a_m, math.cos(r.alpha_rad), math.sin(r.alpha_rad))
                                                     for r in p.dh))


def _as_joint_vector(q, name: str) -> np.ndarray:
    q = np.asarray(q, dtype=float).reshape(-1)
    if q.shape != (6,) or not np.all(np.isfinite(q)):
        raise InputError(f"{name} must be 6 finite joint angles (rad), got {q.tolist()}")
    return q
