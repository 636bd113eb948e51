"""Reconstruction of psi3 from a shape path (memo sec. 3.2, eq. 3.3), two independent ways.

* line integral: delta psi3 = int_path b1 dpsi1 + b2 dpsi2 (Prop. 2 integrated along the path;
  time-parameterisation free), composite Gauss-Legendre;
* area integral: for a closed path, delta psi3 = iint xi w dA with w the winding number
  (covers the memo's cases 1 and 2: simple and self-intersecting loops).  Computed with the
  cone map F(rho, s) = c + rho (psi(s) - c), whose signed Jacobian counts every point with its
  winding number, so no decomposition into simple pieces is needed;
* case 3 (open path): close it with the straight segment end -> start, take the area integral
  and subtract the segment's line integral.
"""

from __future__ import annotations

import functools
from typing import Optional, Sequence

import numpy as np

from .curves import Curve, Line
from .systems import System

_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)
_GL_X = 0.5 * (_GL_X + 1.0)
_GL_W = 0.5 * _GL_W


@functools.lru_cache(maxsize=64)
def _nodes(panels: int):
    """Composite Gauss-Legendre nodes/weights on [0, 1] (cached per panel count: read-only)."""
    edges = np.linspace(0.0, 1.0, panels + 1)
    h = np.diff(edges)
    s = (edges[:-1, None] + h[:, None] * _GL_X[None, :]).ravel()
    w = (h[:, None] * _GL_W[None, :]).ravel()
    s.flags.writeable = False
    w.flags.writeable = False
    return s, w


def line_integral(system: System, curve: Curve, panels: Optional[int] = None) -> float:
    """delta psi3 along the curve: int b . dpsi (eq. 3.3, first line) [rad]."""
    s, w = _nodes(panels or curve.panels())
    p, dp = curve.d01(s)
    b1, b2 = system.b(p[0], p[1])
    return float(np.sum(w * (b1 * dp[0] + b2 * dp[1])))


def loop_integral(system: System, loop, m: Optional[int] = None) -> float:
    """delta psi3 of a FourierLoop (all its turns): turns x the periodic trapezoid rule on one
    turn at m points (default 16 per harmonic, at least 1024), by FFT.  Spectrally accurate
    (the integrand is smooth and periodic) and O(m log m): for loops of many harmonics, where
    line_integral's panels cost O(K^2)."""
    K = loop.A.shape[0]
    m = m or max(1024, 16 * K)
    p, dp = loop.grid(m)
    b1, b2 = system.b(p[0], p[1])
    return float(loop.turns * np.mean(b1 * dp[0] + b2 * dp[1]))


def area_integral(
    system: System,
    curve: Curve,
    about: Optional[Sequence[float]] = None,
    panels: Optional[int] = None,
    radial_nodes: int = 48,
) -> float:
    """iint xi(psi) w(psi) dA over the region a closed curve winds around (eq. 3.3) [rad].

    `about` is the cone apex (any point; default the mean of the curve).
    """
    s, w = _nodes(panels or curve.panels())
    p = curve.d0(s)
    dp = curve.d1(s)
    c = np.mean(p, axis=1) if about is None else np.asarray(about, dtype=float)
    r = p - c[:, None]
    jac_s = r[0] * dp[1] - r[1] * dp[0]  # (psi - c) x psi'
    x, wx = np.polynomial.legendre.leggauss(radial_nodes)
    rho = 0.5 * (x + 1.0)
    wr = 0.5 * wx
    q1 = c[0] + rho[:, None] * r[0][None, :]
    q2 = c[1] + rho[:, None] * r[1][None, :]
    xi = system.xi(q1, q2)
    return float(np.sum(wr[:, None] * rho[:, None] * xi * (w * jac_s)[None, :]))


def open_path_phase(system: System, curve: Curve, **kw) -> float:
    """Case 3: phase of an open path = area integral of (path + closing segment) - segment."""
    from .curves import Composite

    seg = Line(curve.end, curve.start)
    closed = Composite([curve, seg])
    return area_integral(system, closed, **kw) - line_integral(system, seg)
