"""The parts every diagram of the lab is built from: the station and the arm and hand
benches all take their plant, floor and PUMA controller from here, so they step the same
physics and the same controller."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder

from hand_drake.control.puma_controller import PumaController
from hand_drake.control.puma_controller_params import PumaControllerParams
from hand_drake.puma.model import make_puma_controller_plant

# The lab floor: its top face is z = 0 of W (a box rather than a half space, which Drake
# 1.51 warns about for deformable contact), m.
FLOOR_SIZE_M = (4.0, 4.0, 0.02)
FLOOR_RGBA = (0.55, 0.55, 0.52, 1.0)


def add_discrete_plant(builder, *, time_step_s: float, discrete_contact_approximation: str = "similar",
                       use_sampled_output_ports: bool | None = None):
    """A discrete MultibodyPlant (SAP with the given contact approximation; "similar" is
    Drake's advice for grasping) and its SceneGraph, named ``plant`` and ``scene_graph``.
    ``use_sampled_output_ports`` None keeps Drake's default."""
    config = MultibodyPlantConfig(time_step=time_step_s, discrete_contact_approximation=discrete_contact_approximation)
    if use_sampled_output_ports is not None:
        config.use_sampled_output_ports = use_sampled_output_ports
    plant, scene_graph = AddMultibodyPlant(config, builder)
    plant.set_name("plant")
    return plant, scene_graph


def add_floor(plant, friction) -> None:
    """The floor (collision ``floor_collision``, visual ``floor_visual``) with ``friction``
    (a CoulombFriction) on the world body."""
    X_WF = RigidTransform([0.0, 0.0, -FLOOR_SIZE_M[2] / 2.0])
    plant.RegisterCollisionGeometry(plant.world_body(), X_WF, Box(*FLOOR_SIZE_M), "floor_collision", friction)
    plant.RegisterVisualGeometry(plant.world_body(), X_WF, Box(*FLOOR_SIZE_M), "floor_visual", np.array(FLOOR_RGBA))


def add_block(builder, name: str, system):
    """Adds ``system`` to ``builder`` inside a sub-diagram ``name`` that exports each of its
    ports under the port's own name; returns the sub-diagram."""
    inner = DiagramBuilder()
    inner.AddSystem(system)
    for i in range(system.num_input_ports()):
        inner.ExportInput(system.get_input_port(i), system.get_input_port(i).get_name())
    for i in range(system.num_output_ports()):
        inner.ExportOutput(system.get_output_port(i), system.get_output_port(i).get_name())
    block = inner.Build()
    block.set_name(name)
    return builder.AddSystem(block)


def add_puma_controller(builder, plant, puma, *, payload=None, params: PumaControllerParams | None = None,
                        X_ET=None, block_name: str | None = None, clock=None):
    """The 7 ms PUMA controller (named ``puma_controller``) closing the loop on the arm
    instance ``puma`` of ``plant``: its model of the arm carries ``payload`` (SpatialInertia
    about the flange, or None); ``X_ET`` is the tool frame in the flange frame. With
    ``block_name`` the controller sits in a sub-diagram of that name exporting its ports.
    Returns ``(controller, wired)``: the LeafSystem, and the system whose ports are wired
    (the controller itself, or its sub-diagram). ``clock`` (a MachineClock) sets its ticks'
    phase and period (default: the nominal period from t = 0)."""
    controller = PumaController(make_puma_controller_plant(payload),
                                PumaControllerParams() if params is None else params, X_ET=X_ET, clock=clock)
    controller.set_name("puma_controller")
    wired = builder.AddSystem(controller) if block_name is None else add_block(builder, block_name, controller)
    builder.Connect(plant.get_state_output_port(puma), wired.GetInputPort("state_measured"))
    builder.Connect(wired.GetOutputPort("torque_commanded"), plant.get_actuation_input_port(puma))
    return controller, wired
