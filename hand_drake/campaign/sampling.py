"""Reproducible sampling of trial parameters.

Trial ``i`` of a campaign with seed ``S`` draws from its own generator,
``numpy.random.Generator(PCG64(SeedSequence([S, i])))``, so a trial's parameters do not
depend on how many workers ran or in which order the trials finished.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Optional

import numpy as np

from hand_drake.station.campaign_ranges import CampaignConfig


@dataclass(frozen=True)
class TrialParams:
    trial: int
    seed: int
    object: str
    mode: Optional[str]
    x_offset_m: float
    y_offset_m: float
    yaw_deg: float
    mass_kg: Optional[float]
    friction: Optional[float]
    break_torque_Nm: Optional[float]

    def as_dict(self) -> dict:
        return asdict(self)


def _uniform(rng, r, default=None):
    return default if r is None else float(rng.uniform(r[0], r[1]))


def sample_trial(config: CampaignConfig, campaign_seed: int, trial: int) -> TrialParams:
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([campaign_seed, trial])))
    obj = config.objects[int(rng.integers(len(config.objects)))]
    mode = None if config.modes is None else config.modes[int(rng.integers(len(config.modes)))]
    return TrialParams(
        trial=trial,
        seed=int(rng.integers(2**31)),
        object=obj,
        mode=mode,
        x_offset_m=_uniform(rng, config.x_offset_m, 0.0),
        y_offset_m=_uniform(rng, config.y_offset_m, 0.0),
        yaw_deg=_uniform(rng, config.yaw_deg, 0.0),
        mass_kg=_uniform(rng, config.mass_kg),
        friction=_uniform(rng, config.friction),
        break_torque_Nm=_uniform(rng, config.break_torque_Nm),
    )


def sample_trials(config: CampaignConfig, campaign_seed: int, num_trials: int) -> list:
    return [sample_trial(config, campaign_seed, i) for i in range(num_trials)]
