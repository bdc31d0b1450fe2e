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

Discrete state: one group per output port and one "memory" group
(:mod:`hand_drake.control.puma_controller_memory`), which an update reads once and writes
once; a tick's result depends on its state and inputs alone (the ``puma_tick`` benchmark
replays recorded ticks and checks it). The reference logic is
:class:`~hand_drake.control.puma_reference.PumaReference`.

The torque is held until the next update (zero-order hold, as on the real controller).
All discrete updates at a tick see the pre-tick outputs, so the plant starts applying a
torque one plant step (0.875 ms) after the state it was computed from, like a digital
servo's computation delay. The reference computed at a tick is that tick's set-point
(the update at t = 0 already advances the trajectory by one period).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.tree import JointIndex
from pydrake.systems.framework import BasicVector, LeafSystem

from hand_drake.control import puma_controller_memory as mem
from hand_drake.control.arm_command import (DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2, DEFAULT_LINE_MAX_JERK_M_PER_S3,
                                            DEFAULT_LINE_MAX_SPEED_M_PER_S, ArmCommand)
from hand_drake.control.arm_panic import arm_stop_time_bound_s, arm_trip_cause
from hand_drake.control.panic import PanicCause, PanicLatch, same_float
from hand_drake.control.puma_controller_params import NUM_JOINTS, PumaControllerParams, line_limit_margin_rad
from hand_drake.control.puma_reference import MotionPhase, PumaReference
from hand_drake.control.trajectories import KinematicState
from hand_drake.errors import InputError
from hand_drake.params.rates import MachineClock
from hand_drake.transforms import rigid_transform_rows

__all__ = ["MotionPhase", "PumaController"]

# Output port -> the state group behind it (each mirrored in the memory but the torque).
_OUTPUT_GROUPS = (("torque_commanded", "torque"), ("position_commanded", "position"),
                  ("velocity_commanded", "velocity"), ("torque_saturated", "saturated"),
                  ("target_reached", "reached"), ("motion_phase", "phase"),
                  ("line_progress_m", "line_progress"), ("line_unreachable", "line_unreachable"),
                  ("panic_out", "panic_out"), ("panic_cause", "panic_cause"),
                  ("panic_trip_time_s", "panic_trip_time"))
# Mirrored groups written at every update (they change while the arm moves); the others
# only when their value changed.
_ALWAYS_WRITTEN = ("position", "velocity", "saturated")


# MotionPhase by code.
_PHASES = tuple(MotionPhase(code) for code in range(max(MotionPhase) + 1))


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

    def __init__(self, controller_plant, params: PumaControllerParams = PumaControllerParams(), *, X_ET=None,
                 clock: MachineClock | None = None):
        """``clock`` (:class:`~hand_drake.params.rates.MachineClock`, default the nominal
        ``params.period_s`` from t = 0) is when the updates run: a free-running machine's
        own phase and tick period (:mod:`hand_drake.station.clocks`). The control law
        computes with the nominal period."""
        super().__init__()
        clock = MachineClock(params.period_s) if clock is None else clock
        if clock.period_s != params.period_s or clock.offset_s < 0.0 or clock.tick_period_s <= 0.0:
            raise InputError(f"PUMA controller clock must have the nominal period {params.period_s!r} s and a "
                             f"non-negative offset, got {clock!r}")
        if controller_plant.num_positions() != NUM_JOINTS or controller_plant.num_velocities() != NUM_JOINTS:
            raise InputError(
                f"controller_plant must have {NUM_JOINTS} positions and velocities (the arm, with any "
                f"payload welded on), got {controller_plant.num_positions()}")
        self.params = params
        self._plant = controller_plant
        self._plant_context = controller_plant.CreateDefaultContext()
        self._lower = controller_plant.GetPositionLowerLimits()
        self._upper = controller_plant.GetPositionUpperLimits()
        # (B, Kp, Kd, τ_max) per joint as floats, for the control law.
        self._gains = tuple(np.asarray(x, dtype=float).tolist()
                            for x in (_joint_damping(controller_plant), params.kp_Nm_per_rad, params.kd_Nm_s_per_rad,
                                      params.torque_limit_Nm))
        self._max_velocity = np.array(params.motion_limits.max_velocity)
        self.X_ET = np.array(rigid_transform_rows(np.eye(4) if X_ET is None else X_ET, "X_ET"))
        margin = line_limit_margin_rad(params)
        self._reference = PumaReference(params, self.X_ET, self._lower + margin, self._upper - margin)
        # The last joint command and its clamped target (a pure function of the command).
        self._joint_command, self._joint_target = None, None

        self._state_port = self.DeclareVectorInputPort("state_measured", BasicVector(2 * NUM_JOINTS))
        self._command_port = self.DeclareAbstractInputPort("arm_command", AbstractValue.Make(ArmCommand.stop()))
        self._target_port = self.DeclareVectorInputPort("position_target", BasicVector(NUM_JOINTS))
        self._panic_in_port = self.DeclareVectorInputPort("panic_in", BasicVector(1))
        self._fault_port = self.DeclareVectorInputPort("fault", BasicVector(1))
        self._reset_port = self.DeclareVectorInputPort("panic_reset", BasicVector(1))
        sizes = {"torque": NUM_JOINTS, **{name: part.stop - part.start for name, part in mem.MIRRORED_OUTPUTS.items()}}
        self._groups = {group: self.DeclareDiscreteState(sizes[group]) for _, group in _OUTPUT_GROUPS}
        self._memory = self.DeclareDiscreteState(mem.SIZE)
        self._memory_index, self._torque_index = int(self._memory), int(self._groups["torque"])
        self._mirrors = tuple((int(self._groups[name]), part) for name, part in mem.MIRRORED_OUTPUTS.items())
        for port, group in _OUTPUT_GROUPS:
            self.DeclareStateOutputPort(port, self._groups[group])
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(clock.tick_period_s, clock.offset_s, self._update)

    def stop_time_bound_s(self, line_limits=(DEFAULT_LINE_MAX_SPEED_M_PER_S, DEFAULT_LINE_MAX_ACCELERATION_M_PER_S2,
                                             DEFAULT_LINE_MAX_JERK_M_PER_S3)) -> float:
        """Bound (s) from a trip to the arm at rest, for lines with ``line_limits``
        (speed, acceleration, jerk; default the ArmCommand defaults):
        :func:`~hand_drake.control.arm_panic.arm_stop_time_bound_s`."""
        return arm_stop_time_bound_s(self.params.motion_limits, line_limits, self.params.period_s)

    def _initialize(self, context, discrete_state):
        q, v = self._measured(context)
        reference = KinematicState(np.clip(q, self._lower, self._upper),
                                   np.clip(v, -self._max_velocity, self._max_velocity), np.zeros(NUM_JOINTS))
        m = np.zeros(mem.SIZE)
        m[mem.PHASE] = MotionPhase.STOP_JOINT
        self._write_latch(m, PanicLatch())
        torque, _ = self._control(m, reference, q, v, reached=False)
        self._store(discrete_state, m, None, torque)

    def _update(self, context, discrete_state):
        q, v = self._measured(context)
        m0 = discrete_state.get_value(self._memory_index).copy()
        m = m0.copy()
        previous = KinematicState(m[mem.POSITION].copy(), m[mem.VELOCITY].copy(), m[mem.ACCELERATION].copy())
        phase = _PHASES[int(m[mem.PHASE])]
        # On a line the reference brakes along the line, whose followable part keeps
        # clear of the limit band; elsewhere it brakes in joint space.
        on_line = phase in (MotionPhase.LINE, MotionPhase.STOP_LINE)
        own_cause = arm_trip_cause(
            self.params.panic_limits, fault=self._optional_input(context, self._fault_port), q=q,
            reference_position=previous.position, reference_velocity=previous.velocity,
            reference_stop_position=previous.position if on_line else self._reference.joint_brake_end(previous),
            saturated_time_s=m[mem.SATURATED_TIME], lower_rad=self._lower, upper_rad=self._upper)
        panic_in = self._optional_input(context, self._panic_in_port)
        reset_input = self._optional_input(context, self._reset_port)
        if (own_cause == PanicCause.NONE and panic_in == 0.0 and m[mem.PANIC_CAUSE] == 0.0
                and same_float(reset_input, float(m[mem.PANIC_RESET_INPUT]))):
            # Not tripped, nothing to trip on, the reset input as it was: the latch (and
            # its part of the memory) stays as it is (PanicLatch.update returns it).
            tripped = False
        else:
            latch = self._read_latch(m).update(context.get_time(), own_cause=own_cause, panic_in=panic_in,
                                               reset_input=reset_input)
            self._write_latch(m, latch)
            tripped = latch.tripped
        # A tripped arm ignores its commands until reset.
        mode, value = ("stop", None) if tripped else self._command(context)
        reference, phase, at_goal = self._reference.advance(m, phase, previous, mode, value)
        m[mem.PHASE] = phase
        tolerance, speed_tolerance = self.params.position_tolerance_rad, self.params.velocity_tolerance_rad_per_s
        settled = (all(abs(a - b) <= tolerance for a, b in zip(q.tolist(), reference.position.tolist()))
                   and all(abs(x) <= speed_tolerance for x in v.tolist()))
        torque, saturated = self._control(m, reference, q, v, reached=at_goal and settled)
        m[mem.SATURATED_TIME] = m0[mem.SATURATED_TIME] + self.params.period_s if saturated else 0.0
        self._store(discrete_state, m, m0, torque)

    def _command(self, context):
        """("joint", target rad) | ("line", ArmCommand) | ("stop", None)."""
        if self._command_port.HasValue(context):
            command = self._command_port.Eval(context)
            if not isinstance(command, ArmCommand):
                raise InputError(f"arm_command must carry an ArmCommand, got {type(command).__name__}")
            if command.mode == "joint":
                last = self._joint_command
                # The same command (or the station's copy of it, sharing its tuple) comes
                # back every period.
                if command is not last and (last is None or command.q_target_rad is not last.q_target_rad):
                    target = np.clip(np.array(command.q_target_rad), self._lower, self._upper)
                    self._joint_target = target
                self._joint_command = command
                return "joint", self._joint_target.copy()
            return command.mode, (command if command.mode == "line" else None)
        if self._target_port.HasValue(context):
            return "joint", np.clip(self._target_port.Eval(context), self._lower, self._upper)
        return "stop", None

    def _read_latch(self, m) -> PanicLatch:
        return PanicLatch(PanicCause(int(m[mem.PANIC_OUT])), PanicCause(int(m[mem.PANIC_CAUSE])),
                          float(m[mem.PANIC_TRIP_TIME]), float(m[mem.PANIC_RESET_INPUT]))

    @staticmethod
    def _write_latch(m, latch: PanicLatch):
        m[mem.PANIC_OUT], m[mem.PANIC_CAUSE] = float(latch.own_cause), float(latch.cause)
        m[mem.PANIC_TRIP_TIME], m[mem.PANIC_RESET_INPUT] = float(latch.trip_time_s), float(latch.reset_input)

    def _control(self, m, reference: KinematicState, q, v, *, reached: bool) -> tuple:
        """(the torque of the control law, clamped; whether a joint was clamped); writes
        the reference, the clamped joints and ``reached`` into the memory ``m``."""
        plant, plant_context = self._plant, self._plant_context
        position, velocity, acceleration = reference.position, reference.velocity, reference.acceleration
        plant.SetPositions(plant_context, q)
        gravity = plant.CalcGravityGeneralizedForces(plant_context).tolist()
        inertial = (plant.CalcMassMatrix(plant_context) @ acceleration).tolist()
        # τ = -τ_g + M a_ref + B v_ref + Kp (q_ref - q) + Kd (v_ref - v), clamped: element-wise
        # in floats, in numpy's order.
        damping, kp, kd, limits = self._gains
        torque = [-g + Ma + b * v_ref + p * (q_ref - qi) + d * (v_ref - vi) for g, Ma, b, p, d, q_ref, v_ref, qi, vi in
                  zip(gravity, inertial, damping, kp, kd, position.tolist(), velocity.tolist(), q.tolist(), v.tolist())]
        clamped = [min(max(tau, -limit), limit) for tau, limit in zip(torque, limits)]
        m[mem.REFERENCE] = np.concatenate((position, velocity, acceleration))
        saturated = [1.0 if c != t else 0.0 for c, t in zip(clamped, torque)]
        m[mem.SATURATED] = saturated
        m[mem.REACHED] = 1.0 if reached else 0.0
        return np.array(clamped), 1.0 in saturated

    def _store(self, discrete_state, m, m0, torque):
        """Writes the memory ``m``, the torque, and the output groups whose mirrored value
        differs from the memory before the update ``m0`` (all of them when None)."""
        discrete_state.set_value(self._memory_index, m)
        discrete_state.set_value(self._torque_index, torque)
        for (index, part), name in zip(self._mirrors, mem.MIRRORED_OUTPUTS):
            if m0 is None or name in _ALWAYS_WRITTEN or m[part.start] != m0[part.start]:
                discrete_state.set_value(index, m[part])

    def _measured(self, context):
        x = self._state_port.Eval(context)
        return x[:NUM_JOINTS], x[NUM_JOINTS:]

    @staticmethod
    def _optional_input(context, port) -> float:
        """The value of an optional 1-vector input, 0 when it is not connected."""
        return float(port.Eval(context)[0]) if port.HasValue(context) else 0.0


def _joint_damping(plant) -> np.ndarray:
    """Viscous damping (N·m·s/rad) of each velocity of ``plant``, from its joints."""
    damping = np.zeros(plant.num_velocities())
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        if joint.num_velocities() > 0:
            start = joint.velocity_start()
            damping[start:start + joint.num_velocities()] = joint.default_damping_vector()
    return damping
