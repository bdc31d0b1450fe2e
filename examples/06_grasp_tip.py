"""Example 6: a tip grasp of a small cube (ch. 3: "the two fingers are rotated until they
are opposite each other").

The movable fingers turn to ψ = 90° and face each other; the palm stops above the 2 cm
cube where the freely closing fingertips will meet it just above its middle; the two
fingertips close on it in the force servo (gently: the tendon torque never exceeds its
setpoint) and hold it by friction. Two soft fingertips whose connecting line lies inside
both friction cones hold any load (closure's antipodal test). Runs headless and prints what
happened (``hand-drake grasp --mode tip`` shows it):

    python examples/06_grasp_tip.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenario() -> Scenario:
    return with_overrides(Scenario(), hand={"mode": "tip"})


def main() -> int:
    report = run_episode(scenario()).report
    print(summary_text(report))
    print(f"closure: {report['closure']['reason']}")
    return 0 if report["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
