"""The memo's figures as data (CSV) and plots (PNG): Fig. 3.1 xi over shape space with the
singular set, Fig. 3.2 phase per loop vs amplitude where xi keeps one sign, Fig. 3.3 the same
for loops around the singular configuration (0, 0).  Matplotlib is imported only here."""

from __future__ import annotations

import csv
import math
import os
from typing import Dict, List

import numpy as np
from scipy import optimize

from .curves import FourierLoop
from .loops import Box
from .reconstruction import line_integral
from .systems import System


def singular_set(system: System, n: int = 181, lo: float = 0.0, hi: float = 2 * math.pi) -> np.ndarray:
    """Points (M, 2) of the curve {xi = 0}: sign changes of xi along the edges of an n x n grid,
    each refined by Brent's method to |xi| ~ 1e-15."""
    g = np.linspace(lo, hi, n)
    X = system.xi(*np.meshgrid(g, g, indexing="ij"))
    pts: List[tuple] = []
    for i in range(n):
        for j in range(n):
            if X[i, j] == 0.0:
                pts.append((g[i], g[j]))
                continue
            if i + 1 < n and X[i, j] * X[i + 1, j] < 0:
                r = optimize.brentq(lambda x: system.xi(x, g[j]), g[i], g[i + 1], xtol=1e-14)
                pts.append((r, g[j]))
            if j + 1 < n and X[i, j] * X[i, j + 1] < 0:
                r = optimize.brentq(lambda y: system.xi(g[i], y), g[j], g[j + 1], xtol=1e-14)
                pts.append((g[i], r))
    return np.array(pts)


def phase_vs_amplitude(system: System, centre, amplitudes, memo_direction: bool = True) -> np.ndarray:
    """Phase of one loop u1 = k sin t, u2 = k cos t (clockwise circle of radius k; memo step 3)
    around `centre` for each k; memo_direction=False gives counter-clockwise circles."""
    return np.array(
        [
            line_integral(system, FourierLoop.circle(centre, k, ccw=not memo_direction)) if k > 0 else 0.0
            for k in amplitudes
        ]
    )


def _write_csv(path: str, header: List[str], rows) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([f"{x:.17g}" for x in r])


def make_figures(system: System, box: Box, outdir: str, centre, tag: str = "") -> Dict[str, str]:
    """Write fig3_1/3_2/3_3 PNG + CSV (and the singular set CSV) into outdir; returns paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(outdir, exist_ok=True)
    sfx = f"_{tag}" if tag else ""
    out = {}
    # Fig. 3.1
    g = np.linspace(0, 2 * math.pi, 73)  # 5 degree grid
    P1, P2 = np.meshgrid(g, g, indexing="ij")
    X = system.xi(P1, P2)
    f = os.path.join(outdir, f"fig3_1_xi{sfx}.csv")
    _write_csv(f, ["psi1", "psi2", "xi"], zip(P1.ravel(), P2.ravel(), X.ravel()))
    sing = singular_set(system)
    fs = os.path.join(outdir, f"singular_set{sfx}.csv")
    _write_csv(fs, ["psi1", "psi2"], sing)
    fig, ax = plt.subplots(figsize=(6, 5))
    cs = ax.pcolormesh(g, g, X.T, shading="auto", cmap="RdBu_r")
    fig.colorbar(cs, ax=ax, label="xi [1/rad]")
    ax.plot(sing[:, 0], sing[:, 1], "k.", ms=1.5, label="singular set xi = 0")
    lo, hi = box.lower, box.upper
    ax.plot([lo[0], hi[0], hi[0], lo[0], lo[0]], [lo[1], lo[1], hi[1], hi[1], lo[1]], "g-", label="limits - margin")
    ax.set_xlabel("psi1 [rad]")
    ax.set_ylabel("psi2 [rad]")
    ax.set_title(f"Fig. 3.1: xi(psi1, psi2) {tag}")
    ax.legend(loc="upper right", fontsize=7)
    fig.savefig(os.path.join(outdir, f"fig3_1_xi{sfx}.png"), dpi=110)
    plt.close(fig)
    out["fig3_1"] = f
    out["singular_set"] = fs
    # Fig. 3.2 and 3.3
    for name, title, c, kmax in (
        ("fig3_2_phase_vs_amplitude", "Fig. 3.2", centre, 3.5),
        ("fig3_3_phase_at_singular", "Fig. 3.3", (0.0, 0.0), 2.5),
    ):
        k = np.linspace(0, kmax, 126)
        ph = phase_vs_amplitude(system, c, k)
        rlim = box.radius_at(np.asarray(c, dtype=float))
        f = os.path.join(outdir, f"{name}{sfx}.csv")
        _write_csv(f, ["amplitude_k", "phase_per_loop"], zip(k, ph))
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(k, ph, "b-")
        if rlim > 0:
            ax.axvline(rlim, color="g", ls="--", label=f"largest circle inside limits (k = {rlim:.3f})")
            ax.legend(fontsize=7)
        ax.set_xlabel("amplitude k [rad] (u1 = k sin t, u2 = k cos t)")
        ax.set_ylabel("delta psi3 per loop [rad]")
        ax.set_title(f"{title}: memo loops (clockwise) centred at ({c[0]:.3f}, {c[1]:.3f}) {tag}")
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, f"{name}{sfx}.png"), dpi=110)
        plt.close(fig)
        out[name] = f
    return out
