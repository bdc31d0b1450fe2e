"""How ``flex`` closes the hand in each grip (:attr:`~hand_drake.grasp.setup.ModeBehaviour.grip`),
one strategy object per grip in :data:`FLEX_BY_GRIP`, and co-control (:func:`centre`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from hand_drake.control.arm_command import ArmCommand
from hand_drake.grasp.approach import flange_target
from hand_drake.control.hand_commands import MotorCommand
from hand_drake.params.upenn_hand import FINGERS
from hand_drake.grasp.primitives.base import Outcome, elapsed
from hand_drake.grasp.primitives.flex_state import FingerPhase, FlexMemory, FlexSettings, PalmPhase, PalmState
from hand_drake.grasp.primitives.reach import REACH_STYLES
from hand_drake.grasp.unsensed_contact import stopped_without_sensing
from hand_drake.puma.kinematics import UnreachablePoseError, solve_nearest


@dataclass(frozen=True)
class ContactRequirement:
    """What each stalled flexing finger must sense for the grip to hold."""

    any_link: bool  # the finger senses contact somewhere, or "stalled without sensing contact"
    link: int  # and on this link (0: link 1, 1: link 2's fingertip arrays) ...
    missing: str  # ... or this is why not ("{finger}" is filled in)
    # ... unless the closure test is to judge a finger without it (then ``missing`` is only
    # told in the flex's outcome).
    closure_judges_missing: bool = False

    def failure(self, setup, obs) -> str:
        """Why the stalled fingers do not hold the grip ("" if they do). A finger whose
        clutch broke away short of its stop while its arrays sense nothing has met the
        object where they do not reach: the closure test judges it, if it judges missing
        links."""
        contacts = obs.finger_contacts
        unsensed = stopped_without_sensing(setup, obs)
        for i, use in enumerate(setup.behaviour.flex_fingers):
            if not use:
                continue
            if self.any_link and not contacts[i].any() and not (unsensed[i] and self.closure_judges_missing):
                return f"{FINGERS[i]} stalled without sensing contact"
            if not contacts[i, self.link] and not self.closure_judges_missing:
                return self.missing.format(finger=FINGERS[i])
        return ""

    def notes(self, setup, obs) -> list:
        """The fingers missing the link, where the closure test is left to judge them."""
        contacts = obs.finger_contacts
        unsensed = stopped_without_sensing(setup, obs)
        return [(f"{FINGERS[i]} broke away on the object where its arrays sense nothing" if unsensed[i]
                 else self.missing.format(finger=FINGERS[i]))
                for i, use in enumerate(setup.behaviour.flex_fingers)
                if use and self.closure_judges_missing and not contacts[i, self.link]]


def _stall_count(ticks: int, speed: float, setup) -> int:
    return ticks + 1 if speed < setup.settings.stall_speed_rad_per_s else 0


class FingersFlex:
    """The flexing fingers close until each has stalled on the object, while the arm
    co-controls; then the grip's contact requirement is checked."""

    contact: ContactRequirement

    def closing_command(self, setup) -> MotorCommand:
        raise NotImplementedError

    def close(self, i, finger, speed, seq, setup, obs, s: FlexSettings) -> None:
        """One tick of finger ``i`` in its closing phase."""
        raise NotImplementedError

    def start(self, seq, setup, obs, memory: FlexMemory) -> None:
        closing = self.closing_command(setup)
        seq.hand_command = seq.hand_command.with_fingers(
            [closing if use else seq.hand_command.motors[i] for i, use in enumerate(setup.behaviour.flex_fingers)])

    def step(self, seq, setup, memory: FlexMemory, obs, s: FlexSettings):
        st = setup.settings
        for i, finger in enumerate(memory.fingers):
            speed = abs(obs.motor_speed[i])
            if finger.phase is FingerPhase.CLOSING:
                self.close(i, finger, speed, seq, setup, obs, s)
            elif finger.phase is FingerPhase.PRESSING:
                finger.stalled_ticks = _stall_count(finger.stalled_ticks, speed, setup)
        centre(seq, setup, memory, obs, s)
        fingers = setup.behaviour.flex_fingers
        done = [memory.fingers[i].stalled_ticks >= st.stall_ticks or not use for i, use in enumerate(fingers)]
        closed = setup.hand.finger.joint1_closed_rad - s.closed_margin_rad
        if all(done):
            failure = self.contact.failure(setup, obs)
            if failure:
                return Outcome(False, failure)
            _record_contacts(seq, obs)
            contacts = obs.finger_contacts
            notes = self.contact.notes(setup, obs)
            if notes:
                return Outcome(True, f"{notes[0]}; the closure test judges the grasp")
            return Outcome(True, "every flexing finger touches with both links" if all(
                contacts[i].all() for i, use in enumerate(fingers) if use) else "fingers stalled on the object")
        for i, use in enumerate(fingers):
            if use and obs.finger_q1[i] >= closed and not obs.finger_contacts[i].any():
                if not seq.palm_met_object and not obs.finger_contacts.any():
                    # The reach went past where the object must be without touching it, and
                    # the fingers close on nothing: there is nothing to grope for.
                    return Outcome(False, f"{FINGERS[i]} closed fully without touching anything, and the reach "
                                          "met nothing: there is no object where the estimate puts it",
                                   ends_program=True)
                return Outcome(False, f"{FINGERS[i]} closed fully without touching anything")
        if elapsed(seq, obs) > st.flex_timeout_s:
            return Outcome(False, f"fingers still moving after {st.flex_timeout_s:g} s")
        return None


class EnvelopFlex(FingersFlex):
    """Each finger closes at the flex speed (velocity servo); once it slows on contact it
    presses with the flex motor torque (torque servo), which breaks joint 1 away and
    wraps link 2 on (Eq. 1), until it stalls. Each finger must sense the object; one
    whose link 1 does not (ch. 5: "the object is too far away or the object is too small
    for an enveloping grasp") holds it by link 2 alone, which Eq. 6 rejects but friction
    may hold (ch. 5's footnote: fingertip contacts "in practice ... are viable
    configurations"), so the closure test judges it with friction."""

    contact = ContactRequirement(True, 0, "only link 2 of {finger} touched: the object is too far or too small "
                                          "for an enveloping grasp", closure_judges_missing=True)

    def closing_command(self, setup):
        return MotorCommand("velocity", setup.settings.flex_speed_rad_per_s)

    def close(self, i, finger, speed, seq, setup, obs, s):
        flex_speed = setup.settings.flex_speed_rad_per_s
        if speed > s.moving_speed_fraction * flex_speed:
            finger.moved = True
        elif finger.moved and speed < s.slowed_speed_fraction * flex_speed:
            finger.phase = FingerPhase.PRESSING
            seq.hand_command = seq.hand_command.with_motor(i, MotorCommand("torque", setup.flex_motor_torque_Nm))


class FingertipFlex(FingersFlex):
    """Each finger closes in the force servo with the flex tendon torque: governed to its
    speed limit and fed the motor torque that breaks joint 1 away and then holds that
    tendon torque, it never presses harder, where the velocity loop would push at up to
    peak torque between contact and the supervisor's next tick (a fingertip on an egg).
    The fingertip must touch."""

    contact = ContactRequirement(True, 1, "the fingertip of {finger} did not touch: the object is too big or "
                                          "too near the palm")

    def closing_command(self, setup):
        return MotorCommand("force", setup.flex_tendon_torque_Nm)

    def step(self, seq, setup, memory, obs, s):
        met = _fingertips_meeting(setup, obs)
        if met:
            # Another approach angle turns the hand about the same centre: nothing to grope for.
            names = " and ".join(FINGERS[i] for i in met)
            return Outcome(False, f"the fingertips of {names} met each other: there is no object where the "
                                  "estimate puts it", ends_program=True)
        return super().step(seq, setup, memory, obs, s)

    def close(self, i, finger, speed, seq, setup, obs, s):
        if obs.motor_angle[i] - finger.motor_start_rad > setup.settings.flex_moving_motor_rad:
            finger.moved = True
        if finger.moved:
            finger.stalled_ticks = _stall_count(finger.stalled_ticks, speed, setup)


# Choice: two fingertips whose sensed contacts are closer than this (m) touch each other:
# an object between them is at least as thick (the catalogue's smallest is 2 cm).
FINGERTIPS_MEET_M = 0.005


def _fingertips_meeting(setup, obs) -> tuple:
    """Two flexing fingers whose fingertip arrays sense contact at (nearly) one place, or ()."""
    tips = {i: contact[0] for i, use in enumerate(setup.behaviour.flex_fingers)
            if use and (contact := obs.fingertip_contact_H(i)) is not None}
    for i in tips:
        for j in tips:
            if i < j and np.linalg.norm(tips[i] - tips[j]) < FINGERTIPS_MEET_M:
                return i, j
    return ()


class HookFlex:
    """The hook is passive: its pre-curled fingers stay as they are, and flex checks that
    the handle rests on them."""

    contact = ContactRequirement(False, 1, "the handle does not rest on the hook of {finger}")

    def start(self, seq, setup, obs, memory):
        pass

    def step(self, seq, setup, memory, obs, s):
        failure = self.contact.failure(setup, obs)
        return Outcome(not failure, failure or "the handle rests on the pre-curled hooks")


class PinchFlex:
    """No finger flexes: the palm motor closes the pre-curled movable fingers on the object
    (speed, then torque) until the palm DOF stalls; the object is there if it stalls short
    of the angle where the fingers' side faces meet (the mode's preset ψ), which the palm
    potentiometer tells."""

    def start(self, seq, setup, obs, memory):
        seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("velocity", setup.settings.pinch_speed_rad_per_s))
        memory.palm = PalmState()

    def step(self, seq, setup, memory, obs, s):
        st, palm = setup.settings, memory.palm
        speed = abs(obs.motor_speed[3])
        if palm.phase is PalmPhase.CLOSING:
            if speed > s.moving_speed_fraction * st.pinch_speed_rad_per_s:
                palm.moved = True
            elif palm.moved and speed < s.slowed_speed_fraction * st.pinch_speed_rad_per_s:
                palm.phase = PalmPhase.PRESSING
                seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("torque", st.pinch_motor_torque_Nm))
        else:
            palm.stalled_ticks = _stall_count(palm.stalled_ticks, speed, setup)
        meet = setup.palm_angle_rad
        if palm.stalled_ticks >= st.stall_ticks:
            if obs.palm_angle >= meet - st.pinch_empty_margin_rad:
                return Outcome(False, f"the movable fingers closed to ψ = {math.degrees(obs.palm_angle):.1f}° "
                                      "without pinching anything")
            return Outcome(True, f"the movable fingers pinch the object at ψ = {math.degrees(obs.palm_angle):.1f}°")
        if elapsed(seq, obs) > st.flex_timeout_s:
            return Outcome(False, f"the palm DOF still moving after {st.flex_timeout_s:g} s")
        return None


FLEX_BY_GRIP = {"envelop": EnvelopFlex(), "fingertip": FingertipFlex(), "hook": HookFlex(),
                "lateral_pinch": PinchFlex()}


@dataclass(frozen=True)
class CentringAxis:
    column: int  # the palm axis, as a column of X_AH
    imbalance: Callable  # finger_q1 -> rad; positive: the object sits towards +axis


CENTRING_AXES = {
    # The thumb (−x side) closing further than the movable fingers means the object sits
    # towards +x: move the palm towards +x.
    "x": CentringAxis(0, lambda q1: q1[0] - 0.5 * (q1[1] + q1[2])),
    # finger_b (−y) closing further than finger_a: the object is towards +y.
    "y": CentringAxis(1, lambda q1: q1[2] - q1[1]),
}


def centre(seq, setup, memory: FlexMemory, obs, s: FlexSettings) -> None:
    """Co-control (ch. 5): shifts the palm along the centring axis in proportion to the
    opposing fingers' joint-1 imbalance, and (grips that reach to palm contact) along
    its normal towards the object while the palm has lost touch (the links can push
    the object off the palm as they wrap). Small moves, so a joint-space move to the
    shifted palm pose's IK is straight enough."""
    c = memory.centring
    if c is None:
        return
    st = setup.settings
    imbalance = CENTRING_AXES[setup.behaviour.centering_axis].imbalance(obs.finger_q1)
    offset = float(np.clip(st.centering_gain_m_per_rad * imbalance, -st.centering_limit_m, st.centering_limit_m))
    follow = c.follow_m
    if REACH_STYLES[setup.behaviour.reach_until].stops_on_palm_contact and not obs.palm_contact:
        follow = min(follow + st.palm_follow_step_m, st.palm_follow_limit_m)
    if abs(offset - c.offset_m) < s.centring_deadband_m and follow == c.follow_m:
        return
    c.offset_m, c.follow_m = offset, follow
    X_AH = c.X_AH0.copy()
    X_AH[:3, 3] += offset * c.axis_A + follow * c.X_AH0[:3, 2]
    X_WA = np.asarray(setup.X_WA)
    try:
        q = solve_nearest(flange_target(X_WA @ X_AH, X_WA, setup.hand), obs.arm_q).q
    except UnreachablePoseError:
        return
    seq.set_arm(ArmCommand.joint(q))


def _record_contacts(seq, obs) -> None:
    seq.contact_points_H.append({
        "attempt": seq.attempt, "approach_angle_deg": seq.approach_angle_deg,
        "q1": obs.finger_q1.tolist(), "q2": obs.finger_q2.tolist(),
        "link1_cop": obs.link1_cop.tolist(), "link2_cop": obs.link2_cop.tolist(),
        "palm_cop": obs.palm_cop.tolist()})
