"""Example 11: grasping objects of your own (README, "Your own objects").

The shipped scenario ``user_objects`` (``hand_drake/scenarios/user_objects.yaml``)
defines two objects beside the catalogue's: ``hex_can``, a hexagonal prism given by its
polygon, and ``bottle``, a closed OBJ mesh (``bottle.obj`` beside the scenario, in cm,
loaded with scale 0.01) whose mass properties Drake integrates from the mesh and which
collides as its convex hull. The default Fig. 20 program tries each in cylindrical mode at
the default spot (the README gives what it measured for each). Runs headless and prints what happened (``hand-drake objects --scenario user_objects`` lists them,
``hand-drake grasp --scenario user_objects --object bottle`` shows one in Meshcat):

    python examples/11_user_objects.py
"""

from hand_drake.episode.runner import run_episode
from hand_drake.episode.summary import summary_text
from hand_drake.station.scenario import Scenario, load_scenario, with_overrides

OBJECTS = ("hex_can", "bottle")


def scenarios() -> dict:
    """The scenario of each user object: the shipped one, naming it."""
    base = load_scenario("user_objects")
    return {name: with_overrides(base, object={"name": name}) for name in OBJECTS}


def describe(scenario: Scenario) -> str:
    spec = scenario.object_spec()
    size = " × ".join(f"{100 * s:.1f}" for s in spec.bounding_box_m)
    return f"{spec.name} ({spec.parts[0].kind}): {size} cm, {spec.mass_kg:.3f} kg, {spec.description}"


def main() -> int:
    held = 0
    for scenario in scenarios().values():
        print(describe(scenario))
        report = run_episode(scenario).report
        print(summary_text(report))
        held += bool(report["success"])
    return 0 if held == len(OBJECTS) else 1


if __name__ == "__main__":
    raise SystemExit(main())
