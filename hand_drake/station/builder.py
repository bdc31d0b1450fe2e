"""The station builder: one typed :class:`~hand_drake.station.scenario.Scenario` in, one
Drake Diagram out.

One MultibodyPlant (:mod:`hand_drake.station.station_plant`) holds the PUMA 560 on the
floor, the UPenn Hand welded to its flange (``hand_mount`` = ``puma_flange``), a table (and a
stand for small objects) and the object.
Around it, at the rates of App. C, sub-diagrams that mirror the blocks of Fig. 27 (their
names, :func:`block_names`, carry the scenario's rates):

* ``hand`` (the UPenn Hand and its PC/AT): the hand's drives (worm gears + breakaway
  clutches, every plant step), its primary sensors and the 1.75 ms hand servo
  (:func:`hand_drake.station.hand_systems.add_hand_systems`);
* ``puma_controller``: the 7 ms PUMA controller (gravity compensation from a model of the
  arm carrying the hand), commanded by the supervisor's ``arm_command``;
* ``supervisor`` (the VAXstation, RCCL + HCCL): the 28 ms supervisor running the grasp
  program;
* ``secondary_sensors``: the tactile arrays and fingertip force/moment sensors, at the
  supervisor rate;
* ``loggers``: VectorLogSinks of every controller's commanded and measured signals.

Each machine ticks on its :class:`~hand_drake.params.rates.MachineClock`
(:mod:`hand_drake.station.clocks`): phase-locked by default, or with ``rates: {free_running:
true}`` each on a seeded phase and rate of its own, the supervisor's commands then reaching
the hand servo and the PUMA controller through a buffer each (a ``ZeroOrderHold`` on the
receiver's clock: App. C's "all communication is buffered"). Every signal that crosses from
one machine to another leaves its sender from state, so no machine sees another's value of
the same tick.

Between them, at the top level beside the plant and its SceneGraph: the panic line between
the hand servo and the PUMA controller (App. C); the scenario's faults, spliced in last
(:mod:`hand_drake.station.faults`; the encoder and motor faults inside the hand's
sub-diagram); Meshcat (optional) with contact forces.

Exported ports are prefixed by subsystem: ``puma.*``, ``hand.*``, ``supervisor.*``, ``plant.*``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hand_drake.control.puma_controller_params import PumaControllerParams
from hand_drake.grasp.approach import X_EH
from hand_drake.grasp.object_estimate import ObjectEstimate
from hand_drake.grasp.operator import operator_program
from hand_drake.grasp.sequencer import Sequencer
from hand_drake.grasp.setup import GraspSetup
from hand_drake.grasp.supervisor import Supervisor
from hand_drake.hand.breakaway_clutch import check_break_torque
from hand_drake.hand.soft_fingertip_torsion import add_soft_fingertip_torsion
from hand_drake.params.hand_servo import HandServoParams
from hand_drake.params.upenn_hand import UPennHandParams, grasp_mode_palm_angle
from hand_drake.puma.named_poses import named_pose
from hand_drake.sensors.imperfections import ForceTorqueNoise, TaxelImperfection
from hand_drake.sensors.upenn_hand_sensors import add_upenn_hand_sensors
from hand_drake.station.clocks import StationClocks, station_clocks
from hand_drake.station.command_links import connect_commands, latch_buffers
from hand_drake.station.faults import apply_faults, apply_hand_faults
from hand_drake.station.hand_state_display import add_hand_state_display, label_pose_W
from hand_drake.station.hand_systems import add_hand_systems
from hand_drake.station.parts import add_block, add_puma_controller
from hand_drake.station.scenario import Scenario
from hand_drake.station.station_plant import add_station_plant
from hand_drake.visualization import add_meshcat_visualizer

@dataclass
class Station:
    """Handles into a built station."""

    scenario: Scenario
    diagram: object
    plant: object
    scene_graph: object
    puma: object  # model instance
    hand: object  # UPennHandModel
    hand_systems: object
    puma_controller: object
    supervisor: object
    sensors: dict
    object_body: object | None
    object_spec: object | None
    X_WO_initial: object | None
    mode: str
    break_torque_Nm: float
    q_arm_initial: np.ndarray
    loggers: dict = field(default_factory=dict)
    meshcat: object = None
    visualizer: object = None
    faults: dict = field(default_factory=dict)  # systems injecting scenario.faults, by fault
    blocks: dict = field(default_factory=dict)  # the Fig. 27 sub-diagrams by role (block_names' keys)
    clocks: StationClocks | None = None  # every machine's clock
    buffers: dict = field(default_factory=dict)  # free-running: the command buffers, by signal
    hand_state_display: object = None  # HandStateDisplay, with scenario.visualization.show_hand_state

    def create_simulator(self):
        """A Simulator with the initial conditions of the scenario applied."""
        from pydrake.systems.analysis import Simulator

        simulator = Simulator(self.diagram)
        self.set_initial_conditions(simulator.get_mutable_context())
        return simulator

    def set_initial_conditions(self, root_context) -> None:
        plant_context = self.plant.GetMyMutableContextFromRoot(root_context)
        self.plant.SetPositions(plant_context, self.puma, self.q_arm_initial)
        if self.object_body is not None:
            self.plant.SetFreeBodyPose(plant_context, self.object_body, self.X_WO_initial)
        self.hand_systems.match_plant(self.hand, root_context)
        self.hand_systems.set_break_torques(root_context, self.break_torque_Nm)
        latch_buffers(self.buffers, root_context)  # they hold the supervisor's first commands from t = 0


def block_names(rates) -> dict:
    """The name of each Fig. 27 sub-diagram of the station, by role, at ``rates``
    (a :class:`~hand_drake.station.scenario.Scenario`'s ``rates``)."""
    def ms(period_s):
        return f"{period_s * 1e3:g} ms"

    return {
        "hand": f"hand (drives, primary sensors, PC/AT servo {ms(rates.hand_servo_period_s)})",
        "puma_controller": f"PUMA controller {ms(rates.puma_controller_period_s)}",
        "supervisor": f"VAXstation supervisor (RCCL + HCCL) {ms(rates.supervisor_period_s)}",
        "secondary_sensors": f"secondary sensors (tactile arrays, fingertip F/T {ms(rates.supervisor_period_s)})",
        "loggers": "loggers",
    }


def _soft_fingertip_torsion_on(setting, setup: GraspSetup) -> bool:
    """Whether the station models the fingertips' torsional friction: ``plant.soft_fingertip_torsion``
    true or false, or "fingertip_grips": when the mode grips the object by the fingertips."""
    if setting == "fingertip_grips":
        return setup.behaviour.grip == "fingertip"
    return bool(setting)


def build_station(scenario: Scenario, meshcat=None, *, operator: bool = False) -> Station:
    """Builds the station for ``scenario``; ``meshcat`` (a pydrake Meshcat) adds the viewer.
    ``operator`` (the bench): the supervisor runs the operator's program around the
    scenario's (:mod:`hand_drake.grasp.operator`) and the station exports its
    ``supervisor.operator_request`` input."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    hand_params = UPennHandParams()
    spec = scenario.object_spec()
    mode = scenario.hand.mode or spec.default_mode
    grasp_mode_palm_angle(mode)
    break_torque = _default_break_torque(spec) if scenario.hand.break_torque_Nm is None else scenario.hand.break_torque_Nm
    check_break_torque(hand_params, break_torque)
    q_arm_initial = named_pose(scenario.arm.initial_pose)

    builder = DiagramBuilder()
    physics = add_station_plant(builder, scenario, spec, mode)
    plant, scene_graph, puma, hand = physics.plant, physics.scene_graph, physics.puma, physics.hand
    object_body, X_WO, support_z = physics.object_body, physics.X_WO_initial, physics.support_z

    names = block_names(scenario.rates)
    clocks = station_clocks(scenario.rates, scenario.seed)
    # Drives, primary sensors and the 1.75 ms servo, with the hand's faults spliced in
    # between them; the hand instance is driven through the in-plant PD only.
    servo_params = HandServoParams(period_s=scenario.rates.hand_servo_period_s)
    imperfect = scenario.sensors.effective()  # the scenario's sensor model (none with sensors.ideal)
    hand_systems = add_hand_systems(builder, plant, hand, servo_params=servo_params, break_torque_Nm=break_torque,
                                    potentiometer_resolution_rad=imperfect.potentiometer_resolution_rad,
                                    potentiometer_noise_std_rad=imperfect.potentiometer_noise_std_rad,
                                    tendon_resolution_Nm=imperfect.tendon_resolution_Nm,
                                    tendon_noise_std_Nm=imperfect.tendon_noise_std_Nm,
                                    tendon_offset_std_Nm=imperfect.tendon_offset_std_Nm, noise_seed=scenario.seed,
                                    break_torque_calibration_error=scenario.hand.break_torque_calibration_error,
                                    name=names["hand"],
                                    zero_feedforward=True,
                                    splice=lambda inner, leaves: apply_hand_faults(inner, scenario, leaves),
                                    sensor_clock=clocks.hand_sensors, servo_clock=clocks.hand_servo)
    # The 7 ms PUMA controller, whose model of the arm carries the hand.
    payload = _hand_payload(plant, hand)
    arm_controller, controller = add_puma_controller(
        builder, plant, puma, payload=payload,
        params=PumaControllerParams(period_s=scenario.rates.puma_controller_period_s), X_ET=X_EH(hand_params),
        block_name=names["puma_controller"], clock=clocks.puma_controller)  # the block's ports are the leaf's

    # Their noise streams: the seed + 2 (the potentiometers draw from the seed, the tendon
    # sensors from + 1, the encoder-noise fault from + 7), each sensor keyed by its name.
    sensors = add_upenn_hand_sensors(
        builder, plant, scene_graph, period_s=scenario.rates.supervisor_period_s, diagram_name=names["secondary_sensors"],
        taxel_imperfection=TaxelImperfection(imperfect.taxel_threshold_Pa, imperfect.taxel_saturation_Pa,
                                             imperfect.taxel_noise_fraction, seed=scenario.seed + 2),
        force_torque_noise=ForceTorqueNoise(imperfect.force_torque_force_noise_std_N,
                                            imperfect.force_torque_moment_noise_std_Nm, seed=scenario.seed + 2),
        clock=clocks.secondary_sensors)
    sensor_block = builder.GetSubsystemByName(names["secondary_sensors"])

    # The supervisor and its program.
    program = scenario.program.grasp_program()
    if operator:
        program = operator_program(program)
    estimate = _object_estimate(scenario, spec, support_z)
    setup = GraspSetup(mode=mode, estimate=estimate, break_torque_Nm=break_torque,
                       approach_angle_deg=scenario.program.approach_angle_deg,
                       approach_angle_step_deg=program.approach_angle_step_deg,
                       max_attempts=program.max_attempts, q_arm_reference=q_arm_initial,
                       palm_motor_per_joint=hand_params.palm_drive.gear_ratio, hand=hand_params)
    supervisor_system = Supervisor(Sequencer(program, setup), plant, hand, sensors,
                                   period_s=scenario.rates.supervisor_period_s, clock=clocks.supervisor,
                                   operator=operator)
    supervisor_system.set_name("supervisor")
    supervisor = add_block(builder, names["supervisor"], supervisor_system)  # its ports are the leaf's
    c = builder.Connect
    c(plant.get_state_output_port(puma), supervisor.GetInputPort("arm_state"))
    for src, dst in (("target_reached", "arm_target_reached"), ("line_progress_m", "arm_line_progress_m"),
                     ("line_unreachable", "arm_line_unreachable"), ("panic_cause", "arm_panic_cause")):
        c(controller.GetOutputPort(src), supervisor.GetInputPort(dst))
    hs = hand_systems.outputs
    for src, dst in (("motor_position_measured", "hand_motor_position"), ("motor_velocity_estimated", "hand_motor_velocity"),
                     ("joint_position_measured", "hand_joint_position"), ("tendon_torque_measured", "hand_tendon_torque"),
                     ("clutch_state_inferred", "hand_clutch_state_inferred"),
                     ("break_torque_predicted", "hand_break_torque_predicted")):
        c(hs[src], supervisor.GetInputPort(dst))
    if "panic_out" in hs:
        c(hs["panic_out"], supervisor.GetInputPort("hand_panic_cause"))
        c(hs["panic_out"], controller.GetInputPort("panic_in"))
        if "panic_in" in hand_systems.inputs:
            c(controller.GetOutputPort("panic_out"), hand_systems.inputs["panic_in"])
    else:
        no_panic = builder.AddNamedSystem("hand_panic_none", ConstantVectorSource(np.zeros(1)))
        c(no_panic.get_output_port(), supervisor.GetInputPort("hand_panic_cause"))
    for name, sensor in sensors.items():
        for port in ("contact_detected", "normal_force", "center_of_pressure") if hasattr(sensor, "grid") else ("force",):
            c(sensor_block.GetOutputPort(f"{name}.{port}"), supervisor.GetInputPort(f"{name}.{port}"))
    c(plant.get_body_poses_output_port(), supervisor.GetInputPort("body_poses"))
    buffers = connect_commands(builder, supervisor, controller, hand_systems, clocks)

    display = None
    if meshcat is not None and scenario.visualization.show_hand_state:
        # Wired before the faults, so that a dead array shows dead in the viewer too.
        display = add_hand_state_display(
            builder, meshcat, plant=plant, sensors=sensors, sensor_block=sensor_block, hand_model=hand,
            hand_outputs=hs, supervisor=supervisor, program=program, sensor_period_s=scenario.rates.supervisor_period_s,
            pose_period_s=scenario.visualization.publish_period_s,
            X_WL=label_pose_W(scenario.object.xy_m, scenario.table.top_center_xyz_m[2]))
    torsion = (add_soft_fingertip_torsion(builder, plant, hand, object_body, hand_params)
               if _soft_fingertip_torsion_on(scenario.plant.soft_fingertip_torsion, setup) else None)
    faults = apply_faults(builder, scenario, plant=plant, secondary_sensors=sensor_block, object_body=object_body,
                          hand_faults=hand_systems.spliced,
                          applied_force_input=None if torsion is None else torsion.GetInputPort("applied_spatial_force_in"))
    _export(builder, plant, puma, controller, hand_systems, supervisor)
    if operator:
        builder.ExportInput(supervisor.GetInputPort("operator_request"), "supervisor.operator_request")
    blocks = {"hand": hand_systems.diagram, "puma_controller": controller, "supervisor": supervisor,
              "secondary_sensors": sensor_block}
    loggers = {}
    if scenario.logging.enabled:
        loggers, blocks["loggers"] = _add_loggers(builder, scenario, plant, puma, controller, hand_systems,
                                                  supervisor, name=names["loggers"])

    visualizer = None
    if meshcat is not None:
        visualizer = add_meshcat_visualizer(
            builder, scene_graph, meshcat,
            show_contacts_plant=plant if scenario.visualization.show_contact_forces else None,
            publish_period_s=scenario.visualization.publish_period_s)
    diagram = builder.Build()
    diagram.set_name("hand_drake_station")
    return Station(scenario=scenario, diagram=diagram, plant=plant, scene_graph=scene_graph, puma=puma, hand=hand,
                   hand_systems=hand_systems, puma_controller=arm_controller, supervisor=supervisor_system,
                   sensors=sensors, object_body=object_body, object_spec=spec, X_WO_initial=X_WO, mode=mode,
                   break_torque_Nm=break_torque, q_arm_initial=q_arm_initial, loggers=loggers, meshcat=meshcat,
                   visualizer=visualizer, faults=faults, blocks=blocks, clocks=clocks, buffers=buffers,
                   hand_state_display=display)


def _default_break_torque(spec) -> float:
    """The object's own setting if it has one; else the egg needs a gentle τ_break, the
    hammer a firm one (ch. 4: "the same hand ... to pick up both eggs and hammers"); others
    take the middle of the range."""
    if spec.break_torque_Nm is not None:
        return spec.break_torque_Nm
    if spec.crush_force_limit_N is not None:
        return 0.25
    if spec.mass_kg > 0.3:
        return 1.5
    return 0.8


def _hand_payload(plant, hand):
    """The hand's spatial inertia about the flange origin, expressed in the flange frame."""
    context = plant.CreateDefaultContext()
    mount = hand.frames["hand_mount"]
    bodies = [plant.get_body(b).index() for b in plant.GetBodyIndices(hand.model_instance)]
    return plant.CalcSpatialInertia(context, mount, bodies)


def _object_estimate(scenario, spec, support_z):
    """What the supervisor is told (the thesis' "approximate spatial location"): the true
    footprint centre plus the scenario's estimate error, the object's height and radius."""
    o = scenario.object
    e = o.estimate_error_m
    return ObjectEstimate(center_W=(o.xy_m[0] + e[0], o.xy_m[1] + e[1], support_z + e[2]),
                          height_m=spec.height_m, radius_m=spec.bounding_radius_m,
                          grasp_height_m=spec.side_grasp_height_m)


def _export(builder, plant, puma, controller, hand_systems, supervisor):
    builder.ExportOutput(plant.get_state_output_port(puma), "puma.state_measured")
    for name in ("position_commanded", "velocity_commanded", "torque_commanded", "torque_saturated",
                 "target_reached", "line_progress_m", "panic_cause", "panic_trip_time_s"):
        builder.ExportOutput(controller.GetOutputPort(name), f"puma.{name}")
    for name, port in hand_systems.outputs.items():
        builder.ExportOutput(port, f"hand.{name}")
    for name in ("servo_mode", "servo_setpoint", "status"):
        builder.ExportOutput(supervisor.GetOutputPort(name), f"supervisor.{name}")
    builder.ExportOutput(plant.get_contact_results_output_port(), "plant.contact_results")
    builder.ExportOutput(plant.get_body_poses_output_port(), "plant.body_poses")


def _add_loggers(builder, scenario, plant, puma, controller, hand_systems, supervisor, *, name="loggers"):
    """VectorLogSinks of every controller's commanded and measured signals, in one
    sub-diagram ``name`` whose inputs are named by the logged signal (``puma.state_measured``,
    ...). Returns ({signal: VectorLogSink}, the sub-diagram)."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import VectorLogSink

    period = scenario.logging.period_s
    ports = {
        "puma.state_measured": plant.get_state_output_port(puma),
        "puma.position_commanded": controller.GetOutputPort("position_commanded"),
        "puma.torque_commanded": controller.GetOutputPort("torque_commanded"),
        "puma.line_progress_m": controller.GetOutputPort("line_progress_m"),
        "puma.panic_cause": controller.GetOutputPort("panic_cause"),
        "supervisor.status": supervisor.GetOutputPort("status"),
        "supervisor.servo_mode": supervisor.GetOutputPort("servo_mode"),
        "supervisor.servo_setpoint": supervisor.GetOutputPort("servo_setpoint"),
    }
    for signal in ("motor_position_measured", "motor_torque_commanded", "joint_position_measured", "joint_torque",
                 "tendon_torque_measured", "clutch_state", "break_torque", "clutch_state_inferred",
                 "break_torque_predicted"):
        ports[f"hand.{signal}"] = hand_systems.outputs[signal]
    inner = DiagramBuilder()
    loggers = {}
    for signal, port in ports.items():
        sink = inner.AddNamedSystem(f"log {signal}", VectorLogSink(port.size(), period))  # as LogVectorOutput
        inner.ExportInput(sink.get_input_port(), signal)
        loggers[signal] = sink
    block = inner.Build()
    block.set_name(name)
    builder.AddSystem(block)
    for signal, port in ports.items():
        builder.Connect(port, block.GetInputPort(signal))
    return loggers, block

