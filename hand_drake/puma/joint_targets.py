"""Joint-space targets of the PUMA 560 checked against its joint ranges."""

from __future__ import annotations

import numpy as np

from hand_drake.errors import InputError
from hand_drake.params.puma560 import PUMA560, Puma560Params
from hand_drake.units import DEG


def validate_joint_target(q, params: Puma560Params = PUMA560, *, name: str = "target") -> np.ndarray:
    """``q`` as 6 finite angles (rad) inside the joint ranges, or InputError naming the
    joint and its range in degrees."""
    try:
        values = np.asarray(q, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be 6 joint angles, got {q!r}") from None
    if values.shape != (6,):
        raise InputError(f"{name} must have 6 joint angles, got {values.size}")
    for i, (x, lower, upper) in enumerate(zip(values, params.position_lower_rad, params.position_upper_rad), 1):
        if not np.isfinite(x):
            raise InputError(f"{name}: joint {i} must be a finite angle, got {x}")
        if not lower <= x <= upper:
            raise InputError(f"{name}: joint {i} must be in [{lower / DEG:g}, {upper / DEG:g}] deg, got {x / DEG:g} deg")
    return values
