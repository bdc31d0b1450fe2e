"""Unit conversion factors to SI; write a number where it is sourced, e.g. ``2.25 * CM``.

Every quantity in hand_drake is SI (m, kg, s, rad, N, N·m) once it leaves the line
where it is written.
"""

import math

M = 1.0
CM = 0.01
MM = 0.001
INCH = 0.0254
KG = 1.0
G = 0.001
DEG = math.pi / 180.0
RAD = 1.0
MS = 0.001
KPA = 1000.0  # kilopascal, in Pa
# Standard gravity, m/s² (Drake's MultibodyPlant default).
GRAVITY_M_PER_S2 = 9.81
