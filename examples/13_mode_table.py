"""Example 13: the README's table of the five grasp modes (Fig. 7), the egg and the hammer.

One episode of each mode's default object, then the egg and the hammer in their own mode
(spherical), all at the default spot with seed 0 and the default sensor model; prints one
Markdown row per episode (result, attempts, lift, slip relative to the palm, τ_break, the
largest contact force, simulated time). Takes about a minute of simulated time:

    python examples/13_mode_table.py
    python examples/13_mode_table.py --encoder-noise-counts 2   # the same with encoder noise
"""

import argparse

from hand_drake.episode.runner import run_episode
from hand_drake.station.scenario import Scenario, with_overrides

HEADER = ("| mode | object | result | attempts | lift (cm) | slip rel. palm (mm) | τ_break (N·m) | "
          "largest contact force (N) | simulated s |\n|---|---|---|---|---|---|---|---|---|")


def scenarios(encoder_noise_counts: float = 0.0) -> list:
    """(mode, scenario) per row: each mode's default object, then the egg and the hammer,
    with ``encoder_noise_counts`` (σ, counts) of noise on every motor encoder reading."""
    base = with_overrides(Scenario(), faults={"encoder_noise_counts": encoder_noise_counts})
    rows = [(mode, with_overrides(base, hand={"mode": mode}))
            for mode in ("cylindrical", "spherical", "tip", "hook", "pinch")]
    return rows + [("spherical", with_overrides(base, object={"name": name})) for name in ("egg", "hammer")]


def table_row(mode: str, report: dict) -> str:
    crush = report["crush_force_limit_N"]
    result = "held" if report["success"] else f"failed: {report['failure_reason']}"
    force = f"{report['max_contact_force_N']:.1f}" + (f" (crush limit {crush:g})" if crush else "")
    return (f"| {mode} | {report['object']} | {result} | {report['attempts']} | {report['lift_height_m'] * 100:.1f} | "
            f"{report['object_slip_m'] * 1e3:.2f} | {report['break_torque']:.2f} | {force} | "
            f"{report['sim_time_s']:.1f} |")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--encoder-noise-counts", type=float, default=0.0, metavar="N",
                        help="σ of the motor encoders' reading noise, counts (default 0)")
    args = parser.parse_args()
    print(HEADER)
    ok = True
    for mode, scenario in scenarios(args.encoder_noise_counts):
        report = run_episode(scenario).report
        print(table_row(mode, report), flush=True)
        ok = ok and report["success"]
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
