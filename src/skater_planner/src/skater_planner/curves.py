"""Geometric paths in shape space, parameterised by s in [0, 1] (no timing).

Every curve gives its points and first/second derivatives in s, vectorised; the timing layer
(script.py) composes them with a smooth s(t).  Shapes are (psi1, psi2) in rad, arrays (2, M).
"""

from __future__ import annotations

import math
from typing import List, Sequence

import numpy as np


class Curve:
    """A C-infinity path psi(s), s in [0, 1]."""

    closed = False

    def d0(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def d1(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def d2(self, s: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def d01(self, s: np.ndarray):
        """(d0(s), d1(s)) together (a curve may share work between them; the same values)."""
        return self.d0(s), self.d1(s)

    def d12(self, s: np.ndarray):
        """(d1(s), d2(s)) together (as d01)."""
        return self.d1(s), self.d2(s)

    @property
    def start(self) -> np.ndarray:
        return self.d0(np.array([0.0]))[:, 0]

    @property
    def end(self) -> np.ndarray:
        return self.d0(np.array([1.0]))[:, 0]

    def panels(self) -> int:
        """Gauss-Legendre panels that resolve this curve (line integrals)."""
        return 1

    def bounds(self, m: int = 2048):
        """(min, max) per coordinate over the curve, sampled densely, arrays of 2."""
        p = self.d0(np.linspace(0.0, 1.0, m))
        return p.min(axis=1), p.max(axis=1)


class Line(Curve):
    """Straight segment a -> b (memo sec. 3.3 steps 1, 2, 4)."""

    def __init__(self, a: Sequence[float], b: Sequence[float]) -> None:
        self.a = np.asarray(a, dtype=float).reshape(2)
        self.b = np.asarray(b, dtype=float).reshape(2)

    def d0(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return self.a[:, None] + (self.b - self.a)[:, None] * s[None, :]

    def d1(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return np.repeat((self.b - self.a)[:, None], s.size, axis=1)

    def d2(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return np.zeros((2, s.size))

    def bounds(self, m: int = 2):
        return np.minimum(self.a, self.b), np.maximum(self.a, self.b)

    def reversed(self) -> "Line":
        return Line(self.b, self.a)


class FourierLoop(Curve):
    """Closed loop psi(phi) = c + sum_n A_n cos(n phi) + B_n sin(n phi), phi = 2 pi turns s.

    A, B: arrays (N, 2).  The loop starts and ends at psi(0) = c + sum A_n.
    """

    closed = True

    def __init__(self, centre: Sequence[float], A, B, turns: int = 1) -> None:
        self.c = np.asarray(centre, dtype=float).reshape(2)
        self.A = np.asarray(A, dtype=float).reshape(-1, 2)
        self.B = np.asarray(B, dtype=float).reshape(-1, 2)
        self.n = np.arange(1, self.A.shape[0] + 1, dtype=float)
        self.turns = int(turns)

    @staticmethod
    def circle(
        centre: Sequence[float], radius: float, ccw: bool = True, start_angle: float = math.pi, turns: int = 1
    ) -> "FourierLoop":
        """Circle of the given radius; starts at centre + r (cos a, sin a), a = start_angle.

        The memo's loop u1 = k sin t, u2 = k cos t is circle(c, k, ccw=False, start_angle=pi).
        """
        ca, sa = math.cos(start_angle), math.sin(start_angle)
        sg = 1.0 if ccw else -1.0
        A = np.array([[radius * ca, radius * sa]])
        B = np.array([[-sg * radius * sa, sg * radius * ca]])
        return FourierLoop(centre, A, B, turns)

    def with_turns(self, turns: int) -> "FourierLoop":
        return FourierLoop(self.c, self.A, self.B, turns)

    def scaled(self, f: float, about=None) -> "FourierLoop":
        """The loop scaled by f about `about` (default its centre c)."""
        o = self.c if about is None else np.asarray(about, dtype=float)
        return FourierLoop(o + f * (self.c - o), f * self.A, f * self.B, self.turns)

    def reversed(self) -> "FourierLoop":
        """The same loop run the other way round (phi -> -phi)."""
        return FourierLoop(self.c, self.A, -self.B, self.turns)

    def shifted(self, phi0: float) -> "FourierLoop":
        """The same loop started at phi = phi0 (phi -> phi + phi0)."""
        c, s = np.cos(self.n * phi0)[:, None], np.sin(self.n * phi0)[:, None]
        return FourierLoop(self.c, self.A * c + self.B * s, self.B * c - self.A * s, self.turns)

    def _phi(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return 2.0 * math.pi * self.turns * s

    def _cos_sin(self, s):
        na = np.outer(self.n, self._phi(s))
        return np.cos(na), np.sin(na)

    def _d0(self, cs, sn):
        return self.c[:, None] + self.A.T @ cs + self.B.T @ sn

    def _d1(self, cs, sn):
        w = 2.0 * math.pi * self.turns
        return w * ((self.B * self.n[:, None]).T @ cs - (self.A * self.n[:, None]).T @ sn)

    def _d2(self, cs, sn):
        w = 2.0 * math.pi * self.turns
        n2 = (self.n**2)[:, None]
        return -w * w * ((self.A * n2).T @ cs + (self.B * n2).T @ sn)

    def d0(self, s):
        return self._d0(*self._cos_sin(s))

    def d1(self, s):
        return self._d1(*self._cos_sin(s))

    def d2(self, s):
        return self._d2(*self._cos_sin(s))

    def d01(self, s):
        cs, sn = self._cos_sin(s)  # once for both (the same cos/sin as d0 and d1 each compute)
        return self._d0(cs, sn), self._d1(cs, sn)

    def d12(self, s):
        cs, sn = self._cos_sin(s)
        return self._d1(cs, sn), self._d2(cs, sn)

    def panels(self) -> int:
        return max(4, 4 * self.turns * self.A.shape[0])

    def grid(self, m: int):
        """(psi, dpsi/ds), each (2, m), of one turn at s = k / m, k < m, by inverse FFT
        (O(m log m) for any number of harmonics; m must exceed twice their number)."""
        K = self.A.shape[0]
        if m <= 2 * K:
            raise ValueError(f"{m} samples cannot resolve {K} harmonics")
        Z = np.zeros((2, m // 2 + 1), complex)
        Z[:, 0] = self.c
        Z[:, 1 : K + 1] = 0.5 * (self.A - 1j * self.B).T
        p = np.fft.irfft(Z, n=m, axis=1) * m
        dZ = Z * (2j * np.pi * np.arange(m // 2 + 1))
        dZ[:, 0] = 0.0
        return p, np.fft.irfft(dZ, n=m, axis=1) * m

    def length(self, m: int = 1024) -> float:
        """Arc length of one turn [rad]."""
        one = self.with_turns(1)
        s = np.arange(m) / m
        return float(np.mean(np.linalg.norm(one.d1(s), axis=0)))

    def effort(self, period: float = 1.0, m: int = 1024) -> float:
        """Effort int |u|^2 dt of one turn run at uniform phi in `period` seconds [rad^2/s]."""
        one = self.with_turns(1)
        s = np.arange(m) / m
        return float(np.mean(np.sum(one.d1(s) ** 2, axis=0))) / period

    def is_simple(self, m: int = 400) -> bool:
        """True if one turn does not cross itself (polygon test on m samples)."""
        one = self.with_turns(1)
        p = one.d0(np.arange(m) / m).T
        q = np.roll(p, -1, axis=0)
        d = q - p

        # segments i, j intersect if the endpoints of each lie on opposite sides of the other
        def cross(o, a, b):
            return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])

        P, Q = p[:, None, :], q[:, None, :]
        R, S = p[None, :, :], q[None, :, :]
        d1 = cross(R, S, P)
        d2 = cross(R, S, Q)
        d3 = cross(P, Q, R)
        d4 = cross(P, Q, S)
        hit = (d1 * d2 < 0) & (d3 * d4 < 0)
        idx = np.arange(m)
        adj = (np.abs(idx[:, None] - idx[None, :]) <= 1) | (np.abs(idx[:, None] - idx[None, :]) == m - 1)
        del d
        return not bool(np.any(hit & ~adj))


class Warp:
    """A monotone map W of the real line with W(x + 1) = W(x) + 1 and W(0) = 0:
    W(x) = x + sum_k (a_k sin(2 pi k x) + b_k (1 - cos(2 pi k x))) / (2 pi k), so W'(x) = 1 +
    sum_k a_k cos(2 pi k x) + b_k sin(2 pi k x) (periodic, mean 1; positive: checked by the
    builder, script.loop_speed_warp).  Composed with one turn of a loop it changes only where
    along the loop the time goes, not the path."""

    def __init__(self, a, b) -> None:
        self.a = np.asarray(a, dtype=float).reshape(-1)
        self.b = np.asarray(b, dtype=float).reshape(-1)
        self.w = 2.0 * math.pi * np.arange(1, self.a.size + 1, dtype=float)

    def eval(self, x):
        """(W(x), W'(x), W''(x)) at x (array).  With z = exp(2 pi i x) and c_k = a_k - i b_k,
        a_k cos + b_k sin = Re(c_k z^k): the powers z^k by a running product (no trigonometric
        function per harmonic; the samples of a friction simulation are 10^5 per script)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        c = self.a - 1j * self.b
        Z = np.cumprod(np.broadcast_to(np.exp(2j * math.pi * x)[:, None], (x.size, c.size)), axis=1)
        W = x + float(np.sum(self.b / self.w)) + (Z @ (c / (1j * self.w))).real
        return W, 1.0 + (Z @ c).real, (Z @ (1j * self.w * c)).real


class Warped(Curve):
    """A closed loop run with its time redistributed along it: psi(s) = loop(W(n s) / n) for a
    loop of n turns and a Warp W of one turn (every turn warped alike, so the seams between
    turns stay C2).  The same path as `loop`, hence the same geometric phase (eq. 3.3); only
    its parameterisation, which the timing law turns into speed, changes."""

    closed = True

    def __init__(self, loop: "FourierLoop", warp: Warp) -> None:
        self.loop, self.warp = loop, warp
        self.turns = loop.turns

    def _u(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        n = float(self.turns)
        W, W1, W2 = self.warp.eval(n * s)
        return W / n, W1, n * W2  # u(s) and its first two derivatives

    def d0(self, s):
        return self.loop.d0(self._u(s)[0])

    def d1(self, s):
        u, u1, _ = self._u(s)
        return self.loop.d1(u) * u1

    def d2(self, s):
        u, u1, u2 = self._u(s)
        d1, d2 = self.loop.d12(u)
        return d2 * (u1 * u1) + d1 * u2

    def d01(self, s):
        u, u1, _ = self._u(s)
        p, d1 = self.loop.d01(u)
        return p, d1 * u1

    def d12(self, s):
        u, u1, u2 = self._u(s)
        d1, d2 = self.loop.d12(u)
        return d1 * u1, d2 * (u1 * u1) + d1 * u2

    def panels(self) -> int:
        return self.loop.panels() + 2 * self.turns * self.warp.a.size

    @property
    def start(self) -> np.ndarray:
        return self.loop.start

    @property
    def end(self) -> np.ndarray:
        return self.loop.end


class Composite(Curve):
    """Pieces joined end to start, each given an equal share of s."""

    def __init__(self, pieces: List[Curve]) -> None:
        self.pieces = list(pieces)
        self.closed = bool(np.linalg.norm(self.pieces[0].start - self.pieces[-1].end) < 1e-12)

    def _split(self, s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        n = len(self.pieces)
        i = np.minimum((s * n).astype(int), n - 1)
        return i, s * n - i, n

    def _map(self, s, which):
        i, loc, n = self._split(s)
        out = np.zeros((2, loc.size))
        for k, pc in enumerate(self.pieces):
            m = i == k
            if np.any(m):
                out[:, m] = getattr(pc, which)(loc[m]) * (n if which == "d1" else n * n if which == "d2" else 1)
        return out

    def d0(self, s):
        return self._map(s, "d0")

    def panels(self) -> int:
        return len(self.pieces) * max(p.panels() for p in self.pieces)

    def d1(self, s):
        return self._map(s, "d1")

    def d2(self, s):
        return self._map(s, "d2")


def polygon(vertices: Sequence[Sequence[float]], close: bool = True) -> Composite:
    """Straight-edged path through the vertices (closed back to the first if close)."""
    v = [np.asarray(x, dtype=float) for x in vertices]
    if close:
        v = v + [v[0]]
    return Composite([Line(v[i], v[i + 1]) for i in range(len(v) - 1)])
