"""The UPenn Hand model: generated from the params, parses strictly, App. A's numbers,
frames and collision geometry where the README says, and it steps."""

import math
from dataclasses import replace

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.hand.hand_model import (
    ACTUATED_JOINTS, FINGER_GEOMETRIES, PALM_JOINTS, SENSOR_FRAMES, add_upenn_hand, set_grasp_mode)
from hand_drake.hand.upenn_hand_sdf import generate_model, generate_sdf, mesh_path, model_path
from hand_drake.params.upenn_hand import FINGERS, GRASP_MODES, UPennHandParams
from hand_drake.units import CM, DEG


def make_plant(**kwargs):
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=0.875e-3, discrete_contact_approximation="similar"), builder)
    model = add_upenn_hand(plant, **kwargs)
    return builder, plant, scene_graph, model


@pytest.fixture(scope="module")
def finalized():
    builder, plant, scene_graph, model = make_plant()
    plant.Finalize()
    return plant, model


def test_checked_in_model_is_a_fresh_generation():
    sdf, meshes = generate_model()
    assert model_path().read_text() == sdf, "run `python -m hand_drake.hand.upenn_hand_sdf`"
    assert set(meshes) == {"palm_pad", "link1_pad", "link2_pad", "tip_pad", "tip"}
    for name, text in meshes.items():
        assert mesh_path(name).read_text() == text, "run `python -m hand_drake.hand.upenn_hand_sdf`"


def test_generation_follows_the_params():
    """A longer link 1 in the params puts every finger's joint-2 axis that much further
    from its joint-1 axis in the parsed model."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from hand_drake.parsing import configure_parser

    params = UPennHandParams()
    for link1 in (params.finger.link1_length_m, 7.0 * CM):
        plant = MultibodyPlant(0.875e-3)
        sdf = generate_sdf(replace(params, finger=replace(params.finger, link1_length_m=link1)))
        (instance,) = configure_parser(Parser(plant)).AddModelsFromString(sdf, "sdf")
        plant.Finalize()
        context = plant.CreateDefaultContext()
        for finger in FINGERS:
            joint1 = plant.GetJointByName(f"hand_{finger}_joint_1", instance)
            joint2 = plant.GetJointByName(f"hand_{finger}_joint_2", instance)
            X = plant.CalcRelativeTransform(context, joint1.frame_on_child(), joint2.frame_on_parent())
            axis = joint1.revolute_axis()
            offset = X.translation() - np.dot(X.translation(), axis) * axis  # across the parallel axes
            assert np.linalg.norm(offset) == pytest.approx(link1, abs=1e-12)


def test_model_parses_strictly_and_names_no_remote_package(finalized):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    text = model_path().read_text()
    assert "package://drake_models" not in text
    plant = MultibodyPlant(0.875e-3)
    parser = Parser(plant)
    parser.SetStrictParsing()  # warnings become errors
    parser.AddModels(str(model_path()))
    plant.Finalize()
    assert plant.num_bodies() == finalized[0].num_bodies()


def test_seven_dof_four_motors(finalized):
    plant, model = finalized
    joints = [plant.get_joint(i) for i in plant.GetJointIndices(model.model_instance)]
    revolute = [j.name() for j in joints if j.num_positions() == 1]
    assert sorted(revolute) == sorted(ACTUATED_JOINTS + (PALM_JOINTS[1],))
    assert plant.num_constraints() == 1  # hand_palm_joint_b mimics hand_palm_joint_a
    assert len(revolute) - plant.num_constraints() == 7
    actuated = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(model.model_instance)]
    assert tuple(actuated) == ACTUATED_JOINTS
    for index in plant.GetJointActuatorIndices(model.model_instance):
        assert plant.get_joint_actuator(index).has_controller()


def test_mass_is_app_a_1_5_kg_and_inertias_are_valid(finalized):
    plant, model = finalized
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(model.model_instance)]
    assert sum(b.default_mass() for b in bodies) == pytest.approx(1.5, abs=1e-9)
    for body in bodies:
        assert body.default_mass() > 0
        assert body.default_spatial_inertia().IsPhysicallyValid(), body.name()


def test_joint_ranges_are_135_and_90_degrees(finalized):
    plant, model = finalized
    for finger in FINGERS:
        j1 = model.joint(f"hand_{finger}_joint_1")
        j2 = model.joint(f"hand_{finger}_joint_2")
        assert (j1.position_upper_limits()[0] - j1.position_lower_limits()[0]) == pytest.approx(135 * DEG)
        assert (j2.position_upper_limits()[0] - j2.position_lower_limits()[0]) == pytest.approx(90 * DEG)
        assert j1.position_lower_limits()[0] == pytest.approx(-45 * DEG)
    for name in PALM_JOINTS:
        joint = model.joint(name)
        assert joint.position_lower_limits()[0] == pytest.approx(0.0)
        assert joint.position_upper_limits()[0] == pytest.approx(180 * DEG)


def test_palm_is_8_cm_from_the_mounting_plate_and_frames_are_where_documented(finalized):
    plant, model = finalized
    context = plant.CreateDefaultContext()
    M, H = model.frames["hand_mount"], model.frames["hand_palm"]
    X_MH = plant.CalcRelativeTransform(context, M, H)
    np.testing.assert_allclose(X_MH.translation(), [0, 0, 0.08], atol=1e-12)
    np.testing.assert_allclose(X_MH.rotation().matrix(), np.eye(3), atol=1e-12)
    half_t = UPennHandParams().finger.thickness_m / 2

    def pose(name):
        return plant.CalcRelativeTransform(context, H, plant.GetFrameByName(name, model.model_instance))

    # Open hand, cylindrical mode: the thumb leans 45° open towards -x; its first link's
    # tactile frame sits on the palmar surface (towards +x once closed), z out of it.
    for finger, closing_x in (("thumb", +1.0), ("finger_a", -1.0), ("finger_b", -1.0)):
        knuckle = pose(f"hand_{finger}_knuckle")
        np.testing.assert_allclose(knuckle.rotation().matrix()[:, 0], [closing_x, 0, 0], atol=1e-12)
        tactile = pose(f"hand_{finger}_link1_tactile")
        q1 = -45 * DEG
        palmar = closing_x * np.array([math.cos(q1), 0, 0]) + np.array([0, 0, -math.sin(q1)])
        along = closing_x * np.array([math.sin(q1), 0, 0]) + np.array([0, 0, math.cos(q1)])
        np.testing.assert_allclose(tactile.rotation().matrix()[:, 2], palmar, atol=1e-12)
        np.testing.assert_allclose(tactile.rotation().matrix()[:, 0], along, atol=1e-12)
        np.testing.assert_allclose(tactile.translation(), knuckle.translation() + 0.03 * along + half_t * palmar,
                                   atol=1e-12)
    for name in SENSOR_FRAMES:
        assert name in model.frames


def test_taxel_grids_fit_on_their_pads(finalized):
    """App. C's arrays (palm 21 × 30, joint one 6 × 12 at 2.5 mm; fingertip 6 × 9 at
    2.5 mm flat and 11 across × 15 around the 6 mm radius at 1.25 mm) fit on the pads."""
    plant, model = finalized
    inspector = model.scene_graph.model_inspector()

    def extent(name):
        """Size (x, y, z) of a pad's crowned collision shell, in its geometry frame."""
        hull = inspector.GetShape(model.geometry_id(name)).GetConvexHull()
        v = np.array([hull.vertex(i) for i in range(hull.num_vertices())])
        return v.max(axis=0) - v.min(axis=0)

    palm = extent("hand_palm_pad")
    assert palm[0] >= 30 * 2.5e-3 and palm[1] >= 21 * 2.5e-3  # x along the 10 cm side
    for finger in FINGERS:
        link1 = extent(f"hand_{finger}_link1_pad")
        assert link1[1] >= 6 * 2.5e-3 and link1[2] >= 12 * 2.5e-3
        tip_pad = extent(f"hand_{finger}_tip_pad")
        assert tip_pad[1] >= 6 * 2.5e-3 and tip_pad[2] >= 9 * 2.5e-3 - 1e-12
        tip = extent(f"hand_{finger}_tip")
        assert tip[0] / 2 == pytest.approx(6e-3)  # the barrel's waist is the 6 mm tip radius
        assert tip[1] >= 11 * 1.25e-3
        assert 15 * 1.25e-3 <= math.pi * tip[0] / 2  # 15 taxels around fit in half a turn


def test_collision_geometry_is_named_and_filtered_as_documented(finalized):
    plant, model = finalized
    inspector = model.scene_graph.model_inspector()
    names = set(model.geometry_names())
    for finger in FINGERS:
        for part in FINGER_GEOMETRIES:
            assert f"hand_{finger}_{part}" in names
    assert {"hand_palm_pad", "hand_palm_shell", "hand_base_shell"} <= names

    def filtered(a, b):
        return inspector.CollisionFiltered(model.geometry_id(a), model.geometry_id(b))

    assert filtered("hand_palm_pad", "hand_thumb_tip")
    assert filtered("hand_thumb_link1_pad", "hand_thumb_tip")
    assert filtered("hand_finger_a_base_shell", "hand_finger_b_link1_back")
    # Different fingers' links do collide: the pinch squeezes the movable fingers' sides.
    assert not filtered("hand_finger_a_link1_back", "hand_finger_b_link1_back")
    assert not filtered("hand_thumb_tip", "hand_finger_a_tip")


def test_grasp_mode_presets_turn_the_movable_fingers(finalized):
    plant, model = finalized
    context = plant.CreateDefaultContext()
    H = model.frames["hand_palm"]

    def closing(finger):
        knuckle = plant.GetFrameByName(f"hand_{finger}_knuckle", model.model_instance)
        return plant.CalcRelativeTransform(context, H, knuckle).rotation().matrix()[:, 0]

    set_grasp_mode(model, context, "cylindrical")
    np.testing.assert_allclose(closing("finger_a"), -closing("thumb"), atol=1e-12)
    set_grasp_mode(model, context, "tip")
    np.testing.assert_allclose(closing("finger_a"), -closing("finger_b"), atol=1e-12)
    set_grasp_mode(model, context, "hook")
    np.testing.assert_allclose(closing("finger_a"), closing("thumb"), atol=1e-12)
    set_grasp_mode(model, context, "spherical")

    def knuckle(finger):
        frame = plant.GetFrameByName(f"hand_{finger}_knuckle", model.model_instance)
        return plant.CalcRelativeTransform(context, H, frame).translation()

    # The three flexion planes (through each knuckle, spanned by its closing direction and
    # H's z) meet at one point on H's x axis, equidistant from the three knuckles.
    thumb, a, b = knuckle("thumb"), knuckle("finger_a"), knuckle("finger_b")
    ca = closing("finger_a")
    x_meet = a[0] - a[1] * ca[0] / ca[1]  # where finger_a's plane crosses y = 0
    meet = np.array([x_meet, 0.0, thumb[2]])
    for finger, p in (("finger_a", a), ("finger_b", b)):
        c = closing(finger)
        v = meet - p
        assert abs(c[0] * v[1] - c[1] * v[0]) < 1e-12  # the plane passes through it
    distances = [np.linalg.norm((meet - p)[:2]) for p in (thumb, a, b)]
    np.testing.assert_allclose(distances, distances[0], rtol=1e-9)
    psi = set_grasp_mode(model, context, "pinch")
    assert [model.joint(j).get_angle(context) for j in PALM_JOINTS] == [psi, psi]
    with pytest.raises(InputError, match="pinch, cylindrical, spherical, tip, hook"):
        set_grasp_mode(model, context, "fist")
    assert set(GRASP_MODES) == {"pinch", "cylindrical", "spherical", "tip", "hook"}


def test_weld_to_a_parent_frame_at_a_pose():
    from pydrake.math import RigidTransform, RollPitchYaw
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import SpatialInertia, UnitInertia

    plant = MultibodyPlant(0.875e-3)
    flange = plant.AddRigidBody("flange", SpatialInertia(1.0, np.zeros(3), UnitInertia.SolidSphere(0.05)))
    plant.WeldFrames(plant.world_frame(), flange.body_frame(), RigidTransform([0.3, 0.0, 0.5]))
    X_PM = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.0, 0.01, 0.02])
    model = add_upenn_hand(plant, parent_frame=flange.body_frame(), X_PM=X_PM)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    X = plant.CalcRelativeTransform(context, flange.body_frame(), model.frames["hand_mount"])
    assert X.IsNearlyEqualTo(X_PM, 1e-12)
    with pytest.raises(InputError, match="not finalised"):
        add_upenn_hand(plant)


def test_model_steps_and_holds_still_with_the_drives_idle():
    from hand_drake.station.hand_bench import HandBench

    bench = HandBench(mode="spherical")
    start = bench.joint_angles()
    bench.advance(0.05)
    angles = bench.joint_angles()
    assert np.all(np.isfinite(angles))
    np.testing.assert_allclose(angles, start, atol=0.05 * DEG)


def test_readme_pictures_every_grasp_mode():
    from hand_drake.parsing import MODELS_DIR

    readme = (MODELS_DIR / "upenn_hand" / "README.md").read_text()
    for mode in GRASP_MODES:
        picture = MODELS_DIR / "upenn_hand" / f"grasp_{mode}.png"
        assert picture.stat().st_size > 5_000 and picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"(grasp_{mode}.png)" in readme
    for name in SENSOR_FRAMES:
        generic = name
        for finger in FINGERS:
            generic = generic.replace(f"hand_{finger}_", "hand_<finger>_")
        assert f"`{generic}`" in readme, f"{name} is documented"
