"""Example 4: a cylindrical grasp of a can (ch. 3, Fig. 9; ch. 5, Fig. 20).

The palm meets the standing can from the side; the three fingers close round it (each
link 1 breaks away on the can and link 2 wraps on) while the arm centres the can between
the thumb and the movable fingers; Eq. 6 (re-derived) judges the sensed grasp and gives
the squeeze torques; the arm lifts the can 12 cm and holds it for 1 s. Runs headless and
prints what happened (``hand-drake grasp --mode cylindrical`` shows it in Meshcat):

    python examples/04_grasp_cylindrical.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenario() -> Scenario:
    return with_overrides(Scenario(), hand={"mode": "cylindrical"})


def main() -> int:
    report = run_episode(scenario()).report
    print(summary_text(report))
    forces = report["closure"]["forces_N"] or {}
    print("Eq. 6 contact forces: " + ", ".join(f"{k} {v:.1f} N" for k, v in forces.items() if v is not None))
    return 0 if report["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
