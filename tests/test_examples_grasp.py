"""examples/04–09 (one coordinated grasp per mode, egg and hammer) and 11 (the user's own
objects) run the scenarios the system tests run (tests/test_grasp_modes.py,
tests/test_grasp_system.py, tests/test_user_objects.py), so those episodes are what the
examples print; here each example's scenario resolves to its mode
and object, and one example runs end to end."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hand_drake.objects.catalogue import MODE_DEFAULT_OBJECT, default_object_name
from hand_drake.station.scenario import Scenario, with_overrides

ROOT = Path(__file__).resolve().parent.parent
MODE_EXAMPLES = {"cylindrical": "04_grasp_cylindrical", "spherical": "05_grasp_spherical", "tip": "06_grasp_tip",
                 "hook": "07_grasp_hook", "pinch": "08_grasp_pinch"}


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("mode", sorted(MODE_EXAMPLES))
def test_each_mode_example_grasps_the_modes_default_object(mode):
    module = _load(MODE_EXAMPLES[mode])
    scenario = module.scenario()
    assert scenario == with_overrides(Scenario(), hand={"mode": mode})
    assert scenario.object.name is None and default_object_name(scenario.hand.mode) == MODE_DEFAULT_OBJECT[mode]
    assert f"python examples/{MODE_EXAMPLES[mode]}.py" in module.__doc__


def test_egg_and_hammer_example_takes_each_objects_own_settings():
    scenarios = _load("09_egg_and_hammer").scenarios()
    assert sorted(scenarios) == ["egg", "hammer"]
    for name, scenario in scenarios.items():
        assert scenario == with_overrides(Scenario(), object={"name": name})
        assert scenario.hand.mode is None and scenario.hand.break_torque_Nm is None


def test_user_objects_example_grasps_the_scenarios_own_objects():
    from hand_drake.station.scenario import load_scenario

    module = _load("11_user_objects")
    scenarios = module.scenarios()
    assert sorted(scenarios) == ["bottle", "hex_can"]
    for name, scenario in scenarios.items():
        assert scenario == with_overrides(load_scenario("user_objects"), object={"name": name})
        assert scenario.object_spec().default_mode == "cylindrical" and scenario.hand.mode is None
    assert "python examples/11_user_objects.py" in module.__doc__
    assert module.describe(scenarios["bottle"]).startswith("bottle (mesh): 7.6 × 7.6 × 12.0 cm, 0.123 kg")


@pytest.mark.slow
def test_the_tip_example_runs_headless_and_prints_its_outcome():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "06_grasp_tip.py")], capture_output=True, text=True,
                         env=env, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "small_cube in tip mode" in out.stdout and "SUCCESS" in out.stdout
    assert "closure: antipodal soft fingertips" in out.stdout


def test_mode_table_example_runs_each_modes_default_then_the_egg_and_the_hammer():
    module = _load("13_mode_table")
    rows = module.scenarios()
    assert [mode for mode, _ in rows] == ["cylindrical", "spherical", "tip", "hook", "pinch", "spherical", "spherical"]
    assert [s.object.name for _, s in rows] == [None] * 5 + ["egg", "hammer"]
    assert all(s.seed == Scenario().seed for _, s in rows)
    assert all(s.faults.encoder_noise_counts == 0.0 for _, s in rows)
    assert all(s.faults.encoder_noise_counts == 2.0 for _, s in module.scenarios(2.0))
    report = {"object": "egg", "success": True, "failure_reason": "", "attempts": 1, "lift_height_m": 0.12,
              "object_slip_m": 2.3e-4, "break_torque": 0.25, "max_contact_force_N": 9.2, "crush_force_limit_N": 25.0,
              "sim_time_s": 8.5}
    assert module.table_row("spherical", report) == "| spherical | egg | held | 1 | 12.0 | 0.23 | 0.25 | 9.2 (crush limit 25) | 8.5 |"

