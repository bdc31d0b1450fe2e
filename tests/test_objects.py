"""The object catalogue: valid inertias, the payload limit, overrides, contact on a table."""

import numpy as np
import pytest

from hand_drake.errors import InputError
from hand_drake.objects.catalogue import CATALOGUE, OBJECT_NAMES, get_object_spec
from hand_drake.objects.drake_adapter import add_object, prism_unit_inertia
from hand_drake.objects.geometry import convex_pieces, polygon_area
from hand_drake.objects.payload import PAYLOAD_LIMIT_KG
from hand_drake.objects.spec import Part


def test_every_object_is_within_payload_and_has_a_mode():
    from hand_drake.params.upenn_hand import GRASP_MODES

    for spec in CATALOGUE.values():
        assert 0 < spec.mass_kg <= PAYLOAD_LIMIT_KG
        assert spec.default_mode in GRASP_MODES
        assert spec.rest_height_m > 0 and spec.height_m >= spec.rest_height_m


def test_overrides_and_payload_limit():
    assert get_object_spec("box", mass_kg=0.3).mass_kg == pytest.approx(0.3)
    assert get_object_spec("box", friction=0.2).friction == pytest.approx(0.2)
    with pytest.raises(InputError, match="exceeds the payload"):
        get_object_spec("box", mass_kg=0.8)
    assert get_object_spec("box", mass_kg=0.8, force_overweight=True).mass_kg == pytest.approx(0.8)
    with pytest.raises(InputError, match="object must be one of"):
        get_object_spec("anvil")
    with pytest.raises(InputError, match="object friction"):
        get_object_spec("box", friction=-0.1)
    with pytest.raises(InputError, match="object mass_kg"):
        get_object_spec("box", mass_kg=float("nan"))


@pytest.mark.parametrize("name", OBJECT_NAMES)
def test_object_rests_on_a_floor_at_its_rest_height(name):
    """Each object, dropped 1 mm onto a floor, settles with its lowest point on the floor:
    O ends rest_height_m up, within the contact compliance (1.5 mm)."""
    from pydrake.geometry import HalfSpace, ProximityProperties, AddContactMaterial
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import (AddMultibodyPlantSceneGraph, CoulombFriction,
                                         DiscreteContactApproximation)
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.000875)
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSimilar)
    props = ProximityProperties()
    AddContactMaterial(dissipation=20.0, point_stiffness=2e4, friction=CoulombFriction(0.8, 0.8), properties=props)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), "floor", props)
    spec = CATALOGUE[name]
    body = add_object(plant, spec)
    plant.Finalize()
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetFreeBodyPose(context, body, RigidTransform([0, 0, spec.rest_height_m + 0.001]))
    simulator.AdvanceTo(0.5)
    z = plant.EvalBodyPoseInWorld(context, body).translation()[2]
    assert abs(z - spec.rest_height_m) < 1.5e-3
    assert np.linalg.norm(plant.EvalBodySpatialVelocityInWorld(context, body).translational()) < 1e-2


def test_prism_inertia_matches_a_box_and_triangulation_keeps_the_area():
    """A square prism has a box's inertia; the irregular prism's convex pieces tile it."""
    from pydrake.multibody.tree import UnitInertia

    a, h = 0.04, 0.10
    square = Part("prism", (h,), 1000.0, vertices_m=((-a / 2, -a / 2), (a / 2, -a / 2), (a / 2, a / 2), (-a / 2, a / 2)))
    np.testing.assert_allclose(prism_unit_inertia(square).CopyToFullMatrix3(),
                               UnitInertia.SolidBox(a, a, h).CopyToFullMatrix3(), rtol=1e-12, atol=1e-15)
    irregular = CATALOGUE["irregular_prism"].parts[0]
    pieces = convex_pieces(irregular)
    assert len(pieces) > 1
    assert sum(polygon_area(p) for p in pieces) == pytest.approx(polygon_area(np.array(irregular.vertices_m)))


def test_only_the_drake_adapter_imports_pydrake():
    import subprocess
    import sys

    code = ("import sys; import hand_drake.objects.catalogue, hand_drake.objects.payload; "
            "assert not any(m == 'pydrake' or m.startswith('pydrake.') for m in sys.modules), 'pydrake imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
