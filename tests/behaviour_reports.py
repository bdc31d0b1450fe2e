"""Record and compare the reports that pin hand_drake's behaviour, bit for bit.

A restructure that must not change behaviour is checked by recording these reports
before it and after it and comparing them (every field but the wall-clock ones):

    python tests/behaviour_reports.py record before/
    ... change the code ...
    python tests/behaviour_reports.py record after/
    python tests/behaviour_reports.py compare before/ after/

The cases run through the command line (``python -m hand_drake.cli``, so they survive
moves of the modules inside the package and run the ``hand_drake`` first on the path): the default grasp, each mode's default object, the egg,
the hammer, the Fig. 20 regrasp case (the irregular prism turned 135°) and a 6-trial
campaign of the default scenario (its rows CSV). ``compare`` exits 1 on any difference.
"""

from __future__ import annotations

import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

WALL_CLOCK_FIELDS = ("wall_time_s", "realtime_factor", "build_time_s")

# case name -> scenario YAML (None: the shipped defaults)
GRASP_CASES = {
    "default": None,
    **{f"mode_{mode}": f"hand: {{mode: {mode}}}\n" for mode in ("pinch", "spherical", "tip", "hook")},
    "egg": "object: {name: egg}\n",
    "hammer": "object: {name: hammer}\n",
    "regrasp": "object: {name: irregular_prism, yaw_deg: 135.0}\nprogram: {max_attempts: 4}\n",
}
CAMPAIGN_TRIALS = 6
CLI = (sys.executable, "-m", "hand_drake.cli")


def _grasp(case: str, scenario_yaml: str | None, out: Path) -> None:
    command = [*CLI, "grasp", "--no-meshcat", "--report", str(out / f"{case}.raw.json")]
    if scenario_yaml is not None:
        scenario = out / f"{case}.scenario.yaml"
        scenario.write_text(f"name: {case}\n{scenario_yaml}")
        command += ["--scenario", str(scenario)]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    raw = out / f"{case}.raw.json"
    report = json.loads(raw.read_text())
    for name in WALL_CLOCK_FIELDS:
        report.pop(name, None)
    (out / f"{case}.json").write_text(json.dumps(report, indent=1, sort_keys=True))
    raw.unlink()


def record(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = [pool.submit(_grasp, case, yaml, out) for case, yaml in GRASP_CASES.items()]
        for job in jobs:
            job.result()
    subprocess.run([*CLI, "campaign", "--trials", str(CAMPAIGN_TRIALS), "--workers", "2", "--seed", "0",
                    "--no-progress", "--out", str(out / "campaign.csv")], check=True, stdout=subprocess.DEVNULL)


def compare(a: Path, b: Path) -> int:
    names = [f"{case}.json" for case in GRASP_CASES] + ["campaign.csv"]
    differ = [name for name in names if (a / name).read_bytes() != (b / name).read_bytes()]
    for name in names:
        print(f"{'DIFFERS' if name in differ else 'same   '}  {name}")
    return 1 if differ else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "record":
        record(Path(sys.argv[2]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3])))
    else:
        sys.exit("usage: behaviour_reports.py record DIR | compare DIR_A DIR_B")
