"""The hand-only breakaway demo behind ``hand-drake hand`` (ch. 4, "Function").

The UPenn Hand stands palm-up, welded to the world, in a grasp mode (Fig. 7). By default a
fixed peg, a horizontal cylinder across all three fingers above the palm, is in the way of
the first links. The servo closes every finger in velocity mode; each first link meets the
peg, its clutch breaks away and it holds τ_break, while joint 2 keeps closing until link 2
wraps onto the peg too and the motor stalls (the velocity loop then squeezes at peak
torque, and Eq. 1 gives the tendon torque). With ``object="none"`` the fingers close freely
to their stops (or onto each other).

:func:`run_hand_demo` simulates (SAP, "similar", 0.875 ms), optionally in Meshcat with
contact forces shown and recorded to static HTML, and returns the report: per-joint angles,
clutch states, joint and tendon torques, motor torques and contact forces, sampled every
``sample_period_s``, and a summary (τ_break, breakaway times and angles, final torques
against Eq. 1).
"""

from __future__ import annotations

from dataclasses import dataclass

from hand_drake.errors import InputError, require_finite_in_range
from hand_drake.hand.breakaway_clutch import CLUTCH_STATE_NAMES, SLIPPING, check_break_torque, max_break_torque_Nm
from hand_drake.hand.primary_sensors import POTENTIOMETER_JOINTS
from hand_drake.params.rates import Rates
from hand_drake.params.upenn_hand import FINGERS, UPennHandParams, grasp_mode_palm_angle
from hand_drake.station.hand_bench import HandBench, Peg
from hand_drake.units import CM, MS
from hand_drake.visualization import write_static_html

OBJECTS = ("peg", "none")


# Choice: a can-sized peg (Fig. 9's cylindrical grasps) midway between the thumb's and the
# movable fingers' joint-1 axes (x = −4 and +5 cm). In the cylindrical mode each first link
# meets it at q1 ≈ −5°, 3 cm out along the link; link 2 then wraps onto it at q2 ≈ 63°, the
# fingertips still 0.8 cm apart (a smaller peg lets the tips, which overlap in y, meet above
# it first).
DEMO_PEG = Peg(radius_m=4.0 * CM, p_HoPo_H=(0.5 * CM, 0.0, 4.5 * CM))


@dataclass(frozen=True)
class HandDemoConfig:
    """Inputs of the demo; every field is checked by :meth:`validated`."""

    mode: str = "cylindrical"
    break_torque_Nm: float | None = None  # None: k · default reset torque (params)
    object: str = "peg"
    duration_s: float = 1.0
    # Choice: the fingers close at 60 % of the 0.20 s speed limit (App. A).
    closing_speed_fraction: float = 0.6
    sample_period_s: float = 7.0 * MS  # the PUMA controller's period (App. C)
    peg: Peg = DEMO_PEG

    def validated(self) -> "HandDemoConfig":
        grasp_mode_palm_angle(self.mode)
        if self.object not in OBJECTS:
            raise InputError(f"object must be one of {', '.join(OBJECTS)}; got {self.object!r}")
        if self.break_torque_Nm is not None:
            check_break_torque(UPennHandParams(), self.break_torque_Nm)
        require_finite_in_range("duration", self.duration_s, 0.001, 60.0, unit="s")
        require_finite_in_range("closing speed fraction", self.closing_speed_fraction, 0.01, 1.0)
        require_finite_in_range("sample period", self.sample_period_s, 1.75 * MS, 1.0, unit="s")
        return self


class _Recorder:
    """Samples the demo from a periodic publish event (no state: an observer)."""

    def __init__(self, plant, model, diagram_ports, sample_period_s, servo_period_s):
        from pydrake.systems.framework import LeafSystem

        self.samples = []
        self.breakaways = {}
        recorder = self

        class HandDemoRecorder(LeafSystem):
            def __init__(self):
                super().__init__()
                self.contacts_in = self.DeclareAbstractInputPort(
                    "contact_results", plant.get_contact_results_output_port().Allocate())
                self.vector_in = {name: self.DeclareVectorInputPort(name, port.size())
                                  for name, port in diagram_ports.items()}
                self.DeclarePeriodicPublishEvent(servo_period_s, 0.0, self._publish)

            def _publish(self, context):
                recorder._sample(self, context)

        self.system = HandDemoRecorder()
        self._plant, self._model = plant, model
        self._inspector = model.scene_graph.model_inspector()
        self._every = max(1, round(sample_period_s / servo_period_s))
        self._count = 0

    def _sample(self, system, context):
        t = context.get_time()
        read = {name: port.Eval(context) for name, port in system.vector_in.items()}
        for i, finger in enumerate(FINGERS):
            if finger not in self.breakaways and read["clutch_state"][i] == SLIPPING:
                self.breakaways[finger] = {"time_s": t, "joint_1_rad": float(read["joint_position_measured"][2 * i]),
                                           "joint_2_rad": float(read["joint_position_measured"][2 * i + 1])}
        if self._count % self._every == 0:
            self.samples.append({
                "time_s": t,
                "joint_position_rad": read["joint_position_measured"].tolist(),
                "clutch_state": [CLUTCH_STATE_NAMES[int(c)] for c in read["clutch_state"]],
                "joint_torque_Nm": read["joint_torque"].tolist(),
                "tendon_torque_Nm": read["tendon_torque_measured"].tolist(),
                "motor_torque_Nm": read["motor_torque_commanded"].tolist(),
                "contacts": self._contacts(system.contacts_in.Eval(context)),
            })
        self._count += 1

    def _contacts(self, results):
        contacts = []
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            pair = info.point_pair()
            contacts.append({
                "geometry_a": self._inspector.GetName(pair.id_A).split("::")[-1],
                "geometry_b": self._inspector.GetName(pair.id_B).split("::")[-1],
                "force_on_b_N": info.contact_force().tolist(),
                "point_W_m": info.contact_point().tolist(),
            })
        return contacts


def run_hand_demo(config: HandDemoConfig | None = None, *, meshcat=None, record_path=None, realtime_rate=0.0):
    """Runs the demo and returns its report (a JSON-ready dict).

    Args:
        config: the demo inputs (validated here; InputError names a bad field).
        meshcat: a Meshcat to draw in (with contact forces), or None for headless.
        record_path: if given (with ``meshcat``), the recording is written there as
            self-contained HTML.
        realtime_rate: simulator target real-time rate (0 = as fast as possible).
    """
    config = (config or HandDemoConfig()).validated()
    rates = Rates()
    names = ("joint_position_measured", "clutch_state", "joint_torque", "tendon_torque_measured",
             "motor_torque_commanded")
    recorders = []

    def add_recorder(builder, bench):
        ports = {name: bench.systems.outputs[name] for name in names}
        recorder = _Recorder(bench.plant, bench.model, ports, config.sample_period_s, bench.servo_params.period_s)
        builder.AddNamedSystem("hand_demo_recorder", recorder.system)
        builder.Connect(bench.plant.get_contact_results_output_port(), recorder.system.contacts_in)
        for name, port in ports.items():
            builder.Connect(port, recorder.system.vector_in[name])
        recorders.append(recorder)

    bench = HandBench(mode=config.mode, peg=config.peg if config.object == "peg" else None,
                      break_torque_Nm=config.break_torque_Nm, meshcat=meshcat, extra_systems=add_recorder)
    recorder = recorders[0]
    speed = config.closing_speed_fraction * bench.servo_params.max_speed_rad_per_s
    psi = bench.palm_angle_rad
    bench.command([1, 1, 1, 0], [speed, speed, speed, bench.palm_motor_angle(psi)])
    if meshcat is not None:
        meshcat.SetCameraPose([0.10, -0.13, 0.17], [0.0, 0.0, 0.115])
    if bench.visualizer is not None and record_path is not None:
        bench.visualizer.StartRecording()
    bench.simulator.set_target_realtime_rate(realtime_rate)
    bench.simulator.Initialize()
    bench.advance(config.duration_s)
    if bench.visualizer is not None and record_path is not None:
        write_static_html(bench.visualizer, meshcat, record_path)

    model = bench.model
    p = model.params
    break_torques = bench.output("hand.break_torque")
    motor_torques = bench.output("hand.motor_torque_commanded")
    tendon = bench.output("hand.tendon_torque_measured")
    eta = p.gear_train.worm_efficiency
    g1, g2 = p.gear_train.joint1_ratio, p.gear_train.joint2_ratio
    fingers = {}
    final = recorder.samples[-1] if recorder.samples else None
    for i, finger in enumerate(FINGERS):
        entry = {"break_torque_Nm": float(break_torques[i]), "breakaway": recorder.breakaways.get(finger)}
        if final is not None:
            entry["final_joint_position_rad"] = final["joint_position_rad"][2 * i:2 * i + 2]
            entry["final_clutch_state"] = final["clutch_state"][i]
        slipping = final is not None and final["clutch_state"][i] == CLUTCH_STATE_NAMES[SLIPPING]
        if slipping:
            # Eq. 1 with the worm efficiency: τ2 = G2 (η τ_motor − τ_break / G1).
            entry["tendon_torque_Nm"] = float(tendon[i])
            entry["eq1_tendon_torque_Nm"] = float(g2 * (eta * motor_torques[i] - break_torques[i] / g1))
        fingers[finger] = entry
    return {
        "config": {"mode": config.mode, "palm_angle_rad": psi, "object": config.object,
                   "duration_s": config.duration_s, "closing_speed_rad_per_s": speed,
                   "plant_time_step_s": rates.plant_time_step_s, "sample_period_s": config.sample_period_s,
                   "max_break_torque_Nm": max_break_torque_Nm(p), "worm_efficiency": eta},
        "joints": list(POTENTIOMETER_JOINTS),
        "summary": {"fingers": fingers},
        "samples": recorder.samples,
    }

