"""Loops in shape space: the memo's sinusoid circles, the max-phase loop shape (option a), and
Prop. 4 minimum-effort loops (option b) with an independent Fourier-series optimiser check.

All phases are delta psi3 of one loop [rad] (eq. 3.3); signs follow systems.py (CCW: +iint xi).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from .curves import Curve, FourierLoop
from .reconstruction import line_integral
from .systems import System


@dataclass(frozen=True)
class Box:
    """Allowed shapes: lower <= psi_i <= upper (limits already shrunk by the margin) [rad]."""

    lower: Tuple[float, float]
    upper: Tuple[float, float]

    def contains(self, p: np.ndarray, tol: float = 0.0) -> bool:
        p = np.asarray(p, dtype=float).reshape(2, -1)
        lo, hi = np.asarray(self.lower)[:, None], np.asarray(self.upper)[:, None]
        return bool(np.all(p >= lo - tol) and np.all(p <= hi + tol))

    def radius_at(self, c) -> float:
        """Largest circle radius centred at c inside the box."""
        return float(min(c[0] - self.lower[0], self.upper[0] - c[0], c[1] - self.lower[1], self.upper[1] - c[1]))

    @property
    def centre(self) -> np.ndarray:
        return 0.5 * (np.asarray(self.lower) + np.asarray(self.upper))


def circle_phase(system: System, centre, r: float) -> float:
    """Phase of one CCW circle (eq. 3.3) [rad]."""
    return line_integral(system, FourierLoop.circle(centre, r))


def best_circle(system: System, box: Box, grid: int = 13) -> Tuple[np.ndarray, float, float]:
    """The circle inside the box with the largest |phase|: (centre, radius, signed CCW phase).

    Grid search over centres with the largest inscribed radius (the phase of a circle whose
    interior keeps one sign of xi grows with r), then a local polish over (c1, c2, r).
    """
    from scipy import optimize  # here, not at import: the planner's input checks run without SciPy

    lo, hi = np.asarray(box.lower), np.asarray(box.upper)
    best = (None, 0.0, 0.0)
    for c1 in np.linspace(lo[0], hi[0], grid)[1:-1]:
        for c2 in np.linspace(lo[1], hi[1], grid)[1:-1]:
            c = np.array([c1, c2])
            rmax = box.radius_at(c)
            for r in np.linspace(0.2, 1.0, 5) * rmax:
                ph = circle_phase(system, c, r)
                if abs(ph) > abs(best[2]):
                    best = (c, r, ph)
    c0, r0, ph0 = best
    sg = 1.0 if ph0 > 0 else -1.0

    def neg(x):
        return -sg * circle_phase(system, x[:2], x[2])

    cons = {"type": "ineq", "fun": lambda x: np.array([box.radius_at(x[:2]) - x[2], x[2]])}
    res = optimize.minimize(
        neg, np.r_[c0, r0], method="SLSQP", constraints=[cons], options={"ftol": 1e-12, "maxiter": 200}
    )
    x = res.x if res.success and -res.fun >= abs(ph0) else np.r_[c0, r0]
    x[2] = min(x[2], box.radius_at(x[:2]))
    return x[:2].copy(), float(x[2]), circle_phase(system, x[:2], x[2])


def _fit_factor(loop: FourierLoop, box: Box, m: int = 8192, iters: int = 40, guard: float = 1e-6) -> float:
    """Largest f in [0, 1] (bisection, `iters` halvings: bounded time) such that m samples of the
    loop scaled by f about its centre lie `guard` [rad] inside the box (what the loop does between
    samples, its sagitta, stays below the guard); 0 if the centre itself is outside."""
    s = np.linspace(0.0, 1.0, m)
    lo_b, hi_b = np.asarray(box.lower)[:, None] + guard, np.asarray(box.upper)[:, None] - guard

    def fits(lp):
        p = lp.d0(s)
        return bool(np.all(p >= lo_b) and np.all(p <= hi_b))

    if not (np.all(np.isfinite(loop.A)) and np.all(np.isfinite(loop.B)) and box.contains(loop.c, -guard)):
        return 0.0
    if fits(loop):
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if fits(loop.scaled(mid)):
            lo = mid
        else:
            hi = mid
    return lo


def max_phase_loop(
    system: System, box: Box, harmonics: int = 5, samples: int = 96, start: Optional[FourierLoop] = None
) -> FourierLoop:
    """Option (a): the Fourier loop (given harmonics) of largest |phase| inside the box that does
    not cross itself; SLSQP from the best circle with every sample constrained to the box.

    The harmonics are added one stage at a time (1, 2, ..., harmonics), each SLSQP run (at most
    300 iterations) starting from the last accepted loop; a stage's result is kept only if its
    centre is inside the box, it does not cross itself (a loop winding twice would count an area
    twice: SLSQP finds those from some starts) and, shrunk about its centre to fit the box
    (bisection, bounded), it beats the last accepted loop.  Run time is bounded for every box."""
    from scipy import optimize

    if start is None:
        c, r, _ = best_circle(system, box)
        start = FourierLoop.circle(c, r)
    ph0 = line_integral(system, start)
    sg = 1.0 if ph0 > 0 else -1.0
    s = np.arange(samples) / samples
    lo, hi = np.asarray(box.lower)[:, None], np.asarray(box.upper)[:, None]
    best, best_mag = start, abs(ph0)
    for N in range(max(1, start.A.shape[0]), harmonics + 1):
        A0 = np.zeros((N, 2))
        B0 = np.zeros((N, 2))
        A0[: best.A.shape[0]] = best.A
        B0[: best.B.shape[0]] = best.B
        x0 = np.r_[best.c, A0.ravel(), B0.ravel()]

        def loop(x, N=N):
            return FourierLoop(x[:2], x[2 : 2 + 2 * N].reshape(N, 2), x[2 + 2 * N :].reshape(N, 2))

        def obj(x, loop=loop):
            return -sg * line_integral(system, loop(x))

        def inside(x, loop=loop):
            p = loop(x).d0(s)
            return np.concatenate([(p - lo).ravel(), (hi - p).ravel()])

        res = optimize.minimize(
            obj,
            x0,
            method="SLSQP",
            constraints=[{"type": "ineq", "fun": inside}],
            options={"ftol": 1e-10, "maxiter": 300},
        )
        if not np.all(np.isfinite(res.x)):
            continue
        cand = loop(res.x)
        # samples may overshoot slightly between constraint points: shrink about the centre to fit
        f = _fit_factor(cand, box)
        if f <= 0.0:
            continue
        cand = cand.scaled(f)
        mag = sg * line_integral(system, cand)
        if cand.is_simple() and mag > best_mag:
            best, best_mag = cand, mag
    return best


def positive_region_bound(system: System, box: Box, n: int = 400) -> Tuple[float, float]:
    """Upper bounds on |phase| of any loop in the box: iint over the box of max(xi, 0) and of
    max(-xi, 0) (a simple loop encloses each point at most once) [rad]."""
    lo, hi = np.asarray(box.lower), np.asarray(box.upper)
    x, w = np.polynomial.legendre.leggauss(n)
    g1 = lo[0] + (hi[0] - lo[0]) * 0.5 * (x + 1)
    g2 = lo[1] + (hi[1] - lo[1]) * 0.5 * (x + 1)
    W = np.outer(w, w) * 0.25 * (hi[0] - lo[0]) * (hi[1] - lo[1])
    X = system.xi(*np.meshgrid(g1, g2, indexing="ij"))
    return float(np.sum(W * np.maximum(X, 0))), float(np.sum(W * np.maximum(-X, 0)))


# ------------------------------------------------------------------------------------------
# Prop. 4: minimum-effort loops.  Euler-Lagrange of L = 1/2 |psi'|^2 + lambda (psi3' - b.psi')
# gives (derived in doc/planner.md; the memo's 2 lambda and its xi_P4 = -xi only rescale
# lambda):  u' = lambda xi(psi) J u,  J = [[0, -1], [1, 0]],  |u| constant,  lambda constant.


class OdeLoop(Curve):
    """A Prop. 4 extremal psi(t), t in [0, 1] = s, from its dense ODE solution."""

    closed = True

    def __init__(self, system: System, sol, lam: float, base: np.ndarray) -> None:
        self.system, self.sol, self.lam, self.base = system, sol, lam, np.asarray(base, float)

    def _y(self, s):
        return self.sol(np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, 1.0))

    def d0(self, s):
        y = self._y(s)
        s = np.atleast_1d(s)
        p = y[0:2].copy()
        p[:, s <= 0.0] = self.base[:, None]
        p[:, s >= 1.0] = self.base[:, None]  # closed exactly (the shooting residual is ~1e-13)
        return p

    def d1(self, s):
        return self._y(s)[2:4]

    def d2(self, s):
        y = self._y(s)
        xi = self.system.xi(y[0], y[1])
        return self.lam * xi * np.vstack([-y[3], y[2]])

    def panels(self) -> int:
        return 16


def _prop4_rhs(system: System, lam: float):
    def f(t, y):
        xi = system.xi(y[0], y[1])
        b1, b2 = system.b(y[0], y[1])
        return [y[2], y[3], -lam * xi * y[3], lam * xi * y[2], b1 * y[2] + b2 * y[3]]

    return f


def prop4_loop(
    system: System,
    base,
    phase: float,
    guess: Optional[Tuple[float, float, float]] = None,
    direction: Optional[Sequence[float]] = None,
    rtol: float = 1e-12,
):
    """Minimum-effort loop (Prop. 4) of one second through `base` with delta psi3 = phase.

    Shooting on (u1(0), u2(0), lambda) for psi(1) = base and psi3(1) - psi3(0) = phase.
    `direction`: unit vector from base towards where the loop should lie (initial guess).
    Returns (OdeLoop, effort int |u|^2 dt over the 1 s loop [rad^2/s], lambda).
    @throw RuntimeError if the shooting does not converge.
    """
    from scipy import integrate, optimize

    base = np.asarray(base, dtype=float)
    if guess is None:
        if direction is None:  # towards growing |xi|: the extremal bulges that way
            g = np.array(system.grad_xi(*base)) if hasattr(system, "grad_xi") else np.array([0.0, 1.0])
            direction = g * np.sign(system.xi(*base))
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        xi0 = float(system.xi(*(base + 0.3 * d)))
        r = math.sqrt(abs(phase) / (math.pi * max(abs(xi0), 1e-6)))
        xi0 = float(system.xi(*(base + r * d)))
        r = math.sqrt(abs(phase) / (math.pi * max(abs(xi0), 1e-6)))
        ccw = (phase > 0) == (xi0 > 0)
        # circle through base with centre base + r d: tangent at base
        t = np.array([d[1], -d[0]]) if ccw else np.array([-d[1], d[0]])
        u0 = 2 * math.pi * r * t
        lam = (2 * math.pi if ccw else -2 * math.pi) / xi0
        guess = (u0[0], u0[1], lam)

    def run(x, dense=False):
        return integrate.solve_ivp(
            _prop4_rhs(system, x[2]),
            (0.0, 1.0),
            [base[0], base[1], x[0], x[1], 0.0],
            method="DOP853",
            rtol=rtol,
            atol=1e-13,
            dense_output=dense,
        )

    def resid(x):
        y = run(x).y[:, -1]
        return [y[0] - base[0], y[1] - base[1], y[4] - phase]

    x, info, ier, msg = optimize.fsolve(resid, np.asarray(guess, float), full_output=True, xtol=1e-13)
    r = np.abs(resid(x))
    if ier != 1 and np.max(r) > 1e-10:
        raise RuntimeError(f"Prop. 4 shooting did not converge for phase {phase:.6g} at base {base}: {msg}")
    sol = run(x, dense=True)
    effort = float(x[0] ** 2 + x[1] ** 2)  # |u| is constant along an extremal
    return OdeLoop(system, sol.sol, float(x[2]), base), effort, float(x[2])


def fourier_min_effort(
    system: System,
    base,
    phase: float,
    harmonics: int = 24,
    x0: Optional[np.ndarray] = None,
    radius_hint: float = 0.3,
    direction: Sequence[float] = (0.0, 1.0),
):
    """Independent check of Prop. 4: minimise the effort of psi(t) = base + sum c_n sin(n pi t),
    t in [0, 1] (every such path is a loop through base), subject to phase(psi) = phase, by
    SLSQP over the 2 N coefficients.  Returns (effort [rad^2/s], coefficients (N, 2))."""
    from scipy import optimize

    base = np.asarray(base, dtype=float)
    N = harmonics
    n = np.arange(1, N + 1, dtype=float)
    if x0 is None:
        # a circle through base: psi = base + r d (1 - cos 2 pi t) + r t_perp sin 2 pi t, projected
        t = np.linspace(0, 1, 513)
        d = np.asarray(direction, float) / np.linalg.norm(direction)
        perp = (
            np.array([d[1], -d[0]]) * (1 if phase > 0 else -1) * (1 if system.xi(*(base + radius_hint * d)) > 0 else -1)
        )
        path = radius_hint * (np.outer(d, 1 - np.cos(2 * np.pi * t)) + np.outer(perp, np.sin(2 * np.pi * t)))
        S = np.sin(np.outer(n, np.pi * t))
        x0 = np.linalg.lstsq(S.T, path.T, rcond=None)[0].ravel()

    class _Sine(Curve):
        def __init__(self, c):
            self.c = c.reshape(N, 2)

        def d0(self, s):
            s = np.atleast_1d(s)
            return base[:, None] + self.c.T @ np.sin(np.outer(n, np.pi * s))

        def d1(self, s):
            s = np.atleast_1d(s)
            return (self.c * (n * np.pi)[:, None]).T @ np.cos(np.outer(n, np.pi * s))

        def d2(self, s):
            s = np.atleast_1d(s)
            return -(self.c * ((n * np.pi) ** 2)[:, None]).T @ np.sin(np.outer(n, np.pi * s))

        def panels(self):
            return 16

    def effort(x):
        return float(0.5 * np.sum(((n * np.pi)[:, None] * x.reshape(N, 2)) ** 2))

    def effort_grad(x):
        return ((n * np.pi) ** 2)[:, None].repeat(2, axis=1).ravel() * x

    from .reconstruction import _nodes

    sq, wq = _nodes(16)
    S_ = np.sin(np.outer(n, np.pi * sq))
    C_ = np.cos(np.outer(n, np.pi * sq)) * (n * np.pi)[:, None]

    def phase_jac(x):
        """d phase / d c_nj = int (db/dpsi_j . psi') sin(n pi s) + b_j n pi cos(n pi s) ds."""
        c = x.reshape(N, 2)
        p = base[:, None] + c.T @ S_
        dp = c.T @ C_
        b1, b2 = system.b(p[0], p[1])
        (d11, d12), (d21, d22) = system.db(p[0], p[1])
        G = (d11 * dp[0] + d21 * dp[1], d12 * dp[0] + d22 * dp[1])
        bj = (b1, b2)
        return np.stack(
            [(S_ * (wq * G[j])[None, :]).sum(1) + (C_ * (wq * bj[j])[None, :]).sum(1) for j in range(2)], axis=1
        ).ravel()

    res = optimize.minimize(
        effort,
        x0,
        jac=effort_grad,
        method="SLSQP",
        constraints=[{"type": "eq", "fun": lambda x: line_integral(system, _Sine(x)) - phase, "jac": phase_jac}],
        options={"ftol": 1e-14, "maxiter": 500},
    )
    return effort(res.x), res.x.reshape(N, 2), res


def prop4_from_fourier(system: System, base, phase: float, direction, radius_hint: float, harmonics: int = 16):
    """Prop. 4 extremal through `base`, shooting from the initial guess of the sine-series
    optimiser (u(0) = psi'(0), lambda from u' = lambda xi J u averaged along the guess).
    Returns prop4_loop's (OdeLoop, effort, lambda)."""
    base = np.asarray(base, dtype=float)
    _, cf, _ = fourier_min_effort(
        system, base, phase, harmonics=harmonics, direction=direction, radius_hint=radius_hint
    )
    n = np.arange(1, cf.shape[0] + 1) * np.pi
    t = np.linspace(0.02, 0.98, 200)
    U = (cf * n[:, None]).T @ np.cos(np.outer(n, t))
    Ud = -(cf * (n**2)[:, None]).T @ np.sin(np.outer(n, t))
    P = base[:, None] + cf.T @ np.sin(np.outer(n, t))
    lam = float(np.median((Ud[1] * U[0] - Ud[0] * U[1]) / (system.xi(P[0], P[1]) * np.sum(U * U, axis=0))))
    u0 = (cf * n[:, None]).sum(axis=0)
    return prop4_loop(system, base, phase, guess=(u0[0], u0[1], lam))
