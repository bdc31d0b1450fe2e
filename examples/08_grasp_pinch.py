"""Example 8: a lateral pinch of a small cube (ch. 3, Fig. 8: the movable fingers "brought
together on the opposite side of the palm from the thumb", like a split-hook prosthesis).

The movable fingers curl (q1 = 45°, q2 = 60°) side by side, 2.75 cm apart; the palm
comes down with the cube between them, and the palm motor turns them towards each other
until their side faces stall on the cube. The palm potentiometer tells that they stopped
short of meeting, so the cube is there. Runs headless and prints what happened
(``hand-drake grasp --mode pinch`` shows it):

    python examples/08_grasp_pinch.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenario() -> Scenario:
    return with_overrides(Scenario(), hand={"mode": "pinch"})


def main() -> int:
    report = run_episode(scenario()).report
    print(summary_text(report))
    print(f"closure: {report['closure']['reason']}")
    return 0 if report["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
