"""Example 9: the same hand picks up an egg and a hammer (App. A: "The same hand can
consecutively be asked to pick up a hammer, then a fragile glass"; ch. 4).

Both are met from above by the spherical mode's three-fingertip grip. Only the breakaway
setting differs, reset before each grasp (App. B: τ_break = k · τ_reset): 0.25 N·m for
the egg, whose every contact force must stay under its 25 N crush limit, and 1.5 N·m for
the 0.42 kg hammer standing on its head. Runs headless and prints both outcomes:

    python examples/09_egg_and_hammer.py
"""

from hand_drake.episode.summary import summary_text
from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides


def scenarios() -> dict:
    return {name: with_overrides(Scenario(), object={"name": name}) for name in ("egg", "hammer")}


def main() -> int:
    ok = True
    for name, scenario in scenarios().items():
        report = run_episode(scenario).report
        print(summary_text(report))
        limit = report["crush_force_limit_N"]
        print(f"{name}: τ_break {report['break_torque']:.2f} N·m, largest contact force "
              f"{report['max_contact_force_N']:.1f} N" + (f" (crush limit {limit:g} N)" if limit else "") + "\n")
        ok = ok and report["success"]
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
