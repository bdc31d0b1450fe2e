"""Example 5: a spherical grasp of a ball (ch. 3, Fig. 10).

The palm DOF turns the movable fingers to ψ = 39.3°, where the three flexion planes meet
equidistant from the knuckles; the palm comes down on a 10 cm ball resting on a tripod,
and all three fingers wrap round it under breakaway. A 3-D frictional test of the sensed
contacts (the thesis leaves the non-planar modes to future work) judges the grasp. Runs
headless and prints what happened (``hand-drake grasp --mode spherical`` shows it):

    python examples/05_grasp_spherical.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenario() -> Scenario:
    return with_overrides(Scenario(), hand={"mode": "spherical"})


def main() -> int:
    report = run_episode(scenario()).report
    print(summary_text(report))
    print(f"closure: {report['closure']['reason']}")
    return 0 if report["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
