"""The grasp primitives of ch. 5 ("A Simple Grasp Planning Algorithm") as supervisor-level
operations with explicit outcomes, plus the bookkeeping steps that make Fig. 20's loop.

    reach    the arm moves along the palm normal until the palm's tactile array senses
             contact (the arm is then stopped); a reach that meets nothing within its
             range fails. Grips that do not rest the object on the palm reach instead
             to where they want it (fingertip grips, the pinch), or slide the hooks
             under a handle and rise onto it (the hook)
    retract  the arm moves the palm along a direction (``up`` = lift, ``back`` = away
             from the object along the palm normal) by a distance
    flex     the fingers close until they stall on the object (breakaway does the
             wrapping) while the arm moves to equalise opposing fingers' joint-1
             angles; the pinch closes the palm DOF instead, the hook stays as it is
    unflex   the fingers open
    squeeze  the motor torques are raised: force control of the tendon torques τ2
    closure  from the sensed contacts and joint angles, is a stable grasp possible, and
             with which torques (ch. 5, Eq. 6; :mod:`hand_drake.planar`;
             :mod:`hand_drake.grasp.closure` for the other modes)

and ``reset`` (open fully against the stops with τ_reset: sets τ_break = k·τ_reset,
App. B), ``preshape`` (the mode's pre-grasp finger shape), ``approach`` (joint move to the
pre-grasp pose of the current approach angle), ``hold`` (keep the grasp for a while,
watching for slip), ``next_approach`` (approach angle += step, Figs. 21–22), ``move_arm``
(an RCCL-level joint move to a named pose or joint vector), ``goto`` and ``finish``.

A primitive is a stateless object: ``start`` returns its memory (plain data), ``step``
reads the observation, sets the commands in the SequencerState and returns an
:class:`~hand_drake.grasp.sequencer.Outcome` when it is done.
"""

from __future__ import annotations

import math

import numpy as np

from hand_drake.control.hand_commands import MotorCommand
from hand_drake.errors import InputError
from hand_drake.grasp.sequencer import Outcome
from hand_drake.params.upenn_hand import FINGERS


class Primitive:
    name = ""
    instant = False  # completes in the tick it starts
    # Allowed params: name -> (low, high) for numbers or a tuple of allowed strings.
    PARAMS: dict = {}

    @classmethod
    def validate(cls, params: dict, *, where: str) -> None:
        if not isinstance(params, dict):
            raise InputError(f"{where} must be a mapping, got {params!r}")
        for key, value in params.items():
            if key not in cls.PARAMS:
                allowed = ", ".join(sorted(cls.PARAMS)) or "none"
                raise InputError(f"{where}.{key} is not a parameter of {cls.name}; allowed: {allowed}")
            spec = cls.PARAMS[key]
            if isinstance(spec[0], str):
                if value not in spec:
                    raise InputError(f"{where}.{key} must be one of {', '.join(spec)}; got {value!r}")
            else:
                from hand_drake.errors import require_finite_in_range

                require_finite_in_range(f"{where}.{key}", value, spec[0], spec[1])

    def start(self, seq, setup, params, obs) -> dict:
        return {}

    def step(self, seq, setup, params, memory, obs):
        raise NotImplementedError


def _elapsed(seq, obs) -> float:
    return obs.time_s - seq.t_start


def _R_AW(setup) -> np.ndarray:
    return np.asarray(setup.X_WA)[:3, :3].T


def _line_done(obs, distance_m: float) -> bool:
    """A line motion has ended: the controller says so, or its reference has arrived
    and the arm is at rest (with a payload the controller's model lacks, the joints may
    sit a few mrad off their reference for good)."""
    at_rest = bool(np.all(np.abs(obs.arm_v) < 0.01))
    return obs.arm_done or (obs.line_progress_m >= distance_m - 1e-4 and at_rest)


def _joint_done(obs, q_target) -> bool:
    """A joint move has ended: the controller says so, or the arm is at rest within 10 mrad
    of the target (a payload the controller's model lacks, such as pre-curled fingers,
    leaves the joints a few mrad off their reference)."""
    at_rest = bool(np.all(np.abs(obs.arm_v) < 0.01))
    return obs.arm_done or (at_rest and bool(np.all(np.abs(obs.arm_q - np.asarray(q_target)) < 0.01)))


def _line(obs, direction_A, distance_m, speed_m_per_s):
    from hand_drake.control.arm_command import ArmCommand

    return ArmCommand.line(obs.X_AH, tuple(float(x) for x in direction_A), float(distance_m),
                           max_speed_m_per_s=speed_m_per_s)


class Reset(Primitive):
    """Opens every finger fully against its stops with the motor torque τ_reset and holds
    it there until the clutches have taken τ_break = k·τ_reset (App. B); moves the palm DOF
    to where the mode approaches (its preset; the pinch opens it) meanwhile."""

    name = "reset"
    PARAMS = {"break_torque_Nm": (1e-3, 10.0)}

    def start(self, seq, setup, params, obs):
        target = float(params.get("break_torque_Nm", setup.break_torque_Nm))
        reset_torque = target / setup.hand.breakaway.calibration_k
        palm = MotorCommand("position", setup.palm_motor_angle(setup.approach_palm_angle_rad))
        seq.hand_command = seq.hand_command.with_fingers([MotorCommand("torque", -reset_torque)] * 3).with_motor(3, palm)
        return {"target": target}

    def step(self, seq, setup, params, memory, obs):
        target = memory["target"]
        settled = np.all(np.abs(obs.break_torque - target) <= 0.01 * target)
        palm_there = (abs(obs.motor_angle[3] - setup.palm_motor_angle(setup.approach_palm_angle_rad))
                      < 0.05 * setup.palm_motor_per_joint)
        if settled and palm_there and _elapsed(seq, obs) > 0.05:
            seq.hand_command = seq.hand_command.with_fingers(
                [MotorCommand("position", float(a)) for a in obs.motor_angle[:3]])
            return Outcome(True, f"τ_break = {', '.join(f'{t:.3f}' for t in obs.break_torque)} N·m")
        if _elapsed(seq, obs) > setup.settings.reset_timeout_s:
            return Outcome(False, f"breakaway torques {obs.break_torque.round(3).tolist()} N·m did not reach "
                                  f"{target:.3f} N·m within {setup.settings.reset_timeout_s:g} s")
        return None


class Preshape(Primitive):
    """The fingers take the mode's pre-grasp shape: each pre-shaped finger closes freely to
    its joint-1 angle (position servo; ch. 3, Fig. 8: the pinch's curled movable fingers).
    Instant for modes that approach with open fingers."""

    name = "preshape"

    def start(self, seq, setup, params, obs):
        targets = setup.preshape_motor_angles()
        commands = [MotorCommand("position", t) if t > 0.0 else seq.hand_command.motors[i]
                    for i, t in enumerate(targets)]
        seq.hand_command = seq.hand_command.with_fingers(commands)
        return {"targets": list(targets)}

    def step(self, seq, setup, params, memory, obs):
        error = np.abs(obs.motor_angle[:3] - np.array(memory["targets"]))
        if not any(t > 0.0 for t in memory["targets"]):
            return Outcome(True, "open fingers")
        if np.all(error < 0.5) and np.all(np.abs(obs.motor_speed[:3]) < 1.0):
            return Outcome(True, "pre-shaped: q1 = " + ", ".join(f"{math.degrees(q):.0f}°" for q in obs.finger_q1))
        if _elapsed(seq, obs) > setup.settings.unflex_timeout_s:
            return Outcome(False, f"fingers did not take the pre-shape in time (motor errors {error.round(2).tolist()} rad)")
        return None


class Approach(Primitive):
    """Brings the palm to the pre-grasp pose of the current approach angle without
    sweeping through the object: up to a safe height first (when below it), a joint move to
    the pre-grasp pose raised by ``safe_height_m``, then straight down onto it."""

    name = "approach"
    PARAMS = {"safe_height_m": (0.0, 0.5)}

    def start(self, seq, setup, params, obs):
        from hand_drake.grasp.approach import depth_reach_target_m, flange_target, plan_approach
        from hand_drake.puma.kinematics import UnreachablePoseError, solve_nearest

        until = setup.behaviour.reach_until
        target_depth = None
        if until in ("depth", "hook_seat"):
            target_depth = depth_reach_target_m(setup.mode, setup.behaviour, setup.estimate, setup.hand)
        # The hook comes down beside its handle, already at the handle's depth.
        clearance = 0.0 if until == "hook_seat" else setup.settings.approach_clearance_m
        plan = plan_approach(setup.estimate, setup.mode, seq.approach_angle_deg, X_WA=setup.X_WA,
                             clearance_m=clearance, target_depth_m=target_depth, hand=setup.hand)
        seq.plan = plan
        rise = float(params.get("safe_height_m", setup.settings.approach_safe_height_m))
        X_WH_above = plan.X_WH.copy()
        X_WH_above[2, 3] += rise
        try:
            above = solve_nearest(flange_target(X_WH_above, setup.X_WA, setup.hand), setup.q_arm_reference)
        except UnreachablePoseError as e:
            return {"error": f"pre-grasp pose at {seq.approach_angle_deg:g}° is out of reach: {e}"}
        from hand_drake.control.arm_command import ArmCommand

        palm_z_W = (np.asarray(setup.X_WA) @ obs.X_AH)[2, 3]
        memory = {"error": None, "q_above": above.q, "rise": rise, "phase_start": obs.time_s}
        if palm_z_W < X_WH_above[2, 3] - 0.01:
            # Below the safe height (e.g. just retracted from the object): straight up first.
            memory["phase"], memory["line_m"] = "climb", X_WH_above[2, 3] - palm_z_W
            seq.set_arm(_line(obs, _R_AW(setup) @ np.array([0.0, 0.0, 1.0]), memory["line_m"],
                              setup.settings.approach_speed_m_per_s))
        else:
            memory["phase"] = "joint"
            seq.set_arm(ArmCommand.joint(above.q))
        return memory

    def step(self, seq, setup, params, memory, obs):
        from hand_drake.control.arm_command import ArmCommand

        if memory["error"]:
            return Outcome(False, memory["error"])
        if _elapsed(seq, obs) > setup.settings.approach_timeout_s:
            return Outcome(False, f"the arm did not reach the pre-grasp pose in time ({memory['phase']})")
        moving_line = memory["phase"] in ("climb", "descend")
        done = _line_done(obs, memory["line_m"]) if moving_line else _joint_done(obs, memory["q_above"])
        if not done or obs.time_s - memory["phase_start"] < 0.1:
            return None
        memory["phase_start"] = obs.time_s
        if memory["phase"] == "climb":
            memory["phase"] = "joint"
            seq.set_arm(ArmCommand.joint(memory["q_above"]))
            return None
        if memory["phase"] == "joint":
            memory["phase"], memory["line_m"] = "descend", memory["rise"]
            seq.set_arm(_line(obs, _R_AW(setup) @ np.array([0.0, 0.0, -1.0]), memory["rise"],
                              setup.settings.approach_speed_m_per_s))
            return None
        return Outcome(True, f"at the pre-grasp pose for {seq.approach_angle_deg:g}°")


class Reach(Primitive):
    """Moves the palm along its normal until the palm array senses contact, then stops the
    arm; or, for grips that end at a depth, to where the grip wants the object; or, for
    the hook, slides the pre-curled fingers under the handle (along +x_H) and rises until
    their fingertip arrays carry it."""

    name = "reach"
    PARAMS = {"max_distance_m": (0.0, 0.5)}

    def start(self, seq, setup, params, obs):
        until = setup.behaviour.reach_until
        d_A = obs.X_AH[:3, 2].copy()
        limit = float(params.get("max_distance_m", seq.plan.max_distance_m if seq.plan else 0.15))
        if until == "depth":
            limit = seq.plan.depth_reach_m
        elif until == "hook_seat":
            from hand_drake.grasp.approach import hook_entry

            d_A, limit = obs.X_AH[:3, 0].copy(), hook_entry(setup.hand).slide_m
        seq.set_arm(_line(obs, d_A, limit, setup.settings.reach_speed_m_per_s))
        return {"limit": limit, "stopping": False, "phase": "slide" if until == "hook_seat" else "reach"}

    def step(self, seq, setup, params, memory, obs):
        from hand_drake.control.arm_command import ArmCommand

        if memory["phase"] in ("slide", "seat"):
            return self._hook(seq, setup, memory, obs)
        if memory["stopping"]:
            # Pressing on the object the arm may never settle onto its stop point: at rest
            # or after the stop's time budget, the reach is over.
            at_rest = np.all(np.abs(obs.arm_v) < 0.02)
            if obs.arm_done or at_rest or obs.time_s - memory["contact_time"] > 0.5:
                return Outcome(True, f"palm contact after {memory['contact_at']:.3f} m, stopped at "
                                     f"{obs.line_progress_m:.3f} m ({obs.palm_force:.1f} N on the palm)")
            return None
        if setup.behaviour.reach_until == "palm_contact" and obs.palm_contact:
            memory["stopping"] = True
            memory["contact_at"], memory["contact_time"] = obs.line_progress_m, obs.time_s
            seq.set_arm(ArmCommand.stop())
            return None
        if _elapsed(seq, obs) > memory["limit"] / setup.settings.reach_speed_m_per_s + 3.0:
            return Outcome(False, f"reach blocked after {obs.line_progress_m:.3f} m without palm contact")
        if _line_done(obs, memory["limit"]) and _elapsed(seq, obs) > 0.1:
            if obs.line_unreachable:
                # The controller stopped the line where the arm cannot follow it: the palm
                # did not get as far as the reach asked.
                return Outcome(False, f"the arm cannot follow the reach line beyond {obs.line_progress_m:.3f} m "
                                      f"of {memory['limit']:.3f} m (a joint at its limit margin or the wrist "
                                      "singular)")
            if setup.behaviour.reach_until == "depth":
                return Outcome(True, f"at the grasp depth after {obs.line_progress_m:.3f} m")
            return Outcome(False, f"reach met nothing within {memory['limit']:.3f} m")
        return None

    @staticmethod
    def _hook(seq, setup, memory, obs):
        from hand_drake.grasp.approach import HOOK_CLEARANCE_M, HOOK_HANDLE_DIAMETER_M

        st = setup.settings
        hooks = [i for i, use in enumerate(setup.behaviour.flex_fingers) if use]
        carried = all(obs.link2_contact[i] for i in hooks)
        if memory["phase"] == "slide":
            if any(obs.link1_contact[i] for i in hooks):
                return Outcome(False, f"the hooks ran into the handle after {obs.line_progress_m:.3f} m")
            if _line_done(obs, memory["limit"]) and _elapsed(seq, obs) > 0.1:
                memory["phase"], memory["limit"] = "seat", 2.0 * HOOK_CLEARANCE_M + HOOK_HANDLE_DIAMETER_M
                memory["slid"] = obs.line_progress_m
                seq.set_arm(_line(obs, -obs.X_AH[:3, 2], memory["limit"], st.hook_seat_speed_m_per_s))
            return None
        if carried and not memory["stopping"]:
            # Rise a little further, so that the hooks carry the handle's weight before the
            # lift (the lift's line starts from the arm's sagged pose and would let go of a
            # handle that only touches).
            memory["stopping"], memory["contact_at"], memory["contact_time"] = True, obs.line_progress_m, obs.time_s
            seq.set_arm(_line(obs, -obs.X_AH[:3, 2], st.hook_seat_load_m, st.hook_seat_speed_m_per_s))
            return None
        if memory["stopping"]:
            if _line_done(obs, st.hook_seat_load_m) and obs.time_s - memory["contact_time"] > 0.1:
                return Outcome(True, f"slid {memory['slid']:.3f} m under the handle; it rests on the hooks after "
                                     f"rising {memory['contact_at']:.3f} m")
            if obs.time_s - memory["contact_time"] > 2.0:
                return Outcome(False, "the hooks could not take the handle's weight")
            return None
        if _line_done(obs, memory["limit"]) and _elapsed(seq, obs) > 0.1:
            return Outcome(False, f"the hooks rose {memory['limit']:.3f} m without meeting a handle")
        return None


class Flex(Primitive):
    """Closes the mode's fingers until each has stalled on the object; meanwhile the arm
    shifts the palm along the mode's centring axis to equalise the opposing fingers'
    joint-1 angles (ch. 5).

    In an enveloping grip each finger first closes at the flex speed (velocity servo);
    once it slows on contact it presses with the flex motor torque (torque servo), which
    breaks joint 1 away and wraps link 2 on (Eq. 1), until it stalls. Fingertip grips
    close in the force servo with the flex tendon torque: governed to its speed limit and
    fed the motor torque that breaks joint 1 away and then holds that tendon torque, it
    never presses harder, where the velocity loop would push at up to peak torque between
    contact and the supervisor's next tick (a fingertip on an egg). What the stalled
    fingers must sense depends on the grip (:class:`~hand_drake.grasp.setup.ModeBehaviour`):
    link 1 touching (envelop), the fingertip touching (fingertip). The hook is passive: its
    pre-curled fingers stay put, and flex checks that the handle rests on them.

    The lateral pinch flexes no finger: the palm motor closes the pre-curled movable
    fingers on the object (speed, then torque) until the palm DOF stalls; the object is
    there if it stalls short of the angle where the fingers' side faces meet (the mode's
    preset ψ), which the palm potentiometer tells.
    """

    name = "flex"

    def start(self, seq, setup, params, obs):
        fingers = setup.behaviour.flex_fingers
        closing = (MotorCommand("velocity", setup.settings.flex_speed_rad_per_s) if setup.behaviour.grip == "envelop"
                   else MotorCommand("force", setup.flex_tendon_torque_Nm))
        # The hook is passive: its pre-curled fingers stay as they are.
        commands = [closing if use and setup.behaviour.grip != "hook" else seq.hand_command.motors[i]
                    for i, use in enumerate(fingers)]
        seq.hand_command = seq.hand_command.with_fingers(commands)
        memory = {"phase": ["closing" if use else "idle" for use in fingers], "stalled": [0, 0, 0],
                  "moved": [False, False, False], "motor_start": obs.motor_angle[:3].tolist(), "centering": None,
                  "palm": None}
        if setup.behaviour.grip == "lateral_pinch":
            seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("velocity", setup.settings.pinch_speed_rad_per_s))
            memory["palm"] = {"phase": "closing", "stalled": 0, "moved": False}
        axis = setup.behaviour.centering_axis
        if axis is not None:
            column = {"x": 0, "y": 1}[axis]
            memory["centering"] = {"X_AH0": obs.X_AH.copy(), "axis_A": obs.X_AH[:3, column].copy(),
                                   "offset": 0.0}
        return memory

    def step(self, seq, setup, params, memory, obs):
        st = setup.settings
        if memory["palm"] is not None:
            return self._pinch(seq, setup, memory["palm"], obs)
        if setup.behaviour.grip == "hook":
            failure = self._grip_failure(setup, obs)
            return Outcome(not failure, failure or "the handle rests on the pre-curled hooks")
        for i, phase in enumerate(memory["phase"]):
            speed = abs(obs.motor_speed[i])
            if phase == "closing" and setup.behaviour.grip == "envelop":
                if speed > 0.8 * st.flex_speed_rad_per_s:
                    memory["moved"][i] = True
                elif memory["moved"][i] and speed < 0.5 * st.flex_speed_rad_per_s:
                    memory["phase"][i] = "pressing"
                    seq.hand_command = seq.hand_command.with_motor(i, MotorCommand("torque", setup.flex_motor_torque_Nm))
            elif phase == "closing":
                if obs.motor_angle[i] - memory["motor_start"][i] > st.flex_moving_motor_rad:
                    memory["moved"][i] = True
                if memory["moved"][i]:
                    memory["stalled"][i] = memory["stalled"][i] + 1 if speed < st.stall_speed_rad_per_s else 0
            elif phase == "pressing":
                memory["stalled"][i] = memory["stalled"][i] + 1 if speed < st.stall_speed_rad_per_s else 0
        self._centre(seq, setup, memory, obs)
        fingers = setup.behaviour.flex_fingers
        done = [memory["stalled"][i] >= st.stall_ticks or not use for i, use in enumerate(fingers)]
        closed = setup.hand.finger.joint1_closed_rad - 2 * math.pi / 180
        if all(done):
            failure = self._grip_failure(setup, obs)
            if failure:
                return Outcome(False, failure)
            self._record_contacts(seq, obs)
            contacts = obs.finger_contacts
            return Outcome(True, "every flexing finger touches with both links" if all(
                contacts[i].all() for i, use in enumerate(fingers) if use) else "fingers stalled on the object")
        for i, use in enumerate(fingers):
            if use and obs.finger_q1[i] >= closed and not obs.finger_contacts[i].any():
                return Outcome(False, f"{FINGERS[i]} closed fully without touching anything")
        if _elapsed(seq, obs) > st.flex_timeout_s:
            return Outcome(False, f"fingers still moving after {st.flex_timeout_s:g} s")
        return None

    @staticmethod
    def _grip_failure(setup, obs) -> str:
        """Why the stalled fingers do not hold the grip the mode wants ("" if they do)."""
        grip = setup.behaviour.grip
        contacts = obs.finger_contacts
        for i, use in enumerate(setup.behaviour.flex_fingers):
            if not use:
                continue
            if grip == "hook":
                if not contacts[i, 1]:
                    return f"the handle does not rest on the hook of {FINGERS[i]}"
                continue
            if not contacts[i].any():
                return f"{FINGERS[i]} stalled without sensing contact"
            if grip == "envelop" and not contacts[i, 0]:
                return (f"only link 2 of {FINGERS[i]} touched: the object is too far or too small for an "
                        "enveloping grasp")
            if grip == "fingertip" and not contacts[i, 1]:
                return f"the fingertip of {FINGERS[i]} did not touch: the object is too big or too near the palm"
        return ""

    @staticmethod
    def _pinch(seq, setup, palm, obs):
        st = setup.settings
        speed = abs(obs.motor_speed[3])
        if palm["phase"] == "closing":
            if speed > 0.8 * st.pinch_speed_rad_per_s:
                palm["moved"] = True
            elif palm["moved"] and speed < 0.5 * st.pinch_speed_rad_per_s:
                palm["phase"] = "pressing"
                seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("torque", st.pinch_motor_torque_Nm))
        else:
            palm["stalled"] = palm["stalled"] + 1 if speed < st.stall_speed_rad_per_s else 0
        meet = setup.palm_angle_rad
        if palm["stalled"] >= st.stall_ticks:
            if obs.palm_angle >= meet - setup.settings.pinch_empty_margin_rad:
                return Outcome(False, f"the movable fingers closed to ψ = {math.degrees(obs.palm_angle):.1f}° "
                                      "without pinching anything")
            return Outcome(True, f"the movable fingers pinch the object at ψ = {math.degrees(obs.palm_angle):.1f}°")
        if _elapsed(seq, obs) > st.flex_timeout_s:
            return Outcome(False, f"the palm DOF still moving after {st.flex_timeout_s:g} s")
        return None

    @staticmethod
    def _centre(seq, setup, memory, obs):
        """Co-control (ch. 5): shifts the palm along the centring axis in proportion to the
        opposing fingers' joint-1 imbalance, and (grips that reach to palm contact) along
        its normal towards the object while the palm has lost touch (the links can push
        the object off the palm as they wrap). Small moves, so a joint-space move to the
        shifted palm pose's IK is straight enough."""
        c = memory["centering"]
        if c is None:
            return
        from hand_drake.control.arm_command import ArmCommand
        from hand_drake.grasp.approach import flange_target
        from hand_drake.puma.kinematics import UnreachablePoseError, solve_nearest

        q1, st = obs.finger_q1, setup.settings
        if setup.behaviour.centering_axis == "x":
            # The thumb (−x side) closing further than the movable fingers means the object
            # sits towards +x: move the palm towards +x.
            imbalance = q1[0] - 0.5 * (q1[1] + q1[2])
        else:
            # finger_b (−y) closing further than finger_a: the object is towards +y.
            imbalance = q1[2] - q1[1]
        offset = float(np.clip(st.centering_gain_m_per_rad * imbalance, -st.centering_limit_m, st.centering_limit_m))
        follow = c.get("follow", 0.0)
        if setup.behaviour.reach_until == "palm_contact" and not obs.palm_contact:
            follow = min(follow + st.palm_follow_step_m, st.palm_follow_limit_m)
        if abs(offset - c["offset"]) < 2e-4 and follow == c.get("follow", 0.0):
            return
        c["offset"], c["follow"] = offset, follow
        X_AH = c["X_AH0"].copy()
        X_AH[:3, 3] += offset * c["axis_A"] + follow * c["X_AH0"][:3, 2]
        X_WA = np.asarray(setup.X_WA)
        try:
            q = solve_nearest(flange_target(X_WA @ X_AH, X_WA, setup.hand), obs.arm_q).q
        except UnreachablePoseError:
            return
        seq.set_arm(ArmCommand.joint(q))

    @staticmethod
    def _record_contacts(seq, obs):
        seq.contact_points_H.append({
            "attempt": seq.attempt, "approach_angle_deg": seq.approach_angle_deg,
            "q1": obs.finger_q1.tolist(), "q2": obs.finger_q2.tolist(),
            "link1_cop": obs.link1_cop.tolist(), "link2_cop": obs.link2_cop.tolist(),
            "palm_cop": obs.palm_cop.tolist()})


class Unflex(Primitive):
    """Opens the fingers (position servo to the open motor angle) and the palm DOF to where
    the mode approaches."""

    name = "unflex"

    def start(self, seq, setup, params, obs):
        palm = MotorCommand("position", setup.palm_motor_angle(setup.approach_palm_angle_rad))
        seq.hand_command = seq.hand_command.with_fingers([MotorCommand("position", 0.0)] * 3).with_motor(3, palm)
        return {}

    def step(self, seq, setup, params, memory, obs):
        open_q1 = setup.hand.finger.joint1_open_rad + 3 * math.pi / 180
        if np.all(obs.finger_q1 <= open_q1) and np.all(np.abs(obs.motor_speed[:3]) < 1.0):
            return Outcome(True, "fingers open")
        if _elapsed(seq, obs) > setup.settings.unflex_timeout_s:
            return Outcome(False, "fingers did not open in time")
        return None


class Closure(Primitive):
    """Decides, from the sensed contacts and joint angles, whether a stable grasp can be
    had, and with which squeeze torques (ch. 5: "a boolean function ... it would also
    compute τ1 and τ2")."""

    name = "closure"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        from hand_drake.grasp.closure import sensed_closure

        verdict = sensed_closure(setup, obs)
        seq.closure = verdict
        return Outcome(bool(verdict["stable"]), verdict["reason"])


class Squeeze(Primitive):
    """Raises the finger motors' torques: force control of each flexing finger's tendon
    torque τ2 to the value closure computed (or ``tendon_torque_Nm``). The lateral pinch
    presses with the palm motor; a passive hook squeezes nothing."""

    name = "squeeze"
    PARAMS = {"tendon_torque_Nm": (0.0, 12.0)}

    def start(self, seq, setup, params, obs):
        fingers = setup.behaviour.flex_fingers
        if setup.behaviour.grip == "hook":
            # A passive hook: the worms hold the pre-curled fingers; nothing to squeeze.
            return {"tau": [0.0, 0.0, 0.0]}
        tau = params.get("tendon_torque_Nm")
        if tau is None and seq.closure is not None:
            tau = seq.closure.get("tendon_torque_Nm")
        if tau is None:
            tau = setup.squeeze_tendon_torque_Nm
        taus = np.broadcast_to(np.asarray(tau, dtype=float), (3,))
        commands = [MotorCommand("force", float(taus[i])) if use else seq.hand_command.motors[i]
                    for i, use in enumerate(fingers)]
        seq.hand_command = seq.hand_command.with_fingers(commands)
        if setup.behaviour.grip == "lateral_pinch":
            seq.hand_command = seq.hand_command.with_motor(3, MotorCommand("force", setup.settings.pinch_motor_torque_Nm))
        return {"tau": taus.tolist()}

    def step(self, seq, setup, params, memory, obs):
        if _elapsed(seq, obs) < setup.settings.squeeze_settle_s:
            return None
        grip = setup.behaviour.grip
        if grip == "hook":
            return Outcome(True, "a passive hook: nothing to squeeze")
        if grip == "lateral_pinch":
            return Outcome(True, f"the palm motor presses the pinch with {setup.settings.pinch_motor_torque_Nm:g} N·m")
        fingers = [i for i, use in enumerate(setup.behaviour.flex_fingers) if use]
        return Outcome(True, f"tendon torques {obs.tendon_torque[fingers].round(3).tolist()} N·m "
                             f"(targets {np.round(np.asarray(memory['tau'])[fingers], 3).tolist()})")


class Retract(Primitive):
    """Moves the palm ``distance_m`` along ``direction``: ``up`` (W's +z: the lift) or
    ``back`` (−palm normal: away from the object). During a lift, a finger that loses its
    contact means the object slipped: the lift fails."""

    name = "retract"
    PARAMS = {"direction": ("up", "back"), "distance_m": (0.0, 0.5)}

    def start(self, seq, setup, params, obs):
        if params.get("direction", "up") == "up":
            d_A = _R_AW(setup) @ np.array([0.0, 0.0, 1.0])
        else:
            d_A = -obs.X_AH[:3, 2]
        distance = float(params.get("distance_m", 0.1))
        seq.set_arm(_line(obs, d_A, distance, setup.settings.retract_speed_m_per_s))
        return {**_grip_reading(obs), "distance": distance}

    def step(self, seq, setup, params, memory, obs):
        if params.get("direction", "up") == "up":
            slipped = _slipped(setup, memory, obs)
            if slipped:
                return Outcome(False, slipped)
        if _line_done(obs, memory["distance"]) and _elapsed(seq, obs) > 0.1:
            return Outcome(True, f"moved {obs.line_progress_m:.3f} m {params.get('direction', 'up')}")
        return None


def _grip_reading(obs) -> dict:
    """What slip detection compares against: fingers sensing contact, and the palm DOF."""
    return {"contacts": int(obs.finger_contacts.any(axis=1).sum()), "palm_angle": float(obs.palm_angle)}


def _slipped(setup, memory, obs) -> str:
    """A finger that had contact and lost it for ``slip_ticks`` ticks running, or (lateral
    pinch, whose side faces carry no array) the palm DOF closing further, means the object
    slipped."""
    now = int(obs.finger_contacts.any(axis=1).sum())
    lost = memory["contacts"] - now
    memory["lost_ticks"] = memory.get("lost_ticks", 0) + 1 if lost >= setup.settings.slip_contacts_lost else 0
    if memory["contacts"] > 0 and memory["lost_ticks"] >= setup.settings.slip_ticks:
        return f"object slipped: {lost} finger(s) lost contact"
    if setup.behaviour.grip == "lateral_pinch":
        closed_by = obs.palm_angle - memory["palm_angle"]
        if closed_by > setup.settings.slip_palm_closing_rad:
            return f"object slipped: the pinch closed {math.degrees(closed_by):.1f}° further"
    return ""


class Hold(Primitive):
    """Keeps the grasp (arm at rest, motors as squeezed) for ``duration_s``, watching for
    slip."""

    name = "hold"
    PARAMS = {"duration_s": (0.0, 60.0)}

    def start(self, seq, setup, params, obs):
        return _grip_reading(obs)

    def step(self, seq, setup, params, memory, obs):
        slipped = _slipped(setup, memory, obs)
        if slipped:
            return Outcome(False, slipped)
        if _elapsed(seq, obs) >= float(params.get("duration_s", 1.0)):
            return Outcome(True, "held")
        return None


class NextApproach(Primitive):
    """Approach angle += the program's step (Figs. 21–22: 5°); fails once the attempt limit
    is reached."""

    name = "next_approach"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        if seq.attempt >= setup.max_attempts:
            return Outcome(False, f"no stable grasp in {setup.max_attempts} attempts")
        seq.attempt += 1
        seq.approach_angle_deg += setup.approach_angle_step_deg
        return Outcome(True, f"attempt {seq.attempt} at {seq.approach_angle_deg:g}°")


class MoveArm(Primitive):
    """A joint-space move of the arm (the PUMA controller's jerk-limited trajectory) to a
    named pose (``pose``: qz, qr, qs, qn) or to ``joints_deg`` (6 angles, deg); succeeds
    when the arm is at rest on the target, fails after ``timeout_s`` (default 30 s)."""

    name = "move_arm"

    @classmethod
    def validate(cls, params, *, where):
        from hand_drake.puma.joint_targets import validate_joint_target
        from hand_drake.puma.named_poses import NAMED_POSES

        if not isinstance(params, dict):
            raise InputError(f"{where} must be a mapping, got {params!r}")
        unknown = set(params) - {"pose", "joints_deg", "timeout_s"}
        if unknown:
            raise InputError(f"{where}.{sorted(unknown)[0]} is not a parameter of move_arm; "
                             "allowed: joints_deg, pose, timeout_s")
        if ("pose" in params) == ("joints_deg" in params):
            raise InputError(f"{where} needs exactly one of pose (a named pose) or joints_deg (6 angles in deg)")
        if "pose" in params and params["pose"] not in NAMED_POSES:
            raise InputError(f"{where}.pose must be one of {', '.join(NAMED_POSES)}; got {params['pose']!r}")
        if "joints_deg" in params:
            joints = params["joints_deg"]
            if not isinstance(joints, (list, tuple)) or not all(
                    isinstance(x, (int, float)) and not isinstance(x, bool) for x in joints):
                raise InputError(f"{where}.joints_deg must be a list of 6 angles in degrees, got {joints!r}")
            validate_joint_target(np.radians(joints), name=f"{where}.joints_deg")
        if "timeout_s" in params:
            from hand_drake.errors import require_finite_in_range

            require_finite_in_range(f"{where}.timeout_s", params["timeout_s"], 0.1, 600.0, unit="s")

    @staticmethod
    def target_rad(params) -> np.ndarray:
        from hand_drake.puma.named_poses import named_pose

        return named_pose(params["pose"]) if "pose" in params else np.radians(params["joints_deg"])

    def start(self, seq, setup, params, obs):
        from hand_drake.control.arm_command import ArmCommand

        seq.set_arm(ArmCommand.joint(self.target_rad(params)))
        return {}

    def step(self, seq, setup, params, memory, obs):
        q = self.target_rad(params)
        # Not before the controller has taken the command (one supervisor period).
        if _elapsed(seq, obs) > 0.05 and _joint_done(obs, q):
            return Outcome(True, f"at rest {np.degrees(np.max(np.abs(obs.arm_q - q))):.2f}° from the target")
        timeout = float(params.get("timeout_s", 30.0))
        if _elapsed(seq, obs) > timeout:
            return Outcome(False, f"the arm did not reach its target in {timeout:g} s")
        return None


class Goto(Primitive):
    name = "goto"
    instant = True
    PARAMS = {"label": ()}

    @classmethod
    def validate(cls, params, *, where):
        if set(params) - {"label"}:
            raise InputError(f"{where} allows only 'label'")

    def step(self, seq, setup, params, memory, obs):
        return Outcome(True, f"to {params['label']}")


class Finish(Primitive):
    name = "finish"
    instant = True

    def step(self, seq, setup, params, memory, obs):
        return Outcome(True, "grasp held")


PRIMITIVES = {p.name: p() for p in (Reset, Preshape, Approach, Reach, Flex, Unflex, Closure, Squeeze, Retract, Hold,
                                     NextApproach, MoveArm, Goto, Finish)}
