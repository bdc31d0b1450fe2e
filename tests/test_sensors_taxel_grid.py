"""The taxel grid's pressure model on its own: force conservation, edges, off-array
contacts, centre of pressure, and the cylinder's geometry (pure numpy, no plant)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hand_drake.sensors.tactile_array import TactileArrayConfig
from hand_drake.sensors.taxel_grid import TaxelGrid

PITCH_M = 2.5e-3
FLAT = TactileArrayConfig("palm", "palm_frame", rows=21, cols=30, pitch_m=PITCH_M, geometry_names=("pad",))
CURVED = TactileArrayConfig("tip", "tip_frame", rows=11, cols=15, pitch_m=1.25e-3, geometry_names=("tip",),
                            patch="cylindrical", radius_m=6e-3)


def _inner_point(grid, fraction_u, fraction_v):
    """A surface point at least 3σ inside the sensing area's edges."""
    margin = 3.0 * grid.config.footprint_std_m
    u = (2 * fraction_u - 1) * (grid.half_width_u_m - margin)
    v = (2 * fraction_v - 1) * (grid.half_width_v_m - margin)
    return u, v


unit = st.floats(0.0, 1.0)


@settings(max_examples=60, deadline=None)
@given(unit, unit, st.floats(0.01, 100.0), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))
def test_force_on_the_array_is_conserved_and_centred(fu, fv, force_N, tx, ty):
    """A push anywhere 3σ inside the edges: Σ p·A = normal force within 0.5 %, centre of
    pressure within half a pitch of the contact; friction does not add pressure."""
    grid = TaxelGrid(FLAT)
    u, v = _inner_point(grid, fu, fv)
    f_K = np.array([tx * force_N, ty * force_N, -force_N])  # into the skin, with friction
    image = grid.pressure_image_Pa([[u, v, 0.0]], [f_K])
    assert grid.normal_force_N(image) == pytest.approx(force_N, rel=5e-3)
    cop = grid.center_of_pressure_K(image)
    assert np.hypot(cop[0] - u, cop[1] - v) < 0.5 * PITCH_M
    assert cop[2] == 0.0


@settings(max_examples=40, deadline=None)
@given(unit, unit)
def test_curved_patch_conserves_force_along_the_inward_normal(fu, fv):
    grid = TaxelGrid(CURVED)
    u, v = _inner_point(grid, fu, fv)
    p_KC = grid.surface_point_K(u, v)
    n_K = np.array([p_KC[0], 0.0, p_KC[2]]) / CURVED.radius_m  # outward normal
    image = grid.pressure_image_Pa([p_KC], [-2.0 * n_K])
    assert grid.normal_force_N(image) == pytest.approx(2.0, rel=5e-3)
    cop = grid.center_of_pressure_K(image)
    assert np.linalg.norm(cop - p_KC) < 0.5 * CURVED.pitch_m
    assert np.hypot(cop[0], cop[2]) == pytest.approx(CURVED.radius_m, rel=1e-9)  # on the skin


def test_no_contact_gives_an_empty_image():
    grid = TaxelGrid(FLAT)
    image = grid.pressure_image_Pa(np.zeros((0, 3)), np.zeros((0, 3)))
    assert image.shape == (21, 30) and not image.any()
    assert np.array_equal(grid.center_of_pressure_K(image), np.zeros(3))


@pytest.mark.parametrize("p_KC, f_K, why", [
    ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], "pulling away from the skin"),
    ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], "purely tangential"),
    ([0.0, 0.0, -0.005], [0.0, 0.0, -1.0], "on the pad's back face, 5 mm below the skin"),
    ([0.0390, 0.0, 0.0], [0.0, 0.0, -1.0], "more than σ (1.25 mm) beyond the x edge (37.5 mm)"),
    ([0.0, -0.0278, 0.0], [0.0, 0.0, -1.0], "more than σ beyond the y edge (26.25 mm)"),
])
def test_contacts_off_the_skin_give_nothing(p_KC, f_K, why):
    grid = TaxelGrid(FLAT)
    assert not grid.pressure_image_Pa([p_KC], [f_K]).any(), why


def test_contact_on_the_edge_loses_the_part_of_its_footprint_beyond_it():
    grid = TaxelGrid(FLAT)
    image = grid.pressure_image_Pa([[grid.half_width_u_m, 0.0, 0.0]], [[0.0, 0.0, -1.0]])
    assert grid.normal_force_N(image) == pytest.approx(0.5, rel=1e-3)
    assert image[:, -1].sum() > 0 and not image[:, :20].any()


def test_contact_just_beyond_the_edge_presses_the_edge_taxels_through_the_skin():
    grid = TaxelGrid(FLAT)
    sigma = grid.config.footprint_std_m
    image = grid.pressure_image_Pa([[grid.half_width_u_m + 0.5 * sigma, 0.0, 0.0]], [[0.0, 0.0, -1.0]])
    # The footprint's share inside the edge: Φ(−0.5) = 0.309.
    assert grid.normal_force_N(image) == pytest.approx(0.3085, rel=1e-3)
    assert image[:, -1].sum() > 0 and not image[:, :20].any()


def test_several_contacts_add_and_their_centre_of_pressure_is_the_force_weighted_mean():
    grid = TaxelGrid(FLAT)
    points = [[-0.01, -0.005, 0.0], [0.02, 0.01, 0.0]]
    forces = [[0.0, 0.0, -1.0], [0.0, 0.0, -3.0]]
    image = grid.pressure_image_Pa(points, forces)
    assert grid.normal_force_N(image) == pytest.approx(4.0, rel=1e-3)
    expected = (1.0 * np.array(points[0]) + 3.0 * np.array(points[1])) / 4.0
    assert np.allclose(grid.center_of_pressure_K(image), expected, atol=0.1 * PITCH_M)


def test_image_layout_rows_along_y_columns_along_x():
    grid = TaxelGrid(FLAT)
    positions = grid.taxel_positions_K()
    i, j = 3, 25
    image = grid.pressure_image_Pa([positions[i, j]], [[0.0, 0.0, -1.0]])
    assert np.unravel_index(image.argmax(), image.shape) == (i, j)
    assert positions[i, j, 0] == pytest.approx((j - 14.5) * PITCH_M)
    assert positions[i, j, 1] == pytest.approx((i - 10.0) * PITCH_M)


def test_cylinder_taxels_lie_on_the_skin_around_the_tip():
    grid = TaxelGrid(CURVED)
    positions = grid.taxel_positions_K()
    normals = grid.taxel_normals_K()
    assert np.allclose(np.hypot(positions[..., 0], positions[..., 2]), 6e-3)
    assert np.allclose(np.linalg.norm(normals, axis=-1), 1.0)
    assert np.allclose(positions * [1, 0, 1], normals * 6e-3)
    # Middle column faces +x (the end of the finger); 15 columns at 1.25 mm on 6 mm span
    # 3.125 rad, so the first column is 0.5° from +z (palmar), the last 0.5° from −z.
    assert np.allclose(normals[5, 7], [1.0, 0.0, 0.0])
    first_phi = math.atan2(normals[0, 0, 0], normals[0, 0, 2])
    assert first_phi == pytest.approx(math.pi / 2 - 7 * 1.25 / 6, abs=1e-12)
    assert positions[0, 0, 1] == pytest.approx(-5 * 1.25e-3)


def test_cylinder_contact_behind_the_patch_gives_nothing():
    grid = TaxelGrid(CURVED)
    r = 6e-3
    phi = -math.pi / 2  # the proximal side, opposite the patch's middle
    p_KC = [r * math.sin(phi), 0.0, r * math.cos(phi)]
    f_K = [-math.sin(phi), 0.0, -math.cos(phi)]
    assert not grid.pressure_image_Pa([p_KC], [f_K]).any()
