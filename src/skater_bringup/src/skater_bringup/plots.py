"""PNG figures of an experiment (matplotlib, Agg): the memo's sec. 4.2 figures and more.

fig4_4_joints.png    desired vs measured arm angles (memo Fig. 4.4)
fig4_5_psi3.png      psi3: encoder, simulator truth, planner's prediction per script (Figs. 4.5/4.6)
tracking_error.png   desired - measured of both arms
shape_path.png       measured and desired shape-space path over the xi map (Fig. 3.1 background)
"""

from __future__ import annotations

import os
from typing import Dict, List

import numpy as np

from .analysis import Experiment, per_loop_phases


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _decimate(n: int, at_most: int = 20000) -> slice:
    return slice(None, None, max(1, n // at_most))


def _crop(ax, ex: Experiment) -> None:
    """Time axis from 2 s before the first script to 2 s after the last (calibration is left out)."""
    if ex.runs:
        ax.set_xlim(ex.runs[0].t[0] - 2.0, ex.runs[-1].t[-1] + 2.0)


def fig_joints(ex: Experiment, path: str) -> None:
    plt = _plt()
    s = ex.samples
    k = _decimate(len(s["t"]))
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    for j, name in enumerate(("arm1_joint (psi1)", "arm2_joint (psi2)")):
        ax[j].plot(s["t"][k], s["q_des"][k, j], "C0-", lw=1.2, label="desired")
        ax[j].plot(s["t"][k], s["q"][k, j], "C3--", lw=0.9, label="measured (pots)")
        ax[j].set_ylabel(name + " [rad]")
        ax[j].grid(alpha=0.3)
    ax[0].legend(loc="upper right")
    ax[1].set_xlabel("time [s]")
    _crop(ax[1], ex)
    ax[0].set_title("Fig. 4.4: desired and measured joint angles")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_psi3(ex: Experiment, path: str) -> None:
    plt = _plt()
    s = ex.samples
    k = _decimate(len(s["t"]))
    fig, ax = plt.subplots(figsize=(10, 5))
    ax.plot(s["t"][k], s["psi3"][k], "C3-", lw=1.0, label="measured (encoder)")
    if len(ex.truth["t"]):
        ax.plot(ex.truth["t"], ex.truth["psi3"], "k:", lw=1.0, label="simulator truth")
    for i, r in enumerate(ex.runs):
        tp = r.t[0] - r.script_time[0] + r.script.t
        ax.plot(tp, r.script.psi3, "C0-", lw=1.5, alpha=0.8, label="planner prediction" if i == 0 else None)
        ax.axhline(r.script.target, color="C2", lw=0.6, ls="--", label="target" if i == 0 else None)
    ax.set_xlabel("time [s]")
    _crop(ax, ex)
    if ex.runs:
        lo, hi = ax.get_xlim()
        sel = (s["t"] >= lo) & (s["t"] <= hi)
        if np.any(sel):
            y0, y1 = float(np.min(s["psi3"][sel])), float(np.max(s["psi3"][sel]))
            ax.set_ylim(y0 - 0.1 * (y1 - y0 + 0.1), y1 + 0.1 * (y1 - y0 + 0.1))
    ax.set_ylabel("psi3 = free_joint [rad]")
    ax.set_title("Figs. 4.5/4.6: body angle psi3, measured vs the planner's prediction")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_tracking(ex: Experiment, path: str) -> None:
    plt = _plt()
    s = ex.samples
    k = _decimate(len(s["t"]))
    fig, ax = plt.subplots(figsize=(10, 4))
    for j in range(2):
        ax.plot(s["t"][k], 1e3 * s["error"][k, j], lw=0.8, label=f"arm{j + 1}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("desired - measured [mrad]")
    _crop(ax, ex)
    ax.set_title("tracking error of the sliding-mode joint loops")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_shape(ex: Experiment, path: str, system, lower, upper) -> None:
    plt = _plt()
    g1 = np.linspace(lower[0] - 0.3, upper[0] + 0.3, 160)
    g2 = np.linspace(lower[1] - 0.3, upper[1] + 0.3, 160)
    P1, P2 = np.meshgrid(g1, g2)
    X = np.vectorize(lambda a, b: float(system.xi(a, b)))(P1, P2)
    fig, ax = plt.subplots(figsize=(7, 6.5))
    lim = np.percentile(np.abs(X), 98)
    cm = ax.pcolormesh(P1, P2, X, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
    fig.colorbar(cm, ax=ax, label="xi(psi1, psi2)")
    ax.contour(P1, P2, X, levels=[0.0], colors="k", linewidths=0.8)
    ax.add_patch(
        _plt().Rectangle(
            (lower[0], lower[1]), upper[0] - lower[0], upper[1] - lower[1], fill=False, ec="k", ls="--", lw=1.0
        )
    )
    s = ex.samples
    k = _decimate(len(s["t"]))
    ax.plot(s["q_des"][k, 0], s["q_des"][k, 1], "C2-", lw=1.5, label="desired")
    ax.plot(s["q"][k, 0], s["q"][k, 1], "k-", lw=0.6, alpha=0.7, label="measured")
    ax.set_xlabel("psi1 = arm1_joint [rad]")
    ax.set_ylabel("psi2 = arm2_joint [rad]")
    ax.set_title("shape-space path over xi (dashed: joint limits, black: xi = 0)")
    ax.legend(loc="lower right")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_all(ex: Experiment, outdir: str, system=None, lower=None, upper=None) -> List[str]:
    os.makedirs(outdir, exist_ok=True)
    out = []
    for name, fn in (
        ("fig4_4_joints.png", fig_joints),
        ("fig4_5_psi3.png", fig_psi3),
        ("tracking_error.png", fig_tracking),
    ):
        p = os.path.join(outdir, name)
        fn(ex, p)
        out.append(p)
    if system is not None:
        p = os.path.join(outdir, "shape_path.png")
        fig_shape(ex, p, system, lower, upper)
        out.append(p)
    return out


def loop_table(ex: Experiment) -> List[Dict[str, float]]:
    rows = []
    for i, r in enumerate(ex.runs):
        for row in per_loop_phases(r):
            row["script"] = r.number or i + 1
            rows.append(row)
    return rows
