"""What the supervisor senses each 28 ms tick (what it commands the hand to do is
:mod:`hand_drake.control.hand_commands`).

The supervisor reads the primary sensors through the hand servo's outputs and the
secondary sensors (tactile arrays, fingertip force/moment) directly (App. C, Fig. 27);
it never reads the simulator's ground truth.

Finger and motor order everywhere: :data:`hand_drake.params.upenn_hand.FINGERS` and
:data:`~hand_drake.params.upenn_hand.MOTORS`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Observation:
    """One tick of sensing. Angles rad, torques N·m, forces N, positions m.

    Arm: ``arm_q`` / ``arm_v`` (6, measured), ``X_AH`` the palm pose in ``puma_base``
    from the measured joint angles (forward kinematics), ``arm_done`` whether the arm's
    current motion has finished, ``line_progress_m`` its arc length along a line motion,
    ``line_unreachable`` whether that line cannot be followed to its distance (the PUMA
    controller stopped it at its last followable point, or at its start).
    Hand (primary): ``finger_q1``/``finger_q2`` (3, potentiometers), ``palm_angle``,
    ``motor_angle``/``motor_speed`` (4, encoders), ``tendon_torque`` (3, about joint 2),
    ``clutch_slipping`` (3, the servo's inference from encoder and joint-1 potentiometer,
    :mod:`hand_drake.control.slip_inference`), ``break_torque`` (3, joint-1 N·m: τ_break as
    predicted at the last reset, k · the reset's motor torque; the clutch's own differs by
    the reset's calibration error, App. B).
    Tactile (secondary): per array ``*_contact`` (bool), ``*_force`` (N) and ``*_cop``
    (centre of pressure, m, in the array frame K); link 2's reading is the fingertip's
    flat and curved arrays together. ``fingertip_force_S`` (3×3, N, in each S).
    ``panic``: the panic line's cause code (0 = none).
    ``operator_request``: the bench operator's last request (None in a program run).
    """

    time_s: float = 0.0
    arm_q: np.ndarray = field(default_factory=lambda: np.zeros(6))
    arm_v: np.ndarray = field(default_factory=lambda: np.zeros(6))
    X_AH: np.ndarray = field(default_factory=lambda: np.eye(4))
    arm_done: bool = False
    line_progress_m: float = 0.0
    line_unreachable: bool = False
    finger_q1: np.ndarray = field(default_factory=lambda: np.zeros(3))
    finger_q2: np.ndarray = field(default_factory=lambda: np.zeros(3))
    palm_angle: float = 0.0
    motor_angle: np.ndarray = field(default_factory=lambda: np.zeros(4))
    motor_speed: np.ndarray = field(default_factory=lambda: np.zeros(4))
    tendon_torque: np.ndarray = field(default_factory=lambda: np.zeros(3))
    clutch_slipping: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=bool))
    break_torque: np.ndarray = field(default_factory=lambda: np.zeros(3))
    palm_contact: bool = False
    palm_force: float = 0.0
    palm_cop: np.ndarray = field(default_factory=lambda: np.zeros(3))
    link1_contact: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=bool))
    link1_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    link1_cop: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    link2_contact: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=bool))
    link2_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    link2_cop: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    fingertip_force_S: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    # Derived from the arrays' centres of pressure and the hand's kinematics (measured
    # joint angles): where each link senses contact, along the link from its own joint
    # (m), the palm's centre of pressure in H, and every sensed contact as (p_H, n_H):
    # the point and the unit normal of the force on the object, in H; the links' ones also
    # by finger and link (``link_contacts_H[finger][0 or 1]``, one per touching array).
    link1_distance: np.ndarray = field(default_factory=lambda: np.zeros(3))
    link2_distance: np.ndarray = field(default_factory=lambda: np.zeros(3))
    palm_cop_H: np.ndarray = field(default_factory=lambda: np.zeros(3))
    contacts_H: list = field(default_factory=list)
    link_contacts_H: list = field(default_factory=lambda: [[[], []] for _ in range(3)])
    # Per finger, where a contact its arrays cannot sense may lie (the middle of each
    # unsensed stretch of its palmar surfaces, :mod:`hand_drake.grasp.unsensed_contact`),
    # as (p_H, n_H) like ``contacts_H``.
    unsensed_contacts_H: list = field(default_factory=lambda: [[] for _ in range(3)])
    panic: int = 0
    # The operator's last request (primitives/await_operator.OperatorRequest) on the bench;
    # None in a program run.
    operator_request: object = None

    @property
    def finger_contacts(self) -> np.ndarray:
        """(3, 2) bool: link 1 and link 2 of each finger sense contact."""
        return np.stack([self.link1_contact, self.link2_contact], axis=1)

    def fingertip_contact_H(self, finger: int):
        """Finger ``finger``'s sensed fingertip contact (p_H m, unit n_H), averaged over its
        link-2 arrays that touch, or None."""
        readings = self.link_contacts_H[finger][1]
        if not readings:
            return None
        p = np.mean([r[0] for r in readings], axis=0)
        n = np.sum([r[1] for r in readings], axis=0)
        return p, n / np.linalg.norm(n)
