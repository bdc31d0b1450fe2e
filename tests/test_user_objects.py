"""A scenario's own objects: validation of every field, mesh mass properties against an
analytic prism, a mesh that is not closed, the one catalogue look-up, ``hand-drake
objects``, and (slow) the default cylindrical program grasping a user prism and the
shipped mesh bottle."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hand_drake.episode.runner import run_episode
from hand_drake.errors import InputError
from hand_drake.objects.catalogue import OBJECT_NAMES, get_object_spec, object_names
from hand_drake.objects.drake_adapter import prism_unit_inertia
from hand_drake.objects.geometry import polygon_area
from hand_drake.objects.mesh import mesh_properties
from hand_drake.objects.spec import Part
from hand_drake.station.scenario import load_scenario, scenario_from_data, with_overrides

ROOT = Path(__file__).resolve().parents[1]
HEXAGON = [[0.04, 0.0], [0.02, 0.0346], [-0.02, 0.0346], [-0.04, 0.0], [-0.02, -0.0346], [0.02, -0.0346]]


def hex_can(**changes):
    part = {"kind": "prism", "vertices_m": HEXAGON, "size_m": [0.10], "density_kg_per_m3": 275}
    part.update(changes.pop("part", {}))
    obj = {"parts": [part], "friction": 0.8, "default_mode": "cylindrical"}
    obj.update(changes)
    return obj


def prism_obj_file(path: Path, vertices_xy, height_m, *, drop_face=False) -> Path:
    """A closed, outward-wound OBJ of the prism (triangulated caps), optionally with its top missing."""
    n = len(vertices_xy)
    lines = [f"v {x!r} {y!r} {z!r}" for z in (-height_m / 2, height_m / 2) for x, y in vertices_xy]
    faces = [(1, i + 2, i + 1) for i in range(1, n - 1)]  # bottom, facing down
    if not drop_face:
        faces += [(n + 1, n + i + 1, n + i + 2) for i in range(1, n - 1)]  # top, facing up
    for i in range(n):
        j = (i + 1) % n
        faces += [(i + 1, j + 1, n + j + 1), (i + 1, n + j + 1, n + i + 1)]
    lines += ["f " + " ".join(map(str, f)) for f in faces]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_scenario_object_extends_the_catalogue_for_that_scenario():
    scenario = scenario_from_data({"objects": {"hex_can": hex_can()}, "object": {"name": "hex_can"},
                                   "campaign": {"objects": ["hex_can", "cylinder"]}})
    spec = scenario.object_spec()
    area = 3 * math.sqrt(3) / 2 * 0.04 ** 2  # the regular hexagon's; its vertices are rounded to 0.1 mm
    assert spec.mass_kg == pytest.approx(275 * area * 0.10, rel=2e-3)
    assert spec.mass_kg == pytest.approx(275 * polygon_area(np.array(HEXAGON)) * 0.10, rel=1e-12)
    assert spec.bounding_box_m == pytest.approx((0.08, 0.0692, 0.10))
    assert spec.default_mode == "cylindrical" and spec.rest_height_m == pytest.approx(0.05)
    assert object_names(scenario.user_objects) == OBJECT_NAMES + ("hex_can",)
    with pytest.raises(InputError, match=r"object must be one of .*egg; got 'hex_can'"):
        get_object_spec("hex_can")  # not without the scenario
    with pytest.raises(InputError, match=r"object must be one of .*egg, hex_can; got 'anvil'"):
        with_overrides(scenario, object={"name": "anvil"})


def test_mass_kg_instead_of_densities_and_a_polygon_given_clockwise_off_centre():
    clockwise = [[x + 0.01, y - 0.02] for x, y in reversed(HEXAGON)]
    scenario = scenario_from_data({"objects": {"hex": hex_can(mass_kg=0.2, part={"vertices_m": clockwise,
                                                                                  "density_kg_per_m3": None})},
                                   "object": {"name": "hex"}})
    spec = scenario.object_spec()
    assert spec.mass_kg == pytest.approx(0.2)
    v = np.array(spec.parts[0].vertices_m)
    assert v.mean(axis=0) == pytest.approx([0.0, 0.0], abs=1e-12)  # centred (regular: centroid = mean)
    assert spec.bounding_radius_m == pytest.approx(0.04, abs=1e-4)


def test_mesh_mass_properties_match_an_analytic_prism(tmp_path):
    """Drake's volume integral of a closed hexagonal-prism OBJ agrees with the polygon
    formulas within 1 % (in fact to round-off); the mesh's frame is moved to its centroid."""
    vertices = np.array(HEXAGON) + [0.005, 0.01]  # off the origin: the centroid moves
    h = 0.10
    path = prism_obj_file(tmp_path / "hex.obj", vertices.tolist(), h)
    mesh = mesh_properties(path, 1.0)
    prism = Part("prism", (h,), 1.0, vertices_m=tuple(map(tuple, vertices - vertices.mean(axis=0))))
    assert mesh.volume_m3 == pytest.approx(prism.volume_m3(), rel=1e-2)
    np.testing.assert_allclose(mesh.p_PF_m, [-0.005, -0.01, 0.0], atol=1e-9)
    G_prism = prism_unit_inertia(prism).CopyToFullMatrix3()
    np.testing.assert_allclose(np.array(mesh.unit_inertia_m2), G_prism, rtol=1e-2, atol=1e-2 * np.max(G_prism))
    assert mesh.volume_m3 == pytest.approx(prism.volume_m3(), rel=1e-9)  # what was measured
    # A scale (an OBJ in cm) scales volume by scale³ and the unit inertia by scale².
    cm = prism_obj_file(tmp_path / "hex_cm.obj", (100 * vertices).tolist(), 100 * h)
    scaled = mesh_properties(cm, 0.01)
    assert scaled.volume_m3 == pytest.approx(mesh.volume_m3, rel=1e-9)
    np.testing.assert_allclose(scaled.unit_inertia_m2, mesh.unit_inertia_m2, rtol=1e-9, atol=1e-15)


def test_a_mesh_that_is_not_closed_or_is_wound_inward_is_refused(tmp_path):
    open_path = prism_obj_file(tmp_path / "open.obj", HEXAGON, 0.1, drop_face=True)
    with pytest.raises(InputError, match=r"is not a closed \(watertight\) mesh: \d+ of its edges"):
        mesh_properties(open_path)
    inward = tmp_path / "inward.obj"
    text = prism_obj_file(tmp_path / "out.obj", HEXAGON, 0.1).read_text().splitlines()
    inward.write_text("\n".join(" ".join(["f", *reversed(ln.split()[1:])]) if ln.startswith("f ") else ln
                                for ln in text) + "\n")
    with pytest.raises(InputError, match=r"wound clockwise seen from outside"):
        mesh_properties(inward)
    with pytest.raises(InputError, match=r"objects\.jar\.parts\[0\]\.path '.*open\.obj' is not a closed"):
        scenario_from_data({"objects": {"jar": {"parts": [{"kind": "mesh", "path": str(open_path),
                                                           "density_kg_per_m3": 300}]}}})


def test_a_mesh_path_is_relative_to_the_scenario_file(tmp_path):
    prism_obj_file(tmp_path / "hex.obj", (100 * np.array(HEXAGON)).tolist(), 10.0)
    (tmp_path / "mine.yaml").write_text(
        "objects:\n  jar:\n    parts:\n      - {kind: mesh, path: hex.obj, scale: 0.01, density_kg_per_m3: 275}\n"
        "object: {name: jar}\n")
    scenario = load_scenario(tmp_path / "mine.yaml")
    assert Path(scenario.objects["jar"].parts[0].path) == (tmp_path / "hex.obj").resolve()
    assert scenario.object_spec().mass_kg == pytest.approx(get_object_spec_hex_mass(), rel=1e-9)


def get_object_spec_hex_mass():
    return scenario_from_data({"objects": {"h": hex_can()}}).user_objects["h"].mass_kg


def test_the_shipped_example_scenario_defines_a_prism_and_a_mesh():
    scenario = load_scenario("user_objects")
    kinds = {name: spec.parts[0].kind for name, spec in scenario.user_objects.items()}
    assert kinds == {"hex_can": "prism", "bottle": "mesh"}
    bottle = scenario.user_objects["bottle"]
    assert bottle.bounding_box_m == pytest.approx((0.076, 0.076, 0.12), abs=1e-6)
    assert 0.1 < bottle.mass_kg < 0.15
    assert Path(bottle.parts[0].path).is_file()


def test_the_shipped_mesh_is_package_data():
    text = (ROOT / "pyproject.toml").read_text()
    assert '"scenarios/*.obj"' in text and (ROOT / "hand_drake" / "scenarios" / "bottle.obj").is_file()


def _obj(**fields):
    return {"objects": {"mine": fields}}


def _part(**fields):
    part = {"kind": "box", "size_m": [0.05, 0.05, 0.1], "density_kg_per_m3": 300}
    part.update(fields)
    return _obj(parts=[part])


P = r"scenario\.objects\.mine\.parts\[0\]"
O = r"scenario\.objects\.mine"
# Every field of a user object, each bad value → the message naming it.
BAD_OBJECTS = [
    (_obj(parts=[]), rf"{O}: parts must list at least one part"),
    (_obj(parts="box"), rf"{O}\.parts must be a list"),
    (_obj(shape="box"), rf"{O}\.shape is not a known field; allowed: .*parts"),
    (_part(kind="cone"), rf"{P}\.kind must be one of 'box', 'cylinder', 'sphere', 'ellipsoid', 'prism', 'mesh'"),
    (_part(size_m=[0.05, 0.05]), rf"{P}: size_m must have 3 entries for a box \(full x, y, z\), got 2"),
    (_part(kind="cylinder", size_m=[0.04]), rf"{P}: size_m must have 2 entries for a cylinder"),
    (_part(size_m=[0.05, 0.05, 0.0]), rf"{P}: size_m\[2\] must be in \[0\.001, 1\] m, got 0 m"),
    (_part(size_m=[0.05, "wide", 0.1]), rf"{P}\.size_m\[1\] must be a number, got 'wide'"),
    (_part(density_kg_per_m3=-5), rf"{P}: density_kg_per_m3 must be in \[1, 20000\] kg/m³, got -5"),
    (_part(density_kg_per_m3=None), rf"{O}: parts\[0\]\.density_kg_per_m3 is missing: give every part's density, "
                                    r"or the object's mass_kg"),
    (_part(xyz_m=[0.0, 0.0, 2.0]), rf"{P}: xyz_m\[2\] must be in \[-0\.5, 0\.5\] m"),
    (_part(xyz_m=[0.0, 0.0]), rf"{P}\.xyz_m must have 3 entries, got 2"),
    (_part(rpy_rad=[0.0, 0.0, float("nan")]), rf"{P}\.rpy_rad\[2\] must be a finite number"),
    (_part(rpy_rad=[0.0, 0.0, 7.0]), rf"{P}: rpy_rad\[2\] must be in \[-6\.28319, 6\.28319\] rad"),
    (_part(vertices_m=[[0, 0], [1, 0], [0, 1]]), rf"{P}: vertices_m is for a prism only, not a box"),
    (_part(kind="prism", size_m=[0.1], vertices_m=[[0, 0], [0.05, 0]]),
     rf"{P}: vertices_m must give at least 3 \(x, y\) vertices for a prism, got 2"),
    (_part(kind="prism", size_m=[0.1], vertices_m=[[0, 0], [0.05, 0], [0.1, 0]]),
     rf"{P}: vertices_m must enclose at least 1 cm², got 0 cm²"),
    (_part(kind="prism", size_m=[0.1], vertices_m=[[0, 0], [0.05, 0.05], [0.05, 0], [0, 0.05]]),
     rf"{P}: vertices_m must be a simple polygon"),
    (_part(kind="prism", size_m=[0.1], vertices_m=[[0, 0], [0.05, 0], [0.6, 0.05]]),
     rf"{P}: vertices_m\[2\]\[0\] must be in \[-0\.5, 0\.5\] m, got 0\.6 m"),
    (_part(kind="prism", size_m=[0.1], vertices_m=[[0, 0], [0.05, 0, 0], [0, 0.05]]),
     rf"{P}\.vertices_m\[1\] must have 2 entries, got 3"),
    (_part(kind="prism", size_m=[0.1], vertices_m=HEXAGON, rpy_rad=[0.3, 0, 0]),
     rf"{P}: rpy_rad must be \[0, 0, 0\] for a prism \(prisms stand upright\)"),
    (_part(path="jar.obj"), rf"{P}: path is for a mesh only, not a box"),
    (_part(scale=0.01), rf"{P}: scale is for a mesh only, not a box"),
    (_part(kind="mesh", size_m=[]), rf"{P}: path must name the mesh's OBJ file"),
    (_part(kind="mesh", size_m=[0.1], path="jar.obj"), rf"{P}: size_m must have 0 entries for a mesh \(none: give path"),
    (_part(kind="mesh", size_m=[], path="nowhere/jar.obj"), rf"{O}\.parts\[0\]\.path 'nowhere/jar\.obj' does not exist"),
    (_part(kind="mesh", size_m=[], path="jar.stl"), rf"{O}\.parts\[0\]\.path must be a Wavefront \.obj file"),
    (_part(kind="mesh", size_m=[], path="jar.obj", scale=0.0), rf"{P}: scale must be in \[0\.0001, 100\], got 0"),
    (_part(kind="mesh", size_m=[], path=3), rf"{P}\.path must be str or null, got 3"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03]}], mass_kg=0.0), rf"{O}: mass_kg must be in \[0\.001, 50\] kg"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], friction=-1),
     rf"{O}: friction must be in \[0, 5\], got -1"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], default_mode="power"),
     rf"{O}: default_mode: mode must be one of pinch, cylindrical, spherical, tip, hook; got 'power'"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], crush_force_limit_N=0),
     rf"{O}: crush_force_limit_N must be in \[0\.1, 10000\] N"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], grasp_height_m=-0.01),
     rf"{O}: grasp_height_m must be in \[0, 1\] m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], grasp_height_m=0.2),
     rf"{O}\.grasp_height_m must be within the object's height \(0\.06 m\), got 0\.2 m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], color_rgba=[1, 0, 0, 2]),
     rf"{O}: color_rgba\[3\] must be in \[0, 1\]"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], description=7),
     rf"{O}\.description must be a string"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], break_torque_Nm=0.0),
     rf"{O}: break_torque_Nm: break torque must be > 0 N·m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], stand={"kind": "shelf"}),
     rf"{O}\.stand\.kind must be one of 'post', 'tripod'"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], stand={"kind": "post",
                                                                                      "height_m": 2}),
     rf"{O}\.stand: height_m must be in \[0\.01, 0\.5\] m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], stand={"kind": "post",
                                                                                      "post_radius_m": 0}),
     rf"{O}\.stand: post_radius_m must be in \[0\.001, 0\.05\] m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}], stand={"kind": "tripod"}),
     rf"{O}\.stand: tripod_radius_m must be in \[0\.005, 0\.2\] m, got 0 m"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}],
          stand={"kind": "tripod", "tripod_radius_m": 0.03, "tripod_angles_deg": []}),
     rf"{O}\.stand: tripod_angles_deg must give at least one angle"),
    (_obj(parts=[{"kind": "sphere", "size_m": [0.03], "density_kg_per_m3": 500}],
          stand={"kind": "tripod", "tripod_radius_m": 0.03, "tripod_angles_deg": [0, 400]}),
     rf"{O}\.stand: tripod_angles_deg\[1\] must be in \[-360, 360\] deg"),
    ({"objects": {"cylinder": hex_can()}}, r"objects\.cylinder: 'cylinder' is a catalogue object's name; give your "
                                           r"object another name"),
    ({"objects": ["hex_can"]}, r"scenario\.objects must be a mapping"),
    ({"objects": {"hex_can": hex_can()}, "object": {"name": "hex_can", "xy_m": [0.83, 0.0]}},
     r"object\.xy_m: hex_can's footprint \(radius 4\.0 cm about \(0\.83, 0\) m\) is not on the table top "
     r"\(x 0\.35–0\.85 m, y -0\.4–0\.4 m\)"),
    ({"objects": {"hex_can": hex_can()}, "campaign": {"objects": ["hex_can", "jar"]}},
     r"campaign\.objects: 'jar' is not one of box, .*, egg, hex_can"),
]


@pytest.mark.parametrize("data, message", BAD_OBJECTS, ids=[m[:60] for _, m in BAD_OBJECTS])
def test_every_bad_user_object_field_names_the_field(data, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "jar.obj").write_text(prism_obj_file(tmp_path / "x.obj", HEXAGON, 0.1).read_text())
    with pytest.raises(InputError, match=message):
        scenario_from_data(data)


def test_a_user_object_over_the_payload_is_refused_at_the_look_up():
    scenario = scenario_from_data({"objects": {"brick": {"parts": [{"kind": "box", "size_m": [0.08, 0.08, 0.1],
                                                                    "density_kg_per_m3": 2000}]}}})
    with pytest.raises(InputError, match=r"object mass_kg 1\.280 kg exceeds the payload"):
        with_overrides(scenario, object={"name": "brick"}).object_spec()


def _cli(*argv, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "hand_drake.cli", *argv], cwd=cwd, capture_output=True, text=True,
                          timeout=120)


def test_hand_drake_objects_lists_the_catalogue_and_a_scenarios_own():
    done = _cli("objects")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].split()[:2] == ["object", "size"] and len(lines) == 1 + len(OBJECT_NAMES)
    assert lines[2].split()[:7] == ["cylinder", "9.0", "×", "9.0", "×", "12.0", "0.210"]
    done = _cli("objects", "--scenario", "user_objects")
    assert done.returncode == 0, done.stderr
    rows = {line.split()[0]: line for line in done.stdout.splitlines()[1:]}
    assert list(rows)[-2:] == ["hex_can", "bottle"]
    assert rows["bottle"].split()[1:9] == ["7.6", "×", "7.6", "×", "12.0", "0.123", "cylindrical",
                                           str(ROOT / "hand_drake" / "scenarios" / "user_objects.yaml")]
    assert rows["cylinder"].split()[-1] == "catalogue"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["hex_can", "bottle"])
def test_the_default_cylindrical_program_holds_a_user_object(name):
    """The shipped scenario's prism and mesh, at the default spot, grasped by the default
    program (Fig. 20, cylindrical): held after a lift of at least 10 cm with less than
    5 mm of slip relative to the palm."""

    scenario = with_overrides(load_scenario("user_objects"), object={"name": name})
    report = run_episode(scenario).report
    assert report["object"] == name and report["mode"] == "cylindrical"
    assert report["success"], report["failure_reason"]
    assert report["lift_height_m"] >= 0.10 and report["object_slip_m"] < 0.005
