"""Campaign summary: the failure groups and the success map, drawn from synthetic rows
(as read back from a campaign CSV: strings) and inspected through its matplotlib artists."""

import math

import matplotlib
import numpy as np
import pytest

import hand_drake.campaign.summary as summary
from hand_drake.campaign.summary import (failure_group, map_groups, map_points, plot_success_map, sampled_region,
                                         summarize, varies_position)
from hand_drake.campaign.trial import ROW_FIELDS
from hand_drake.station.campaign_ranges import CampaignConfig
from hand_drake.station.scenario import TableConfig, load_scenario

matplotlib.use("Agg")

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("reason, status, group", [
    ("reach failed: reach met nothing within 0.150 m", "ok", "reach failed"),
    ("reach failed: the arm cannot follow the reach line beyond 0.042 m", "ok", "reach failed"),
    ("panic line tripped: arm: tracking error over 2°", "ok", "panic line tripped"),
    ("approach failed: pre-grasp pose at 5° is out of reach: wrist centre 1.2 m away", "ok", "object out of reach"),
    ("retract failed: object slipped: 2 finger(s) lost contact", "ok", "slipped"),
    ("object slipped 6.1 mm relative to the palm", "ok", "slipped"),
    ("the program did not finish within 0.3 s", "ok", "the program did not finish"),
    ("object lifted only 3.2 cm", "ok", "not lifted high enough"),
    ("object turned 6.0° relative to the palm", "ok", "object turned"),
    ("flex failed: finger_a never touched", "ok", "flex failed"),
    ("InputError: object.xy_m is off the table", "error", "trial error"),
    ("trial ran past its 600 s time limit (campaign.trial_timeout_s)", "timeout", "trial timed out"),
    ("", "ok", "unknown"),
])
def test_failures_are_grouped_by_their_leading_phrase(reason, status, group):
    assert failure_group(reason, status) == group


def _row(trial, x, y, yaw, success, reason="", status="ok"):
    """A row as the campaign CSV gives it back: every column, every value a string."""
    row = dict.fromkeys(ROW_FIELDS, "")
    row.update(trial=str(trial), object="cylinder", x_offset_m=repr(x - 0.61), y_offset_m=repr(y),
               yaw_deg=repr(yaw), object_x_m=repr(x), object_y_m=repr(y), object_yaw_deg=repr(yaw),
               status=status, success=str(success), failure_reason=reason)
    return row


ROWS = [
    _row(0, 0.52, -0.12, 30.0, True),
    _row(1, 0.70, 0.14, -90.0, False, "reach failed: reach met nothing within 0.150 m"),
    _row(2, 0.61, 0.00, 0.0, True),
    _row(3, 0.55, 0.10, 170.0, False, "panic line tripped: arm: joint 5 within 2° of its limit"),
    _row(4, 0.71, -0.15, 45.0, False, "reach failed: the arm cannot follow the reach line beyond 0.042 m"),
    _row(5, 0.66, 0.05, 120.0, True),
    _row(6, 0.50, 0.02, -10.0, False, "trial process exited with status 1: boom", status="error"),
]
TABLE = TableConfig(top_center_xyz_m=(0.60, 0.0, 0.30), size_xy_m=(0.50, 0.80))


def _figure_of(monkeypatch):
    """The figures plot_success_map saves, kept open for inspection (the file is still written)."""
    kept, save = [], summary._save

    def keep(fig, path, **savefig):
        kept.append(fig)
        return save(fig, path, **savefig)

    monkeypatch.setattr(summary, "_save", keep)
    return kept


def test_the_map_puts_each_trial_at_its_absolute_position_with_counts_in_the_legend(tmp_path, monkeypatch):
    kept = _figure_of(monkeypatch)
    out = plot_success_map(ROWS, tmp_path / "c.map.png", table=TABLE, region=((0.50, 0.72), (-0.15, 0.15)))
    assert out.read_bytes()[:8] == PNG
    (fig,) = kept
    ax = fig.axes[0]
    trials = {c.get_gid(): c for c in ax.collections if (c.get_gid() or "").startswith("trials:")}
    assert set(trials) == {"trials:success", "trials:reach failed", "trials:panic line tripped",
                           "trials:trial error"}
    expected = {"success": [(0.52, -0.12), (0.61, 0.0), (0.66, 0.05)], "reach failed": [(0.70, 0.14), (0.71, -0.15)],
                "panic line tripped": [(0.55, 0.10)], "trial error": [(0.50, 0.02)]}
    for group, xy in expected.items():
        np.testing.assert_allclose(trials[f"trials:{group}"].get_offsets(), xy)
    legend = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
    assert legend == ["success (3)", "reach failed (2)", "panic line tripped (1)", "trial error (1)", "table top",
                      "sampled positions"]
    (ticks,) = [c for c in ax.collections if c.get_gid() == "yaw ticks"]
    segments = ticks.get_segments()
    assert len(segments) == len(ROWS)
    by_start = {tuple(np.round(s[0], 6)): s for s in segments}
    for r in ROWS:
        start = (float(r["object_x_m"]), float(r["object_y_m"]))
        seg = by_start[tuple(np.round(start, 6))]
        d = seg[1] - seg[0]
        assert math.degrees(math.atan2(d[1], d[0])) == pytest.approx(float(r["object_yaw_deg"]), abs=1e-6)
    (table,) = [p for p in ax.patches if p.get_gid() == "table"]
    assert (table.get_x(), table.get_y(), table.get_width(), table.get_height()) == pytest.approx((0.35, -0.4, 0.5, 0.8))
    (base,) = [p for p in ax.patches if p.get_gid() == "robot base"]
    assert base.center == (0.0, 0.0) and base.radius == pytest.approx(0.20)
    assert len(fig.axes) == 1  # the trials spread over the table: no enlarged panel


def test_a_tight_cluster_gets_an_enlarged_panel_too(tmp_path, monkeypatch):
    kept = _figure_of(monkeypatch)
    rows = [_row(i, 0.62 + 0.002 * i, -0.003 * i, 5.0 * i, i % 2 == 0, "reach failed: x") for i in range(5)]
    plot_success_map(rows, tmp_path / "tight.map.png", table=TABLE)
    (fig,) = kept
    assert len(fig.axes) == 2
    zoom = fig.axes[1]
    xy = np.vstack([c.get_offsets() for c in zoom.collections if (c.get_gid() or "").startswith("trials:")])
    lo, hi = zoom.get_xlim()
    assert lo < xy[:, 0].min() and xy[:, 0].max() < hi and hi - lo < 0.05


def test_the_map_reads_rows_as_the_csv_gives_them():
    points = map_points(ROWS + [dict(_row(9, 0.6, 0.0, 0.0, True), object_x_m="")])  # no position: left out
    assert [p.trial for p in points] == list(range(len(ROWS)))
    assert list(map_groups(points)) == ["success", "reach failed", "panic line tripped", "trial error"]


def test_the_summary_counts_failures_by_the_maps_groups():
    s = summarize(ROWS)
    assert s["failure_groups"] == {"reach failed": 2, "panic line tripped": 1, "trial error": 1}
    assert sum(s["failures"].values()) == 4


def test_which_campaigns_vary_the_position():
    assert varies_position(CampaignConfig())  # the default ±1 cm
    assert not varies_position(CampaignConfig(x_offset_m=None, y_offset_m=(0.0, 0.0)))
    assert varies_position(CampaignConfig(x_offset_m=None, y_offset_m=(-0.1, 0.1)))


def test_the_can_patch_scenario_covers_the_patch_the_readme_names():
    s = load_scenario("can_patch")
    (x0, x1), (y0, y1) = sampled_region(s)
    assert (x0, x1, y0, y1) == pytest.approx((0.50, 0.72, -0.15, 0.15))
    assert s.campaign.yaw_deg == (-180.0, 180.0) and s.campaign.objects == ("cylinder",)
    tx, ty = s.table.top_center_xyz_m[:2]
    assert tx - s.table.size_xy_m[0] / 2 < x0 and x1 < tx + s.table.size_xy_m[0] / 2
    assert ty - s.table.size_xy_m[1] / 2 < y0 and y1 < ty + s.table.size_xy_m[1] / 2
