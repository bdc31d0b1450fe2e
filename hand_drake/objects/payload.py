"""How heavy an object the arm may carry: the PUMA 560's payload less the hand's mass.

App. A: "The robot arms used in the lab are Puma 560's, which have a maximum payload of
about 2 kg"; the hand's own mass is App. A's, from :class:`~hand_drake.params.upenn_hand.HandMass`.
"""

from __future__ import annotations

from hand_drake.errors import InputError
from hand_drake.params.upenn_hand import HandMass
from hand_drake.units import KG

PUMA_PAYLOAD_KG = 2.0 * KG
HAND_MASS_KG = HandMass().total_kg
PAYLOAD_LIMIT_KG = PUMA_PAYLOAD_KG - HAND_MASS_KG


def check_payload(mass_kg: float, *, force_overweight: bool = False) -> None:
    """InputError when ``mass_kg`` exceeds :data:`PAYLOAD_LIMIT_KG`, unless ``force_overweight``."""
    if mass_kg > PAYLOAD_LIMIT_KG + 1e-12 and not force_overweight:
        raise InputError(
            f"object mass_kg {mass_kg:.3f} kg exceeds the payload left by the {HAND_MASS_KG:g} kg hand on a "
            f"{PUMA_PAYLOAD_KG:g} kg PUMA 560 ({PAYLOAD_LIMIT_KG:.1f} kg, App. A); pass force_overweight to try "
            "anyway")
