"""Parameters of the UPenn Hand (Ulrich 1988, chapters 3–4, appendices A–C).

Numbers the thesis gives are cited where they are written. Numbers it does not give
(link split, pulley radii, motor constants, the joint-2 reference) are our choices; each
says so ("choice") and why, and the model README repeats them.

Joint conventions (all fingers identical, App. A: "three fingers which are essentially
identical"):

* ``q1`` (joint 1) is the angle of link 1 from the palm normal, positive closing
  (flexion towards the palm). Fully open is ``q1 = -45°`` (splayed outwards), fully closed
  ``q1 = +90°`` (link 1 folded parallel to the palm): a 135° range (App. A).
* ``q2`` (joint 2) is the angle of link 2 **relative to link 1**, positive closing,
  ``0`` straight, ``90°`` fully closed: a 90° range (App. A).
* The joint-2 cable is routed through the joint-1 axis, so joint-1 motion does not stretch
  it and ``q2`` depends on the joint-2 pulley alone. That makes the two joint torques
  independent, as Eq. 1 (ch. 4) assumes: ``τ1/G1 + τ2/G2 = τ_motor``.
* Free closing (ch. 4, "Function"): ``q1 - q1_open = θ_motor / G1`` and
  ``q2 - q2_open = (θ_motor / G_pulley) · r_pulley / r_joint2``. The pulley radii are chosen
  so that free closing reaches both closed stops together: 135° of joint 1 is
  ``135° · 64 = 8640°`` of motor, which turns the pulley ``8640° / 40 = 216°``; joint 2
  must then turn 90°, so ``r_pulley / r_joint2 = 90 / 216 = 5 / 12``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from hand_drake.errors import InputError
from hand_drake.units import CM, DEG, G, KG, MM

# The fingers, in the order of every per-finger vector: the thumb, fixed to the palm, and
# the two movable fingers, which the palm DOF turns about their lobes (ch. 3).
FINGERS = ("thumb", "finger_a", "finger_b")
MOVABLE_FINGERS = ("finger_a", "finger_b")
# The hand's four motors, in the order of every per-motor vector (drives, encoders, servo).
MOTORS = FINGERS + ("palm",)


def check_finger(finger: str) -> str:
    """``finger`` if it names one of :data:`FINGERS`, else InputError naming them."""
    if finger not in FINGERS:
        raise InputError(f"finger must be one of {', '.join(FINGERS)}; got {finger!r}")
    return finger


@dataclass(frozen=True)
class GearTrain:
    """One finger's drive (App. B, last paragraph; ch. 4, Fig. 13).

    Motor → 24T pinion → two 32T gears. One 32T gear drives, through the breakaway
    clutch, a single-start worm and a 48T wheel on joint 1; the other drives a worm and a
    30T wheel on the joint-2 pulley, which drives joint 2 by cable.
    """

    pinion_teeth: int = 24  # App. B
    spur_teeth: int = 32  # App. B (both spur gears)
    joint1_wheel_teeth: int = 48  # App. B
    pulley_wheel_teeth: int = 30  # App. B
    worm_starts: int = 1  # App. B: "48 pitch worm gear reductions", single start assumed
    # Choice: radius of the pulley on the worm wheel and of the pulley at joint 2. Their
    # ratio, 5/12, makes free closing reach both closed stops together (module docstring).
    pulley_radius_m: float = 5.0 * MM
    joint2_pulley_radius_m: float = 12.0 * MM
    # ch. 4: "Theoretical values on the order of sixty-five percent". Power flowing from
    # the motor to a joint is multiplied by this; Eq. 1 is the ideal case (1.0).
    worm_efficiency: float = 0.65

    @property
    def joint1_ratio(self) -> float:
        """G1, motor angle / joint-1 angle: (32/24)·(48/1) = 64 (App. B)."""
        return (self.spur_teeth / self.pinion_teeth) * (self.joint1_wheel_teeth / self.worm_starts)

    @property
    def pulley_ratio(self) -> float:
        """Motor angle / joint-2-pulley angle: (32/24)·(30/1) = 40 (App. B)."""
        return (self.spur_teeth / self.pinion_teeth) * (self.pulley_wheel_teeth / self.worm_starts)

    @property
    def joint2_ratio(self) -> float:
        """G2, motor angle / joint-2 angle: 40 · r_joint2 / r_pulley = 96."""
        return self.pulley_ratio * self.joint2_pulley_radius_m / self.pulley_radius_m


@dataclass(frozen=True)
class Motor:
    """A finger or palm motor (all four are the same, App. A).

    The thesis names no motor; these are our choices, derived from App. A:

    * speed: fully open → fully closed in 0.20 s minimum (App. A) is 135° of joint 1,
      i.e. 24 motor revolutions, in 0.20 s: 120 rev/s = 754 rad/s at the gear train's
      average speed. The no-load speed is set 10 % above that so the servo has headroom.
    * torque: 50 N dynamic fingertip force (App. A) on the link-2 lever (5.5 cm) is
      2.75 N·m at joint 2, which the motor gives through G2 = 96 at 65 % efficiency:
      2.75 / (96 · 0.65) = 0.044 N·m peak. That sizing gives the whole motor torque to
      joint 2, i.e. τ_break → 0: in a squeeze after breakaway the slipping clutch takes
      τ_break/(G1 η) of it (Eq. 1), so the fingertip force is
      :meth:`UPennHandParams.squeeze_fingertip_force_N`, 50 N at τ_break = 0.8 N·m only
      3.09 cm out along link 2 (28 N at the tip); the README's "Fingertip force" gives the
      derivation and what 50 N at the tip would need.
    """

    peak_torque_Nm: float = 0.044
    no_load_speed_rad_per_s: float = 1.10 * 120.0 * 2.0 * math.pi
    # Choice: a 1.3 g·cm² rotor (a typical 13 mm coreless DC motor).
    rotor_inertia_kg_m2: float = 1.3e-7
    # Back-EMF and bearing drag, as viscous damping at the motor: peak torque at no-load
    # speed (the torque–speed line of a DC motor run at rated voltage).
    viscous_damping_Nm_s_per_rad: float = 0.044 / (1.10 * 120.0 * 2.0 * math.pi)
    # App. C: Disk Instruments size-11 encoders on the motor shaft.
    encoder_counts_per_rev: int = 4000


@dataclass(frozen=True)
class Breakaway:
    """Rotary breakaway clutch between the joint-1 spur gear and worm (App. B, Fig. 26).

    τ_break = k · τ_reset, with τ_reset the motor torque held when the finger is opened
    fully against its stops (App. B: "a scalar multiple of the motor current applied at
    resetting", predicted to 0.5 %). ``k`` is our calibration constant, in joint-1 N·m
    per motor N·m.
    """

    # Choice: k = G1 · η, so that resetting at full motor torque sets the largest τ_break
    # the motor can drive through the joint-1 worm (0.044 · 64 · 0.65 = 1.83 N·m).
    calibration_k: float = 64.0 * 0.65
    default_reset_torque_Nm: float = 0.5 * 0.044
    # App. B: the soft set screw 80 adds "a constant torque [that] must be maintained on
    # wheel 32 to allow pinion shaft 12 to continue to unscrew", so a slipping clutch
    # re-couples only once the joint-1 torque has fallen a little below τ_break.
    # Choice: 2 % below.
    recouple_fraction: float = 0.98
    # Choice: the motor must hold the finger against its open stops this long before the
    # reset takes (τ_break := k · mean motor torque over the stay).
    reset_dwell_s: float = 20.0e-3
    # Choice: a joint counts as on its open stop within 0.5° of it.
    open_stop_tolerance_rad: float = 0.5 * DEG
    # Choice: a motor turning slower than 1 rad/s (0.16 rev/s) counts as stalled.
    stall_speed_rad_per_s: float = 1.0
    # App. B: opening, the pinion screws back into the worm ("clockwise ... compresses
    # rubber spring 50") against the relaxed spring and the set screw's drag until it is
    # home; only then does the motor's torque compress the spring (the reset). Choice:
    # that drag, as joint-1 torque, is 0.05 N·m (under 3 % of the largest τ_break).
    rewind_torque_Nm: float = 0.05
    # Choice: point contact is detected only once a pad has sunk in, up to a plant step of
    # travel, so a fast finger passes τ_break within the step it meets the object. For
    # this many plant steps after a breakaway the drive may turn the wheel back
    # to bring τ1 to τ_break (never behind the last contact-free joint angle), ≈ 140 ms at
    # most: long enough for a pad's friction to let go.
    breakaway_settle_updates: int = 160
    # Choice: settling ends early once τ1 has stayed within 0.5 % of τ_break with the joint
    # at rest (slower than 0.005 rad/s: the pads' Hunt–Crossley damping then adds < 0.5 %).
    settled_speed_rad_per_s: float = 0.005


@dataclass(frozen=True)
class FingerGeometry:
    """One finger (App. A); the three are identical."""

    # App. A: "Finger length: 11.5 cm". The split between the links is our choice: a
    # 6.0 cm proximal link carries the 72-taxel joint-one array (App. C), the 5.5 cm
    # distal link the fingertip array on a 6 mm tip radius.
    link1_length_m: float = 6.0 * CM
    link2_length_m: float = 5.5 * CM
    width_base_m: float = 2.25 * CM  # App. A
    width_tip_m: float = 2.0 * CM  # App. A
    # Choice: link thickness normal to the palmar surface. The joint axes run through the
    # middle of it, so the palmar surface is thickness/2 from each axis.
    thickness_m: float = 1.6 * CM
    tip_radius_m: float = 6.0 * MM  # App. C: fingertip curved in a 6 mm radius
    joint1_open_rad: float = -45.0 * DEG  # App. A: 135° range; split is our choice
    joint1_closed_rad: float = 90.0 * DEG
    joint2_open_rad: float = 0.0 * DEG  # App. A: 90° range
    joint2_closed_rad: float = 90.0 * DEG
    # Choice: link masses; with the palm they add up to App. A's 1.5 kg (HandMass).
    link1_mass_kg: float = 60.0 * G
    link2_mass_kg: float = 45.0 * G
    # App. C: the fingertip piece carries a flat 6 × 9 array at 2.5 mm, i.e. 2.25 cm of flat
    # palmar surface before the 6 mm tip radius; it mounts on link 2 through the fingertip
    # force/moment sensor, at the proximal end of that flat stretch.
    fingertip_flat_length_m: float = 9 * 2.5 * MM
    # Choice: thickness of the elastomer pads (the replaceable "first joint inside surfaces"
    # and fingertip of App. A) that carry the tactile arrays.
    pad_thickness_m: float = 2.0 * MM


@dataclass(frozen=True)
class PalmGeometry:
    """Palm and finger bases in frame H (ch. 3, "One Special Set"; App. A).

    H: origin at the centre of the palm surface, z the palm normal away from the arm, x
    from the thumb towards the movable fingers.
    """

    length_x_m: float = 10.0 * CM  # App. A: "Palm Size: 6.0 cm by 10.0 cm"
    width_y_m: float = 6.0 * CM
    mount_to_palm_m: float = 8.0 * CM  # App. A: palm to arm mounting plate
    # Choice: the thumb's joint-1 axis (along H's y) and the movable fingers' palm-DOF
    # axes (along H's z) sit 4.0 cm from the palm centre, near the ends of the 10 cm side.
    thumb_joint1_x_m: float = -4.0 * CM
    movable_lobe_x_m: float = 4.0 * CM
    # Choice: movable lobes at y = ±2.5 cm, on the palm's long edges, leave a 2.75 cm gap
    # between the two 2.25 cm fingers when they lie side by side (cylindrical mode), so
    # the thumb closes between them (the fingers interleave instead of meeting tip to
    # tip), and keep the movable fingers' tips apart when they converge (spherical).
    movable_lobe_y_m: float = 2.5 * CM
    # Choice: joint-1 axis height above the palm surface.
    joint1_height_m: float = 1.0 * CM
    # Choice (ch. 3, "One Special Set", Fig. 5): each movable finger's joint-1 axis sits
    # r = 1.0 cm from its lobe (palm-DOF) axis, on the side away from the closing
    # direction; r = 0 is the degenerate junction. In the cylindrical mode this puts the
    # joint-1 axes at x = +5 cm, on the palm's edge.
    movable_joint1_offset_m: float = 1.0 * CM
    # Choice: palm plate thickness (the palm tactile array sits on its top face).
    plate_thickness_m: float = 1.0 * CM
    # Choice: the housing between the mounting plate and the palm (four motors, drives).
    housing_length_x_m: float = 8.0 * CM
    housing_width_y_m: float = 5.0 * CM
    palm_dof_min_rad: float = 0.0 * DEG
    palm_dof_max_rad: float = 180.0 * DEG


@dataclass(frozen=True)
class HandMass:
    """How App. A's 1.5 kg is shared among the bodies. The housing takes what the others
    leave, so the bodies always sum to ``total_kg``."""

    total_kg: float = 1.5 * KG  # App. A: "Mass: 1.5 kg"
    # Choice: an aluminium palm plate 10 × 6 × 1 cm (≈ 160 g) less its pockets.
    palm_plate_kg: float = 150.0 * G
    # Choice: each movable finger base (the lobe link carrying joint 1's bearings).
    movable_finger_base_kg: float = 40.0 * G


@dataclass(frozen=True)
class PalmDrive:
    """The fourth motor, which turns both movable fingers about their lobes (ch. 3).

    App. A: "the drive motor, encoder, potentiomotors, and some of the transmission
    components are the same for all of the three fingers and the palm movement".
    """

    # Choice: the same 24T pinion, 32T gear and single-start worm with a 48T wheel as
    # joint 1: 64:1, so 180° of palm travel is 32 motor revolutions (≈ 0.27 s at speed).
    gear_ratio: float = (32.0 / 24.0) * 48.0
    worm_efficiency: float = 0.65  # ch. 4, as the finger worms
    # Choice: the palm worm and wheel are the joint-1 parts, so they hold the same static
    # torque (N·m about the lobe axes, summed over both movable fingers).
    static_limit_Nm: float = 225.0 * (6.0 + 5.5) * CM


@dataclass(frozen=True)
class JointLock:
    """The in-plant implicit PD that locks each hand joint to its worm wheel.

    The worm is non-backdrivable (ch. 4), so a joint moves only with its wheel. The
    plant's PD pulls the joint to the wheel angle the drive system outputs; its stiffness
    is the transmission stiffness, its effort limit the static strength (App. A).
    Choice: stiff enough that the static limit deflects a joint < 0.5° (225 N at the
    fingertip is 25.9 N·m on joint 1 → 25.9 / 4000 = 0.37°), and lightly damped: a link
    on the lock rings at ≈ 3 kHz, far beyond the plant step, where SAP's implicit step
    damps it anyway, and a stiffer damping would add Kd·ẇ of torque when a moving link
    meets an object.
    """

    joint1_stiffness_Nm_per_rad: float = 4000.0
    joint1_damping_Nm_s_per_rad: float = 0.5
    joint2_stiffness_Nm_per_rad: float = 4000.0
    joint2_damping_Nm_s_per_rad: float = 0.5
    palm_stiffness_Nm_per_rad: float = 4000.0
    palm_damping_Nm_s_per_rad: float = 0.5


@dataclass(frozen=True)
class ContactSurface:
    """Point-contact parameters of one kind of hand surface (SAP, "similar")."""

    stiffness_N_per_m: float
    hunt_crossley_dissipation_s_per_m: float
    friction_coefficient: float


@dataclass(frozen=True)
class HandContact:
    """Contact parameters of the hand's collision geometry.

    Choice: the tactile pads (App. C) are elastomer, stiff enough that τ_break = 1.83 N·m
    on a 3 cm lever (61 N) sinks a pad 0.3 mm. The shells (black-anodised aluminium, but
    "lined with rubber" on the faces the pinch squeezes together, ch. 3) are twice as
    stiff: stiffer contacts than that would be resolved by neither the plant step nor the
    drives (a motor pressing through a worm onto a 4e5 N/m contact 6 cm out rings at
    ω·h ≈ 1.4 at 0.875 ms).
    """

    pad: ContactSurface = field(default_factory=lambda: ContactSurface(2.0e5, 20.0, 1.0))
    shell: ContactSurface = field(default_factory=lambda: ContactSurface(4.0e5, 20.0, 0.4))
    # Choice: the pads collide as slightly crowned (domed) convex shells, lower at the edges
    # by these sagittas across their width and along their length. Point contact reports
    # one point per touching pair; on a flat pad a line or face contact could put it
    # anywhere on the line, even off the tactile array, while on a crowned pad it falls
    # at the middle of the contact — the thesis' own model of a line contact: "a single
    # frictionless point contact at the midpoint of the contact segment" (ch. 5). The
    # length crown is small, so a cylinder across a link still touches where it lies
    # (within 6 % of its offset from the pad's centre).
    pad_crown_width_m: float = 1.0e-3
    pad_crown_length_m: float = 0.4e-3


def spherical_palm_angle_rad(palm: "PalmGeometry" = None) -> float:
    """ψ at which the three fingers' flexion planes meet at one point equidistant from the
    three knuckles (joint-1 axes), so that a sphere there is met by all three alike.

    The thesis' "roughly 120 degrees apart" (ch. 3) assumes knuckles around a circle; in
    this palm (thumb and lobes 8 cm apart along x) closing directions 120° apart (ψ = 60°)
    would meet 7 cm from the thumb's knuckle but 3 cm from the movable ones. A movable
    finger's plane holds its lobe (x_l, y_l) and its closing direction (−cos ψ, −sin ψ),
    so it crosses the thumb's plane y = 0 at x_p = x_l − y_l cot ψ; its knuckle is r behind
    the lobe. Solved by bisection for |x_p − x_thumb| = |knuckle − (x_p, 0)|.
    """
    import math

    palm = palm or PalmGeometry()
    xl, yl, r, xt = palm.movable_lobe_x_m, palm.movable_lobe_y_m, palm.movable_joint1_offset_m, palm.thumb_joint1_x_m

    def imbalance(psi):
        xp = xl - yl / math.tan(psi)
        return (xp - xt) - math.hypot(xl + r * math.cos(psi) - xp, yl + r * math.sin(psi))

    lo, hi = 5.0 * DEG, 85.0 * DEG
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if (imbalance(lo) > 0) == (imbalance(mid) > 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# Palm-DOF presets for the five grasp modes of Fig. 7 (ch. 3). ψ is the angle each
# movable finger has turned about its palm-normal lobe axis from the cylindrical pose,
# positive turning its closing direction towards the other movable finger.
GRASP_MODE_PALM_ANGLE_RAD = {
    # "two movable fingers brought together on the opposite side of the palm from the
    # thumb", rubber-lined faces against each other, like a split-hook prosthesis (Fig. 8):
    # the fingers are pre-curled and the palm DOF squeezes their side faces together.
    "pinch": 10.0 * DEG,
    # "the two fingers are opposite the thumb" (Fig. 9).
    "cylindrical": 0.0 * DEG,
    # "the three fingers roughly 120 degrees apart" (Fig. 10): in this palm, the angle at
    # which the three flexion planes meet equidistantly (28.1°, spherical_palm_angle_rad).
    "spherical": spherical_palm_angle_rad(),
    # "the two fingers are rotated until they are opposite each other".
    "tip": 90.0 * DEG,
    # "all three fingers located together on one side of the palm" (Fig. 11).
    "hook": 180.0 * DEG,
}

GRASP_MODES = tuple(GRASP_MODE_PALM_ANGLE_RAD)


@dataclass(frozen=True)
class UPennHandParams:
    gear_train: GearTrain = field(default_factory=GearTrain)
    motor: Motor = field(default_factory=Motor)
    breakaway: Breakaway = field(default_factory=Breakaway)
    finger: FingerGeometry = field(default_factory=FingerGeometry)
    palm: PalmGeometry = field(default_factory=PalmGeometry)
    mass: HandMass = field(default_factory=HandMass)
    palm_drive: PalmDrive = field(default_factory=PalmDrive)
    lock: JointLock = field(default_factory=JointLock)
    contact: HandContact = field(default_factory=HandContact)
    # App. A: "Maximum Fingertip Force: 50 N dynamically, 225 N statically".
    fingertip_force_dynamic_N: float = 50.0
    fingertip_force_static_N: float = 225.0
    # App. A: "Fully Open to Fully Closed, Minimum Time: 0.20 seconds".
    open_to_closed_min_time_s: float = 0.20

    @property
    def joint1_static_limit_Nm(self) -> float:
        """Joint-1 torque the non-backdrivable worm holds: 225 N at the fingertip of a
        straight finger (lever 11.5 cm)."""
        f = self.finger
        return self.fingertip_force_static_N * (f.link1_length_m + f.link2_length_m)

    @property
    def joint2_static_limit_Nm(self) -> float:
        """Joint-2 torque the non-backdrivable worm holds: 225 N on the link-2 lever."""
        return self.fingertip_force_static_N * self.finger.link2_length_m

    def squeeze_joint2_torque_Nm(self, break_torque_Nm: float, motor_torque_Nm: float | None = None) -> float:
        """Joint-2 torque (N·m) a squeeze gives after breakaway: Eq. 1 (ch. 4) with the
        worms' efficiency η, τ2 = G2 (η τ_motor − τ_break / G1); ``motor_torque_Nm``
        defaults to the motor's peak (0.044 N·m: 2.7456 − 1.5 τ_break)."""
        g = self.gear_train
        tau_m = self.motor.peak_torque_Nm if motor_torque_Nm is None else motor_torque_Nm
        return g.joint2_ratio * (g.worm_efficiency * tau_m - break_torque_Nm / g.joint1_ratio)

    def squeeze_fingertip_force_N(self, break_torque_Nm: float, lever_m: float,
                                  motor_torque_Nm: float | None = None) -> float:
        """Fingertip force (N) of that squeeze on a contact ``lever_m`` (m) out along link 2
        from joint 2, pressing normal to the pad: τ2 / lever (link 2's statics, its weight
        aside)."""
        return self.squeeze_joint2_torque_Nm(break_torque_Nm, motor_torque_Nm) / lever_m


def grasp_mode_palm_angle(mode: str) -> float:
    """ψ (rad) for a grasp mode name; raises InputError naming the allowed modes."""
    try:
        return GRASP_MODE_PALM_ANGLE_RAD[mode]
    except KeyError:
        raise InputError(f"mode must be one of {', '.join(GRASP_MODES)}; got {mode!r}") from None
