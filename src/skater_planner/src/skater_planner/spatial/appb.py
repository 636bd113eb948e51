"""Example Satellite 1 (memo App. B): the matrices computed from the stated geometry against the
ones the memo prints, entry by entry, with the reason for each difference (doc/spatial.md)."""

from __future__ import annotations

import os
from typing import Dict, List, Tuple

import numpy as np

from .model import ThreeBodyModel, load_model
from .so3 import rot

_HERE = os.path.dirname(os.path.abspath(__file__))
_PKG = os.path.normpath(os.path.join(_HERE, "..", "..", ".."))


def package_path(*parts: str) -> str:
    """Path inside the skater_planner package source (config/, urdf/, ...)."""
    return os.path.join(_PKG, *parts)


def example_satellite_1() -> ThreeBodyModel:
    """The model built from config/spatial_example_satellite_1.yaml (its geometry)."""
    return load_model(package_path("config", "spatial_example_satellite_1.yaml"))


def memo_printed() -> Dict[str, np.ndarray]:
    import yaml

    with open(package_path("config", "spatial_memo_appb.yaml"), "r", encoding="utf-8") as f:
        d = yaml.safe_load(f)
    return {k: np.array(v, float) for k, v in d.items()}


def memo_J(printed: Dict[str, np.ndarray], S1: np.ndarray, S3: np.ndarray) -> np.ndarray:
    """J(R12, R13, R23) assembled exactly as Prop. 1 writes it from the printed matrices."""
    M11 = M33 = printed["M11"]
    M22 = printed["M22"]
    M12 = printed["M12"]
    M23, M13 = -M12, -M12
    K12, K13, K23 = printed["K12"], printed["K13"], printed["K23"]
    R12, R23 = S1.T, S3
    R13 = R12 @ R23
    J12, J13, J23 = M12 @ R12 @ K12, M13 @ R13 @ K13, M23 @ R23 @ K23
    return np.block([[M11, J12, J13], [J12.T, M22, J23], [J13.T, J23.T, M33]])


def comparison() -> List[Tuple[str, str, str, float, str]]:
    """Rows (quantity, memo, computed, max |difference|, verdict)."""
    m = example_satellite_1()
    p = memo_printed()

    def fmt(a):
        a = np.asarray(a, float)
        if a.ndim == 2 and np.allclose(a, np.diag(np.diag(a))):
            a = np.diag(a)
        return np.array2string(np.round(a, 3), separator=", ", suppress_small=True).replace("\n", "")

    rows = []

    def row(name, memo, comp, verdict):
        memo, comp = np.asarray(memo, float), np.asarray(comp, float)
        rows.append((name, fmt(memo), fmt(comp), float(np.abs(memo - comp).max()), verdict))

    row("eps12 = eps23 [kg]", p["eps12"], m.eps12, "agree (memo rounds 22.22)")
    row("eps13 [kg]", p["eps13"], m.eps13, "agree (memo truncates 8.889)")
    row(
        "J11 = J33 (arm inertia) [kg m^2]",
        p["J11"],
        m.bodies[0].inertia,
        "DIFFER: memo's 13.5 is the arm's inertia about its shoulder end, m(a^2/4 + L^2/3); "
        "App. A needs it about the centre of mass, m(3a^2 + L^2)/12 = 3.49",
    )
    row(
        "J22 (body inertia) [kg m^2]",
        p["J22"],
        m.bodies[1].inertia,
        "agree to rounding (100 (3 0.25 + 1)/12 = 14.58, memo 14.5)",
    )
    row(
        "M11 = M33 [kg m^2]",
        p["M11"],
        m.M["11"],
        "DIFFER by 10.0 = m1 |d1|^2: the memo adds (eps12 + eps13)(d1 x)^T(d1 x) to the inertia "
        "about the shoulder, counting the arm's offset twice",
    )
    row("M22 [kg m^2]", p["M22"], m.M["22"], "agree to rounding/truncation (<= 0.2)")
    row("M12 [m]", p["M12"], m.M["12"], "agree: (d1 x)^T")
    row("M13 = -M12 [m]", -p["M12"], m.M["13"], "agree: (d1 x)")
    row("K12 [kg m]", p["K12"], m.K["12"], "agree to truncation: ((eps12 r1 + eps13 z) x), 19.98")
    row("K13 [kg m]", p["K13"], m.K["13"], "agree to rounding: eps13 (d3 x)")
    # J23: compare the products (factorisations differ); memo M23 R23 K23 vs derived
    I3 = np.eye(3)
    S = rot(np.array([0.3, -0.5, 0.8]), 1.1)
    J_memo_h, J_ours_h = memo_J(p, I3, I3), m.J(I3, I3)
    S3 = rot(np.array([-0.7, 0.2, 0.4]), 0.9)
    J_memo_g, J_ours_g = memo_J(p, S, S3), m.J(S, S3)
    row(
        "J23 block at home [kg m^2]",
        J_memo_h[3:6, 6:9],
        J_ours_h[3:6, 6:9],
        "DIFFER: the memo's K23 = 2.3 has the eps13 term with the wrong sign "
        "(eps23 r3 + eps13 z = 2.22 instead of eps23 r3 - eps13 z = 20.0)",
    )
    row(
        "J23 block at a generic shape [kg m^2]",
        J_memo_g[3:6, 6:9],
        J_ours_g[3:6, 6:9],
        "DIFFER: also the factor order; App. A writes (d3 x)^T R23 (...) but the derivation gives "
        "((eps23 r3 - eps13 z) x)^T R23 (d3 x)",
    )
    row("full J at home, max entry difference", J_memo_h, J_ours_h, "see the blocks above")
    return rows


def markdown_table() -> str:
    lines = ["| quantity | memo (App. B) | computed from geometry | max abs diff | verdict |", "|---|---|---|---|---|"]
    for name, a, b, d, v in comparison():
        if name.startswith("full J"):
            a = b = "(9x9)"
        lines.append(f"| {name} | {a} | {b} | {d:.3g} | {v} |")
    return "\n".join(lines)
