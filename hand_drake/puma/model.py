"""The PUMA 560 in a Drake MultibodyPlant: the simulated arm and the controller's model."""

from __future__ import annotations

from hand_drake.params.puma560 import BASE_FRAME_NAME, FLANGE_FRAME_NAME
from hand_drake.parsing import configure_parser, model_url
from hand_drake.puma.urdf_generator import URDF_RELATIVE_PATH


def add_puma560(plant, *, X_WA=None):
    """Parses the PUMA 560 into ``plant`` (not yet finalized) and welds ``puma_base`` to
    the world at ``X_WA`` (default: identity, the pedestal on the floor). Returns the
    model instance (named ``puma560``). Parsing is strict: any Drake warning is an
    error."""
    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser

    parser = configure_parser(Parser(plant))
    parser.SetStrictParsing()
    (model,) = parser.AddModels(url=model_url(URDF_RELATIVE_PATH))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(BASE_FRAME_NAME, model),
                     RigidTransform() if X_WA is None else X_WA)
    return model


def make_puma_controller_plant(payload=None):
    """A finalized, continuous MultibodyPlant of the arm alone, for the controller's
    gravity model.

    ``payload`` (a pydrake ``SpatialInertia`` about the flange origin Eo, expressed in E)
    is added as a body welded to ``puma_flange``, e.g. the 1.5 kg UPenn Hand (App. A).
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(time_step=0.0)
    model = add_puma560(plant)
    if payload is not None:
        body = plant.AddRigidBody("puma_payload", model, payload)
        plant.WeldFrames(plant.GetFrameByName(FLANGE_FRAME_NAME, model), body.body_frame(), RigidTransform())
    plant.Finalize()
    return plant
