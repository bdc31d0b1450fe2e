"""The App. C sensor set: taxel counts and frames, and the whole set wired to a plant
that carries the hand model's sensor frames and geometry names (a stand-in built here:
palm and finger pads welded in a row, laid out as the frame conventions say)."""

import numpy as np
import pytest
from pydrake.geometry import Box, Cylinder, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
from pydrake.multibody.tree import FixedOffsetFrame, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from hand_drake.errors import InputError
from hand_drake.params.upenn_hand import FINGERS
from hand_drake.sensors import upenn_hand_sensors as hand_sensors

FRICTION = CoulombFriction(0.8, 0.6)
TIP_RADIUS_M = 0.006


def test_arrays_have_the_taxel_counts_and_pitches_of_appendix_c():
    arrays = {c.name: c for c in hand_sensors.tactile_arrays()}
    assert len(arrays) == 10
    assert arrays["hand_palm_tactile"].num_taxels == 630
    for finger in FINGERS:
        link1 = arrays[f"hand_{finger}_link1_tactile"]
        curved = arrays[f"hand_{finger}_tip_curved_tactile"]
        flat = arrays[f"hand_{finger}_tip_flat_tactile"]
        assert (link1.num_taxels, link1.pitch_m) == (72, 2.5e-3)
        assert (curved.num_taxels, curved.pitch_m, curved.patch, curved.radius_m) == (165, 1.25e-3, "cylindrical", 6e-3)
        assert (flat.num_taxels, flat.pitch_m, flat.patch) == (54, 2.5e-3, "flat")
        assert curved.frame_name == flat.frame_name == f"hand_{finger}_tip_tactile"
    assert sum(c.num_taxels for c in arrays.values()) == 630 + 3 * (72 + 165 + 54)
    sensors = hand_sensors.force_torque_sensors()
    assert [s.frame_name for s in sensors] == [f"hand_{f}_tip_ft" for f in FINGERS]
    assert sensors[0].geometry_names == ("hand_thumb_tip_pad", "hand_thumb_tip")


def test_model_instance_scopes_every_name():
    config = hand_sensors.palm_array("hand")
    assert config.frame_name == "hand::hand_palm_tactile"
    assert config.geometry_names == ("hand::hand_palm_pad",)
    assert hand_sensors.tip_force_torque("thumb", "hand").frame_name == "hand::hand_thumb_tip_ft"


def test_unknown_finger_raises_input_error():
    with pytest.raises(InputError, match="finger must be one of thumb, finger_a, finger_b"):
        hand_sensors.link1_array("finger_c")


def _stand_in_hand():
    """Welded pads with the hand's names. Palm pad top at z = 0 around the origin; each
    finger in a row at y = 0.1, 0.2, 0.3 m: link 1 pad, and link 2 with its flat pad
    (palmar face at z = r of the tip frame, x from −25 mm to 0) and the 6 mm tip cylinder
    about the tip frame's y. All frames' z point up (palmar side), x along the finger."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=0.000875, discrete_contact_approximation="similar"), builder)
    inertia = SpatialInertia.SolidBoxWithMass(0.05, 0.02, 0.02, 0.02)

    def welded(name, X_WB):
        body = plant.AddRigidBody(name, inertia)
        plant.WeldFrames(plant.world_frame(), body.body_frame(), X_WB)
        return body

    palm = welded("hand_palm", RigidTransform())
    plant.RegisterCollisionGeometry(palm, RigidTransform([0, 0, -0.005]), Box(0.1, 0.06, 0.01), "hand_palm_pad",
                                    FRICTION)
    plant.AddFrame(FixedOffsetFrame("hand_palm_tactile", palm.body_frame(), RigidTransform()))
    for k, finger in enumerate(FINGERS):
        y = 0.1 * (k + 1)
        link1 = welded(f"hand_{finger}_link1", RigidTransform([0.0, y, 0.0]))
        plant.RegisterCollisionGeometry(link1, RigidTransform([0, 0, -0.005]), Box(0.06, 0.02, 0.01),
                                        f"hand_{finger}_link1_pad", FRICTION)
        plant.AddFrame(FixedOffsetFrame(f"hand_{finger}_link1_tactile", link1.body_frame(), RigidTransform()))
        # Link 2's frame is the tip frame F, at the centre of curvature.
        link2 = welded(f"hand_{finger}_link2", RigidTransform([0.1, y, -TIP_RADIUS_M]))
        plant.RegisterCollisionGeometry(link2, RigidTransform([-0.0125, 0, 0]), Box(0.025, 0.02, 2 * TIP_RADIUS_M),
                                        f"hand_{finger}_tip_pad", FRICTION)
        plant.RegisterCollisionGeometry(link2, RigidTransform(RotationMatrix.MakeXRotation(-np.pi / 2)),
                                        Cylinder(TIP_RADIUS_M, 0.014), f"hand_{finger}_tip", FRICTION)
        plant.AddFrame(FixedOffsetFrame(f"hand_{finger}_tip_tactile", link2.body_frame(), RigidTransform()))
        plant.AddFrame(FixedOffsetFrame(f"hand_{finger}_tip_ft", link2.body_frame(),
                                        RigidTransform(RotationMatrix.MakeZRotation(np.pi / 2), [-0.025, 0, 0])))
    balls = {}
    for name, mass_kg in (("palm_ball", 0.3), ("tip_ball", 0.1)):
        ball = plant.AddRigidBody(name, SpatialInertia.SolidSphereWithMass(mass_kg, 0.004))
        plant.RegisterCollisionGeometry(ball, RigidTransform(), Sphere(0.004), name, FRICTION)
        balls[name] = (ball, mass_kg)
    plant.Finalize()
    return builder, plant, scene_graph, balls


def test_whole_set_responds_only_where_touched():
    builder, plant, scene_graph, balls = _stand_in_hand()
    systems = hand_sensors.add_upenn_hand_sensors(builder, plant, scene_graph)
    assert len(systems) == 13
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    # A ball on the palm at (+15, −10) mm, and one on finger_a's flat fingertip pad
    # 10 mm behind the start of the curve (tip frame x = −10 mm).
    plant.SetFreeBodyPose(plant_context, balls["palm_ball"][0], RigidTransform([0.015, -0.01, 0.0042]))
    plant.SetFreeBodyPose(plant_context, balls["tip_ball"][0], RigidTransform([0.09, 0.2, 0.0042]))
    simulator.AdvanceTo(0.3)

    def out(name, port):
        system = systems[name]
        return system.GetOutputPort(port).Eval(system.GetMyContextFromRoot(context))

    g = 9.81
    assert out("hand_palm_tactile", "normal_force")[0] == pytest.approx(0.3 * g, rel=0.05)
    assert np.allclose(out("hand_palm_tactile", "center_of_pressure"), [0.015, -0.01, 0.0], atol=2.5e-3)
    assert out("hand_finger_a_tip_flat_tactile", "normal_force")[0] == pytest.approx(0.1 * g, rel=0.05)
    # The flat patch's frame is 11.25 mm behind the tip frame, on the palmar face.
    assert np.allclose(out("hand_finger_a_tip_flat_tactile", "center_of_pressure"), [0.00125, 0.0, 0.0],
                       atol=2.5e-3)
    # S is turned 90° about z: the weight's push down on the pad is −z in S too, and its
    # moment about So (15 mm behind the ball, along F's x = S's −y) is about S's +x.
    f_S = out("hand_finger_a_tip_ft", "force")
    m_S = out("hand_finger_a_tip_ft", "moment")
    assert np.allclose(f_S, [0.0, 0.0, -0.1 * g], atol=0.05 * 0.1 * g)
    assert np.allclose(m_S, [0.015 * 0.1 * g, 0.0, 0.0], atol=0.05 * 0.015 * 0.1 * g)
    touched = {"hand_palm_tactile", "hand_finger_a_tip_flat_tactile", "hand_finger_a_tip_ft"}
    for name in set(systems) - touched:
        for port in range(systems[name].num_output_ports()):
            assert not out(name, systems[name].get_output_port(port).get_name()).any(), name


def test_the_whole_set_reads_the_contact_results_once_per_sample():
    # One ContactDigester feeds all 13 sensors: a sample instant reads the plant's point
    # pairs once, not once per sensor (issue 13).
    from hand_drake.sensors.contact_forces import ContactDigest, ContactDigester

    builder, plant, scene_graph, balls = _stand_in_hand()
    systems = hand_sensors.add_upenn_hand_sensors(builder, plant, scene_graph)
    digesters = [s for s in builder.GetSystems() if isinstance(s, ContactDigester)]
    assert len(digesters) == 1
    made = []
    original = ContactDigest.__init__

    def counting(self, contact_results=None):
        made.append(contact_results is not None)
        original(self, contact_results)

    ContactDigest.__init__ = counting
    try:
        simulator = Simulator(builder.Build())
        plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
        plant.SetFreeBodyPose(plant_context, balls["palm_ball"][0], RigidTransform([0.015, -0.01, 0.0042]))
        simulator.AdvanceTo(0.1)  # samples at 0, 28, 56 and 84 ms
    finally:
        ContactDigest.__init__ = original
    assert len(systems) == 13
    assert sum(made) == 4
