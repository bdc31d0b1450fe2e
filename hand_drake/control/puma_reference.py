"""The PUMA controller's joint reference, advanced one period per command: jerk-limited
joint motion, a Cartesian line (:mod:`hand_drake.control.cartesian_line`) joined by a
joint-space move to its start, and the stop (the behaviour is described in
:mod:`hand_drake.control.puma_controller`).

Plain numpy and ruckig, no Drake: :class:`PumaReference` reads and writes the line's
state in the controller's memory vector (:mod:`hand_drake.control.puma_controller_memory`)
and keeps only what is a pure function of its inputs between calls (ruckig planners, the
last command's derived arrays, the last line), so a tick's result depends on the memory
and the command alone.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from hand_drake.control import puma_controller_memory as mem
from hand_drake.control.arm_command import ArmCommand
from hand_drake.control.cartesian_line import CartesianLine, LineReach, extend_reach, joint_reference, start_reach
from hand_drake.control.puma_controller_params import PumaControllerParams
from hand_drake.control.trajectories import KinematicState, PlannerCache


class MotionPhase(IntEnum):
    """What the reference is doing; the value is the ``motion_phase`` output."""

    JOINT = 0  # jerk-limited joint-space motion to a joint target
    LINE_JOIN = 1  # joint-space move to the start of a commanded line
    LINE = 2  # along the line, towards distance_m
    STOP_JOINT = 3  # braking to rest, then holding, in joint space
    STOP_LINE = 4  # braking to rest, then holding, on the line


class PumaReference:
    """Advances the joint reference of the PUMA controller with ``params`` one period.

    ``X_ET`` (4×4 array) is the tool frame T that lines move, in the flange frame E;
    ``lower_rad``/``upper_rad`` the joint limits; ``line_lower_rad``/``line_upper_rad``
    the limits shrunk by the margin a line keeps from them.
    """

    def __init__(self, params: PumaControllerParams, X_ET: np.ndarray, line_lower_rad, line_upper_rad):
        self.params = params
        self.X_ET = X_ET
        self._line_lower, self._line_upper = line_lower_rad, line_upper_rad
        # ruckig planners, kept (PlannerCache); plans themselves keep no state between calls.
        self._planners = PlannerCache()
        # The last line command and its arrays, and the last line built from the memory
        # (the same command and line come back every period while a line runs).
        self._command, self._command_arrays = None, None
        self._line_key, self._line = None, None

    def advance(self, m: np.ndarray, phase: MotionPhase, previous: KinematicState, mode: str, value):
        """The next reference, the phase, and whether the reference rests on its goal,
        for the command ``(mode, value)``: ("joint", target rad), ("line", ArmCommand) or
        ("stop", None). Updates the line's part of the memory ``m`` in place."""
        if mode == "joint":
            m[mem.LINE_UNREACHABLE] = 0.0
            reference = self.joint_step(previous, value)
            return reference, MotionPhase.JOINT, bool(np.array_equal(reference.position, value)
                                                      and not reference.velocity.any())
        if mode == "stop":
            if phase in (MotionPhase.LINE, MotionPhase.STOP_LINE):
                line, s_state, limits = self._stored_line(m)
                s_next, reference = self._follow_line(
                    m, line, previous, s_state, limits, lambda trajectory, state: trajectory.brake_step_1d(*state))
                return reference, MotionPhase.STOP_LINE, s_next[1] == 0.0 and s_next[2] == 0.0
            reference = self.joint_brake(previous)
            return reference, MotionPhase.STOP_JOINT, at_rest(reference)
        return self._line_step(m, phase, previous, value)

    def _line_step(self, m, phase: MotionPhase, previous: KinematicState, command: ArmCommand):
        X_AT_start, direction, geometry = self._arrays(command)
        if phase in (MotionPhase.LINE_JOIN, MotionPhase.LINE, MotionPhase.STOP_LINE) and (
                m[mem.LINE_GEOMETRY].tolist() == geometry.tolist()):
            line, s_state, limits = self._stored_line(m)
            scanned_m, reachable_m, boundary_found = m[mem.LINE_REACH][:3].tolist()
            if boundary_found > 0.5 or command.distance_m <= scanned_m:
                # The reach is known to distance_m already: extend_reach would return it
                # as it is (its part of the memory stays).
                reach = None
            else:
                reach = LineReach(scanned_m, reachable_m, False, m[mem.LINE_REACH][3:].copy())
        else:
            # A new line; its limits hold until it ends (its reach depends on them).
            limits = command.line_limits
            line = self._make_line(X_AT_start, direction, limits)
            s_state = (0.0, 0.0, 0.0)
            reach = start_reach(line, previous.position)
            if reach is None:
                # The line's start cannot be followed: stay (brake) where the arm is, with
                # no progress along it.
                m[mem.LINE_UNREACHABLE] = 1.0
                m[mem.LINE_PROGRESS] = 0.0
                reference = self.joint_brake(previous)
                return reference, MotionPhase.STOP_JOINT, at_rest(reference)
            m[mem.LINE_GEOMETRY] = geometry
            m[mem.LINE_Q0] = reach.q_at_scanned_rad
            m[mem.LINE_PROGRESS] = 0.0
            m[mem.LINE_MOTION] = (0.0, 0.0, *limits)
            phase = MotionPhase.LINE_JOIN
        if reach is not None:
            reach = extend_reach(line, reach, command.distance_m)
            m[mem.LINE_REACH] = (reach.scanned_m, reach.reachable_m, float(reach.boundary_found),
                                 *reach.q_at_scanned_rad)
            reachable_m = reach.reachable_m
        m[mem.LINE_UNREACHABLE] = float(command.distance_m > reachable_m)
        if phase == MotionPhase.LINE_JOIN:
            q_start = m[mem.LINE_Q0].copy()
            reference = self.joint_step(previous, q_start)
            if np.array_equal(reference.position, q_start) and at_rest(reference):
                phase = MotionPhase.LINE  # on the line's start: along it from the next update
            return reference, phase, False
        goal = min(command.distance_m, reachable_m)
        s_next, reference = self._follow_line(m, line, previous, s_state, limits,
                                              lambda trajectory, state: trajectory.step_1d(*state, goal))
        return reference, MotionPhase.LINE, s_next == (goal, 0.0, 0.0)

    def _follow_line(self, m, line: CartesianLine, previous: KinematicState, s_state: tuple, limits, advance):
        """Advances the arc-length state (s m, ṡ m/s, s̈ m/s²) with ``advance(OnlineTrajectory,
        state)`` and maps it to the joint reference; returns (next arc-length state, joint
        reference)."""
        speed, acceleration, jerk = limits
        trajectory = self._planners.get_1d(speed, acceleration, jerk, self.params.period_s)
        try:
            s_next = tuple(advance(trajectory, s_state))
        except RuntimeError:
            s_next = (s_state[0], 0.0, 0.0)
        joint = joint_reference(line, *s_next, previous.position)
        if joint is None:
            # Not expected inside the scanned reach; never NaN or an exception in the loop.
            s_next, reference = (s_state[0], 0.0, 0.0), KinematicState.at_rest(previous.position)
            m[mem.LINE_UNREACHABLE] = 1.0
        else:
            reference = KinematicState(*joint)
        m[mem.LINE_PROGRESS] = s_next[0]
        m[mem.LINE_MOTION] = (s_next[1], s_next[2], *limits)
        return s_next, reference

    def _arrays(self, command: ArmCommand) -> tuple:
        """(X_AT_start 4×4, direction_A, the 15 geometry numbers the memory keeps) of a
        line command, from the last call when it is the same object or carries the same
        ``X_AT_start`` and ``direction_A`` tuples (ArmCommand is frozen; equal commands
        could still differ in the sign of a zero, the same tuple objects cannot)."""
        last = self._command
        if command is not last and (last is None or command.X_AT_start is not last.X_AT_start
                                    or command.direction_A is not last.direction_A):
            # A new pose or direction: the station's copies of one command share their
            # field tuples (the same floats), so only those are compared.
            X_AT_start = command.X_AT_start_matrix
            direction = np.array(command.direction_A)
            geometry = np.concatenate((X_AT_start[:3, :3].ravel(), X_AT_start[:3, 3], direction))
            self._command_arrays = X_AT_start, direction, geometry
        self._command = command
        return self._command_arrays

    def _stored_line(self, m):
        """(CartesianLine, arc-length state (s, ṡ, s̈), line limits) of the active line."""
        motion = m[mem.LINE_MOTION].tolist()
        limits = tuple(motion[2:5])
        key = (m[mem.LINE].tobytes(), limits)
        if key != self._line_key:
            X_AT_start = np.eye(4)
            X_AT_start[:3, :3] = m[mem.LINE_R].reshape(3, 3)
            X_AT_start[:3, 3] = m[mem.LINE_P]
            self._line_key, self._line = key, self._make_line(X_AT_start, m[mem.LINE_D].copy(), limits)
        return self._line, (float(m[mem.LINE_PROGRESS]), motion[0], motion[1]), limits

    def _make_line(self, X_AT_start, direction_A, limits) -> CartesianLine:
        return CartesianLine(X_AT_start, direction_A, self.X_ET, self._line_lower, self._line_upper,
                             self.params.motion_limits, limits[0], limits[1])

    def joint_step(self, previous: KinematicState, target) -> KinematicState:
        """One period of the jerk-limited joint motion to ``target`` (rad)."""
        try:
            return self._joint_planner().step(previous, target)
        except RuntimeError:
            return KinematicState.at_rest(previous.position)  # never an exception in the loop

    def joint_brake(self, previous: KinematicState) -> KinematicState:
        """One period of the time-optimal joint-space stop."""
        try:
            return self._joint_planner().brake_step(previous)
        except RuntimeError:
            return KinematicState.at_rest(previous.position)

    def _joint_planner(self):
        # Looked up, not kept: the cache drops its planners at exit (PlannerCache).
        return self._planners.get(self.params.motion_limits, self.params.period_s)

    def joint_brake_end(self, previous: KinematicState) -> np.ndarray:
        """Where the time-optimal joint-space brake from ``previous`` comes to rest (rad)."""
        if not previous.velocity.any() and not previous.acceleration.any():
            return previous.position
        try:
            trajectory = self._joint_planner().plan_brake(previous)
        except RuntimeError:
            return previous.position
        return np.array(trajectory.at_time(trajectory.duration)[0])


def at_rest(state: KinematicState) -> bool:
    return not state.velocity.any() and not state.acceleration.any()
