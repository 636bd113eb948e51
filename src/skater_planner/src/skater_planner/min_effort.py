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
from .loops import Box
from .optional import casadi_for


class MinEffortError(RuntimeError):
    """No minimum-effort loop of the requested phase (solver failure or no room)."""


def _casadi():
    return casadi_for("min_effort", MinEffortError)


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
    only, so IPOPT's KKT matrices are banded (exact Hessian from CasADi).

    The smooth loop is the polygon's Fourier series filtered by a periodic Gaussian kernel of
    width `sigma` grid spacings (smooth()).  The kernel is positive with unit mass, so (i) every
    point of the smooth loop is an average of points of the polygon: inside the box, coordinate
    by coordinate (the optimum hugs both limits in the corner: an interpolant would overshoot
    there), and (ii) by Jensen its effort is at most the polygon's.  Smoothing rounds the corner
    and loses a little phase, so the NLP is asked for phase / ratio, the ratio solved by a secant
    (predicted from the nearest solution: mostly one solve), and the rest polished by
    Newton steps on the Fourier coefficients (relative phase error <= `polish` = 1e-5: moves of
    ~1e-6 rad, inside the guard; a dense grid check confirms, else one more solve).  Warm starts
    (warm_start_init_point, small mu_init) reuse a neighbouring solution's primal and dual values."""

    def __init__(self, system, box: Box, points: int = 128, sigma: float = 0.6, guard: float = 2e-5) -> None:
        ca = _casadi()
        if not hasattr(system, "k"):
            raise MinEffortError("min_effort (IPOPT) needs a SkaterSystem (k_ij)")
        self.system, self.box, self.M, self.guard = system, box, points, guard
        self.sigma = sigma * 2.0 * math.pi / points  # kernel width in the loop's angle [rad]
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
        nlp = {"x": x, "p": p, "f": effort, "g": phase - p}
        base = {
            "ipopt.print_level": 0,
            "print_time": 0,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-10,
            "ipopt.constr_viol_tol": 1e-12,
            "ipopt.max_iter": 300,
            "expand": True,
        }
        self._cold = ca.nlpsol("min_effort", "ipopt", nlp, base)
        warm = dict(base)
        warm.update(
            {
                "ipopt.warm_start_init_point": "yes",
                "ipopt.mu_init": 1e-6,
                "ipopt.warm_start_bound_push": 1e-9,
                "ipopt.warm_start_mult_bound_push": 1e-9,
                "ipopt.warm_start_slack_bound_push": 1e-9,
            }
        )
        self._warm = ca.nlpsol("min_effort_warm", "ipopt", nlp, warm)
        self.polish = 1e-5  #: the smoothed loop's relative phase error left to the Newton polish
        self._lbx = np.tile(np.asarray(box.lower, float) + guard, M)
        self._ubx = np.tile(np.asarray(box.upper, float) - guard, M)
        # periodic Gaussian (a positive kernel) times sinc^2: the piecewise-linear loop's own
        # Fourier coefficients from its vertices' DFT; truncated where the weight is 1.5e-8
        self._n = np.arange(1, int(math.ceil(6.0 / self.sigma)) + 1)
        self._w = np.exp(-0.5 * (self.sigma * self._n) ** 2) * np.sinc(self._n / M) ** 2

    def smooth(self, P: np.ndarray) -> FourierLoop:
        """The polygon with vertices P (2, M) filtered by the Gaussian kernel (class doc); the
        harmonics past the one where the remaining amplitudes sum to < 1e-9 rad are dropped."""
        F = np.fft.fft(P, axis=1) / self.M
        c = F[:, self._n % self.M] * self._w
        # drop the tail whose sum of amplitudes (a bound on the pointwise change) is below 1e-9 rad
        tail = np.cumsum((2.0 * np.abs(c).max(axis=0))[::-1])[::-1]
        K = max(1, int(np.searchsorted(-tail, -1e-9)))
        return FourierLoop(F[:, 0].real, (2.0 * c[:, :K].real).T, (-2.0 * c[:, :K].imag).T)

    def _nlp(self, target: float, x0: np.ndarray, lam=None):
        x0 = np.clip(x0, self._lbx, self._ubx)
        solver = self._cold if lam is None else self._warm
        kw = {} if lam is None else {"lam_x0": lam[0], "lam_g0": lam[1]}
        r = solver(x0=x0, p=target, lbx=self._lbx, ubx=self._ubx, lbg=0.0, ubg=0.0, **kw)
        st = dict(solver.stats())
        if not st.get("success", False):
            raise MinEffortError(
                f"IPOPT found no minimum-effort loop of phase {target:.6g} rad: {st.get('return_status')}"
            )
        lam = (np.asarray(r["lam_x"]).ravel(), np.asarray(r["lam_g"]).ravel())
        return np.asarray(r["x"]).ravel(), lam, float(r["f"]), st

    def solve(
        self, phase: float, guess=None, start: Optional["MinEffortSolution"] = None
    ) -> Tuple[FourierLoop, float, dict]:
        """Minimum-effort loop of the given phase [rad], from an initial closed curve `guess`
        (about that phase; cold start) or from a neighbouring `start` solution (warm start: its
        polygon scaled about its centroid to the phase, its multipliers, its smoothing ratio).
        Returns (loop, effort of the 1 s loop [rad^2/s], stats: 'iter_count' (IPOPT's, summed
        over the solves), 'solves', 'discrete_effort', 'solution' (a MinEffortSolution for warm
        starts)).  @throw MinEffortError."""
        M = self.M
        if start is not None:
            P = start.x.reshape(M, 2).T
            cen = P.mean(axis=1, keepdims=True)
            f = math.sqrt(abs(phase / start.phase))
            x0 = (cen + f * (P - cen)).T.ravel()
            lam, ratio = (start.lam[0], start.lam[1] * f), start.ratio
        elif guess is not None:
            x0, lam, ratio = guess.d0(np.arange(M) / M).T.ravel(), None, 1.0
        else:
            raise MinEffortError("min_effort solve needs a guess or a start solution")
        hist = []
        lo_b, hi_b = np.asarray(self.box.lower)[:, None], np.asarray(self.box.upper)[:, None]
        target = phase / ratio
        iters = solves = 0
        for _ in range(6):
            x0, lam, fd, st = self._nlp(target, x0, lam)
            iters += int(st.get("iter_count", 0))
            solves += 1
            lp = self.smooth(x0.reshape(M, 2).T)
            ph, _ = fourier_phase(self.system, lp)
            hist.append((target, ph))
            if abs(ph - phase) <= self.polish * abs(phase):
                polished = _polish_phase(self.system, lp, phase)
                q, _ = _grid(polished, max(8192, 1 << int(math.ceil(math.log2(8 * lp.A.shape[0] + 1)))))
                over = float(max(np.max(lo_b - q), np.max(q - hi_b)))
                if over <= 0.0:
                    break
            (t0, p0), (t1, p1) = hist[-2] if len(hist) > 1 else (0.0, 0.0), hist[-1]
            target = t1 + (phase - p1) * (t1 - t0) / (p1 - p0)  # secant (first: through the origin)
        else:
            raise MinEffortError(
                f"minimum-effort loop of phase {phase:.6g} rad: no smoothed loop inside the box "
                f"with that phase after {solves} solves (last phase {ph:.9g} rad)"
            )
        lp = polished
        stats = {
            "iter_count": iters,
            "solves": solves,
            "discrete_effort": fd,
            "return_status": st.get("return_status"),
            "solution": MinEffortSolution(phase, x0, lam, ph / target),
        }
        return lp, loop_effort(lp), stats


class MinEffortSolution:
    """One solution of PolygonMinEffort, kept for warm starts: the phase asked [rad], the NLP's
    vertices x (2 M) and multipliers (lam_x, lam_g), ratio = smoothed phase / the NLP's phase."""

    def __init__(self, phase: float, x: np.ndarray, lam, ratio: float) -> None:
        self.phase, self.x, self.lam, self.ratio = phase, x, lam, ratio


def _grid(lp: FourierLoop, m: int):
    """psi and dpsi/ds of one turn at s = k / m (FourierLoop.grid)."""
    return lp.grid(m)


def fourier_phase(system, lp: FourierLoop, m: Optional[int] = None):
    """Phase of one turn (eq. 3.3) by the periodic trapezoid rule on m points (spectrally
    accurate for a smooth loop; default 8 points per harmonic, at least 4096) and its gradient
    w.r.t. (c, A.ravel(), B.ravel()).  Samples and projections by FFT."""
    K = lp.A.shape[0]
    m = m or max(4096, 1 << int(math.ceil(math.log2(8 * K + 1))))
    p, dp = _grid(lp, m)
    b1, b2 = system.b(p[0], p[1])
    (d11, d12), (d21, d22) = system.db(p[0], p[1])
    ph = float(np.mean(b1 * dp[0] + b2 * dp[1]))
    gp = np.vstack([d11 * dp[0] + d21 * dp[1], d12 * dp[0] + d22 * dp[1]])  # d(b . dp)/dp
    bb = np.vstack([b1, b2])
    # (1/m) sum_j f_j cos(2 pi n j / m) = Re F_n / m, and sin: -Im F_n / m  (F = FFT of f)
    G, Bf = np.fft.rfft(gp, axis=1)[:, : K + 1] / m, np.fft.rfft(bb, axis=1)[:, : K + 1] / m
    w = 2 * np.pi * np.arange(1, K + 1)
    g_c = G[:, 0].real
    g_A = (G[:, 1:].real + w * Bf[:, 1:].imag).T  # C gp - w S bb
    g_B = (-G[:, 1:].imag + w * Bf[:, 1:].real).T  # S gp + w C bb
    return ph, np.r_[g_c, g_A.ravel(), g_B.ravel()]


def _polish_phase(system, lp: FourierLoop, phase: float, iters: int = 6) -> FourierLoop:
    """Least-norm Newton steps on the Fourier coefficients until the loop's phase is `phase` to
    1e-13 rad (fourier_phase; the steps are of the size of the transcription error, ~1e-6)."""
    K = lp.A.shape[0]
    x = np.r_[lp.c, lp.A.ravel(), lp.B.ravel()]
    for _ in range(iters):
        cur = FourierLoop(x[:2], x[2 : 2 + 2 * K].reshape(K, 2), x[2 + 2 * K :].reshape(K, 2))
        ph, g = fourier_phase(system, cur)
        if abs(ph - phase) < 1e-13:
            break
        x = x - (ph - phase) * g / float(g @ g)
    return FourierLoop(x[:2], x[2 : 2 + 2 * K].reshape(K, 2), x[2 + 2 * K :].reshape(K, 2))


def loop_effort(loop: FourierLoop) -> float:
    """int_0^1 |psi'(t)|^2 dt of one turn of a FourierLoop run in 1 s (Parseval) [rad^2/s]."""
    n = np.arange(1, loop.A.shape[0] + 1, dtype=float)
    w2 = (2 * np.pi * n) ** 2
    return float(0.5 * np.sum(w2[:, None] * (loop.A**2 + loop.B**2)))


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
            cons = [
                {"type": "eq", "fun": lambda x: abs(circle_phase(system, x[:2], x[2])) - target},
                {"type": "ineq", "fun": lambda x: np.array([box.radius_at(x[:2]) - x[2], x[2]])},
            ]
            res = optimize.minimize(
                lambda x: x[2], x0, method="SLSQP", constraints=cons, options={"ftol": 1e-14, "maxiter": 200}
            )
            x = (
                res.x
                if (
                    res.success
                    and abs(abs(circle_phase(system, res.x[:2], res.x[2])) - target) < 1e-10
                    and box.radius_at(res.x[:2]) >= res.x[2] - 1e-12
                )
                else x0
            )
            if best is None or x[2] < best[2]:
                best = x.copy()
    if best is None:
        raise MinEffortError(f"no circle of phase {phase:.6g} rad fits in the box")
    return best[:2], float(best[2]), float((2 * np.pi * best[2]) ** 2)
