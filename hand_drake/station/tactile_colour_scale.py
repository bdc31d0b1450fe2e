"""The viewer's colour scale for taxel pressure (kPa), and its colours for the clutch states.

Pressure is binned on a roughly logarithmic kPa scale (the sensed pressures of a grasp span
three decades: a few N spread over the palm read tens of kPa, a fingertip point load MPa).
The bins are fixed, so that the colours mean the same in every scenario whatever its sensor
model; the first edge is the default taxel threshold (9.8 kPa, ``hand_drake/params/sensors.py``)
rounded, the last the default saturation (3.73 MPa). The colours are matplotlib's
*viridis* sampled at nine points (dark violet → yellow), with the untouched taxel grey and a
saturated one red. The colours are sRGB.

=====  ================  ==========================
level  pressure (kPa)    colour (RGB)
=====  ================  ==========================
0      < 10              grey (0.30, 0.30, 0.33)
1      10 – 20           (0.27, 0.00, 0.33)
2      20 – 50           (0.28, 0.20, 0.49)
3      50 – 100          (0.21, 0.36, 0.55)
4      100 – 200         (0.15, 0.50, 0.56)
5      200 – 500         (0.12, 0.63, 0.53)
6      500 – 1000        (0.29, 0.76, 0.43)
7      1000 – 2000       (0.63, 0.86, 0.22)
8      2000 – 3730       (0.99, 0.91, 0.15)
9      ≥ 3730            red (0.90, 0.10, 0.10): at the default saturation
=====  ================  ==========================
"""

from __future__ import annotations

import numpy as np

from hand_drake.hand.clutch_state_machine import ENGAGED, REWINDING, SLIPPING
from hand_drake.units import KPA

# Lower edge of levels 1..9, Pa.
PRESSURE_EDGES_PA = np.array([10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 3730.0]) * KPA

LEVEL_RGB = (
    (0.30, 0.30, 0.33),
    (0.27, 0.00, 0.33),
    (0.28, 0.20, 0.49),
    (0.21, 0.36, 0.55),
    (0.15, 0.50, 0.56),
    (0.12, 0.63, 0.53),
    (0.29, 0.76, 0.43),
    (0.63, 0.86, 0.22),
    (0.99, 0.91, 0.15),
    (0.90, 0.10, 0.10),
)

# The clutch state the servo infers (hand_drake/control/slip_inference.py) → colour of the
# mark on the back of the finger's link 1.
CLUTCH_RGB = {
    ENGAGED: (0.85, 0.85, 0.85),  # light grey: joint 1 turns with the motor (Drake draws contact forces green)
    SLIPPING: (0.95, 0.55, 0.05),  # orange: broken away, joint 2 closing on
    REWINDING: (0.20, 0.45, 0.95),  # blue: opening, the clutch winding its memory back
}
CLUTCH_NAMES = {ENGAGED: "engaged", SLIPPING: "slipping", REWINDING: "rewinding"}


def pressure_levels(image_Pa) -> np.ndarray:
    """The colour level (0..9, int) of each taxel pressure in ``image_Pa`` (Pa, any shape)."""
    return np.searchsorted(PRESSURE_EDGES_PA, np.asarray(image_Pa, dtype=float), side="right")


def linear_rgb(srgb) -> list:
    """The linear RGB three.js keeps in a material's colour, for an sRGB colour (the sRGB
    transfer function). Meshcat's page converts the sRGB colour of an object it is sent, but
    takes a colour property (live or in an animation) as linear, so the display sends those
    converted: the same colour looks the same whichever way it came."""
    return [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in srgb]


def clutch_state(value: float) -> int:
    """The clutch state code of an inferred-state reading (the nearest of 0, 1, 2)."""
    return min((ENGAGED, SLIPPING, REWINDING), key=lambda s: abs(value - s))
