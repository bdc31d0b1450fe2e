"""Speed of the planar analysis: ``python -m hand_drake.benchmarks.planar [--json PATH]``.

Measures (best of ``--repeat`` runs, wall time on this machine):

* Eq. 6 verdicts per second, batched with numpy (:func:`equation6_batch`) over random
  grasps: joint angles uniform in their ranges, contact distances uniform along the links
  and the palm;
* closure tests per second of the exact batched positive-spanning test
  (:func:`positively_spans`) on random five-contact grasps, and of the linear-programming
  reference (:func:`form_closure_lp`, one scipy HiGHS solve each), with their agreement;
* a 72-angle plan on a 64-vertex polygon (the ellipse): every approach angle in 5° steps
  simulated (no early stop), and the Fig. 20 plan that stops at the first stable grasp.
"""

from __future__ import annotations

import math
import platform
import time

import numpy as np

from hand_drake.benchmarks.common import benchmark_main, benchmark_parser, cpu_model
from hand_drake.errors import InputError
from hand_drake.planar.closure import form_closure_lp, positively_spans
from hand_drake.planar.equation6 import STABLE, equation6_batch
from hand_drake.planar.hand_geometry import PlanarHand
from hand_drake.planar.planner import plan_grasp, sweep_approach_angles
from hand_drake.planar.shapes import named_shape


def _best_time(fn, repeat):
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def random_grasps(n, hand, rng):
    """Random thesis angles (n, 4) and distances (n, 5) within the hand's ranges."""
    q1 = rng.uniform(hand.joint1_open_rad, hand.joint1_closed_rad, (n, 2))
    q2 = rng.uniform(hand.joint2_open_rad, hand.joint2_closed_rad, (n, 2))
    theta = np.stack([q1[:, 0] + math.pi / 2, q2[:, 0], q1[:, 1] + math.pi / 2, q2[:, 1]], axis=1)
    lengths = np.array([hand.joint_separation_m, hand.link1_length_m, hand.link2_length_m, hand.link1_length_m, hand.link2_length_m])
    d = rng.uniform(0.02, 1.0, (n, 5)) * lengths
    return theta, d


def random_wrench_sets(n, k, rng):
    """Scaled wrench matrices (n, 3, k) of k random contacts in the unit disc."""
    r = np.sqrt(rng.uniform(0, 1, (n, k)))
    a = rng.uniform(0, 2 * math.pi, (n, k))
    p = np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)
    b = rng.uniform(0, 2 * math.pi, (n, k))
    nrm = np.stack([np.cos(b), np.sin(b)], axis=-1)
    m = p[..., 0] * nrm[..., 1] - p[..., 1] * nrm[..., 0]
    return np.stack([nrm[..., 0], nrm[..., 1], m], axis=-2)


def run_benchmark(eq6_size=200_000, closure_size=100_000, lp_size=300, plan_angles=72, repeat=3, seed=0) -> dict:
    rng = np.random.default_rng(seed)
    hand = PlanarHand()
    theta, d = random_grasps(eq6_size, hand, rng)
    t_eq6, out = _best_time(
        lambda: equation6_batch(theta, d, hand.break_torque_Nm, hand.joint_separation_m, hand.link1_length_m), repeat
    )
    W = random_wrench_sets(closure_size, 5, rng)
    t_fast, spans = _best_time(lambda: positively_spans(W), repeat)
    W_lp = W[:lp_size]
    t_lp, lp = _best_time(lambda: [form_closure_lp(w)[0] for w in W_lp], 1)
    shape = named_shape("ellipse")
    angles = np.radians(np.arange(plan_angles) * 360.0 / plan_angles)
    t_sweep, sweep = _best_time(lambda: sweep_approach_angles(shape, angles), 1)
    t_plan, plan = _best_time(lambda: plan_grasp(shape, max_attempts=plan_angles), 1)
    return {
        "machine": {"cpu": cpu_model(), "python": platform.python_version(), "numpy": np.__version__},
        "eq6": {"grasps": eq6_size, "seconds": t_eq6, "verdicts_per_s": eq6_size / t_eq6,
                "stable_fraction": float(np.mean(out[3] == STABLE))},
        "closure_fast": {"grasps": closure_size, "seconds": t_fast, "tests_per_s": closure_size / t_fast,
                         "closure_fraction": float(np.mean(spans))},
        "closure_lp": {"grasps": lp_size, "seconds": t_lp, "tests_per_s": lp_size / t_lp,
                       "agreement_with_fast": float(np.mean(np.array(lp) == spans[:lp_size]))},
        "plan": {"shape": shape.name, "vertices": len(shape.vertices), "angles": plan_angles,
                 "sweep_seconds": t_sweep, "stable_angles": int(sum(r.stable for r in sweep)),
                 "plan_seconds": t_plan, "plan_attempts": plan.n_attempts, "plan_success": plan.success},
    }  # fmt: skip


def format_table(report: dict) -> str:
    e, f, lp, p = report["eq6"], report["closure_fast"], report["closure_lp"], report["plan"]
    rows = [
        ("Eq. 6 verdicts (numpy batch)", f"{e['grasps']:,}", f"{e['verdicts_per_s']:,.0f} /s"),
        ("closure, exact batched test", f"{f['grasps']:,}", f"{f['tests_per_s']:,.0f} /s"),
        ("closure, linprog reference", f"{lp['grasps']:,}", f"{lp['tests_per_s']:,.0f} /s"),
        (f"{p['angles']}-angle sweep, {p['vertices']}-vertex {p['shape']}", f"{p['angles']}", f"{p['sweep_seconds']:.2f} s"),
        (f"Fig. 20 plan, {p['shape']}", f"{p['plan_attempts']} attempts", f"{p['plan_seconds']:.2f} s"),
    ]
    w = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = [f"{'what':<{w[0]}}  {'size':>{w[1]}}  {'speed':>{w[2]}}"]
    lines += [f"{a:<{w[0]}}  {b:>{w[1]}}  {c:>{w[2]}}" for a, b, c in rows]
    lines.append(f"linprog agrees with the exact test on {lp['agreement_with_fast']:.1%} of its grasps")
    lines.append(f"machine: {report['machine']['cpu']}, Python {report['machine']['python']}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = benchmark_parser("planar", __doc__)
    parser.add_argument("--eq6-size", type=int, default=200_000)
    parser.add_argument("--closure-size", type=int, default=100_000)
    parser.add_argument("--lp-size", type=int, default=300)
    parser.add_argument("--plan-angles", type=int, default=72)
    parser.add_argument("--repeat", type=int, default=3)

    def prepare(args):
        sizes = ("eq6_size", "closure_size", "lp_size", "plan_angles", "repeat")
        for name in sizes:
            if getattr(args, name) < 1:
                raise InputError(f"--{name.replace('_', '-')} must be at least 1")
        if args.lp_size > args.closure_size:
            raise InputError("--lp-size must not exceed --closure-size")
        return tuple(getattr(args, name) for name in sizes)

    return benchmark_main(parser, argv, prepare, run_benchmark, format_table)


if __name__ == "__main__":
    raise SystemExit(main())
