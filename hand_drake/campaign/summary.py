"""Campaign summary: success rate by grasp mode and object, as JSON and a bar plot; and,
for a campaign that moves the object, a success map of the trials over the table.

Everything here reads the rows as written to the campaign CSV (dicts of strings), so the
summary and the map can be redrawn from a finished or resumed campaign.
"""

from __future__ import annotations

import io
import math
import re
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

from hand_drake.io import atomic_write_bytes, write_json_report
from hand_drake.puma.urdf_generator import PEDESTAL


def _truthy(value) -> bool:
    return str(value).strip().lower() in ("true", "1")


def failure_kind(reason: str) -> str:
    """A failure reason without its numbers: the text before the first colon
    (``"reach failed: reach met nothing within 0.150 m"`` → ``"reach failed"``)."""
    return (reason or "unknown").split(":")[0].strip() or "unknown"


def summarize(rows: list, *, trials_planned: int | None = None) -> dict:
    """``{"trials", "trials_planned", "complete", "successes", "success_rate", "status",
    "by_mode_object": [...], "failures": {kind: count}, "failure_groups": {group: count}}``
    of campaign rows (dicts, as read from the CSV or as produced by the trials);
    ``failure_groups`` counts the failures by the success map's groups (:func:`failure_group`)."""
    groups = defaultdict(lambda: [0, 0])
    failures, groups_of_failures, status = Counter(), Counter(), Counter()
    for r in rows:
        key = (r.get("grasp_mode") or "default", r["object"])
        groups[key][0] += 1
        status[r.get("status") or "unknown"] += 1
        if _truthy(r["success"]):
            groups[key][1] += 1
        else:
            failures[failure_kind(r.get("failure_reason"))] += 1
            groups_of_failures[failure_group(r.get("failure_reason"), r.get("status") or "ok")] += 1
    total = len(rows)
    ok = sum(s for _, s in groups.values())
    planned = total if trials_planned is None else trials_planned
    return {
        "trials": total,
        "trials_planned": planned,
        "complete": total >= planned,
        "successes": ok,
        "success_rate": ok / total if total else 0.0,
        "status": dict(sorted(status.items())),
        "by_mode_object": [
            {"mode": m, "object": o, "trials": n, "successes": s, "success_rate": s / n}
            for (m, o), (n, s) in sorted(groups.items())
        ],
        "failures": dict(sorted(failures.items(), key=lambda kv: (-kv[1], kv[0]))),
        "failure_groups": dict(sorted(groups_of_failures.items(), key=lambda kv: (-kv[1], kv[0]))),
    }


def plot_summary(summary: dict, path) -> Path:
    """Bar chart of success rate per (mode, object), written atomically to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = summary["by_mode_object"]
    labels = [f"{g['mode']}\n{g['object']}" for g in groups]
    rates = [100.0 * g["success_rate"] for g in groups]
    fig, ax = plt.subplots(figsize=(max(4.0, 1.2 * len(groups) + 2), 3.6))
    bars = ax.bar(labels, rates, color="#4c78a8")
    for bar, g in zip(bars, groups):
        ax.annotate(f"{g['successes']}/{g['trials']}", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                    ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 110)
    ax.set_ylabel("success rate (%)")
    done = "" if summary.get("complete", True) else f" (interrupted: {summary['trials']} of {summary['trials_planned']})"
    ax.set_title(f"{summary['successes']}/{summary['trials']} grasps succeeded{done}")
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path, **savefig) -> Path:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, **savefig)
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())


def write_summary_json(summary: dict, path) -> Path:
    return write_json_report(path, summary)


# --- the success map ---------------------------------------------------------------------

SUCCESS = "success"
# A failure reason's group on the map, by the first of these phrases it contains (so that
# "approach failed: pre-grasp pose at 0° is out of reach: ..." and "retract failed: object
# slipped: ..." land with their kind, not with their primitive).
_PHRASE_GROUPS = (
    ("panic line tripped", "panic line tripped"),
    ("out of reach", "object out of reach"),
    ("slipped", "slipped"),
    ("the program did not finish", "the program did not finish"),
    ("lifted only", "not lifted high enough"),
)
# Rows whose trial gave no report (trial.py's status values other than "ok").
_STATUS_GROUPS = {"error": "trial error", "timeout": "trial timed out", "nan": "non-finite report"}
# Fixed colours and markers, so that a kind looks the same on every campaign's map.
_STYLES = {
    SUCCESS: ("#2ca02c", "o"),
    "reach failed": ("#ff7f0e", "X"),
    "panic line tripped": ("#d62728", "s"),
    "object out of reach": ("#9467bd", "^"),
    "the program did not finish": ("#7f7f7f", "v"),
    "slipped": ("#1f77b4", "D"),
}
_OTHER_STYLES = (("#8c564b", "P"), ("#e377c2", "<"), ("#bcbd22", ">"), ("#17becf", "h"), ("#000000", "*"),
                 ("#aec7e8", "p"))
_BASE_RADIUS_M = PEDESTAL[0].size[0]  # the PUMA's base plate, centred on W's origin


def failure_group(reason: str, status: str = "ok") -> str:
    """The leading phrase a failure is grouped by on the map: a known kind (``"reach failed"``,
    ``"panic line tripped"``, ``"object out of reach"``, ``"slipped"``, ``"the program did
    not finish"``, ...), else the reason's text before its first colon and first number."""
    if status in _STATUS_GROUPS:
        return _STATUS_GROUPS[status]
    text = " ".join((reason or "").split())
    lower = text.lower()
    for phrase, group in _PHRASE_GROUPS:
        if phrase in lower:
            return group
    head = text.split(":")[0]
    words = []
    for word in head.split():
        if re.search(r"\d", word):
            break
        words.append(word)
    return " ".join(words) or "unknown"


@dataclass(frozen=True)
class MapPoint:
    """One trial on the map: the object's pose in W (m, deg) and its outcome's group."""

    trial: int
    x_m: float
    y_m: float
    yaw_deg: float
    group: str


def _float(value):
    try:
        f = float(value)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def map_points(rows: list) -> list:
    """The rows as MapPoints, from their ``object_x_m``, ``object_y_m``, ``object_yaw_deg``
    columns (a row without a position is left out)."""
    points = []
    for r in rows:
        x, y = _float(r.get("object_x_m")), _float(r.get("object_y_m"))
        if x is None or y is None:
            continue
        yaw = _float(r.get("object_yaw_deg")) or 0.0
        group = SUCCESS if _truthy(r.get("success")) else failure_group(r.get("failure_reason"), r.get("status") or "ok")
        points.append(MapPoint(int(r["trial"]), x, y, yaw, group))
    return points


def map_groups(points: list) -> dict:
    """``{group: [MapPoint, ...]}``: success first, then the failure groups by count (most first)."""
    by = defaultdict(list)
    for p in points:
        by[p.group].append(p)
    order = sorted(by, key=lambda g: (g != SUCCESS, -len(by[g]), g))
    return {g: by[g] for g in order}


def varies_position(campaign) -> bool:
    """Whether a CampaignConfig samples the object's x or y over a range."""
    return any(r is not None and r[1] > r[0] for r in (campaign.x_offset_m, campaign.y_offset_m))


def sampled_region(scenario) -> tuple:
    """``((x_low, x_high), (y_low, y_high))`` in W that a scenario's campaign places the object in."""
    x0, y0 = scenario.object.xy_m
    rx = scenario.campaign.x_offset_m or (0.0, 0.0)
    ry = scenario.campaign.y_offset_m or (0.0, 0.0)
    return (x0 + rx[0], x0 + rx[1]), (y0 + ry[0], y0 + ry[1])


def _styles(groups) -> dict:
    others = iter(_OTHER_STYLES * (1 + len(groups) // len(_OTHER_STYLES)))
    return {g: _STYLES[g] if g in _STYLES else next(others) for g in groups}


def _draw_trials(ax, groups: dict, styles: dict, tick_m: float, *, labels: bool):
    from matplotlib.collections import LineCollection

    for group, points in groups.items():
        colour, marker = styles[group]
        ax.scatter([p.x_m for p in points], [p.y_m for p in points], s=34, c=colour, marker=marker,
                   edgecolors="black", linewidths=0.4, zorder=3, gid=f"trials:{group}",
                   label=f"{group} ({len(points)})" if labels else None)
    ticks = [((p.x_m, p.y_m), (p.x_m + tick_m * math.cos(math.radians(p.yaw_deg)),
                                p.y_m + tick_m * math.sin(math.radians(p.yaw_deg))))
             for points in groups.values() for p in points]
    ax.add_collection(LineCollection(ticks, colors="black", linewidths=0.8, zorder=4, gid="yaw ticks"))


def _draw_workcell(ax, table, region):
    from matplotlib.patches import Circle, Rectangle

    if table is not None:
        (cx, cy), (sx, sy) = table.top_center_xyz_m[:2], table.size_xy_m
        ax.add_patch(Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, facecolor="#f3ead9", edgecolor="#8c6d46",
                               linewidth=1.2, zorder=1, gid="table", label="table top"))
    ax.add_patch(Circle((0.0, 0.0), _BASE_RADIUS_M, facecolor="#c7c9cc", edgecolor="#595b5e", linewidth=1.0,
                        zorder=1, gid="robot base"))
    ax.annotate("PUMA 560\nbase", (0.0, 0.0), ha="center", va="center", fontsize=7, zorder=2)
    if region is not None:
        (x0, x1), (y0, y1) = region
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor="#4c78a8", linestyle="--",
                               linewidth=0.9, zorder=2, gid="sampled region", label="sampled positions"))


def plot_success_map(rows: list, path, *, table=None, region=None, title: str | None = None) -> Path:
    """The trials over the table in W (x, y in m; the PUMA base at the origin), one marker
    per trial coloured by success or failure group (legend with counts), the object's yaw
    a short tick from each marker; written atomically to ``path`` (PNG).

    ``table`` (a TableConfig: ``top_center_xyz_m``, ``size_xy_m``) draws the table top;
    ``region`` (:func:`sampled_region`) the rectangle the positions were sampled from. When
    the trials cover less than a quarter of the table, a second panel zooms on them."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = map_points(rows)
    groups = map_groups(points)
    styles = _styles(groups)
    xs = [p.x_m for p in points] + [-_BASE_RADIUS_M, _BASE_RADIUS_M]
    ys = [p.y_m for p in points] + [-_BASE_RADIUS_M, _BASE_RADIUS_M]
    if table is not None:
        (cx, cy), (sx, sy) = table.top_center_xyz_m[:2], table.size_xy_m
        xs += [cx - sx / 2, cx + sx / 2]
        ys += [cy - sy / 2, cy + sy / 2]
    spread = max([max(p.x_m for p in points) - min(p.x_m for p in points),
                  max(p.y_m for p in points) - min(p.y_m for p in points)]) if points else 0.0
    reference = min(table.size_xy_m) if table is not None else 0.4
    zoom = bool(points) and spread < reference / 4
    fig, axes = plt.subplots(1, 2 if zoom else 1, figsize=(10.5 if zoom else 7.2, 5.0), squeeze=False)
    ax = axes[0][0]
    _draw_workcell(ax, table, region)
    span = max(max(xs) - min(xs), max(ys) - min(ys))
    _draw_trials(ax, groups, styles, 0.04 * span, labels=True)
    margin = 0.05 * span
    ax.set_xlim(min(xs) - margin, max(xs) + margin)
    ax.set_ylim(min(ys) - margin, max(ys) + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x in W (m)")
    ax.set_ylabel("y in W (m)")
    ax.grid(True, linewidth=0.3, alpha=0.5)
    if zoom:
        zx = axes[0][1]
        _draw_workcell(zx, table, region)
        half = max(spread, 0.005) * 0.6
        mx = (max(p.x_m for p in points) + min(p.x_m for p in points)) / 2
        my = (max(p.y_m for p in points) + min(p.y_m for p in points)) / 2
        _draw_trials(zx, groups, styles, 0.12 * half, labels=False)
        zx.set_xlim(mx - half, mx + half)
        zx.set_ylim(my - half, my + half)
        zx.set_aspect("equal")
        zx.set_xlabel("x in W (m)")
        zx.set_title("the trials, enlarged", fontsize=9)
        zx.grid(True, linewidth=0.3, alpha=0.5)
    ok = len(groups.get(SUCCESS, ()))
    ax.set_title(title or f"{ok}/{len(points)} grasps succeeded; tick: object yaw", fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    trials_first = sorted(zip(handles, labels), key=lambda hl: not (hl[0].get_gid() or "").startswith("trials:"))
    axes[0][-1].legend(*zip(*trials_first), loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
                       frameon=False)
    fig.tight_layout()
    return _save(fig, path, bbox_inches="tight")  # the legend stands outside the axes
