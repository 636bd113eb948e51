"""Timed joint scripts: geometric curves run with a C2-smooth time law, sampled into knots.

Each segment runs its curve psi(sigma), sigma in [0, 1], with the time law
    sigma_dot(t) = V h(t / Ta)            ramp up   (h = 10x^3 - 15x^4 + 6x^5, smoothstep)
                 = V                      cruise
                 = V h((T - t) / Ta)      ramp down
so every segment starts and ends at rest with zero acceleration: position, velocity and
acceleration are continuous across segment boundaries (no velocity step at loop entry/exit),
and the jerk is bounded.  The geometry is unchanged by the timing, so the geometric phase of
every piece (eq. 3.3) is exactly that of its curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from .curves import Curve, Warp
from .reconstruction import _GL_W, _GL_X
from .systems import System


def _h(x):
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


def _dh(x):
    return 30.0 * x * x * (1.0 - x) ** 2


def _ih(x):  # integral of h from 0 to x
    return x**4 * (2.5 + x * (-3.0 + x))


def _ascending(t: np.ndarray) -> bool:
    """t non-decreasing (no NaN): then the samples of each piece form one slice of t (the same
    elements in the same order as a boolean mask picks, in less time)."""
    return t.size < 2 or bool(np.all(t[:-1] <= t[1:]))


@dataclass
class Segment:
    """One curve run in `duration` s with ramps of `ramp` s (2 ramp <= duration)."""

    curve: Curve
    duration: float
    ramp: float
    kind: str = "move"  #: move | transfer | loop | return
    phase: float = 0.0  #: predicted delta psi3 of the segment [rad]

    def sigma(self, t):
        """(sigma, sigma_dot, sigma_ddot) at local times t (array) in [0, duration]."""
        T, Ta = self.duration, self.ramp
        t = np.clip(np.asarray(t, dtype=float), 0.0, T)
        V = 1.0 / (T - Ta)
        s = np.empty_like(t)
        sd = np.empty_like(t)
        sdd = np.empty_like(t)
        if t.ndim == 1 and math.isfinite(T) and math.isfinite(Ta) and _ascending(t):
            i, j = int(np.searchsorted(t, Ta, "left")), int(np.searchsorted(t, T - Ta, "right"))
            if i <= j:  # up = t < Ta: t[:i], dn = t > T - Ta: t[j:], mid between
                up, dn, mid = slice(0, i), slice(j, None), slice(i, j)
            else:
                up, dn = t < Ta, t > T - Ta
                mid = ~(up | dn)
        else:
            up = t < Ta
            dn = t > T - Ta
            mid = ~(up | dn)
        x = t[up] / Ta
        s[up], sd[up], sdd[up] = V * Ta * _ih(x), V * _h(x), V * _dh(x) / Ta
        x = (T - t[dn]) / Ta
        s[dn], sd[dn], sdd[dn] = 1.0 - V * Ta * _ih(x), V * _h(x), -V * _dh(x) / Ta
        s[mid], sd[mid], sdd[mid] = V * (0.5 * Ta + t[mid] - Ta), V, 0.0
        return s, sd, sdd

    def eval(self, t, accelerations: bool = True):
        """Shape position, velocity, acceleration (each (2, M)) at local times t (without the
        acceleration if not `accelerations`)."""
        s, sd, sdd = self.sigma(t)
        p, d1 = self.curve.d01(s)
        if not accelerations:
            return p, d1 * sd
        return p, d1 * sd, self.curve.d2(s) * sd * sd + d1 * sdd

    def velocity_acceleration(self, t):
        """Shape velocity and acceleration (each (2, M)) at local times t (eval without positions)."""
        s, sd, sdd = self.sigma(t)
        d1, d2 = self.curve.d12(s)
        return d1 * sd, d2 * sd * sd + d1 * sdd

    def stretched(self, f: float) -> "Segment":
        return Segment(self.curve, self.duration * f, self.ramp * f, self.kind, self.phase)


def time_segment(
    curve: Curve, vmax: float, amax: float, kind: str = "move", phase: float = 0.0, samples: int = 1024
) -> Optional[Segment]:
    """Shortest-ish timing of a curve within |psi_dot_i| <= vmax [rad/s], |psi_ddot_i| <= amax
    [rad/s^2] (checked on samples, then stretched exactly: stretching time by f divides the
    velocity by f and the acceleration by f^2).  None for a zero-length curve."""
    vmax, amax = vmax * (1.0 - 1e-4), amax * (1.0 - 1e-4)  # headroom for the sampled maxima
    s = np.linspace(0.0, 1.0, samples)
    d1, d2 = curve.d12(s)
    D1 = float(np.max(np.abs(d1)))
    D2 = float(np.max(np.abs(d2)))
    if D1 < 1e-15:
        return None
    V = min(vmax / D1, math.sqrt(amax / (2.0 * D2)) if D2 > 0 else math.inf)
    Ta = 3.75 * D1 * V / amax
    if Ta > 1.0 / V:  # no cruise: T = 2 Ta, V Ta = 1
        Ta = math.sqrt(3.75 * D1 / amax)
    T = max(2.0 * Ta, 1.0 / V + Ta)
    Ta = min(Ta, 0.5 * T)
    seg = Segment(curve, T, Ta, kind, phase)
    tt = np.linspace(0.0, T, 4 * samples)
    v, a = seg.velocity_acceleration(tt)
    f = max(1.0, float(np.max(np.abs(v))) / vmax, math.sqrt(float(np.max(np.abs(a))) / amax))
    return seg.stretched(f * (1.0 + 1e-9)) if f > 1.0 else seg


def _accelerate(v2: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The periodic profile v2 [rad^2/s^2] lowered so that v2[j + 1] <= v2[j] + c[j] (indices
    mod len): v2'[i] = min over l of v2[l] + the c's from l to i, a min-plus prefix scan over two
    laps (the second lap has seen a whole turn before each point)."""
    m = v2.size
    inc = np.concatenate([[0.0], np.tile(c, 2)[:-1]])  # inc[j] = c[(j - 1) mod m]
    C = np.cumsum(inc)
    return np.minimum(v2, (C + np.minimum.accumulate(np.tile(v2, 2) - C))[m:])


def loop_speed_warp(
    loop: Curve, vmax: float, amax: float, harmonics: int = 32, normal_share: float = 0.5, m: int = 4096
) -> Optional[Warp]:
    """A Warp of one turn of `loop` (a closed curve, s in [0, 1]) under which the uniform time law
    runs the loop near the speed its path allows everywhere, instead of at the speed its tightest
    bend allows (a loop with corners, such as the max-phase shape, otherwise crawls around all of
    it at its corners' speed).  The speed allowed at each point of the path, with velocity t v and
    acceleration k v^2 + t a_t (t the unit tangent, k the curvature vector):
        v <= vmax / max_i |t_i|,   v^2 max_i |k_i| <= normal_share amax,
    and along the path |a_t| max_i |t_i| <= (1 - normal_share) amax (a forward and a backward
    pass, twice round the loop).  W' is the time that profile spends per turn fraction, as a
    Fourier series of `harmonics` terms tapered until W' stays above a fifth of its mean.
    time_segment still checks the sampled limits of the warped curve and stretches it exactly.
    None if the loop has no length.  [rad/s, rad/s^2]"""
    s = np.arange(m) / m
    d1, d2 = loop.d12(s)
    speed = np.linalg.norm(d1, axis=0)
    if not np.all(speed > 1e-12 * max(1.0, float(np.max(speed)))):
        return None
    t = d1 / speed
    k = (d2 - t * np.sum(d2 * t, axis=0)) / speed**2  # curvature vector [1/rad]
    tmax = np.max(np.abs(t), axis=0)
    v = np.minimum(vmax / tmax, np.sqrt(normal_share * amax / np.maximum(np.max(np.abs(k), axis=0), 1e-300)))
    ds = speed / m  # arc length between samples
    at = (1.0 - normal_share) * amax / tmax
    c = 2.0 * at * ds  # v^2 gained at most from sample j to j + 1
    v2 = _accelerate(v * v, c)
    v2 = _accelerate(v2[::-1], np.roll(c[::-1], -1))[::-1]  # and lost at most: the same backwards
    g = speed / np.sqrt(v2)  # time per unit s at the allowed speed
    x = np.concatenate([[0.0], np.cumsum(0.5 * (g + np.roll(g, -1)))])  # time fraction at s = j / m
    x /= x[-1]
    xs = np.arange(m) / m
    sx = np.interp(xs, x, np.arange(m + 1) / m)  # s(x): the loop's parameter at time fraction x
    wp = 1.0 / np.interp(sx, np.arange(m + 1) / m, np.append(g, g[0]) / (x[-1] if x[-1] else 1.0))
    wp /= np.mean(wp)  # W'(x), mean 1
    F = np.fft.rfft(wp) / m
    K = min(harmonics, m // 2 - 1)
    kk = np.arange(1, K + 1)
    for width in (1.0, 0.7, 0.5, 0.35, 0.25, 0.0):
        taper = np.exp(-((kk / (width * K)) ** 2)) if width > 0 else np.zeros(K)
        a, b = 2.0 * F[1 : K + 1].real * taper, -2.0 * F[1 : K + 1].imag * taper
        warp = Warp(a, b)
        if np.min(warp.eval(xs)[1]) >= 0.2:
            return warp
    return None


@dataclass
class Script:
    """A sequence of segments starting from shape start at psi3 = start_psi3."""

    start: np.ndarray
    start_psi3: float
    segments: List[Segment] = field(default_factory=list)

    @property
    def duration(self) -> float:
        return float(sum(s.duration for s in self.segments))

    @property
    def offsets(self) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum([s.duration for s in self.segments])])

    @property
    def end(self) -> np.ndarray:
        return self.segments[-1].curve.end if self.segments else np.asarray(self.start, dtype=float)

    @property
    def predicted_final_psi3(self) -> float:
        return self.start_psi3 + float(sum(s.phase for s in self.segments))

    def eval(self, t, accelerations: bool = True):
        """(pos, vel, acc), each (2, M), at script times t [s] (clamped to [0, duration]);
        (pos, vel) if not `accelerations`."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = [np.repeat(np.asarray(self.start, float)[:, None], t.size, axis=1), np.zeros((2, t.size))]
        if accelerations:
            out.append(np.zeros((2, t.size)))
        if not self.segments:
            return tuple(out)
        off = self.offsets
        idx = np.clip(np.searchsorted(off, t, side="right") - 1, 0, len(self.segments) - 1)
        ascending = _ascending(t)
        for i, seg in enumerate(self.segments):
            if ascending:  # the samples of segment i: one slice
                m = slice(int(np.searchsorted(idx, i, "left")), int(np.searchsorted(idx, i, "right")))
                if m.start == m.stop:
                    continue
            else:
                m = idx == i
                if not np.any(m):
                    continue
            for o, v in zip(out, seg.eval(t[m] - off[i], accelerations)):
                o[:, m] = v
        return tuple(out)

    def knot_times(self, dt: float) -> np.ndarray:
        """Uniform knots of spacing <= dt plus every segment boundary."""
        T = self.duration
        n = max(1, int(math.ceil(T / dt)))
        return np.unique(np.concatenate([np.linspace(0.0, T, n + 1), self.offsets]))

    def psi3_at(self, system: System, t) -> np.ndarray:
        """Predicted psi3 at sorted script times t: start_psi3 + int b . dpsi, per segment
        (Gauss-Legendre on every interval between consecutive requested times)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.full(t.size, self.start_psi3)
        acc = self.start_psi3
        off = self.offsets
        for i, seg in enumerate(self.segments):
            m = (t > off[i]) & (t <= off[i + 1] + 1e-12)
            loc = np.concatenate([[0.0], np.clip(t[m] - off[i], 0.0, seg.duration)])
            sg = seg.sigma(loc)[0]
            a, b = sg[:-1], sg[1:]
            nodes = a[:, None] + (b - a)[:, None] * _GL_X[None, :]
            p, d = seg.curve.d01(nodes.ravel())
            b1, b2 = system.b(p[0], p[1])
            f = ((b1 * d[0] + b2 * d[1]).reshape(nodes.shape) * _GL_W[None, :]).sum(axis=1) * (b - a)
            out[m] = acc + np.cumsum(f)
            acc += seg.phase
            out[t > off[i + 1] + 1e-12] = acc
        return out

    def effort(self, samples_per_s: float = 2000.0) -> float:
        """int (u1^2 + u2^2) dt over the script [rad^2/s] (trapezoid on a fine grid)."""
        T = self.duration
        if T <= 0:
            return 0.0
        t = np.linspace(0.0, T, max(2001, int(T * samples_per_s)))
        _, v = self.eval(t, accelerations=False)
        return float(np.trapz(np.sum(v * v, axis=0), t))
