"""The PUMA 560 on the floor under its 7 ms joint controller: build, move, measure.

:func:`build_arm_diagram` builds the arm bench from the station's parts
(:mod:`hand_drake.station.parts`); :func:`run_arm_move` simulates one joint-space move
with it and returns an :class:`ArmMoveResult`.

Exported diagram ports (``puma.*``):

====================================  ======  =============================================
``puma.position_target`` (input)      6       joint target, rad
``puma.state_measured``               12      q (rad), v (rad/s) of the simulated arm
``puma.position_commanded``           6       controller reference sample, rad
``puma.velocity_commanded``           6       rad/s
``puma.torque_commanded``             6       N·m (clamped)
``puma.torque_saturated``             6       1 where clamped
``puma.target_reached``               1       1 once at rest on the target
====================================  ======  =============================================
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from hand_drake.control.puma_controller_params import PumaControllerParams
from hand_drake.control.trajectories import KinematicState, OnlineTrajectory
from hand_drake.errors import InputError
from hand_drake.params.rates import Rates
from hand_drake.puma.joint_targets import validate_joint_target
from hand_drake.puma.model import add_puma560
from hand_drake.puma.named_poses import named_pose
from hand_drake.station.parts import add_discrete_plant, add_floor, add_puma_controller
from hand_drake.visualization import add_meshcat_visualizer

# Settling: every joint within this of the target from then on (rad).
SETTLE_TOLERANCE_RAD = 1e-3
# Simulated time added after the planned trajectory ends, for settling (s).
SETTLE_MARGIN_S = 0.75


@dataclass
class ArmDiagram:
    """Handles into a built arm diagram."""

    diagram: object
    plant: object
    scene_graph: object
    model: object
    controller: object
    state_log: object  # VectorLogSink of the arm state, every controller period
    command_log: object  # VectorLogSink of position_commanded
    saturation_log: object  # VectorLogSink of torque_saturated
    visualizer: object = None  # MeshcatVisualizer, when built with a Meshcat


def build_arm_diagram(*, meshcat=None, controller_params=None, rates: Rates = Rates(), payload=None) -> ArmDiagram:
    """PUMA 560 welded at ``puma_base`` = world origin on a floor, in a discrete
    MultibodyPlant (SAP, "similar" contact, ``rates.plant_time_step_s``), with the 7 ms
    :class:`~hand_drake.control.puma_controller.PumaController` closing the loop.

    ``payload`` (SpatialInertia about the flange) is given to the controller's model only.
    With ``meshcat``, adds the illustration visualizer.
    """
    from pydrake.multibody.plant import CoulombFriction
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput

    params = PumaControllerParams() if controller_params is None else controller_params
    if abs(params.period_s / rates.plant_time_step_s - round(params.period_s / rates.plant_time_step_s)) > 1e-9:
        raise InputError(f"controller period {params.period_s} s must be a multiple of the plant step "
                         f"{rates.plant_time_step_s} s")
    builder = DiagramBuilder()
    plant, scene_graph = add_discrete_plant(builder, time_step_s=rates.plant_time_step_s)
    add_floor(plant, CoulombFriction(0.8, 0.6))
    model = add_puma560(plant)
    plant.Finalize()
    controller, _ = add_puma_controller(builder, plant, model, payload=payload, params=params)
    builder.ExportInput(controller.GetInputPort("position_target"), "puma.position_target")
    builder.ExportOutput(plant.get_state_output_port(model), "puma.state_measured")
    for name in ("position_commanded", "velocity_commanded", "torque_commanded", "torque_saturated",
                 "target_reached"):
        builder.ExportOutput(controller.GetOutputPort(name), f"puma.{name}")

    period = params.period_s
    state_log = LogVectorOutput(plant.get_state_output_port(model), builder, period)
    command_log = LogVectorOutput(controller.GetOutputPort("position_commanded"), builder, period)
    saturation_log = LogVectorOutput(controller.GetOutputPort("torque_saturated"), builder, period)
    for log, name in ((state_log, "puma_state_log"), (command_log, "puma_command_log"),
                      (saturation_log, "puma_saturation_log")):
        log.set_name(name)

    visualizer = None
    if meshcat is not None:
        visualizer = add_meshcat_visualizer(builder, scene_graph, meshcat)
    diagram = builder.Build()
    diagram.set_name("puma_arm")
    return ArmDiagram(diagram, plant, scene_graph, model, controller, state_log, command_log,
                      saturation_log, visualizer)


@dataclass(frozen=True)
class ArmMoveResult:
    """What one move did; angles in rad, times in s."""

    q_initial_rad: tuple
    q_target_rad: tuple
    q_final_rad: tuple
    final_joint_error_rad: tuple  # q_final - q_target
    max_tracking_error_rad: float  # max over controller ticks and joints of |q - reference|
    settle_time_s: float | None  # from then on every joint within SETTLE_TOLERANCE_RAD; None: never
    target_reached: bool  # the controller's flag at the end
    torque_saturated: bool  # any joint clamped at any logged instant
    planned_duration_s: float  # the jerk-limited trajectory's length
    sim_time_s: float
    wall_time_s: float

    @classmethod
    def measured(cls, q_initial, q_target, q_final, tracking_and_settle_s: tuple, **outcome) -> "ArmMoveResult":
        """The result of a move from ``q_initial`` to ``q_target`` that ended at ``q_final``
        (6 angles each, rad), with ``tracking_and_settle_s`` as :func:`tracking_and_settle`
        returns it; ``outcome`` gives the remaining fields (target_reached,
        torque_saturated, planned_duration_s, sim_time_s, wall_time_s)."""
        q_final = np.asarray(q_final)
        tracking, settle = tracking_and_settle_s
        return cls(q_initial_rad=tuple(float(x) for x in q_initial), q_target_rad=tuple(float(x) for x in q_target),
                   q_final_rad=tuple(float(x) for x in q_final),
                   final_joint_error_rad=tuple(float(x) for x in q_final - q_target),
                   max_tracking_error_rad=tracking, settle_time_s=settle, **outcome)

    @property
    def max_final_joint_error_rad(self) -> float:
        return float(np.max(np.abs(self.final_joint_error_rad)))

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s

    def as_report(self) -> dict:
        return {
            "q_initial_rad": list(self.q_initial_rad),
            "q_target_rad": list(self.q_target_rad),
            "q_final_rad": list(self.q_final_rad),
            "final_joint_error_rad": list(self.final_joint_error_rad),
            "max_final_joint_error_rad": self.max_final_joint_error_rad,
            "max_tracking_error_rad": self.max_tracking_error_rad,
            "settle_tolerance_rad": SETTLE_TOLERANCE_RAD,
            "settle_time_s": self.settle_time_s,
            "target_reached": self.target_reached,
            "torque_saturated": self.torque_saturated,
            "planned_duration_s": self.planned_duration_s,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "real_time_factor": self.real_time_factor,
        }


def planned_duration_s(q_initial, q_target, controller_params=None) -> float:
    """Length (s) of the controller's jerk-limited move from rest at ``q_initial``."""
    params = PumaControllerParams() if controller_params is None else controller_params
    trajectory = OnlineTrajectory(params.motion_limits, params.period_s)
    return trajectory.time_to_target(KinematicState.at_rest(q_initial), q_target)


def run_arm_move(q_target, *, q_initial=None, duration_s: float | None = None, meshcat=None,
                 record: bool = False, realtime_rate: float = 0.0, controller_params=None):
    """Simulates a move from rest at ``q_initial`` (default ``qz``) to ``q_target`` (rad).

    ``duration_s`` defaults to the planned trajectory plus ``SETTLE_MARGIN_S``. With
    ``meshcat`` the arm is drawn; ``record`` also records it (publish it with
    :func:`hand_drake.visualization.write_static_html`). Returns ``(ArmMoveResult,
    ArmDiagram)``.
    """
    from pydrake.systems.analysis import Simulator

    q_target = validate_joint_target(q_target, name="target")
    q_initial = validate_joint_target(named_pose("qz") if q_initial is None else q_initial, name="initial")
    planned = planned_duration_s(q_initial, q_target, controller_params)
    if duration_s is None:
        duration_s = planned + SETTLE_MARGIN_S
    if not (np.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"duration must be finite and > 0 s, got {duration_s!r}")

    arm = build_arm_diagram(meshcat=meshcat, controller_params=controller_params)
    simulator = Simulator(arm.diagram)
    context = simulator.get_mutable_context()
    arm.plant.SetPositions(arm.plant.GetMyMutableContextFromRoot(context), arm.model, q_initial)
    arm.diagram.GetInputPort("puma.position_target").FixValue(context, q_target)
    simulator.set_target_realtime_rate(realtime_rate)
    if record and arm.visualizer is not None:
        arm.visualizer.StartRecording()
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    wall = time.perf_counter() - start
    return _measure(arm, context, q_initial, q_target, planned, duration_s, wall), arm


def tracking_and_settle(t, q, q_commanded, q_target) -> tuple:
    """From logged samples — times ``t`` (s), joint angles ``q`` and commanded references
    ``q_commanded`` (rows per sample, rad) — the largest tracking error (rad) and the time
    (s) from which every joint stays within SETTLE_TOLERANCE_RAD of ``q_target`` (None if
    the last sample is outside it)."""
    # A log publishes before the discrete updates at its instant, so the command logged at
    # t_{k+1} is the reference the controller computed (and aimed at) at tick t_k.
    n = min(len(q), len(q_commanded) - 1)
    tracking = float(np.max(np.abs(q[:n] - q_commanded[1:n + 1]))) if n > 0 else 0.0
    outside = np.any(np.abs(q - q_target) > SETTLE_TOLERANCE_RAD, axis=1)
    if not len(outside) or outside[-1]:
        return tracking, None
    last_outside = np.flatnonzero(outside)
    return tracking, float(t[last_outside[-1] + 1]) if last_outside.size else float(t[0])


def _measure(arm: ArmDiagram, context, q_initial, q_target, planned, duration_s, wall) -> ArmMoveResult:
    states = arm.state_log.FindLog(context)
    saturation = arm.saturation_log.FindLog(context)
    tracking = tracking_and_settle(states.sample_times(), states.data()[:6].T,
                                   arm.command_log.FindLog(context).data().T, q_target)
    q_final = arm.plant.GetPositions(arm.plant.GetMyContextFromRoot(context), arm.model)
    reached = bool(arm.diagram.GetOutputPort("puma.target_reached").Eval(context)[0] > 0.5)
    return ArmMoveResult.measured(q_initial, q_target, q_final, tracking, target_reached=reached,
                                  torque_saturated=bool(np.any(saturation.data() > 0.5)),
                                  planned_duration_s=float(planned), sim_time_s=float(duration_s),
                                  wall_time_s=float(wall))
