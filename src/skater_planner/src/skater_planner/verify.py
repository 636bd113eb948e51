"""Independent verification: integrate Prop. 2 (eq. 2.5) along produced scripts in time with an
adaptive high-order integrator (scipy DOP853), using only the script's psi(t), psi_dot(t).

It does not use the planner's quadrature, tables or predicted phases.  ``integrate_script``
handles one script; ``integrate_many`` integrates thousands at once: every segment of every
script is run in its own normalised time tau = t / T_segment (an exact change of variable), all
segments as one vectorised ODE system, then summed per script.
"""

from __future__ import annotations

from typing import List, Sequence

import numpy as np
from scipy import integrate

from .curves import FourierLoop, Line, Warped
from .script import Script, _h, _ih
from .systems import System


def integrate_script(system: System, script: Script, rtol: float = 1e-12, atol: float = 1e-13) -> float:
    """Final psi3 of the script: psi3' = b1 u1 + b2 u2 integrated segment by segment [rad]."""
    psi3 = script.start_psi3
    off = script.offsets
    for i, seg in enumerate(script.segments):

        def f(t, y):
            p, v, _ = script.eval(np.array([t]))
            b1, b2 = system.b(p[0, 0], p[1, 0])
            return [b1 * v[0, 0] + b2 * v[1, 0]]

        # evaluate strictly inside the segment (script.eval picks the segment by time)
        eps = 1e-12 * max(1.0, seg.duration)
        sol = integrate.solve_ivp(f, (off[i] + eps, off[i + 1] - eps), [psi3], method="DOP853", rtol=rtol, atol=atol)
        psi3 = float(sol.y[0, -1])
    return psi3


def _sigma(tau, Ta):
    """Timing law of script.Segment in normalised time: tau in [0, 1], ramp fraction Ta."""
    V = 1.0 / (1.0 - Ta)
    up = tau < Ta
    dn = tau > 1.0 - Ta
    x_up = np.where(up, tau / Ta, 0.0)
    x_dn = np.where(dn, (1.0 - tau) / Ta, 0.0)
    s = np.where(up, V * Ta * _ih(x_up), np.where(dn, 1.0 - V * Ta * _ih(x_dn), V * (0.5 * Ta + tau - Ta)))
    sd = np.where(up, V * _h(x_up), np.where(dn, V * _h(x_dn), V))
    return s, sd


def integrate_many(
    system: System, scripts: Sequence[Script], rtol: float = 1e-11, atol: float = 1e-12, chunk: int = 256
) -> np.ndarray:
    """Final psi3 of every script (vectorised adaptive integration of eq. 2.5) [rad]."""
    lines: List[tuple] = []
    loops: List[tuple] = []
    others: List[tuple] = []
    for j, sc in enumerate(scripts):
        for seg in sc.segments:
            rec = (j, seg)
            (
                lines
                if isinstance(seg.curve, Line)
                else loops
                if isinstance(seg.curve, (FourierLoop, Warped))
                else others
            ).append(rec)
    out = np.array([sc.start_psi3 for sc in scripts], dtype=float)

    def run(recs, rhs_builder):
        for k in range(0, len(recs), chunk):
            part = recs[k : k + chunk]
            rhs = rhs_builder([r[1] for r in part])
            sol = integrate.solve_ivp(rhs, (0.0, 1.0), np.zeros(len(part)), method="DOP853", rtol=rtol, atol=atol)
            np.add.at(out, [r[0] for r in part], sol.y[:, -1])

    def line_rhs(segs):
        a = np.array([s.curve.a for s in segs])
        d = np.array([s.curve.b - s.curve.a for s in segs])
        Ta = np.array([s.ramp / s.duration for s in segs])

        def f(tau, y):
            s, sd = _sigma(tau, Ta)
            p = a + d * s[:, None]
            b1, b2 = system.b(p[:, 0], p[:, 1])
            return (b1 * d[:, 0] + b2 * d[:, 1]) * sd  # dpsi3/dtau = b . dpsi/dsigma dsigma/dtau

        return f

    def loop_rhs(segs):
        # a Warped loop runs its FourierLoop at u = W(turns s) / turns: u' = W'(turns s)
        base = [s.curve.loop if isinstance(s.curve, Warped) else s.curve for s in segs]
        N = max(b.A.shape[0] for b in base)
        K = len(segs)
        c = np.array([b.c for b in base])
        A = np.zeros((K, N, 2))
        B = np.zeros((K, N, 2))
        for i, b in enumerate(base):
            A[i, : b.A.shape[0]] = b.A
            B[i, : b.B.shape[0]] = b.B
        turns = np.array([float(b.turns) for b in base])
        w = 2 * np.pi * turns
        M = max([s.curve.warp.a.size for s in segs if isinstance(s.curve, Warped)], default=0)
        wa, wb = np.zeros((K, M)), np.zeros((K, M))
        for i, s in enumerate(segs):
            if isinstance(s.curve, Warped):
                wa[i, : s.curve.warp.a.size], wb[i, : s.curve.warp.b.size] = s.curve.warp.a, s.curve.warp.b
        wk = 2 * np.pi * np.arange(1, M + 1)
        Ta = np.array([s.ramp / s.duration for s in segs])
        n = np.arange(1, N + 1)

        def f(tau, y):
            s, sd = _sigma(tau, Ta)
            if M:
                x = turns * s
                cs, sn = np.cos(x[:, None] * wk), np.sin(x[:, None] * wk)
                s = (x + np.sum(wa / wk * sn + wb / wk * (1.0 - cs), axis=1)) / turns
                sd = sd * (1.0 + np.sum(wa * cs + wb * sn, axis=1))
            ph = (w * s)[:, None] * n[None, :]
            cs, sn = np.cos(ph)[:, :, None], np.sin(ph)[:, :, None]
            p = c + np.sum(A * cs + B * sn, axis=1)
            dp = w[:, None] * np.sum((B * cs - A * sn) * n[None, :, None], axis=1)
            b1, b2 = system.b(p[:, 0], p[:, 1])
            return (b1 * dp[:, 0] + b2 * dp[:, 1]) * sd

        return f

    run(lines, line_rhs)
    run(loops, loop_rhs)
    for j, seg in others:  # e.g. Prop. 4 loops: one at a time
        sc = Script(seg.curve.start, 0.0, [seg])
        out[j] += integrate_script(system, sc, rtol=rtol, atol=atol)
    return out
