"""The one check that a pose given as input is a rigid transform."""

from __future__ import annotations

import numpy as np

from hand_drake.errors import InputError


def rigid_transform_matrix(X, name: str) -> np.ndarray:
    """``X`` (4×4 array-like or pydrake RigidTransform) as a 4×4 float array, or InputError
    naming ``name`` when it is not a finite rigid transform (orthonormal rotation with
    det +1, last row 0 0 0 1, to 1e-9)."""
    if hasattr(X, "GetAsMatrix4"):
        X = X.GetAsMatrix4()
    try:
        X = np.asarray(X, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a 4×4 rigid transform, got {X!r}") from None
    if X.shape != (4, 4) or not np.all(np.isfinite(X)):
        raise InputError(f"{name} must be a finite 4×4 rigid transform, got shape {X.shape}")
    R = X[:3, :3]
    if (np.abs(R.T @ R - np.eye(3)).max() > 1e-9 or abs(np.linalg.det(R) - 1.0) > 1e-9
            or np.abs(X[3] - [0.0, 0.0, 0.0, 1.0]).max() > 0.0):
        raise InputError(f"{name} must be a rigid transform (orthonormal rotation with det +1, last row 0 0 0 1)")
    return X


def rigid_transform_rows(X, name: str) -> tuple:
    """``X`` checked as :func:`rigid_transform_matrix` does, as 4 rows of 4 floats (hashable,
    for frozen dataclasses)."""
    return tuple(tuple(float(x) for x in row) for row in rigid_transform_matrix(X, name))
