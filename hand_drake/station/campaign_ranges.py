"""Ranges that campaign trials are sampled from (the ``campaign`` section of a scenario).

A range is ``[low, high]`` (sampled uniformly) or ``null`` (keep the scenario's value);
lists of names are sampled uniformly. ``modes: null`` gives each object its default mode.
``objects`` may name the catalogue's objects and the scenario's own; the scenario checks
the names (:class:`~hand_drake.station.scenario.Scenario`), since only it knows its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.params.upenn_hand import GRASP_MODES


def _check_range(name, r, low, high, unit=""):
    if r is None:
        return
    a = require_finite_in_range(f"{name}[0]", r[0], low, high, unit=unit)
    b = require_finite_in_range(f"{name}[1]", r[1], low, high, unit=unit)
    if a > b:
        raise InputError(f"{name} must be [low, high] with low <= high, got {list(r)}")


@dataclass(frozen=True)
class CampaignConfig:
    objects: tuple[str, ...] = ("cylinder",)
    modes: Optional[tuple[str, ...]] = None
    x_offset_m: Optional[tuple[float, float]] = (-0.01, 0.01)
    y_offset_m: Optional[tuple[float, float]] = (-0.01, 0.01)
    yaw_deg: Optional[tuple[float, float]] = (-10.0, 10.0)
    mass_kg: Optional[tuple[float, float]] = None
    friction: Optional[tuple[float, float]] = None
    break_torque_Nm: Optional[tuple[float, float]] = None
    # A trial still running after this much wall time is killed and recorded as a timeout.
    trial_timeout_s: float = 600.0

    def __post_init__(self):
        if not self.objects:
            raise InputError("campaign.objects must name at least one object")
        for name in self.objects:
            if not isinstance(name, str) or not name:
                raise InputError(f"campaign.objects: {name!r} is not an object name")
        if self.modes is not None:
            if not self.modes:
                raise InputError("campaign.modes must be null or name at least one mode")
            for mode in self.modes:
                if mode not in GRASP_MODES:
                    raise InputError(f"campaign.modes: {mode!r} is not one of {', '.join(GRASP_MODES)}")
        _check_range("campaign.x_offset_m", self.x_offset_m, -0.2, 0.2, "m")
        _check_range("campaign.y_offset_m", self.y_offset_m, -0.2, 0.2, "m")
        _check_range("campaign.yaw_deg", self.yaw_deg, -180.0, 180.0, "deg")
        _check_range("campaign.mass_kg", self.mass_kg, 0.001, 50.0, "kg")
        _check_range("campaign.friction", self.friction, 0.0, 5.0)
        _check_range("campaign.break_torque_Nm", self.break_torque_Nm, 0.0, 100.0, "N·m")
        require_finite_in_range("campaign.trial_timeout_s", self.trial_timeout_s, 1.0, 86400.0, unit="s")
