"""The bad-input catalogue: wrong types, out-of-range values, unknown
names, inconsistent rates, malformed and missing files, a payload over the limit, across
the CLI (every subcommand), the scenario YAML and the public Python API.

Each gives one clear message naming the field and what is allowed. The CLI exits with
status 2, writes one line on stderr and no traceback, and writes nothing (every output
path named on the command line is still absent afterwards, and no other file appears).
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from hand_drake.errors import InputError

ROOT = Path(__file__).resolve().parents[1]

# Input files the cases refer to as {name}; created fresh in each test's directory.
INPUT_FILES = {
    "malformed.yaml": "object: {name: [cylinder\n",
    "list.yaml": "- object\n- hand\n",
    "heavy.yaml": "object: {name: hammer, mass_kg: 0.8}\n",
    "rates.yaml": "rates: {supervisor_period_s: 0.010}\n",
    "steps.yaml": "program:\n  steps:\n    - {primitive: jump}\n",
    "pose.yaml": "arm: {initial_pose: qx}\n",
    "publish.yaml": "visualization: {publish_period_s: 0}\n",
    "campaign_object.yaml": "campaign: {objects: [anvil]}\n",
    "campaign_range.yaml": "campaign: {mass_kg: [0.4, 0.1]}\n",
    "contacts_malformed.json": '{"contacts": [',
    "contacts_keys.json": '{"contacts": [{"p": [0, 0], "n": [1, 0]}], "colour": "red"}',
    "contacts_zero.json": '{"contacts": [{"p": [0, 0], "n": [0, 0]}]}',
    "polygon.txt": "0,0\n1,0\n0,1\n",
    "not_a_dir": "a file, not a directory\n",
    # A tetrahedron with one face missing: not closed.
    "open.obj": "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 2 3 4\n",
    "user_shadow.yaml": "objects:\n  cylinder:\n    parts: [{kind: sphere, size_m: [0.04], density_kg_per_m3: 300}]\n",
    "user_open_mesh.yaml": "objects:\n  jar:\n    parts: [{kind: mesh, path: open.obj, density_kg_per_m3: 300}]\n",
    "user_part.yaml": "objects:\n  jar:\n    parts: [{kind: box, size_m: [0.05, 0.05], density_kg_per_m3: 300}]\n",
    "user_ok.yaml": "objects:\n  jar:\n    parts: [{kind: cylinder, size_m: [0.04, 0.1], density_kg_per_m3: 300}]\n",
    "user_campaign.yaml": "objects:\n  jar:\n    parts: [{kind: cylinder, size_m: [0.04, 0.1], density_kg_per_m3: 300}]\n"
                          "campaign: {objects: [jar, can]}\n",
    "user_off_table.yaml": "objects:\n  jar:\n    parts: [{kind: cylinder, size_m: [0.04, 0.1], "
                           "density_kg_per_m3: 300}]\nobject: {name: jar, xy_m: [0.62, 0.38]}\n",
}

# (subcommand and arguments, regex the one stderr line must match). "{x}" is a path in
# the test's directory (an input file above, or an output that must not be written).
CLI_CASES = [
    ("arm --pose qx --no-meshcat --report {out.json}", r"pose must be one of qz, qr, qs, qn; got 'qx'"),
    ("arm --joints-deg 1,2,3 --no-meshcat --report {out.json}",
     r"--joints-deg must be 6 comma-separated angles in degrees, got 3"),
    ("arm --joints-deg 0,0,0,0,0,400 --no-meshcat --report {out.json}", r"--joints-deg.*joint 6.*\[.*\]"),
    ("arm --duration nan --no-meshcat --report {out.json}", r"--duration must be a finite number, got 'nan'"),
    ("arm --no-meshcat --report {out.txt}", r"--report must end in \.json, got"),
    ("arm --host 10.255.255.1 --report {out.json}",
     r"--host '10\.255\.255\.1': Meshcat cannot listen on this address .*localhost \(the default\) or 0\.0\.0\.0"),
    ("hand --mode grip --no-meshcat --report {out.json}",
     r"mode must be one of pinch, cylindrical, spherical, tip, hook; got 'grip'"),
    ("hand --break-torque -1 --no-meshcat --report {out.json}", r"break torque must be in \[0, [0-9.]+\] N·m, got -1"),
    ("hand --object anvil --no-meshcat --report {out.json}", r"object must be one of peg, none; got 'anvil'"),
    ("hand --duration abc --no-meshcat", r"argument --duration: invalid float value: 'abc'"),
    ("grasp --object anvil --no-meshcat --report {out.json}", r"object must be one of box, cylinder, .*, egg; got 'anvil'"),
    ("grasp --object cylinder --mass 1.2 --no-meshcat --report {out.json}",
     r"mass_kg 1\.200 kg exceeds the payload .* \(0\.5 kg, App\. A\)"),
    ("grasp --scenario {heavy.yaml} --no-meshcat --report {out.json}", r"mass_kg 0\.800 kg exceeds the payload"),
    ("grasp --seed -3 --no-meshcat --report {out.json}", r"seed must be an integer in \[0, 2\^63\), got -3"),
    ("grasp --seed 1.5 --no-meshcat", r"--seed must be an integer, got '1\.5'"),
    ("grasp --break-torque 50 --no-meshcat --report {out.json}", r"break torque must be in \[0, [0-9.]+\] N·m, got 50"),
    ("grasp --friction -0.2 --no-meshcat --report {out.json}", r"--friction must be in \[0, 5\], got -0\.2"),
    ("grasp --approach-angle 400 --no-meshcat", r"--approach-angle must be in \[-180, 180\] deg, got 400 deg"),
    ("grasp --no-meshcat --record {out.png}", r"--record must end in \.html, got"),
    ("grasp --scenario {missing.yaml} --no-meshcat",
     r"scenario '.*missing\.yaml' is neither a file nor a shipped scenario \(.*\bdefaults, .*\beverything\b.*\)"),
    ("grasp --scenario {user_shadow.yaml} --no-meshcat --report {out.json}",
     r"objects\.cylinder: 'cylinder' is a catalogue object's name; give your object another name"),
    ("grasp --scenario {user_open_mesh.yaml} --no-meshcat --report {out.json}",
     r"scenario\.objects\.jar\.parts\[0\]\.path '.*open\.obj' is not a closed \(watertight\) mesh"),
    ("grasp --scenario {user_part.yaml} --no-meshcat",
     r"scenario\.objects\.jar\.parts\[0\]: size_m must have 3 entries for a box \(full x, y, z\), got 2"),
    ("grasp --scenario {user_off_table.yaml} --no-meshcat --report {out.json}",
     r"scenario\.object\.xy_m: jar's footprint \(radius 4\.0 cm about \(0\.62, 0\.38\) m\) is not on the table top"),
    ("grasp --scenario {user_ok.yaml} --object vase --no-meshcat --report {out.json}",
     r"object must be one of box, cylinder, .*, egg, jar; got 'vase'"),
    ("grasp --scenario {malformed.yaml} --no-meshcat", r"scenario file '.*malformed\.yaml' is not valid YAML at line 2"),
    ("grasp --scenario {list.yaml} --no-meshcat", r"must hold a mapping of fields, got list"),
    ("grasp --scenario {rates.yaml} --no-meshcat", r"supervisor_period_s \(10 ms\) must be an integer multiple"),
    ("grasp --scenario {steps.yaml} --no-meshcat", r"program\.steps\[0\]\.primitive must be one of .*reach.*; got 'jump'"),
    ("grasp --scenario {pose.yaml} --no-meshcat", r"arm\.initial_pose must be one of qz, qr, qs, qn; got 'qx'"),
    ("bench --mode grip", r"mode must be one of pinch, cylindrical, spherical, tip, hook; got 'grip'"),
    ("bench --realtime-rate -1", r"--realtime-rate must be in \[0, 100\], got -1"),
    ("bench --publish-period 0", r"--publish-period must be in \[0\.001, 1\] s, got 0 s"),
    ("grasp --scenario {publish.yaml} --no-meshcat",
     r"visualization\.publish_period_s must be in \[0\.001, 1\] s, got 0 s"),
    ("bench --object anvil", r"object must be one of box, cylinder, .*, egg; got 'anvil'"),
    ("planar --shape blob --json", r"shape must be one of .*; got 'blob'"),
    ("planar --polygon {missing.json}", r"polygon file '.*missing\.json' does not exist"),
    ("planar --polygon {polygon.txt}", r"polygon file must end in \.json or \.csv"),
    ("planar --shape square --plan --step 0 --plot {out.png}", r"--step must be in \[0\.01, 180\] deg, got 0 deg"),
    ("planar --shape square --break-torque nan --plot {out.png}", r"--break-torque must be a finite number"),
    ("closure --contacts {missing.json}", r"contacts file '.*missing\.json' does not exist"),
    ("closure --contacts {contacts_malformed.json}", r"contacts file '.*' is not valid JSON"),
    ("closure --contacts {contacts_keys.json}", r"unknown key\(s\) colour; allowed: "),
    ("closure --contacts {contacts_zero.json}", r"contact 0 n must have non-zero length"),
    ("campaign --trials 0 --out {c.csv}", r"--trials must be an integer in \[1, 1000000\], got 0"),
    ("campaign --trials ten --out {c.csv}", r"--trials must be an integer in \[1, 1000000\], got 'ten'"),
    ("campaign --trials 2 --workers 0 --out {c.csv}", r"--workers must be an integer in \[1, 256\], got 0"),
    ("campaign --trials 2 --out {c.txt}", r"--out must end in \.csv, got"),
    ("campaign --trials 2 --out {c.csv} --summary {s.jpg}", r"--summary must end in \.png, got"),
    ("campaign --trials 2 --out {c.csv} --dask scheduler", r"--dask must be a scheduler address like tcp://host:8786"),
    ("campaign --trials 2 --out {c.csv} --workers 2 --dask tcp://h:8786",
     r"argument --dask: not allowed with argument --workers"),
    ("campaign --trials 2 --out {c.csv} --resume", r"--resume: there is no campaign to resume at '.*c\.csv'"),
    ("campaign --trials 2 --out {c.csv} --scenario {campaign_object.yaml}",
     r"campaign\.objects: 'anvil' is not one of box, cylinder, "),
    ("campaign --trials 2 --out {c.csv} --scenario {campaign_range.yaml}",
     r"campaign\.mass_kg must be \[low, high\] with low <= high, got \[0\.4, 0\.1\]"),
    ("campaign --trials 2 --out {c.csv} --seed -1", r"--seed must be an integer in \[0, 9223372036854775807\], got -1"),
    ("campaign --trials 2 --out {c.csv} --scenario {user_campaign.yaml}",
     r"campaign\.objects: 'can' is not one of box, cylinder, .*, egg, jar"),
    ("objects --scenario {missing.yaml}", r"scenario '.*missing\.yaml' is neither a file nor a shipped scenario"),
    ("objects --scenario {user_part.yaml}", r"scenario\.objects\.jar\.parts\[0\]: size_m must have 3 entries"),
    ("objects --colour red", r"unrecognized arguments: --colour red"),
    ("diagrams --out {not_a_dir}", r"--out '.*not_a_dir' is not a directory"),
    ("diagrams --colour red", r"unrecognized arguments: --colour red"),
]


def _expand(text: str, directory: Path):
    """Splits the case into argv with ``{name}`` replaced by paths in ``directory``; returns
    (argv, output paths: the ones that are not input files)."""
    outputs, argv = [], []
    for word in text.split():
        match = re.fullmatch(r"\{(.+)\}", word)
        if match:
            path = directory / match.group(1)
            if match.group(1) not in INPUT_FILES:
                outputs.append(path)
            word = str(path)
        argv.append(word)
    return argv, outputs


@pytest.fixture
def inputs(tmp_path):
    for name, text in INPUT_FILES.items():
        (tmp_path / name).write_text(text)
    return tmp_path


def test_the_catalogue_is_at_least_thirty_inputs_across_every_subcommand():
    subcommands = {case.split()[0] for case, _ in CLI_CASES}
    assert subcommands == {"arm", "hand", "grasp", "bench", "planar", "closure", "campaign", "diagrams", "objects"}
    assert len(CLI_CASES) + len(SCENARIO_CASES) + len(API_CASES) >= 30


@pytest.mark.parametrize("case, message", CLI_CASES, ids=[c for c, _ in CLI_CASES])
def test_bad_cli_input_is_one_line_exit_2_and_writes_nothing(inputs, case, message):
    argv, outputs = _expand(case, inputs)
    before = sorted(p.name for p in inputs.iterdir())
    done = subprocess.run([sys.executable, "-m", "hand_drake.cli", *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2, (done.stdout, done.stderr)
    assert "Traceback" not in done.stderr
    assert done.stderr.endswith("\n") and done.stderr.count("\n") == 1, done.stderr
    assert re.search(message, done.stderr), done.stderr
    assert done.stderr.startswith("hand-drake"), done.stderr
    assert not [p for p in outputs if p.exists()]
    assert sorted(p.name for p in inputs.iterdir()) == before


# Scenario data (as a YAML file would give it) → the message of the InputError.
SCENARIO_CASES = [
    ({"object": {"yaw_deg": "ten"}}, r"scenario\.object\.yaw_deg must be a number, got 'ten'"),
    ({"object": {"colour": "red"}}, r"scenario\.object\.colour is not a known field; allowed: .*name"),
    ({"object": {"xy_m": [0.6]}}, r"scenario\.object\.xy_m must have 2 entries, got 1"),
    ({"max_sim_time_s": 0.0}, r"max_sim_time_s must be in \[0\.01, 3600\] s, got 0 s"),
    ({"plant": {"time_step_s": 0.001}},
     r"hand_servo_period_s \(1\.75 ms\) must be an integer multiple of plant\.time_step_s \(1 ms\)"),
    ({"plant": {"discrete_contact_approximation": "tamsi"}},
     r"scenario\.plant\.discrete_contact_approximation must be one of 'similar', 'sap', 'lagged'; got 'tamsi'"),
    ({"logging": {"period_s": 0.0}}, r"logging\.period_s must be in \[0\.0001, 1\] s"),
    ({"program": {"max_attempts": 0}}, r"program\.max_attempts must be an integer in \[1, 360\], got 0"),
    ({"program": {"steps": [{"primitive": "retract", "params": {"direction": "sideways"}}]}},
     r"program\.steps\[0\]\.params\.direction must be one of up, back; got 'sideways'"),
    ({"program": {"steps": [{"primitive": "reach", "on_failure": "nowhere"}]}},
     r"program\.steps\[0\]\.on_failure must be a step label or 'abort'; got 'nowhere'"),
    ({"faults": {"knock_object_at_s": -1.0}}, r"faults\.knock_object_at_s must be in \[0, 3600\] s"),
    ({"hand": {"break_torque_calibration_error": -0.005}},
     r"hand\.break_torque_calibration_error must be in \[0, 0\.1\], got -0\.005"),
    ({"seed": 2**64}, r"seed must be an integer in \[0, 2\^63\)"),
    ({"visualization": {"show_hand_state": "yes"}},
     r"scenario\.visualization\.show_hand_state must be true or false, got 'yes'"),
    # Every field of the sensors section (hand_drake/params/sensors.py).
    ({"sensors": {"ideal": "yes"}}, r"scenario\.sensors\.ideal must be true or false, got 'yes'"),
    ({"sensors": {"colour": 1}}, r"scenario\.sensors\.colour is not a known field; allowed: .*taxel_saturation_Pa"),
    ({"sensors": {"encoder_counts_per_rev": 2000}},
     r"scenario\.sensors\.encoder_counts_per_rev must be 4000 \(App\. C's encoders\), got 2000"),
    ({"sensors": {"potentiometer_resolution_rad": -1e-4}},
     r"scenario\.sensors\.potentiometer_resolution_rad must be in \[0, 0\.1\] rad, got -0\.0001 rad"),
    ({"sensors": {"potentiometer_noise_std_rad": 0.5}},
     r"scenario\.sensors\.potentiometer_noise_std_rad must be in \[0, 0\.1\] rad, got 0\.5 rad"),
    ({"sensors": {"tendon_resolution_Nm": -0.01}},
     r"scenario\.sensors\.tendon_resolution_Nm must be in \[0, 1\] N·m, got -0\.01 N·m"),
    ({"sensors": {"tendon_noise_std_Nm": 2.0}}, r"scenario\.sensors\.tendon_noise_std_Nm must be in \[0, 1\] N·m, got 2"),
    ({"sensors": {"tendon_offset_std_Nm": float("nan")}},
     r"scenario\.sensors\.tendon_offset_std_Nm must be a finite number, got nan"),
    ({"sensors": {"taxel_threshold_Pa": -1.0}}, r"scenario\.sensors\.taxel_threshold_Pa must be in \[0, 1e\+06\] Pa"),
    ({"sensors": {"taxel_saturation_Pa": 5e9}}, r"scenario\.sensors\.taxel_saturation_Pa must be in \[0, 1e\+09\] Pa"),
    ({"sensors": {"taxel_saturation_Pa": 5000.0}},
     r"scenario\.sensors\.taxel_saturation_Pa \(5000 Pa\) must exceed taxel_threshold_Pa"),
    ({"sensors": {"taxel_saturation_Pa": "1e9"}},
     r"scenario\.sensors\.taxel_saturation_Pa must be a number, got '1e9' \(YAML reads this as text: .*1\.0e\+9\)"),
    ({"sensors": {"taxel_noise_fraction": 1.5}}, r"scenario\.sensors\.taxel_noise_fraction must be in \[0, 1\], got 1\.5"),
    ({"sensors": {"force_torque_force_noise_std_N": -0.1}},
     r"scenario\.sensors\.force_torque_force_noise_std_N must be in \[0, 10\] N, got -0\.1 N"),
    ({"sensors": {"force_torque_moment_noise_std_Nm": 3.0}},
     r"scenario\.sensors\.force_torque_moment_noise_std_Nm must be in \[0, 1\] N·m, got 3 N·m"),
    # The free-running machines (hand_drake/station/clocks.py).
    ({"rates": {"free_running": "yes"}}, r"scenario\.rates\.free_running must be true or false, got 'yes'"),
    ({"rates": {"free_running": True, "clock_rate_tolerance_ppm": -5.0}},
     r"scenario\.rates\.clock_rate_tolerance_ppm must be in \[0, 10000\] ppm, got -5 ppm"),
]


@pytest.mark.parametrize("data, message", SCENARIO_CASES, ids=[m[:40] for _, m in SCENARIO_CASES])
def test_bad_scenario_data_names_the_field(data, message):
    from hand_drake.station.scenario import scenario_from_data

    with pytest.raises(InputError, match=message):
        scenario_from_data(data)


def test_a_scenario_file_that_is_not_utf8_is_refused(tmp_path):
    from hand_drake.station.scenario import load_scenario

    path = tmp_path / "latin1.yaml"
    path.write_bytes("name: caf\xe9\n".encode("latin-1"))
    with pytest.raises(InputError, match=r"scenario file '.*latin1\.yaml' is not UTF-8 text"):
        load_scenario(path)


def _api_cases():
    from hand_drake.station.campaign_ranges import CampaignConfig
    from hand_drake.campaign.runner import run_campaign
    from hand_drake.objects.catalogue import get_object_spec
    from hand_drake.params.upenn_hand import grasp_mode_palm_angle
    from hand_drake.puma.named_poses import named_pose
    from hand_drake.station.rates import validate_periods

    return [
        (lambda: get_object_spec("anvil"), r"object must be one of box, cylinder, "),
        (lambda: get_object_spec("cylinder", mass_kg=0.9), r"exceeds the payload left by the 1\.5 kg hand"),
        (lambda: get_object_spec("cylinder", friction=-1), r"object friction must be in \[0, 5\]"),
        (lambda: named_pose("home"), r"pose must be one of qz, qr, qs, qn; got 'home'"),
        (lambda: grasp_mode_palm_angle("power"), r"mode must be one of pinch, cylindrical, spherical, tip, hook"),
        (lambda: validate_periods(plant_time_step_s=0.000875, hand_servo_period_s=0.00175,
                                  puma_controller_period_s=0.007, supervisor_period_s=0.03),
         r"supervisor_period_s \(30 ms\) must be an integer multiple"),
        (lambda: CampaignConfig(trial_timeout_s=0.1), r"campaign\.trial_timeout_s must be in \[1, 86400\] s"),
        (lambda: run_campaign({}, CampaignConfig(), num_trials=0, seed=0, out_path="never.csv"),
         r"num_trials must be an integer in \[1, 1000000\], got 0"),
        (lambda: run_campaign({}, CampaignConfig(), num_trials=1, seed=0, out_path="never.csv", workers=0),
         r"workers must be an integer in \[1, 256\], got 0"),
    ]


API_CASES = list(range(9))  # the cases are built lazily (imports), one per index of _api_cases()


@pytest.mark.parametrize("index", API_CASES)
def test_bad_api_calls_name_the_field(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    call, message = _api_cases()[index]
    with pytest.raises(InputError, match=message):
        call()
    assert list(tmp_path.iterdir()) == []


def test_the_api_case_count_matches():
    assert len(_api_cases()) == len(API_CASES)
