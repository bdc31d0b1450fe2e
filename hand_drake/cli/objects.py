"""``hand-drake objects``: what can be grasped — the catalogue's objects and, with
``--scenario``, the scenario's own — with each one's bounding box (cm, resting), mass
(kg), default grasp mode and where it is defined.

Exit status: 0; 2 on bad input (one line on stderr).
"""

from __future__ import annotations

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser):
    parser.add_argument("--scenario", help="also list the objects a scenario defines (shipped name or YAML file)")


def object_rows(scenario_arg=None) -> list:
    """One dict per graspable object: name, size_cm (x, y, z), mass_kg, default_mode, defined."""
    from hand_drake.objects.catalogue import CATALOGUE

    specs = [(spec, "catalogue") for spec in CATALOGUE.values()]
    if scenario_arg is not None:
        from hand_drake.station.scenario import load_scenario, scenario_file

        where = str(scenario_file(scenario_arg))
        specs += [(spec, where) for spec in load_scenario(scenario_arg).user_objects.values()]
    return [{"name": spec.name, "size_cm": tuple(100.0 * s for s in spec.bounding_box_m), "mass_kg": spec.mass_kg,
             "default_mode": spec.default_mode, "defined": where} for spec, where in specs]


def run(args) -> int:
    rows = object_rows(args.scenario)
    sizes = [" × ".join(f"{s:.1f}" for s in row["size_cm"]) for row in rows]
    width = max(len(row["name"]) for row in rows)
    size_width = max(len(s) for s in sizes)
    print(f"{'object':<{width}}  {'size x × y × z (cm)':<{size_width}}  {'mass (kg)':>9}  {'default mode':<12}  defined in")
    for row, size in zip(rows, sizes):
        print(f"{row['name']:<{width}}  {size:<{size_width}}  {row['mass_kg']:9.3f}  {row['default_mode']:<12}  "
              f"{row['defined']}")
    return 0
