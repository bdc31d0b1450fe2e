"""The fixed facts of one grasp episode that every primitive needs (the :class:`GraspSetup`).

The supervisor is told the grasp mode, the breakaway setting, the object's approximate
location and size, and where the arm's base is; it knows the hand's parameters. Mode by
mode (ch. 3, Fig. 7), the setup says which fingers flex, how the reach ends and along which
palm axis the arm co-controls the flex (ch. 5: "keep the joint angles as close as possible
to each other, which will center the object in the grasp").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hand_drake.control.hand_commands import HandCommand, MotorCommand
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.observation import Observation
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle
from hand_drake.planar import PlanarHand
from hand_drake.units import CM, DEG

GRIPS = ("envelop", "fingertip", "hook", "lateral_pinch")
REACHES = ("palm_contact", "depth", "hook_seat")


@dataclass(frozen=True)
class ModeBehaviour:
    """How a grasp mode uses the hand.

    ``flex_fingers``: which of (thumb, finger_a, finger_b) close in flex.
    ``grip``: what flex must achieve, and closure judges —

    * ``"envelop"``: link 1 of every flexing finger touches, breakaway wraps link 2 on
      (ch. 4–5; "only link 2 touched" is the thesis' "object too far or too small");
    * ``"fingertip"``: the fingertip (link 2's arrays) of every flexing finger touches; a
      precision grip (ch. 3: tip mode, the spherical "three-sided fingertip grasp ...
      similar to the chuck on a drill");
    * ``"hook"``: the pre-curled fingers are slid under the handle and carry it on link 2
      (ch. 3, Fig. 11: "a passive grip on a handle where the fingers act as a hook");
    * ``"lateral_pinch"``: the palm DOF closes the pre-curled movable fingers' side faces
      on the object (ch. 3, Fig. 8, the split-hook prosthesis); the fingers do not flex.

    ``reach_until``: ``"palm_contact"`` (the thesis' reach), ``"depth"`` (the palm
    stops where the grip needs the object, from the supervisor's estimate of it; the palm
    need not touch) or ``"hook_seat"`` (the hooks slide under the handle along +x_H, then
    rise until their fingertip arrays carry it). ``centering_axis``: palm axis (``"x"``,
    ``"y"`` or ``None``) along which the arm moves during flex to equalise the opposing
    fingers' joint-1 angles.
    ``preshape_q1_rad``: per finger, the joint-1 angle it closes to (free closing, so
    joint 2 follows at 1/1.5 of joint 1's travel) before the approach; ``None`` leaves
    the fingers open. ``approach_palm_rad``: the palm DOF during the approach (``None``:
    the mode's preset).
    """

    flex_fingers: tuple
    grip: str
    reach_until: str
    centering_axis: str | None
    preshape_q1_rad: tuple | None = None
    approach_palm_rad: float | None = None

    def __post_init__(self):
        if self.grip not in GRIPS or self.reach_until not in REACHES:
            raise ValueError(f"grip must be one of {GRIPS} and reach_until one of {REACHES}")


# Choice: the lateral pinch pre-curls the movable fingers to q1 = 45° (q2 = 60°), so that
# each forms a hook whose side faces stand over the palm's thumb half (Fig. 8), and opens
# the palm DOF to ψ = 0 (the fingers' side faces 2.75 cm apart) before the squeeze.
PINCH_PRESHAPE_Q1_RAD = 45.0 * DEG
# Choice: the hook pre-curls the movable fingers to q1 = 39° (q2 = 56°): link 2 then rises
# 5° towards the fingertip, a shallow cup that a handle resting on it cannot roll out of.
HOOK_PRESHAPE_Q1_RAD = 39.0 * DEG

MODE_BEHAVIOUR = {
    "cylindrical": ModeBehaviour((True, True, True), "envelop", "palm_contact", "x"),
    "spherical": ModeBehaviour((True, True, True), "envelop", "palm_contact", "x"),
    "hook": ModeBehaviour((False, True, True), "hook", "hook_seat", None,
                          preshape_q1_rad=(None, HOOK_PRESHAPE_Q1_RAD, HOOK_PRESHAPE_Q1_RAD)),
    "tip": ModeBehaviour((False, True, True), "fingertip", "depth", "y"),
    "pinch": ModeBehaviour((False, False, False), "lateral_pinch", "depth", None,
                           preshape_q1_rad=(None, PINCH_PRESHAPE_Q1_RAD, PINCH_PRESHAPE_Q1_RAD),
                           approach_palm_rad=0.0),
}
# The spherical mode's precision grip (ch. 3, Fig. 10: "the three fingertips form a
# three-sided fingertip grasp"), for objects too small to envelop.
SPHERICAL_PRECISION = ModeBehaviour((True, True, True), "fingertip", "depth", None)
# Choice: below this bounding radius an object is too small for the spherical power
# grasp (link 1 would meet it only near the knuckle and the fingertips would meet each
# other under it), so the spherical mode takes its fingertip variant.
SPHERICAL_ENVELOP_MIN_RADIUS_M = 4.0 * CM


@dataclass(frozen=True)
class PrimitiveSettings:
    """Tunable numbers of the primitives (choices; units in the names)."""

    # Flex closes each finger at this motor speed (joint 1 at 2.3 rad/s, open → closed in
    # about 1 s: slow enough to meet the object gently and to co-control), then presses
    # with the motor torque that breaks joint 1 away and then holds a tendon torque of
    # this fraction of τ_break (Eq. 1 with the worms' losses): τ_m = (τ_break/G1 +
    # f·τ_break/G2)/η, 0.030 N·m at τ_break = 0.8 N·m; at most the motor's peak. Scaling
    # with τ_break keeps a gentle setting gentle (the egg) and lets a firm one break away
    # (the hammer).
    flex_speed_rad_per_s: float = 150.0
    flex_tendon_fraction: float = 0.8
    # A finger closing in the force servo (governed to 100 rad/s) whose motor has turned
    # this far has left its start; from then on it stalls like a pressing one.
    flex_moving_motor_rad: float = 5.0
    # The pinch's palm motor closes the movable fingers at this speed and then presses
    # with this motor torque (1.25 N·m about the lobes through the 64:1 palm worm).
    pinch_speed_rad_per_s: float = 40.0
    pinch_motor_torque_Nm: float = 0.030
    # A pinch whose palm DOF stalls within this of the preset (where the fingers' side
    # faces meet) has closed on nothing.
    pinch_empty_margin_rad: float = 1.0 * DEG
    # A motor slower than this for `stall_ticks` supervisor ticks has stalled on contact.
    stall_speed_rad_per_s: float = 8.0
    stall_ticks: int = 3
    flex_timeout_s: float = 3.0
    # Co-control: palm shift per rad of joint-1 imbalance, and its bound.
    centering_gain_m_per_rad: float = 0.02
    centering_limit_m: float = 0.03
    # While flexing without palm contact the palm advances this much per tick, up to the
    # limit, to keep the object against it.
    palm_follow_step_m: float = 0.001
    palm_follow_limit_m: float = 0.015
    # Slow enough that the 28 ms tactile sampling + 28 ms supervisor stop the palm within
    # a few millimetres of first contact.
    reach_speed_m_per_s: float = 0.04
    # The hook rises onto its handle this slowly, so that the arrays sense it within a
    # millimetre or so.
    hook_seat_speed_m_per_s: float = 0.01
    # ... and, once they touch it, rises this much more to take its weight.
    hook_seat_load_m: float = 0.003
    # The pre-grasp pose is this far from the object (outside its radius, or above its top).
    approach_clearance_m: float = 0.04
    retract_speed_m_per_s: float = 0.08
    # The approach climbs and descends through free space at this speed.
    approach_speed_m_per_s: float = 0.15
    approach_timeout_s: float = 15.0
    # The pre-grasp pose is reached from this far above it, straight down.
    approach_safe_height_m: float = 0.12
    reset_timeout_s: float = 2.5
    # Squeeze: the tendon torque closure asks for at least, as a fraction of τ_break
    # (1.2 N·m at τ_break = 0.8 N·m), and how long to settle.
    squeeze_tendon_fraction: float = 1.5
    squeeze_settle_s: float = 0.3
    unflex_timeout_s: float = 2.0
    # Lift/hold: a finger that had contact and lost it, for this many ticks running (a
    # contact may flicker off an array's edge for a tick as the load comes on), means the
    # object slipped.
    slip_contacts_lost: int = 1
    slip_ticks: int = 3
    # ... or, in the lateral pinch, the palm DOF closing this much further.
    slip_palm_closing_rad: float = 1.0 * DEG


@dataclass(frozen=True)
class GraspSetup:
    mode: str
    estimate: ObjectEstimate
    break_torque_Nm: float
    approach_angle_deg: float = 0.0
    approach_angle_step_deg: float = 5.0
    max_attempts: int = 8
    X_WA: np.ndarray = field(default_factory=lambda: np.eye(4))
    q_arm_reference: np.ndarray = field(default_factory=lambda: np.zeros(6))
    palm_motor_per_joint: float = 64.0  # palm motor rad per palm-DOF rad
    hand: UPennHandParams = field(default_factory=UPennHandParams)
    settings: PrimitiveSettings = field(default_factory=PrimitiveSettings)

    @property
    def behaviour(self) -> ModeBehaviour:
        """The mode's behaviour; the spherical mode grips a small object by the fingertips."""
        if self.mode == "spherical" and self.estimate.radius_m < SPHERICAL_ENVELOP_MIN_RADIUS_M:
            return SPHERICAL_PRECISION
        return MODE_BEHAVIOUR[self.mode]

    @property
    def squeeze_tendon_torque_Nm(self) -> float:
        """The least tendon torque squeeze holds (N·m). Past what the motor can hold after
        breakaway (G2 (η τ_peak − τ_break/G1): 0.5 N·m at τ_break = 1.5 N·m) the force
        servo saturates at peak torque and the finger simply stalls there (aiming just
        under that limit instead, its easing hunts at high τ_break)."""
        return self.settings.squeeze_tendon_fraction * self.break_torque_Nm

    @property
    def flex_tendon_torque_Nm(self) -> float:
        """The tendon torque flex closes with (N·m; like squeeze, saturating the motor
        where it asks for more than the motor can give)."""
        return self.settings.flex_tendon_fraction * self.break_torque_Nm

    @property
    def flex_motor_torque_Nm(self) -> float:
        """The motor torque an enveloping flex presses with (N·m): breaks joint 1 away at
        τ_break, then holds the flex tendon torque about joint 2 (Eq. 1 with losses)."""
        g, eta = self.hand.gear_train, self.hand.gear_train.worm_efficiency
        torque = (self.break_torque_Nm / g.joint1_ratio + self.flex_tendon_torque_Nm / g.joint2_ratio) / eta
        return min(torque, self.hand.motor.peak_torque_Nm)

    @property
    def approach_palm_angle_rad(self) -> float:
        """The palm DOF while the hand approaches (rad)."""
        b = self.behaviour
        return self.palm_angle_rad if b.approach_palm_rad is None else b.approach_palm_rad

    def preshape_motor_angles(self) -> tuple:
        """Per finger motor angle (rad) of the mode's pre-shape; open (0) where none."""
        shape = self.behaviour.preshape_q1_rad or (None, None, None)
        f, g1 = self.hand.finger, self.hand.gear_train.joint1_ratio
        return tuple(0.0 if q1 is None else g1 * (q1 - f.joint1_open_rad) for q1 in shape)

    @property
    def planar_hand(self):
        """The ch. 5 planar hand matching this hand's cylindrical-mode geometry."""
        palm = self.hand.palm
        return PlanarHand(finger1_joint_x_m=palm.thumb_joint1_x_m,
                          finger2_joint_x_m=palm.movable_lobe_x_m + palm.movable_joint1_offset_m)

    @property
    def palm_angle_rad(self) -> float:
        return grasp_mode_palm_angle(self.mode)

    @property
    def reset_torque_Nm(self) -> float:
        """The motor torque that, held against the open stops, sets τ_break (App. B)."""
        return self.break_torque_Nm / self.hand.breakaway.calibration_k

    def palm_motor_angle(self, palm_angle_rad: float) -> float:
        return palm_angle_rad * self.palm_motor_per_joint

    def initial_hand_command(self) -> HandCommand:
        """Fingers held open, palm where the mode approaches."""
        return HandCommand((MotorCommand("position", 0.0),) * 3
                           + (MotorCommand("position", self.palm_motor_angle(self.approach_palm_angle_rad)),))

    def hold_hand_command(self, obs: Observation) -> HandCommand:
        """Every motor held where its encoder reads now."""
        return HandCommand(tuple(MotorCommand("position", float(a)) for a in obs.motor_angle))
