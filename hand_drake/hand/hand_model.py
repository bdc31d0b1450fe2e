"""Adds the UPenn Hand model (``models/upenn_hand/upenn_hand.sdf``) to a MultibodyPlant.

:func:`add_upenn_hand` parses the model, welds its mounting plate M (``hand_mount``) to a
parent frame (the world by default, the PUMA's ``puma_flange`` on the arm) and returns an
:class:`UPennHandModel`: the model instance, joints, actuators, frames and collision
geometry by name, and the index maps the drive systems need. The plant must be a
discrete SAP plant (the joints are held by in-plant PD controllers, see
:mod:`hand_drake.hand.breakaway_clutch`).

Grasp-mode presets (ch. 3, Fig. 7) are palm-DOF angles,
:func:`hand_drake.params.upenn_hand.grasp_mode_palm_angle`;
:func:`set_grasp_mode` puts the model in one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hand_drake.errors import InputError
from hand_drake.hand.upenn_hand_sdf import JOINT_ORDER, MODEL_RELATIVE_PATH
from hand_drake.params.upenn_hand import FINGERS, UPennHandParams, check_finger, grasp_mode_palm_angle
from hand_drake.parsing import configure_parser, model_url

MODEL_INSTANCE_NAME = "upenn_hand"
PALM_JOINTS = ("hand_palm_joint_a", "hand_palm_joint_b")
# Actuated joints in the plant's actuator order (the model file fixes it, JOINT_ORDER).
ACTUATED_JOINTS = JOINT_ORDER[:-1]
# Collision geometry names on each finger (see the model README).
FINGER_GEOMETRIES = ("link1_pad", "link1_back", "link2_pad", "link2_back", "tip_pad", "tip")
SENSOR_FRAMES = ("hand_palm_tactile",) + tuple(
    f"hand_{f}_{s}" for f in FINGERS for s in ("link1_tactile", "tip_tactile", "tip_ft"))


def finger_joint_names(finger: str) -> tuple:
    """(joint 1, joint 2) names of ``finger``; raises InputError for an unknown finger."""
    check_finger(finger)
    return (f"hand_{finger}_joint_1", f"hand_{finger}_joint_2")


@dataclass
class UPennHandModel:
    """Handles into a plant that holds the UPenn Hand (valid after ``plant.Finalize()``
    for the index maps, which need the finalised plant).

    Attributes:
        plant: the MultibodyPlant.
        scene_graph: the SceneGraph the plant registers its geometry with.
        model_instance: the ``upenn_hand`` model instance.
        params: the parameters the model file was generated from.
        frames: every sensor frame by name (``SENSOR_FRAMES``), plus ``hand_mount`` (M)
            and ``hand_palm`` (H).
    """

    plant: object
    scene_graph: object
    model_instance: object
    params: UPennHandParams
    frames: dict = field(default_factory=dict)

    # --- joints --------------------------------------------------------------------
    def joint(self, name: str):
        return self.plant.GetJointByName(name, self.model_instance)

    def position_index(self, joint_name: str) -> int:
        """Index of a joint's angle in the hand instance's position vector (and in the
        first half of ``plant.get_state_output_port(model_instance)``)."""
        return self._instance_position_indices().index(self.joint(joint_name).position_start())

    def velocity_index(self, joint_name: str) -> int:
        """Index of a joint's rate in the hand instance's state vector [q; v]."""
        local = self._instance_velocity_indices().index(self.joint(joint_name).velocity_start())
        return self.plant.num_positions(self.model_instance) + local

    def _instance_position_indices(self):
        starts = []
        for joint_index in self.plant.GetJointIndices(self.model_instance):
            j = self.plant.get_joint(joint_index)
            starts += range(j.position_start(), j.position_start() + j.num_positions())
        return sorted(starts)

    def _instance_velocity_indices(self):
        starts = []
        for joint_index in self.plant.GetJointIndices(self.model_instance):
            j = self.plant.get_joint(joint_index)
            starts += range(j.velocity_start(), j.velocity_start() + j.num_velocities())
        return sorted(starts)

    @property
    def num_states(self) -> int:
        return self.plant.num_multibody_states(self.model_instance)

    # --- actuators -----------------------------------------------------------------
    def actuator_index(self, joint_name: str) -> int:
        """Index of a joint's actuator within the hand instance's actuation (and desired
        position) vector; raises InputError for an unactuated joint."""
        if joint_name not in ACTUATED_JOINTS:
            raise InputError(f"joint must be one of {', '.join(ACTUATED_JOINTS)}; got {joint_name!r}")
        actuators = [self.plant.get_joint_actuator(i).joint().name()
                     for i in self.plant.GetJointActuatorIndices(self.model_instance)]
        if not actuators:
            raise RuntimeError("the plant is not finalised: hand actuators are not indexed yet")
        return actuators.index(joint_name)

    @property
    def num_actuators(self) -> int:
        return len(ACTUATED_JOINTS)

    # --- geometry ------------------------------------------------------------------
    def geometry_id(self, name: str):
        """The GeometryId of a named collision geometry (e.g. ``hand_thumb_link1_pad``)."""
        return self._geometry_ids()[name]

    def geometry_names(self) -> tuple:
        return tuple(self._geometry_ids())

    def _geometry_ids(self):
        inspector = self.scene_graph.model_inspector()
        ids = {}
        for body_index in self.plant.GetBodyIndices(self.model_instance):
            for geometry_id in self.plant.GetCollisionGeometriesForBody(self.plant.get_body(body_index)):
                # SceneGraph scopes names by model instance ("upenn_hand::hand_palm_pad").
                ids[inspector.GetName(geometry_id).split("::")[-1]] = geometry_id
        return ids


def add_upenn_hand(plant, parser=None, parent_frame=None, X_PM=None) -> UPennHandModel:
    """Adds the UPenn Hand to ``plant`` (before Finalize) and welds its mounting plate.

    Args:
        plant: a MultibodyPlant that is not finalised yet (discrete, SAP).
        parser: a Parser for ``plant`` (one is made if None); it is configured for
            ``package://hand_drake``.
        parent_frame: the frame the mounting plate M is welded to (the world frame if
            None; the PUMA's ``puma_flange`` on the arm).
        X_PM: pose of M in ``parent_frame`` (identity if None).

    Returns:
        the :class:`UPennHandModel`. The plant's default hand pose is fully open in the
        cylindrical mode (:func:`set_default_grasp_mode` picks another mode).
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser

    if plant.is_finalized():
        raise InputError("add_upenn_hand needs a plant that is not finalised yet")
    parser = configure_parser(parser if parser is not None else Parser(plant))
    (model_instance,) = parser.AddModels(url=model_url(MODEL_RELATIVE_PATH))
    mount = plant.GetFrameByName("hand_mount", model_instance)
    parent = parent_frame if parent_frame is not None else plant.world_frame()
    plant.WeldFrames(parent, mount, X_PM if X_PM is not None else RigidTransform())
    frames = {name: plant.GetFrameByName(name, model_instance)
              for name in ("hand_mount", "hand_palm", *SENSOR_FRAMES)}
    model = UPennHandModel(plant=plant, scene_graph=parser.scene_graph(), model_instance=model_instance,
                           params=UPennHandParams(), frames=frames)
    # The drives start with their wheels fully open (no clutch memory), so does the plant.
    set_default_grasp_mode(model, "cylindrical")
    return model


def open_hand_positions(model: UPennHandModel, palm_angle_rad: float = 0.0) -> dict:
    """Joint angles (rad) of the fully open hand at palm angle ψ, by joint name."""
    f = model.params.finger
    positions = {name: palm_angle_rad for name in PALM_JOINTS}
    for finger in FINGERS:
        j1, j2 = finger_joint_names(finger)
        positions[j1] = f.joint1_open_rad
        positions[j2] = f.joint2_open_rad
    return positions


def set_grasp_mode(model: UPennHandModel, plant_context, mode: str) -> float:
    """Puts the palm DOF of the hand in ``plant_context`` at the preset for ``mode``
    (one of ``GRASP_MODES``) with the fingers fully open; returns ψ (rad). Raises
    InputError for an unknown mode."""
    psi = grasp_mode_palm_angle(mode)
    for name, angle in open_hand_positions(model, psi).items():
        model.joint(name).set_angle(plant_context, angle)
    return psi


def set_default_grasp_mode(model: UPennHandModel, mode: str) -> float:
    """Like :func:`set_grasp_mode`, for the plant's default context (before or after
    Finalize); returns ψ (rad)."""
    psi = grasp_mode_palm_angle(mode)
    for name, angle in open_hand_positions(model, psi).items():
        model.joint(name).set_default_angle(angle)
    return psi
