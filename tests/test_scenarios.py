"""Shipped scenarios load; no model or scenario depends on downloads."""

from pathlib import Path

import pytest

from hand_drake.errors import InputError
from hand_drake.station.scenario import SCENARIOS_DIR, load_scenario, scenario_from_data

PACKAGE = Path(__file__).resolve().parents[1] / "hand_drake"


@pytest.mark.parametrize("name", sorted(p.stem for p in SCENARIOS_DIR.glob("*.yaml")))
def test_shipped_scenarios_load(name):
    scenario = load_scenario(name)
    assert scenario.name == name


def test_everything_turns_things_on():
    s = load_scenario("everything")
    assert s.visualization.meshcat and s.visualization.show_hand_state and s.logging.enabled
    assert s.rates.supervisor_period_s == pytest.approx(0.014)


def test_no_model_or_scenario_names_drake_models():
    files = [p for p in PACKAGE.rglob("*") if p.suffix in (".sdf", ".urdf", ".xml", ".yaml", ".obj", ".mtl")]
    assert {p.suffix for p in files} >= {".sdf", ".urdf", ".xml", ".yaml"}
    offenders = [str(p) for p in files if "drake_models" in p.read_text(encoding="utf-8")]
    assert offenders == []


@pytest.mark.parametrize("data, message", [
    ({"object": {"name": 3}}, r"scenario\.object\.name must be str or null"),
    ({"rates": {"supervisor_period_s": 0.010}}, r"supervisor_period_s \(10 ms\) must be an integer multiple"),
    ({"plant": {"time_step_s": 0.001}}, r"hand_servo_period_s .* must be an integer multiple of plant\.time_step_s"),
    ({"hand": {"mode": "grip"}}, r"mode must be one of"),
    ({"table": {"friction": -1}}, r"table\.friction must be in"),
    ({"seed": -1}, r"seed must be an integer"),
    ({"campaign": {"objects": ["anvil"]}}, r"campaign\.objects: 'anvil'"),
    ({"campaign": {"yaw_deg": [10, -10]}}, r"campaign\.yaw_deg must be \[low, high\]"),
    ({"unknown": 1}, r"scenario\.unknown is not a known field"),
])
def test_bad_scenarios_name_the_field(data, message):
    with pytest.raises(InputError, match=message):
        scenario_from_data(data)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(InputError, match="neither a file nor a shipped scenario"):
        load_scenario(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("object: {name: [\n")
    with pytest.raises(InputError, match="not valid YAML"):
        load_scenario(bad)
    assert SCENARIOS_DIR.is_dir()
