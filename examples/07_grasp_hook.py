"""Example 7: a hook grasp of a basket's handle (ch. 3, Fig. 11: "a passive grip on a
handle or similar structure where the fingers act as a hook").

The palm DOF turns the movable fingers to ψ = 180°, on the same side as the thumb; they
curl into hooks (q1 = 39°, q2 = 56°), the palm comes down beside the handle, slides the
hooks under it and rises until the fingertip arrays feel it. Nothing squeezes: the
non-backdrivable worms hold the hooks, which carry the basket on link 2. Runs headless
and prints what happened (``hand-drake grasp --mode hook`` shows it):

    python examples/07_grasp_hook.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenario() -> Scenario:
    return with_overrides(Scenario(), hand={"mode": "hook"})


def main() -> int:
    report = run_episode(scenario()).report
    print(summary_text(report))
    print(f"closure: {report['closure']['reason']}; the largest contact force, "
          f"{report['max_contact_force_N']:.1f} N, is a share of the basket's weight")
    return 0 if report["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
