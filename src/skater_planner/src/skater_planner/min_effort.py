"""Minimum-effort loops (memo Prop. 4, option b) with a free base point and the joint limits:
a direct transcription solved by IPOPT (CasADi, pinned in scripts/requirements.txt).

Problem (one loop of 1 s, memo sec. 3.4):  minimise  E = int_0^1 |psi'(t)|^2 dt  over closed
loops psi(t) in the joint-limit box (shrunk by the margin) with  int b(psi) . dpsi = phase
(eq. 3.3).  The base point psi(0) is free, so the optimum satisfies Prop. 4's extremal equation
u' = lambda xi J u on its free arcs *and* the transversality condition at the base; where a joint
limit binds, the loop runs along it (in the corner of the box where |xi| is largest the optimum
hugs both limits).  Prop. 4 alone (shooting through a fixed base point, loops.prop4_loop) misses
both: it cost 2-71 % more (doc/planner.md).

Transcription: psi(t) = c + sum_{n<=K} A_n cos(2 pi n t) + B_n sin(2 pi n t), K harmonics.  Then
  * E = sum_n (2 pi n)^2 (|A_n|^2 + |B_n|^2) / 2 exactly;
  * the phase is the periodic trapezoid rule on M points (spectrally accurate for a smooth loop);
  * the box holds at the M points, `guard` rad inside (the loop between points stays inside:
    checked on a dense grid afterwards, and the loop shrunk about its centre if not).
IPOPT gets exact first and second derivatives from CasADi.  The result is a FourierLoop (C-inf,
so script.time_segment can time it), with the phase polished to 1e-12 rad by one Newton step.
"""

from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np

from .curves import FourierLoop
from .loops import Box, _fit_factor
from .reconstruction import line_integral


class MinEffortError(RuntimeError):
    """No minimum-effort loop of the requested phase (solver failure or no room)."""


def _casadi():
    try:
        import casadi  # noqa: F401
    except ImportError as e:  # pragma: no cover - installed by scripts/pydeps.sh
        raise MinEffortError("method min_effort needs casadi (scripts/pydeps.sh installs the pinned wheel "
                             f"into .deps/python): {e}") from None
    return casadi


def skater_b_casadi(ca, k, p1, p2):
    """(b1, b2) of eq. 2.5 as CasADi expressions (same formula as skater_description.model)."""
    c1, c2, c12 = ca.cos(p1), ca.cos(p2), ca.cos(p1 - p2)
    a1 = k.k11 + k.k12 * c1 + k.k13 * c12
    a2 = k.k12 * c1 + k.k22 + k.k23 * c2
    a3 = k.k13 * c12 + k.k23 * c2 + k.k33
    v = 1.0 / (a1 + a2 + a3)
    return -a1 * v, -a3 * v


class PolygonMinEffort:
    """IPOPT on a local (sparse) transcription, built once per (system, box); solve() per phase.

    M points psi_k = psi(k / M) of the closed loop; effort M sum |psi_{k+1} - psi_k|^2 (the
    piecewise-linear loop run in 1 s); phase sum b(midpoint) . (psi_{k+1} - psi_k) (midpoint
    rule, second order); every point `guard` rad inside the box.  Every term couples neighbours
    only, so IPOPT's KKT matrices are banded (exact Hessian from CasADi).  The solution becomes a
    FourierLoop: the trigonometric interpolant of the M points low-passed to `harmonics`, its phase
    polished to 1e-12 rad by Newton steps on its coefficients (moving it by ~1e-7 rad, inside the
    guard), and checked on a dense grid."""

    def __init__(self, system, box: Box, points: int = 128, harmonics: int = 32, guard: float = 2e-5) -> None:
        ca = _casadi()
        if not hasattr(system, "k"):
            raise MinEffortError("min_effort (IPOPT) needs a SkaterSystem (k_ij)")
        self.system, self.box, self.M, self.K, self.guard = system, box, points, harmonics, guard
        M = points
        X = ca.MX.sym("X", 2, M)
        Xn = ca.horzcat(X[:, 1:], X[:, 0])
        a, bq = ca.SX.sym("a", 2), ca.SX.sym("b", 2)
        mid = 0.5 * (a + bq)
        b1, b2 = skater_b_casadi(ca, system.k, mid[0], mid[1])
        d = bq - a
        seg = ca.Function("seg", [a, bq], [b1 * d[0] + b2 * d[1], ca.dot(d, d)])
        segm = seg.map(M)
        ph, sq = segm(X, Xn)
        phase = ca.sum2(ph)
        effort = M * ca.sum2(sq)
        p = ca.MX.sym("p")
        x = ca.vec(X)
        opts = {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-10,
                "ipopt.constr_viol_tol": 1e-12, "ipopt.max_iter": 300}
        self._solver = ca.nlpsol("min_effort", "ipopt", {"x": x, "p": p, "f": effort, "g": phase - p}, opts)
        self._lbx = np.tile(np.asarray(box.lower, float) + guard, M)
        self._ubx = np.tile(np.asarray(box.upper, float) - guard, M)

    def solve(self, phase: float, guess) -> Tuple[FourierLoop, float, dict]:
        """Minimum-effort loop of the given phase [rad] from an initial closed curve (about that
        phase).  Returns (loop, effort of the 1 s loop [rad^2/s], IPOPT stats + 'discrete_effort').
        @throw MinEffortError."""
        M = self.M
        x0 = np.clip(guess.d0(np.arange(M) / M), np.asarray(self.box.lower)[:, None] + self.guard,
                     np.asarray(self.box.upper)[:, None] - self.guard).T.ravel()
        s = np.linspace(0.0, 1.0, 8192, endpoint=False)
        lo_b, hi_b = np.asarray(self.box.lower)[:, None], np.asarray(self.box.upper)[:, None]
        guard = self.guard
        for attempt in range(3):
            lbx = np.tile(np.asarray(self.box.lower, float) + guard, M)
            ubx = np.tile(np.asarray(self.box.upper, float) - guard, M)
            r = self._solver(x0=x0, p=phase, lbx=lbx, ubx=ubx, lbg=0.0, ubg=0.0)
            st = dict(self._solver.stats())
            if not st.get("success", False):
                raise MinEffortError(f"IPOPT found no minimum-effort loop of phase {phase:.6g} rad: "
                                     f"{st.get('return_status')}")
            st["discrete_effort"] = float(r["f"])
            st["guard"] = guard
            x0 = np.asarray(r["x"]).ravel()
            lp = _polish_phase(self.system, _interpolant(x0.reshape(M, 2).T, self.K), phase)
            q = lp.d0(s)
            over = float(max(np.max(lo_b - q), np.max(q - hi_b)))
            if over <= 0.0:
                return lp, loop_effort(lp), st
            guard += 1.5 * over + guard  # the interpolant overshoots between points: keep further in
        raise MinEffortError(f"minimum-effort loop of phase {phase:.6g} rad: its smooth interpolant leaves the "
                             f"box by {over:.3g} rad")


def _interpolant(P: np.ndarray, K: int) -> FourierLoop:
    """Trigonometric interpolant of M equally spaced points of a closed loop, harmonics 1..K."""
    M = P.shape[1]
    F = np.fft.rfft(P, axis=1) / M
    K = min(K, (M - 1) // 2)
    A = 2 * F[:, 1:K + 1].real.T
    B = -2 * F[:, 1:K + 1].imag.T
    return FourierLoop(F[:, 0].real, A, B)


def fourier_phase(system, lp: FourierLoop, m: int = 4096):
    """Phase of one turn (eq. 3.3) by the periodic trapezoid rule on m points (spectrally
    accurate for a smooth loop) and its gradient w.r.t. (c, A.ravel(), B.ravel())."""
    K = lp.A.shape[0]
    t = np.arange(m) / m
    n = np.arange(1, K + 1, dtype=float)
    C, S = np.cos(2 * np.pi * np.outer(n, t)), np.sin(2 * np.pi * np.outer(n, t))  # (K, m)
    w = (2 * np.pi * n)[:, None]
    p = lp.c[:, None] + lp.A.T @ C + lp.B.T @ S
    dp = lp.A.T @ (-w * S) + lp.B.T @ (w * C)
    b1, b2 = system.b(p[0], p[1])
    (d11, d12), (d21, d22) = system.db(p[0], p[1])
    ph = float(np.mean(b1 * dp[0] + b2 * dp[1]))
    gp = np.vstack([d11 * dp[0] + d21 * dp[1], d12 * dp[0] + d22 * dp[1]])  # d(b . dp)/dp
    bb = np.vstack([b1, b2])
    g_c = gp.mean(axis=1)
    g_A = (C @ gp.T) / m + ((-w * S) @ bb.T) / m  # (K, 2)
    g_B = (S @ gp.T) / m + ((w * C) @ bb.T) / m
    return ph, np.r_[g_c, g_A.ravel(), g_B.ravel()]


def _polish_phase(system, lp: FourierLoop, phase: float, iters: int = 6) -> FourierLoop:
    """Least-norm Newton steps on the Fourier coefficients until the loop's phase is `phase` to
    1e-13 rad (fourier_phase; the steps are of the size of the transcription error, ~1e-6)."""
    K = lp.A.shape[0]
    x = np.r_[lp.c, lp.A.ravel(), lp.B.ravel()]
    for _ in range(iters):
        cur = FourierLoop(x[:2], x[2:2 + 2 * K].reshape(K, 2), x[2 + 2 * K:].reshape(K, 2))
        ph, g = fourier_phase(system, cur)
        if abs(ph - phase) < 1e-13:
            break
        x = x - (ph - phase) * g / float(g @ g)
    return FourierLoop(x[:2], x[2:2 + 2 * K].reshape(K, 2), x[2 + 2 * K:].reshape(K, 2))


def loop_effort(loop: FourierLoop) -> float:
    """int_0^1 |psi'(t)|^2 dt of one turn of a FourierLoop run in 1 s (Parseval) [rad^2/s]."""
    n = np.arange(1, loop.A.shape[0] + 1, dtype=float)
    w2 = (2 * np.pi * n) ** 2
    return float(0.5 * np.sum(w2[:, None] * (loop.A ** 2 + loop.B ** 2)))


def best_circle_of_phase(system, box: Box, phase: float, start=None) -> Tuple[np.ndarray, float, float]:
    """The least-effort circle with the given phase anywhere in the box: minimise the radius r
    over (centre, r) with circle phase = phase (CCW if phase and xi inside agree, else CW) and the
    circle inside the box; SLSQP from a grid of centres.  Returns (centre, r, effort of the 1 s
    loop (2 pi r)^2)."""
    from scipy import optimize

    from .loops import circle_phase

    lo, hi = np.asarray(box.lower), np.asarray(box.upper)
    target = abs(phase)
    best = None
    for c1 in np.linspace(lo[0], hi[0], 9)[1:-1]:
        for c2 in np.linspace(lo[1], hi[1], 9)[1:-1]:
            c = np.array([c1, c2])
            rmax = box.radius_at(c)
            mags = [abs(circle_phase(system, c, r)) for r in (rmax,)]
            if mags[0] < target:
                continue
            # smallest r with |phase| = target along this centre (phase grows with r here)
            from scipy.optimize import brentq

            f = lambda r: abs(circle_phase(system, c, r)) - target  # noqa: E731
            r0 = brentq(f, 1e-6, rmax, xtol=1e-12)
            x0 = np.r_[c, r0]
            cons = [{"type": "eq", "fun": lambda x: abs(circle_phase(system, x[:2], x[2])) - target},
                    {"type": "ineq", "fun": lambda x: np.array([box.radius_at(x[:2]) - x[2], x[2]])}]
            res = optimize.minimize(lambda x: x[2], x0, method="SLSQP", constraints=cons,
                                    options={"ftol": 1e-14, "maxiter": 200})
            x = res.x if (res.success and abs(abs(circle_phase(system, res.x[:2], res.x[2])) - target) < 1e-10
                          and box.radius_at(res.x[:2]) >= res.x[2] - 1e-12) else x0
            if best is None or x[2] < best[2]:
                best = x.copy()
    if best is None:
        raise MinEffortError(f"no circle of phase {phase:.6g} rad fits in the box")
    return best[:2], float(best[2]), float((2 * np.pi * best[2]) ** 2)
