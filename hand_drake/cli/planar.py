"""``hand-drake planar``: the chapter-5 grasp simulator and the Fig. 20 planner.

One approach angle (``--angle DEG``, default 0) or a plan (``--plan``: regrasp in
``--step`` degree steps until stable). ``--json`` prints a JSON object with at least
``stable``, ``reason``, ``approach_angle_deg``, ``attempts`` and ``forces`` (F0, F11, F12,
F21, F22 in N; null where Eq. 6 was not reached); otherwise the thesis' data block and
verdict are printed. ``--plot PNG`` writes the figure. The exit status is 0 whether or
not the grasp is stable (the verdict is in the output), 2 on bad input.
"""

import math

from hand_drake.errors import require_finite_in_range
from hand_drake.io import check_output_path

# The parser imports every subcommand's module: imports that load pydrake (or what
# builds on it) wait inside the functions, so each subcommand starts only what it needs.


def add_arguments(parser):
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--shape", metavar="NAME", help="a shipped shape: triangle … dodecagon, regular:N, circle, five_sided, ellipse, irregular")
    what.add_argument("--polygon", metavar="FILE", help="vertex list, .json or .csv, metres")
    how = parser.add_mutually_exclusive_group()
    how.add_argument("--angle", metavar="DEG", type=float, help="approach angle, degrees (default 0)")
    how.add_argument("--plan", action="store_true", help="grope for a stable grasp (Fig. 20)")
    parser.add_argument("--start", metavar="DEG", type=float, default=0.0, help="first approach angle of --plan (default 0)")
    parser.add_argument("--step", metavar="DEG", type=float, default=5.0, help="--plan angle step, degrees (default 5, Figs. 21-22)")
    parser.add_argument("--max-attempts", metavar="N", type=int, help="--plan attempts (default one full turn)")
    parser.add_argument("--learn-outline", action="store_true", help="--plan: estimate the outline from the contacts")
    parser.add_argument("--break-torque", metavar="NM", type=float, help="breakaway torque of both fingers, N·m (default k·τ_reset)")
    parser.add_argument("--centering", choices=("centroid", "extent"), default="centroid", help="how the object is centred in the grasp")
    parser.add_argument("--plot", metavar="PNG", help="write the figure (Figs. 17-19 / 21-22 style)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")


def run(args) -> int:
    import json

    from hand_drake.planar.planner import plan_grasp
    from hand_drake.planar.plotting import data_lines, verdict_text
    from hand_drake.planar.shapes import load_polygon, named_shape
    from hand_drake.planar.simulator import simulate_grasp

    plot = check_output_path("--plot", args.plot, (".png",)) if args.plot else None
    if args.break_torque is None:
        tau = None
    else:
        t = require_finite_in_range("--break-torque", args.break_torque, 1e-6, 100.0, unit="N·m")
        tau = (t, t)
    shape = named_shape(args.shape) if args.shape else load_polygon(args.polygon)
    if args.plan:
        start = require_finite_in_range("--start", args.start, -360.0, 360.0, unit="deg")
        step = require_finite_in_range("--step", args.step, 0.01, 180.0, unit="deg")
        plan = plan_grasp(
            shape, math.radians(start), math.radians(step), args.max_attempts, break_torques_Nm=tau,
            learn_outline=args.learn_outline, centering=args.centering,
        )  # fmt: skip
        log = [f"attempt {k + 1}: {math.degrees(a.approach_angle_rad):.1f} deg, {a.outcome}" for k, a in enumerate(plan.attempts)]
        report, lines = plan.to_dict(), log + data_lines(plan.last) + [verdict_text(plan.success, plan.reason)]
    else:
        angle = require_finite_in_range("--angle", 0.0 if args.angle is None else args.angle, -360.0, 360.0, unit="deg")
        result = simulate_grasp(shape, math.radians(angle), break_torques_Nm=tau, centering=args.centering)
        report, lines = result.to_dict(), data_lines(result) + [verdict_text(result.stable, result.reason)]
        report["attempts"] = 1
    if plot is not None:
        from hand_drake.planar.plotting import grasp_figure, plan_figure, save_png

        save_png(plan_figure(plan) if args.plan else grasp_figure(result), plot)
    print(json.dumps(report, indent=2, allow_nan=False) if args.json else "\n".join(lines))
    return 0
