"""The PUMA 560 controller at the Unimation controller's 7 ms interrupt rate (App. C).

Every 7 ms it reads the measured arm state, advances a jerk-limited (ruckig) joint
reference one period according to the current command, and computes

    τ = clamp( -τ_g(q) + M(q) a_ref + B v_ref + Kp (q_ref - q) + Kd (v_ref - v), ±τ_max )

with the gravity forces τ_g, mass matrix M (including the reflected rotor inertia) and
joint damping B of a *controller* MultibodyPlant, so that a payload such as the UPenn Hand
can be added to the model the controller believes in. The gravity and mass matrix share
one kinematics pass: one plant evaluation per update.

Commands (:class:`~hand_drake.control.arm_command.ArmCommand` on ``arm_command``, or a
joint target on ``position_target``):

* joint: the reference moves towards the target (clamped into the joint limits) and
  follows it smoothly from wherever it is when the target changes;
* line: the tool frame T (``X_ET``) moves along a straight line, orientation held: a 1-D
  jerk-limited reference s(t) of the arc length follows ``distance_m`` online, and the
  joint reference is the closed-form IK of X_AT(s) X_TE with q̇, q̈ from the tool Jacobian
  (:mod:`hand_drake.control.cartesian_line`). A line that does not start where the
  reference is (or that is commanded mid-motion) is first joined by a jerk-limited
  joint-space move to its start. The line ends at the last followable point before any
  point the arm cannot follow (out of reach, joint limit, singular wrist, IK branch
  change); ``line_unreachable`` then reads 1;
* stop: the reference brakes to rest as fast as the limits allow (along the line when on
  one, else in joint space) and holds.

Every switch starts from the current reference state, so position and velocity of the
reference stay continuous.

Panic line (App. C, :mod:`hand_drake.control.panic`): the controller trips itself on the
causes of :mod:`hand_drake.control.arm_panic` or on a non-zero ``panic_in``, then stops as
above and ignores commands until a rising edge on ``panic_reset``.

The torque is held until the next update (zero-order hold, as on the real controller).
All discrete updates at a tick see the pre-tick outputs, so the plant starts applying a
torque one plant step (0.875 ms) after the state it was computed from, like a digital
servo's computation delay. The reference computed at a tick is that tick's set-point
(the update at t = 0 already advances the trajectory by one period).
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import JointIndex
from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.control.arm_command import (DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2, DEFAULT_LINE_MAX_JERK_M_PER_S3,
                                            DEFAULT_LINE_MAX_SPEED_M_PER_S, ArmCommand)
from hand_drake.control.arm_panic import arm_stop_time_bound_s, arm_trip_cause
from hand_drake.control.cartesian_line import CartesianLine, LineReach, extend_reach, joint_reference, start_reach
from hand_drake.control.panic import PanicCause, PanicLatch
from hand_drake.control.puma_controller_params import NUM_JOINTS, PumaControllerParams, line_limit_margin_rad
from hand_drake.control.trajectories import KinematicState, PlannerCache
from hand_drake.errors import InputError
from hand_drake.transforms import rigid_transform_rows


class MotionPhase(IntEnum):
    """What the reference is doing; the value is the ``motion_phase`` output."""

    JOINT = 0  # jerk-limited joint-space motion to a joint target
    LINE_JOIN = 1  # joint-space move to the start of a commanded line
    LINE = 2  # along the line, towards distance_m
    STOP_JOINT = 3  # braking to rest, then holding, in joint space
    STOP_LINE = 4  # braking to rest, then holding, on the line


# Layout of the "line" state group (the active line): R_AT_start row-major, p_ATo_A at
# the start (m), direction_A, and the joint angles at the start (rad).
_LINE_R, _LINE_P, _LINE_D, _LINE_Q0 = slice(0, 9), slice(9, 12), slice(12, 15), slice(15, 21)


class PumaController(LeafSystem):
    """Joint-space PD + gravity (+ inertia and damping feed-forward) control of the
    PUMA 560 with joint, straight-line and stop commands and the arm side of the panic
    line; one periodic discrete update every ``params.period_s`` (7 ms).

    ``X_ET`` (4×4 or RigidTransform, default identity) is the pose in the flange frame E
    of the tool frame T that line commands move; for the UPenn Hand, the palm H, 8.0 cm
    along E's z (App. A). (T here is this tool frame, not the table.)

    Input ports:
      - ``state_measured`` (12): q (rad), v (rad/s) of the six arm joints.
      - ``arm_command`` (abstract, :class:`~hand_drake.control.arm_command.ArmCommand`):
        the command, when connected. May change at any time.
      - ``position_target`` (6, rad): a joint target (clamped into the joint limits of
        the controller plant), used when ``arm_command`` is not connected. With neither
        connected the arm holds (stop).
      - ``panic_in`` (1, optional): the hand servo's ``panic_out`` (a PanicCause code).
      - ``fault`` (1, optional): a non-zero value trips the arm (its code if a known
        PanicCause, else ARM_FAULT); for fault injection.
      - ``panic_reset`` (1, optional): a rising edge through 0.5 clears a trip.

    Output ports (all from discrete state, so they change only at the updates):
      - ``torque_commanded`` (6, N·m): to the arm's actuation input.
      - ``position_commanded`` (6, rad), ``velocity_commanded`` (6, rad/s): the
        jerk-limited joint reference sample.
      - ``torque_saturated`` (6): 1 where the torque was clamped this period, else 0.
      - ``target_reached`` (1): 1 once the reference rests on its goal (the joint target;
        the line's ``distance_m``, or its last followable point when that is nearer; the
        stop point) and every joint is within the position and velocity tolerances of it.
      - ``motion_phase`` (1): a :class:`MotionPhase` code.
      - ``line_progress_m`` (1, m): the arc length s of the reference along the current
        (or last) line.
      - ``line_unreachable`` (1): 1 while the commanded line cannot be followed to
        ``distance_m`` (its reference stops at the last followable point), else 0.
      - ``panic_out`` (1): the PanicCause this arm tripped on itself (latched), else 0.
      - ``panic_cause`` (1): the PanicCause that stopped the arm (its own or the one
        received on ``panic_in``; latched), else 0.
      - ``panic_trip_time_s`` (1, s): the update time of the trip; -1 when not tripped.

    On initialization the reference is set to the measured state (zero acceleration)
    and the torque to the gravity compensation there, so that a resting arm holds still
    from t = 0; the panic latch starts clear.
    """

    def __init__(self, controller_plant, params: PumaControllerParams = PumaControllerParams(), *, X_ET=None):
        super().__init__()
        if controller_plant.num_positions() != NUM_JOINTS or controller_plant.num_velocities() != NUM_JOINTS:
            raise InputError(
                f"controller_plant must have {NUM_JOINTS} positions and velocities (the arm, with any "
                f"payload welded on), got {controller_plant.num_positions()}")
        self.params = params
        self._plant = controller_plant
        self._plant_context = controller_plant.CreateDefaultContext()
        # ruckig planners, kept (PlannerCache); plans themselves keep no state between calls.
        self._planners = PlannerCache()
        self._lower = controller_plant.GetPositionLowerLimits()
        self._upper = controller_plant.GetPositionUpperLimits()
        self._damping = _joint_damping(controller_plant)
        self._kp = np.array(params.kp_Nm_per_rad)
        self._kd = np.array(params.kd_Nm_s_per_rad)
        self._torque_limit = np.array(params.torque_limit_Nm)
        self.X_ET = np.array(rigid_transform_rows(np.eye(4) if X_ET is None else X_ET, "X_ET"))
        margin = line_limit_margin_rad(params)
        self._line_lower, self._line_upper = self._lower + margin, self._upper - margin

        self._state_port = self.DeclareVectorInputPort("state_measured", BasicVector(2 * NUM_JOINTS))
        self._command_port = self.DeclareAbstractInputPort("arm_command", AbstractValue.Make(ArmCommand.stop()))
        self._target_port = self.DeclareVectorInputPort("position_target", BasicVector(NUM_JOINTS))
        self._panic_in_port = self.DeclareVectorInputPort("panic_in", BasicVector(1))
        self._fault_port = self.DeclareVectorInputPort("fault", BasicVector(1))
        self._reset_port = self.DeclareVectorInputPort("panic_reset", BasicVector(1))
        self._groups = {
            name: self.DeclareDiscreteState(size)
            for name, size in (("position", NUM_JOINTS), ("velocity", NUM_JOINTS),
                               ("acceleration", NUM_JOINTS), ("torque", NUM_JOINTS),
                               ("saturated", NUM_JOINTS), ("reached", 1), ("phase", 1),
                               # s (m); ṡ (m/s), s̈ (m/s²) and the line's three limits.
                               ("line_progress", 1), ("line_motion", 5), ("line_unreachable", 1),
                               ("line", 21), ("line_reach", 3 + NUM_JOINTS),
                               ("panic_out", 1), ("panic_cause", 1), ("panic_trip_time", 1),
                               ("panic_reset_input", 1),
                               # How long (s) some joint's torque has been clamped in a row.
                               ("saturated_time", 1))
        }
        for port, group in (("torque_commanded", "torque"), ("position_commanded", "position"),
                            ("velocity_commanded", "velocity"), ("torque_saturated", "saturated"),
                            ("target_reached", "reached"), ("motion_phase", "phase"),
                            ("line_progress_m", "line_progress"), ("line_unreachable", "line_unreachable"),
                            ("panic_out", "panic_out"), ("panic_cause", "panic_cause"),
                            ("panic_trip_time_s", "panic_trip_time")):
            self.DeclareStateOutputPort(port, self._groups[group])
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(params.period_s, 0.0, self._update)

    def stop_time_bound_s(self, line_limits=(DEFAULT_LINE_MAX_SPEED_M_PER_S, DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2,
                                             DEFAULT_LINE_MAX_JERK_M_PER_S3)) -> float:
        """Bound (s) from a trip to the arm at rest, for lines with ``line_limits``
        (speed, acceleration, jerk; default the ArmCommand defaults):
        :func:`~hand_drake.control.arm_panic.arm_stop_time_bound_s`."""
        return arm_stop_time_bound_s(self.params.motion_limits, line_limits, self.params.period_s)

    def _initialize(self, context, discrete_state):
        q, v = self._measured(context)
        reference = KinematicState(
            np.clip(q, self._lower, self._upper),
            np.clip(v, -np.array(self.params.motion_limits.max_velocity),
                    np.array(self.params.motion_limits.max_velocity)),
            np.zeros(NUM_JOINTS))
        for index in self._groups.values():
            discrete_state.get_mutable_vector(index).SetZero()
        self._set(discrete_state, "phase", [MotionPhase.STOP_JOINT])
        self._write_latch(discrete_state, PanicLatch())
        self._write(discrete_state, reference, q, v, reached=False)

    def _update(self, context, discrete_state):
        q, v = self._measured(context)
        previous = KinematicState(self._get(discrete_state, "position"), self._get(discrete_state, "velocity"),
                                  self._get(discrete_state, "acceleration"))
        phase = MotionPhase(int(self._get(discrete_state, "phase")[0]))
        # On a line the reference brakes along the line, whose followable part keeps
        # clear of the limit band; elsewhere it brakes in joint space.
        on_line = phase in (MotionPhase.LINE, MotionPhase.STOP_LINE)
        own_cause = arm_trip_cause(
            self.params.panic_limits, fault=self._optional_input(context, self._fault_port), q=q,
            reference_position=previous.position, reference_velocity=previous.velocity,
            reference_stop_position=previous.position if on_line else self._joint_brake_end(previous),
            saturated_time_s=self._get(discrete_state, "saturated_time")[0],
            lower_rad=self._lower, upper_rad=self._upper)
        latch = self._read_latch(discrete_state).update(
            context.get_time(), own_cause=own_cause, panic_in=self._optional_input(context, self._panic_in_port),
            reset_input=self._optional_input(context, self._reset_port))
        self._write_latch(discrete_state, latch)
        # A tripped arm ignores its commands until reset.
        command = ("stop", None) if latch.tripped else self._command(context)
        reference, phase, at_goal = self._advance(discrete_state, phase, previous, command)
        self._set(discrete_state, "phase", [phase])
        settled = (np.all(np.abs(q - reference.position) <= self.params.position_tolerance_rad)
                   and np.all(np.abs(v) <= self.params.velocity_tolerance_rad_per_s))
        saturated = self._write(discrete_state, reference, q, v, reached=at_goal and settled)
        time_saturated = self._get(discrete_state, "saturated_time")[0] + self.params.period_s if saturated else 0.0
        self._set(discrete_state, "saturated_time", [time_saturated])

    def _command(self, context):
        """("joint", target rad) | ("line", ArmCommand) | ("stop", None)."""
        if self._command_port.HasValue(context):
            command = self._command_port.Eval(context)
            if not isinstance(command, ArmCommand):
                raise InputError(f"arm_command must carry an ArmCommand, got {type(command).__name__}")
            if command.mode == "joint":
                return "joint", np.clip(np.array(command.q_target_rad), self._lower, self._upper)
            return command.mode, (command if command.mode == "line" else None)
        if self._target_port.HasValue(context):
            return "joint", np.clip(self._target_port.Eval(context), self._lower, self._upper)
        return "stop", None

    def _advance(self, xd, phase: MotionPhase, previous: KinematicState, command):
        """The next reference, the phase, and whether the reference rests on its goal."""
        mode, value = command
        if mode == "joint":
            self._set(xd, "line_unreachable", [0.0])
            reference = self._joint_step(previous, value)
            return reference, MotionPhase.JOINT, bool(np.array_equal(reference.position, value)
                                                      and not reference.velocity.any())
        if mode == "stop":
            if phase in (MotionPhase.LINE, MotionPhase.STOP_LINE):
                line, s_state, limits = self._stored_line(xd)
                s_next, reference = self._follow_line(
                    xd, line, previous, s_state, limits,
                    lambda trajectory, state: trajectory.brake_step(state))
                return reference, MotionPhase.STOP_LINE, _at_rest(s_next)
            reference = self._joint_brake(previous)
            return reference, MotionPhase.STOP_JOINT, _at_rest(reference)
        return self._line_step(xd, phase, previous, value)

    def _line_step(self, xd, phase: MotionPhase, previous: KinematicState, command: ArmCommand):
        X_AT_start = command.X_AT_start_matrix
        direction = np.array(command.direction_A)
        geometry = np.r_[X_AT_start[:3, :3].ravel(), X_AT_start[:3, 3], direction]
        if phase in (MotionPhase.LINE_JOIN, MotionPhase.LINE, MotionPhase.STOP_LINE) and np.array_equal(
                self._get(xd, "line")[:_LINE_D.stop], geometry):
            line, s_state, limits = self._stored_line(xd)
            reach = self._read_reach(xd)
        else:
            # A new line; its limits hold until it ends (its reach depends on them).
            limits = command.line_limits
            line = self._make_line(X_AT_start, direction, limits)
            s_state = KinematicState.at_rest([0.0])
            reach = start_reach(line, previous.position)
            if reach is None:
                # The line's start cannot be followed: stay (brake) where the arm is, with
                # no progress along it.
                self._set(xd, "line_unreachable", [1.0])
                self._set(xd, "line_progress", [0.0])
                reference = self._joint_brake(previous)
                return reference, MotionPhase.STOP_JOINT, _at_rest(reference)
            self._set(xd, "line", np.r_[geometry, reach.q_at_scanned_rad])
            self._set(xd, "line_progress", [0.0])
            self._set(xd, "line_motion", np.r_[0.0, 0.0, limits])
            phase = MotionPhase.LINE_JOIN
        reach = extend_reach(line, reach, command.distance_m)
        self._write_reach(xd, reach)
        self._set(xd, "line_unreachable", [float(command.distance_m > reach.reachable_m)])
        if phase == MotionPhase.LINE_JOIN:
            q_start = self._get(xd, "line")[_LINE_Q0]
            reference = self._joint_step(previous, q_start)
            if np.array_equal(reference.position, q_start) and _at_rest(reference):
                phase = MotionPhase.LINE  # on the line's start: along it from the next update
            return reference, phase, False
        goal = min(command.distance_m, reach.reachable_m)
        s_next, reference = self._follow_line(xd, line, previous, s_state, limits,
                                              lambda trajectory, state: trajectory.step(state, [goal]))
        return reference, MotionPhase.LINE, bool(s_next.position[0] == goal and _at_rest(s_next))

    def _follow_line(self, xd, line: CartesianLine, previous: KinematicState, s_state: KinematicState,
                     limits, advance):
        """Advances the arc-length state with ``advance(OnlineTrajectory, state)`` and maps
        it to the joint reference; returns (next arc-length state, joint reference)."""
        speed, acceleration, jerk = limits
        trajectory = self._planners.get_1d(speed, acceleration, jerk, self.params.period_s)
        try:
            s_next = advance(trajectory, s_state)
        except RuntimeError:
            s_next = KinematicState.at_rest(s_state.position)
        joint = joint_reference(line, s_next.position[0], s_next.velocity[0], s_next.acceleration[0],
                                previous.position)
        if joint is None:
            # Not expected inside the scanned reach; never NaN or an exception in the loop.
            s_next, reference = KinematicState.at_rest(s_state.position), KinematicState.at_rest(previous.position)
            self._set(xd, "line_unreachable", [1.0])
        else:
            reference = KinematicState(*joint)
        self._set(xd, "line_progress", s_next.position)
        self._set(xd, "line_motion", np.r_[s_next.velocity, s_next.acceleration, limits])
        return s_next, reference

    def _stored_line(self, xd):
        """(CartesianLine, arc-length state, line limits) of the active line."""
        stored, motion = self._get(xd, "line"), self._get(xd, "line_motion")
        X_AT_start = np.eye(4)
        X_AT_start[:3, :3] = stored[_LINE_R].reshape(3, 3)
        X_AT_start[:3, 3] = stored[_LINE_P]
        limits = tuple(float(x) for x in motion[2:5])
        s_state = KinematicState(self._get(xd, "line_progress"), motion[0:1], motion[1:2])
        return self._make_line(X_AT_start, stored[_LINE_D], limits), s_state, limits

    def _make_line(self, X_AT_start, direction_A, limits) -> CartesianLine:
        return CartesianLine(X_AT_start, direction_A, self.X_ET, self._line_lower, self._line_upper,
                             self.params.motion_limits, limits[0], limits[1])

    def _read_reach(self, xd) -> LineReach:
        x = self._get(xd, "line_reach")
        return LineReach(float(x[0]), float(x[1]), bool(x[2] > 0.5), x[3:])

    def _write_reach(self, xd, reach: LineReach):
        self._set(xd, "line_reach", np.r_[reach.scanned_m, reach.reachable_m, float(reach.boundary_found),
                                          reach.q_at_scanned_rad])

    def _joint_step(self, previous: KinematicState, target) -> KinematicState:
        try:
            return self._joint_planner().step(previous, target)
        except RuntimeError:
            return KinematicState.at_rest(previous.position)  # never an exception in the loop

    def _joint_brake(self, previous: KinematicState) -> KinematicState:
        try:
            return self._joint_planner().brake_step(previous)
        except RuntimeError:
            return KinematicState.at_rest(previous.position)

    def _joint_brake_end(self, previous: KinematicState) -> np.ndarray:
        """Where the time-optimal joint-space brake from ``previous`` comes to rest (rad)."""
        if not previous.velocity.any() and not previous.acceleration.any():
            return previous.position
        try:
            trajectory = self._joint_planner().plan_brake(previous)
        except RuntimeError:
            return previous.position
        return np.array(trajectory.at_time(trajectory.duration)[0])

    def _joint_planner(self):
        return self._planners.get(self.params.motion_limits, self.params.period_s)

    def _read_latch(self, xd) -> PanicLatch:
        value = {name: self._get(xd, name)[0]
                 for name in ("panic_out", "panic_cause", "panic_trip_time", "panic_reset_input")}
        return PanicLatch(PanicCause(int(value["panic_out"])), PanicCause(int(value["panic_cause"])),
                          float(value["panic_trip_time"]), float(value["panic_reset_input"]))

    def _write_latch(self, xd, latch: PanicLatch):
        for name, value in (("panic_out", latch.own_cause), ("panic_cause", latch.cause),
                            ("panic_trip_time", latch.trip_time_s), ("panic_reset_input", latch.reset_input)):
            self._set(xd, name, [float(value)])

    def _write(self, discrete_state, reference: KinematicState, q, v, *, reached: bool) -> bool:
        """Writes the reference and the torque of the control law; returns whether the
        torque was clamped on some joint."""
        plant, plant_context = self._plant, self._plant_context
        plant.SetPositions(plant_context, q)
        gravity = plant.CalcGravityGeneralizedForces(plant_context)
        mass_matrix = plant.CalcMassMatrix(plant_context)
        torque = (-gravity + mass_matrix @ reference.acceleration + self._damping * reference.velocity
                  + self._kp * (reference.position - q) + self._kd * (reference.velocity - v))
        clamped = np.clip(torque, -self._torque_limit, self._torque_limit)
        saturated = clamped != torque
        for name, value in (("position", reference.position), ("velocity", reference.velocity),
                            ("acceleration", reference.acceleration), ("torque", clamped),
                            ("saturated", saturated.astype(float)),
                            ("reached", [1.0 if reached else 0.0])):
            self._set(discrete_state, name, value)
        return bool(saturated.any())

    def _get(self, discrete_state, name: str) -> np.ndarray:
        return discrete_state.get_vector(self._groups[name]).CopyToVector()

    def _set(self, discrete_state, name: str, value):
        discrete_state.get_mutable_vector(self._groups[name]).SetFromVector(np.asarray(value, dtype=float))

    def _measured(self, context):
        x = self._state_port.Eval(context)
        return x[:NUM_JOINTS], x[NUM_JOINTS:]

    @staticmethod
    def _optional_input(context, port) -> float:
        """The value of an optional 1-vector input, 0 when it is not connected."""
        return float(port.Eval(context)[0]) if port.HasValue(context) else 0.0


def _at_rest(state: KinematicState) -> bool:
    return not state.velocity.any() and not state.acceleration.any()


def _joint_damping(plant) -> np.ndarray:
    """Viscous damping (N·m·s/rad) of each velocity of ``plant``, from its joints."""
    damping = np.zeros(plant.num_velocities())
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        if joint.num_velocities() > 0:
            start = joint.velocity_start()
            damping[start:start + joint.num_velocities()] = joint.default_damping_vector()
    return damping
