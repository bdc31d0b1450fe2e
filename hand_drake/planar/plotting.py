"""Figures in the style of the thesis' simulator output (Figs. 17–19, 21–22).

The graph shows the final position of the object in the hand: palm, the two fingers,
the object, the contacts with force arrows (length proportional to force), the verdict
("This grasp is stable." / "This grasp is NOT stable: <reason>"), and below it the data of
Eq. 6: distances, angles, forces, A, A⁻¹, x and b. matplotlib is imported inside the
functions (object-oriented API with the Agg canvas: no pyplot, no global backend change),
so importing :mod:`hand_drake.planar` stays light.
"""

from __future__ import annotations

import io
import math
import textwrap

import numpy as np

from hand_drake.io import atomic_write_bytes
from hand_drake.planar.hand_geometry import PlanarHand

CM_PER_M = 100.0
_ARROW_MAX_CM = 2.5  # the largest force's arrow


def verdict_text(stable: bool, reason: str) -> str:
    """The caption of Figs. 17–19."""
    return "This grasp is stable." if stable else f"This grasp is NOT stable: {reason}"


def _matrix_lines(name, m):
    if m is None:
        return [f"{name} = (none)"]
    m = np.atleast_2d(np.asarray(m, dtype=float))
    rows = [" ".join(f"{v:9.4g}" for v in row) for row in m]
    pad = " " * (len(name) + 3)
    return [f"{name} = [{rows[0]}]"] + [f"{pad}[{r}]" for r in rows[1:]]


def data_lines(result) -> list[str]:
    """The data block below the graph (the thesis prints the same quantities)."""
    lines = [f"shape {result.shape_name}, approach angle {math.degrees(result.approach_angle_rad):.1f} deg"]
    e = result.eq6
    if e is None:
        for f in result.fingers:
            lines.append(f"finger {f.finger}: q1 = {math.degrees(f.q1_rad):.1f} deg, q2 = {math.degrees(f.q2_rad):.1f} deg, {f.outcome}")
        return lines
    d = {k: v * CM_PER_M for k, v in e.distances_m.items()}
    lines.append("distances (cm): " + ", ".join(f"{k} = {v:.2f}" for k, v in d.items()))
    th = np.degrees(e.theta_rad)
    lines.append(
        "angles (deg): " + ", ".join(f"theta{k} = {v:.1f}" for k, v in zip(("11", "12", "21", "22"), th))
    )
    lines.append("forces (N): " + ", ".join(f"{k} = {'-' if v is None else f'{v:.2f}'}" for k, v in e.forces_N.items()))
    if e.motor_torques_Nm is not None:
        lines.append(
            f"squeeze: motor torques {e.motor_torques_Nm[0] * 1e3:.1f}, {e.motor_torques_Nm[1] * 1e3:.1f} mN·m; "
            f"epsilon = {result.epsilon:.3g}"
        )
    block = [_matrix_lines("A", e.A), _matrix_lines("A^-1", e.A_inv), _matrix_lines("x", None if e.x is None else e.x[:, None]),
             _matrix_lines("b", e.b[:, None])]  # fmt: skip
    width = max(len(s) for part in block for s in part)
    for i in range(3):
        lines.append("   ".join(part[i].ljust(width) if i < len(part) else " " * width for part in block[:2]))
    for i in range(3):
        lines.append("   ".join(part[i].ljust(width) if i < len(part) else " " * width for part in block[2:]))
    return lines


def _draw_grasp(ax, result, hand):
    from matplotlib.patches import Polygon as PolygonPatch
    from matplotlib.patches import Rectangle

    s = CM_PER_M
    half = hand.palm_half_length_m * s
    ax.add_patch(Rectangle((-half, -1.0), 2 * half, 1.0, facecolor="0.85", edgecolor="0.3", hatch="///", lw=1))
    obj = result.object_H.boundary_m() * s
    ax.add_patch(PolygonPatch(obj, closed=True, facecolor="#cfe0f3", edgecolor="#1f4e79", lw=1.5, zorder=2))
    for f in result.fingers:
        p1, p2, tip = (np.asarray(p) * s for p in hand.finger_points_H(f.finger, f.q1_rad, f.q2_rad))
        ax.plot([p1[0], p2[0], tip[0]], [p1[1], p2[1], tip[1]], "-", color="0.15", lw=4, solid_capstyle="round", zorder=3)
        ax.plot([p1[0], p2[0]], [p1[1], p2[1]], "o", color="white", mec="0.15", ms=6, zorder=4)
    touches = result.touch_points_H() * s
    ax.plot(touches[:, 0], touches[:, 1], "o", color="#c00000", ms=5, zorder=5)
    e = result.eq6
    if e is not None and e.x is not None:
        forces = np.array([v for v in e.forces_N.values()], dtype=float)
        scale = _ARROW_MAX_CM / max(np.max(np.abs(forces)), 1e-12)
        for p, n, F, name in zip(e.contact_points_H * s, e.contact_normals_H, forces, e.forces_N):
            color = "#c00000" if F > 0 else "#ff8c00"
            ax.annotate("", xy=p + n * F * scale, xytext=p, arrowprops=dict(arrowstyle="-|>", color=color, lw=1.5), zorder=6)
            ax.annotate(name, xy=p + n * F * scale * 1.1, fontsize=8, color=color, ha="center", va="center", zorder=6)
    lo = np.minimum(obj.min(axis=0), [-half, -1.0])
    hi = np.maximum(obj.max(axis=0), [half, 1.0])
    for f in result.fingers:
        for p in hand.finger_points_H(f.finger, f.q1_rad, f.q2_rad):
            lo, hi = np.minimum(lo, np.asarray(p) * s), np.maximum(hi, np.asarray(p) * s)
    pad = 1.0
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")


def _new_figure(height_in):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, height_in))
    FigureCanvasAgg(fig)
    return fig


def _caption(fig, stable, reason, y):
    text = textwrap.fill(verdict_text(stable, reason), 80)
    fig.text(0.5, y, text, ha="center", va="top", fontsize=10, weight="bold", color="#006400" if stable else "#a00000")


def grasp_figure(result, hand=None, title: str | None = None):
    """A Figs. 17–19 style figure of one :class:`~hand_drake.planar.simulator.GraspResult`."""
    hand = PlanarHand() if hand is None else hand
    lines = data_lines(result)
    graph_in, caption_in, text_in = 5.0, 0.9, 0.13 * len(lines) + 0.2
    height = graph_in + caption_in + text_in
    fig = _new_figure(height)
    bottom = (caption_in + text_in) / height
    ax = fig.add_axes([0.1, bottom + 0.6 / height, 0.85, (graph_in - 0.9) / height])
    _draw_grasp(ax, result, hand)
    ax.set_title(title or f"Grasping {result.shape_name} (approach angle {math.degrees(result.approach_angle_rad):.0f} deg)")
    _caption(fig, result.stable, result.reason, bottom + 0.1 / height)
    fig.text(0.03, (text_in - 0.05) / height, "\n".join(lines), family="monospace", fontsize=7, va="top")
    return fig


def plan_figure(plan, hand=None, title: str | None = None):
    """A Figs. 21–22 style figure of a :class:`~hand_drake.planar.planner.PlanResult`: the
    final configuration, the attempts, and (if learned) the outline estimate."""
    hand = PlanarHand() if hand is None else hand
    last = plan.last
    fig = _new_figure(5.8)
    with_outline = plan.outline is not None and len(plan.outline.hull_O) >= 3
    ax = fig.add_axes([0.08, 0.24, 0.55 if with_outline else 0.86, 0.68])
    _draw_grasp(ax, last, hand)
    angles = [math.degrees(a.approach_angle_rad) for a in plan.attempts]
    ax.set_title(title or f"Finding a stable grasp on {last.shape_name}: {plan.n_attempts} attempts, "
                 f"{angles[0]:.0f} to {angles[-1]:.0f} deg")  # fmt: skip
    if with_outline:
        ax2 = fig.add_axes([0.7, 0.35, 0.27, 0.45])
        true = plan.attempts[0].to_object_frame(plan.attempts[0].object_H.boundary_m()) * CM_PER_M
        ax2.plot(true[:, 0], true[:, 1], "-", color="#1f4e79", lw=1, label="object")
        pts = plan.outline.points_O * CM_PER_M
        hull = np.vstack([plan.outline.hull_O, plan.outline.hull_O[:1]]) * CM_PER_M
        ax2.plot(pts[:, 0], pts[:, 1], ".", color="#c00000", ms=3, label="contacts")
        ax2.plot(hull[:, 0], hull[:, 1], "--", color="#c00000", lw=1, label="estimate")
        ax2.set_aspect("equal")
        ax2.set_title("learned outline (object frame, cm)", fontsize=8)
        ax2.tick_params(labelsize=7)
        ax2.legend(fontsize=6, loc="lower center", bbox_to_anchor=(0.5, -0.45))
    _caption(fig, plan.success, plan.reason, 0.12)
    summary = [ln for ln in data_lines(last) if ln.startswith(("forces", "squeeze"))]
    fig.text(0.5, 0.05, "\n".join(summary), ha="center", va="top", family="monospace", fontsize=7)
    return fig


def save_png(fig, path) -> None:
    """Writes the figure as a PNG, atomically (the caller validates ``path`` first)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    atomic_write_bytes(path, buf.getvalue())
