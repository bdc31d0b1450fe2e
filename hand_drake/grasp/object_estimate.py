"""What the supervisor is told about the object before it moves.

The thesis' planner knows the object only approximately (its "approximate spatial
location", e.g. from vision): a centre, a height and a bounding radius.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ObjectEstimate:
    """What the supervisor is told about the object, in W (m): the centre of its footprint
    on the table top at ``center_W`` (z = table top), its ``height_m``, a bounding radius
    in the table plane, and the height above the table to grasp it at (side approach)."""

    center_W: tuple
    height_m: float
    radius_m: float
    grasp_height_m: float
