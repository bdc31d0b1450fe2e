"""Plots of a grasp episode: joint angles, clutch states, motor and joint torques, contact
forces against time, with the primitives marked (matplotlib, written atomically)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from hand_drake.io import atomic_write_bytes
from hand_drake.params.upenn_hand import FINGERS

_PRIMITIVE_COLOURS = {"reset": "#dddddd", "approach": "#e8f0ff", "reach": "#d0e4ff", "flex": "#ffe0c0",
                      "closure": "#f0d0ff", "squeeze": "#ffd0d0", "retract": "#d8f5d8", "hold": "#c0ecc0",
                      "unflex": "#fff3c0"}


def plot_episode(result, path) -> Path:
    """Writes the episode figure to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    station, context = result.station, result.simulator.get_context()

    def log(name):
        data = station.loggers[name].FindLog(context)
        return data.sample_times(), data.data()

    fig, axes = plt.subplots(5, 1, figsize=(10, 12), sharex=True)
    t, q = log("hand.joint_position_measured")
    for i, f in enumerate(FINGERS):
        axes[0].plot(t, np.degrees(q[2 * i]), label=f"{f} q1")
        axes[0].plot(t, np.degrees(q[2 * i + 1]), "--", label=f"{f} q2")
    axes[0].plot(t, np.degrees(q[6]), "k:", label="palm ψ")
    axes[0].set_ylabel("joint angle (deg)")
    t, c = log("hand.clutch_state")
    for i, f in enumerate(FINGERS):
        axes[1].step(t, c[i] + 0.05 * i, where="post", label=f)
    axes[1].set_yticks([0, 1, 2], ["engaged", "slipping", "rewinding"])
    axes[1].set_ylabel("clutch")
    t, m = log("hand.motor_torque_commanded")
    for i, name in enumerate(FINGERS + ("palm",)):
        axes[2].plot(t, m[i] * 1e3, label=name)
    axes[2].set_ylabel("motor torque (mN·m)")
    t, j = log("hand.joint_torque")
    for i, f in enumerate(FINGERS):
        axes[3].plot(t, j[2 * i], label=f"{f} τ1")
        axes[3].plot(t, j[2 * i + 1], "--", label=f"{f} τ2 (tendon)")
    axes[3].set_ylabel("joint torque (N·m)")
    truth = result.truth
    if truth.times:
        axes[4].plot(truth.times, truth.max_contact_force, label="largest contact force on the object")
        crush = station.object_spec.crush_force_limit_N
        if crush is not None:
            axes[4].axhline(crush, color="r", ls="--", label=f"crush limit {crush:g} N")
    axes[4].set_ylabel("force (N)")
    axes[4].set_xlabel("time (s)")
    for ax in axes:
        for p in result.report["primitives"]:
            if p["t_end"] > p["t_start"]:
                ax.axvspan(p["t_start"], p["t_end"], color=_PRIMITIVE_COLOURS.get(p["name"], "#f4f4f4"), alpha=0.6,
                           lw=0)
        ax.legend(fontsize=7, loc="upper left", ncol=4)
        ax.grid(alpha=0.3)
    for p in result.report["primitives"]:
        if p["t_end"] > p["t_start"]:
            axes[0].annotate(p["name"], ((p["t_start"] + p["t_end"]) / 2, 1.01), xycoords=("data", "axes fraction"),
                             ha="center", fontsize=7, rotation=30)
    r = result.report
    fig.suptitle(f"{r['object']} ({r['mode']}): {'success' if r['success'] else 'FAILED: ' + r['failure_reason']}",
                 fontsize=11)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())
