"""A closed loop of the simulated PUMA 560 (SAP, 0.875 ms) and its 7 ms controller with
every controller input exported, for the Cartesian and panic tests.

The optional payload (e.g. the 1.5 kg UPenn Hand, App. A) is welded to the flange in the
simulated plant and, when ``controller_knows_payload``, in the controller's model too.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hand_drake.params.puma560 import FLANGE_FRAME_NAME
from hand_drake.params.rates import Rates
from hand_drake.params.upenn_hand import PalmGeometry
from hand_drake.units import CM

PERIOD_S = Rates().puma_controller_period_s
STEP_S = Rates().plant_time_step_s

# The palm H 8.0 cm along the flange's z (App. A), same orientation.
X_EH = np.eye(4)
X_EH[2, 3] = PalmGeometry().mount_to_palm_m

OUTPUTS = ("position_commanded", "velocity_commanded", "torque_commanded", "torque_saturated", "target_reached",
           "motion_phase", "line_progress_m", "line_unreachable", "panic_out", "panic_cause", "panic_trip_time_s")


def hand_payload():
    """SpatialInertia about the flange origin of a 1.5 kg block standing in for the hand
    (App. A: 1.5 kg; 6 × 10 cm palm, 11.5 cm fingers): a 10 × 6 × 16 cm box whose centre
    is 8 cm out along the flange's z."""
    from pydrake.multibody.tree import SpatialInertia

    return SpatialInertia.SolidBoxWithMass(1.5, 10.0 * CM, 6.0 * CM, 16.0 * CM).Shift([0.0, 0.0, -8.0 * CM])


@dataclass
class PumaLoop:
    diagram: object
    plant: object
    model: object
    controller: object
    simulator: object
    context: object
    samples: list = field(default_factory=list)

    def port(self, name):
        return self.diagram.GetInputPort(name)

    def fix(self, name, value):
        self.port(name).FixValue(self.context, value)

    def command(self, arm_command):
        """Fixes the ``arm_command`` input to an ArmCommand."""
        from pydrake.common.value import AbstractValue

        self.port("arm_command").FixValue(self.context, AbstractValue.Make(arm_command))

    def output(self, name):
        return self.diagram.GetOutputPort(name).Eval(self.context).copy()

    def q(self):
        return self.plant.GetPositions(self.plant.GetMyContextFromRoot(self.context), self.model)

    def v(self):
        return self.plant.GetVelocities(self.plant.GetMyContextFromRoot(self.context), self.model)

    def advance_ticks(self, n_ticks: int, on_tick=None):
        """Advances ``n_ticks`` controller periods, sampling after each one
        (``on_tick(loop, tick_index)`` runs before each period, to change inputs)."""
        start = len(self.samples)
        for k in range(n_ticks):
            if on_tick is not None:
                on_tick(self, start + k)
            self.simulator.AdvanceTo((start + k + 1) * PERIOD_S)
            sample = {name: self.output(name) for name in OUTPUTS}
            sample["time"] = self.context.get_time()
            sample["q"], sample["v"] = self.q(), self.v()
            self.samples.append(sample)
        return self.samples[start:]

    def series(self, name):
        return np.array([s[name] for s in self.samples])


def build_puma_loop(q_initial, *, payload=None, controller_knows_payload=True, X_ET=None, params=None,
                    controller_type=None) -> PumaLoop:
    """The loop with the arm at rest at ``q_initial`` (rad); ``controller_type`` defaults
    to PumaController (a subclass may record its updates)."""
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from hand_drake.control.puma_controller import PumaController
    from hand_drake.control.puma_controller_params import PumaControllerParams
    from hand_drake.puma.model import add_puma560, make_puma_controller_plant

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=STEP_S, discrete_contact_approximation="similar"), builder)
    model = add_puma560(plant)
    if payload is not None:
        body = plant.AddRigidBody("payload", model, payload)
        plant.WeldFrames(plant.GetFrameByName(FLANGE_FRAME_NAME, model), body.body_frame(), RigidTransform())
    plant.Finalize()
    controller_plant = make_puma_controller_plant(payload if controller_knows_payload else None)
    controller = builder.AddSystem((PumaController if controller_type is None else controller_type)(
        controller_plant, PumaControllerParams() if params is None else params, X_ET=X_ET))
    controller.set_name("puma_controller")
    builder.Connect(plant.get_state_output_port(model), controller.GetInputPort("state_measured"))
    builder.Connect(controller.GetOutputPort("torque_commanded"), plant.get_actuation_input_port(model))
    for name in ("arm_command", "position_target", "panic_in", "fault", "panic_reset"):
        builder.ExportInput(controller.GetInputPort(name), name)
    builder.ExportInput(plant.get_applied_generalized_force_input_port(), "applied_generalized_force")
    for name in OUTPUTS:
        builder.ExportOutput(controller.GetOutputPort(name), name)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), model, q_initial)
    return PumaLoop(diagram, plant, model, controller, simulator, context)
