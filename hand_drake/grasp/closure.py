"""The ``closure`` primitive's decision from sensed data (ch. 5, Fig. 20).

* Cylindrical mode — the thesis' case: the flexion planes are parallel, so the grasp is
  the planar one of ch. 5. The thumb is finger 1, the movable fingers (their mean; they
  project onto one finger in the plane) finger 2. The sensed joint angles and contact
  distances (from the tactile arrays' centres of pressure) go to the re-derived Eq. 6
  (:func:`hand_drake.planar.analyze_sensed_grasp`): stable iff F0, F12, F22 > 0 with
  F11, F21 set by τ_break. Squeeze then drives each finger's tendon torque to the
  joint-2 torque that Eq. 6's solution needs, at least the default squeeze.
* Other modes — the thesis leaves them to future work ("five analyses, one for each
  grasping mode"). Our choices, by grip:

  - spherical (enveloping or three fingertips): the general 3-D test, force closure of
    the sensed contacts (tactile centres of pressure and surface normals, in the palm
    frame H) with Coulomb friction of a conservative assumed μ, by linear programming (the
    wrench cones' edges positively span R⁶);
  - tip (two opposed fingertips): two point contacts never span R⁶ (nothing resists a
    twist about the line between them), but the fingertips are soft elastomer pads, which
    do; two soft contacts are in force closure when the line between them lies inside
    both friction cones (Nguyen's antipodal condition);
  - hook: force closure only for loads that pull the handle into the hook (ch. 5: "a
    coat hanging on a hook is force closure"): it holds if the handle rests on link 2 of
    every hook, whose palmar face is within 45° of up (in W, from the arm's and the
    hand's kinematics);
  - lateral pinch: the side faces carry no arrays; the palm DOF stalled short of where the
    faces meet says the object is between them, and two faces squeezing it are antipodal
    while each is turned less than the friction angle from the squeeze direction.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from hand_drake.errors import InputError
from hand_drake.grasp.finger_sweep import knuckles_H
from hand_drake.grasp.unsensed_contact import stopped_without_sensing
from hand_drake.params.upenn_hand import FINGERS
from hand_drake.planar import analyze_sensed_grasp

# Conservative friction coefficient the supervisor assumes (it cannot sense μ).
ASSUMED_FRICTION = 0.3
FRICTION_CONE_EDGES = 6


def sensed_closure(setup, obs) -> dict:
    """``{"stable", "reason", "tendon_torque_Nm" (3 or None), "forces_N" (dict or None),
    "method"}`` for the observation at the end of flex."""
    grip = setup.behaviour.grip
    if grip == "lateral_pinch":
        return _pinch_closure(setup, obs)
    if grip == "hook":
        return _hook_closure(setup, obs)
    if setup.mode == "cylindrical":
        return _planar_then_frictional_closure(setup, obs)
    if grip == "fingertip" and sum(setup.behaviour.flex_fingers) == 2:
        return _antipodal_closure(setup, obs)
    return _frictional_closure(setup, obs)


def _planar_then_frictional_closure(setup, obs) -> dict:
    planar = _planar_closure(setup, obs)
    if planar["stable"]:
        return planar
    frictional = _frictional_closure(setup, obs)
    reason = f"Eq. 6: {planar['reason']}; with friction: {frictional['reason']}"
    if frictional["stable"]:
        return _verdict(True, reason, "eq6+lp", frictional["tendon_torque_Nm"], planar["forces_N"])
    return _verdict(False, reason, "eq6", None, planar["forces_N"])


def _planar_closure(setup, obs) -> dict:
    contacts = obs.finger_contacts
    if not contacts[0].all():
        return _verdict(False, "the thumb does not touch with both links", "eq6")
    movable = [i for i in (1, 2) if contacts[i].all()]
    if not movable:
        return _verdict(False, "no movable finger touches with both links", "eq6")
    if not obs.palm_contact:
        return _verdict(False, "the palm senses no contact", "eq6")
    q = (obs.finger_q1[0], obs.finger_q2[0], float(np.mean(obs.finger_q1[movable])),
         float(np.mean(obs.finger_q2[movable])))
    d = (obs.link1_distance[0], obs.link2_distance[0], float(np.mean(obs.link1_distance[movable])),
         float(np.mean(obs.link2_distance[movable])))
    tau = (float(obs.break_torque[0]), float(np.mean(obs.break_torque[movable])))
    try:
        result = analyze_sensed_grasp(q, d, float(obs.palm_cop_H[0]), tau, hand=setup.planar_hand)
    except InputError as e:
        return _verdict(False, f"sensed grasp outside the planar model: {e}", "eq6")
    forces = {k: (None if v is None else float(v)) for k, v in result.forces_N.items()}
    tendon = None
    if result.stable:
        _, tau_12, _, tau_22 = (float(t) for t in result.joint_torques_Nm)
        floor = setup.squeeze_tendon_torque_Nm
        tendon = [max(floor, tau_12), max(floor, tau_22), max(floor, tau_22)]
    return _verdict(bool(result.stable), result.reason, "eq6", tendon, forces)


def _frictional_closure(setup, obs) -> dict:
    fingers = setup.behaviour.flex_fingers
    unsensed = stopped_without_sensing(setup, obs)
    for i, use in enumerate(fingers):
        if use and not obs.finger_contacts[i].any() and not unsensed[i]:
            return _verdict(False, f"{FINGERS[i]} senses no contact", "lp")
    if len(obs.contacts_H) < 2:
        return _verdict(False, f"only {len(obs.contacts_H)} contact(s) sensed", "lp")
    contacts = f"{len(obs.contacts_H)} sensed contacts"
    # A finger stopped where nothing senses it touches at one of its unsensed places: the
    # grasp must close wherever that is (unsensed_contact).
    stopped = np.flatnonzero(unsensed)
    if stopped.size:
        contacts += f" and {', '.join(FINGERS[i] for i in stopped)} at each of its unsensed places"
    for inferred in itertools.product(*(obs.unsensed_contacts_H[i] for i in stopped)):
        closes = _force_closure(list(obs.contacts_H) + list(inferred))
        if closes is None:
            return _verdict(False, f"the {contacts} cannot resist every wrench (rank < 6)"
                            if stopped.size else "the sensed contacts cannot resist every wrench (rank < 6)", "lp")
        if not closes:
            break
    reason = (f"force closure of {contacts} with μ = {ASSUMED_FRICTION}" if closes
              else f"{contacts} are not in force closure with μ = {ASSUMED_FRICTION}")
    return _verdict(closes, reason, "lp", [setup.squeeze_tendon_torque_Nm] * 3 if closes else None)


def _force_closure(contacts: list):
    """Whether the contacts [(p_H, n_H)] are in force closure with friction
    ASSUMED_FRICTION; None when their wrench cones do not even span R⁶."""
    from scipy.optimize import linprog

    W = _wrench_cone_edges(np.array([p for p, _ in contacts]), np.array([n for _, n in contacts]), ASSUMED_FRICTION)
    if np.linalg.matrix_rank(W, tol=1e-9 * max(1.0, np.abs(W).max())) < 6:
        return None
    # Maximise t with W c = 0, c ≥ t, Σc = 1: t* > 0 iff the edges positively span R⁶.
    n = W.shape[1]
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    A_eq = np.vstack([np.hstack([W, np.zeros((6, 1))]), np.hstack([np.ones((1, n)), [[0.0]]])])
    b_eq = np.zeros(7)
    b_eq[-1] = 1.0
    A_ub = np.hstack([-np.eye(n), np.ones((n, 1))])
    res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(n), A_eq=A_eq, b_eq=b_eq,
                  bounds=[(0, None)] * n + [(None, None)], method="highs")
    return bool(res.status == 0 and -res.fun > 1e-9)


def _antipodal_closure(setup, obs) -> dict:
    fingers = [i for i, use in enumerate(setup.behaviour.flex_fingers) if use]
    contacts = []
    for i in fingers:
        c = obs.fingertip_contact_H(i)
        if c is None:
            return _verdict(False, f"the fingertip of {FINGERS[i]} senses no contact", "antipodal")
        contacts.append(c)
    (p1, n1), (p2, n2) = contacts
    line = p2 - p1
    if np.linalg.norm(line) < 1e-6:
        return _verdict(False, "the two fingertip contacts coincide", "antipodal")
    line = line / np.linalg.norm(line)
    cone = np.arctan(ASSUMED_FRICTION)
    off = max(np.arccos(np.clip(n1 @ line, -1, 1)), np.arccos(np.clip(-n2 @ line, -1, 1)))
    stable = bool(off <= cone)
    reason = (f"antipodal soft fingertips: the line between them is {np.degrees(off):.1f}° off the normals "
              f"({'within' if stable else 'outside'} the {np.degrees(cone):.1f}° friction cones of μ = {ASSUMED_FRICTION})")
    verdict = _verdict(stable, reason, "antipodal", [setup.squeeze_tendon_torque_Nm] * 3 if stable else None)
    if not stable:
        verdict["squaring_turn_sign"] = _squaring_turn_sign(setup, obs, n1 - n2, line)
    return verdict


# Choice: a line turned less than this (deg) about W's z from the fingertips' opposition
# says nothing of which way the faces are turned.
SQUARING_MIN_TURN_DEG = 1.0


def _squaring_turn_sign(setup, obs, opposition_H, line_H) -> int | None:
    """Which way (+1: about W's +z, i.e. a larger top-approach angle; −1 the other way) a
    turn of the palm would square two parallel faces with the fingertips; None if the
    contacts do not say.

    A fingertip's curved pad closing on a face turned by θ (about the palm normal) from the
    pad's axis first touches it with the end of the pad that trails the turn, and the
    opposite fingertip the opposite face with its other end: the line between the two
    contacts is turned from the fingertips' opposition (their sensed, radial normals) the
    other way, by about atan(pad width / object width) whatever θ ≠ 0 is. So the contacts
    tell the sign of θ, not its size, and turning the palm against the line's turn squares
    the faces (in the plant's contacts of a tip grasp of a cube turned +7°: finger a's
    contact 4.8 mm one way along the pad, finger b's 4.8 mm the other, the line 27° off)."""
    R_WH = (np.asarray(setup.X_WA) @ obs.X_AH)[:3, :3]
    a, line = (R_WH @ opposition_H)[:2], (R_WH @ line_H)[:2]
    line_turn = math.atan2(a[0] * line[1] - a[1] * line[0], a @ line)
    if abs(math.degrees(line_turn)) < SQUARING_MIN_TURN_DEG:
        return None
    return -1 if line_turn > 0 else 1


def _hook_closure(setup, obs) -> dict:
    R_WH = (np.asarray(setup.X_WA) @ obs.X_AH)[:3, :3]
    for i, use in enumerate(setup.behaviour.flex_fingers):
        if not use:
            continue
        if not obs.finger_contacts[i, 1]:
            return _verdict(False, f"the handle does not rest on link 2 of {FINGERS[i]}", "hook")
        up = (R_WH @ _palmar_normal_H(setup, obs, i, link=2))[2]
        if up < math.cos(math.radians(HOOK_MAX_TILT_DEG)):
            return _verdict(False, f"link 2 of {FINGERS[i]} faces {math.degrees(math.acos(np.clip(up, -1, 1))):.0f}° "
                                   "from up: it would not carry the handle", "hook")
    return _verdict(True, "every hook carries the handle on link 2, facing up under it", "hook")


# Choice: a hook's link 2 carries a load if its palmar face is within 45° of up.
HOOK_MAX_TILT_DEG = 45.0


def _palmar_normal_H(setup, obs, finger: int, link: int) -> np.ndarray:
    """Unit palmar normal (out of the pad) of ``link`` (1 or 2) in H, from the measured
    joint angles and the palm layout."""
    _, d = knuckles_H(obs.palm_angle, setup.hand)[finger]
    a = obs.finger_q1[finger] + (obs.finger_q2[finger] if link == 2 else 0.0)
    # In the flexion plane (u along d, v along the palm normal z_H), the palmar normal is
    # (cos a, −sin a).
    return np.array([np.cos(a) * d[0], np.cos(a) * d[1], -np.sin(a)])


def _pinch_closure(setup, obs) -> dict:
    meet = setup.palm_angle_rad
    if obs.palm_angle >= meet - setup.settings.pinch_empty_margin_rad:
        return _verdict(False, f"the pinch closed to ψ = {math.degrees(obs.palm_angle):.1f}° on nothing", "pinch")
    cone = np.arctan(ASSUMED_FRICTION)
    stable = bool(obs.palm_angle <= cone)
    reason = (f"lateral pinch at ψ = {math.degrees(obs.palm_angle):.1f}°: the side faces are "
              f"{'within' if stable else 'outside'} the {math.degrees(cone):.1f}° friction angle of μ = {ASSUMED_FRICTION}")
    return _verdict(stable, reason, "pinch")


def _wrench_cone_edges(points: np.ndarray, normals: np.ndarray, mu: float) -> np.ndarray:
    """6 × (n·k) edge wrenches [f; (p − c) × f / L] of the linearised friction cones, about
    the contacts' centroid c, moments scaled by the contacts' radius L."""
    c = points.mean(axis=0)
    scale = max(1e-3, float(np.max(np.linalg.norm(points - c, axis=1))))
    columns = []
    for p, n in zip(points, normals):
        n = n / np.linalg.norm(n)
        t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        for k in range(FRICTION_CONE_EDGES):
            a = 2 * np.pi * k / FRICTION_CONE_EDGES
            f = n + mu * (np.cos(a) * t1 + np.sin(a) * t2)
            columns.append(np.concatenate([f, np.cross(p - c, f) / scale]))
    return np.array(columns).T


def _verdict(stable, reason, method, tendon=None, forces=None) -> dict:
    return {"stable": bool(stable), "reason": reason, "method": method, "tendon_torque_Nm": tendon,
            "forces_N": forces}
