"""Strictly triangular two-input systems (memo Prop. 3): x1' = u1, x2' = u2, x3' = g1 u1 + g2 u2.

The planar skater (Prop. 2, eq. 2.5) and the unicycle (sec. 2.4) are both of this form; the
planner only needs b(psi) = (b1, b2) and the bracket density xi(psi).

Sign convention (derived here, checked numerically in test_systems.py):
  Lie bracket, eq. 3.1: [v1, v2] = (Dv2) v1 - (Dv1) v2 = (0, 0, xi) with
      xi = d b2 / d psi1 - d b1 / d psi2.
  For the skater this equals the memo's printed closed form, eq. 3.2,
      xi = 2 v^2 (a1 k23 sin psi2 - a3 k12 sin psi1 + a2 k13 sin(psi1 - psi2)),  v = 1/(a1+a2+a3),
  and by Green's theorem a loop run COUNTER-CLOCKWISE in the (psi1 horizontal, psi2 vertical)
  plane gives delta psi3 = + double integral of xi over the enclosed area (eq. 3.3).
  The memo's sec. 3.2 integrand "d(-v a1)/d psi1 - d(-v a3)/d psi2" is a typo (wrong partials);
  its Prop. 4 uses xi_P4 = d b1/d psi2 - d b2/d psi1 = -xi (opposite sign), which only flips
  the sign of the multiplier lambda.  The memo's loops u1 = k sin t, u2 = k cos t run CLOCKWISE
  (psi = c + (-k cos t, k sin t)), so they give -(integral of xi).
"""

from __future__ import annotations

import math
from typing import Tuple

import numpy as np


class System:
    """Interface: b(p1, p2) -> (b1, b2), xi(p1, p2); array friendly."""

    name = "system"

    def b(self, p1, p2) -> Tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def db(self, p1, p2):
        """Partial derivatives ((db1/dp1, db1/dp2), (db2/dp1, db2/dp2))."""
        raise NotImplementedError

    def xi(self, p1, p2):
        """Bracket density xi = db2/dp1 - db1/dp2 (eq. 3.1 convention)."""
        (_, d12), (d21, _) = self.db(p1, p2)
        return d21 - d12

    def xi_fd(self, p1, p2, h: float = 1e-5):
        """xi by central finite differences of b (independent check of the closed forms)."""
        b2p = self.b(p1 + h, p2)[1]
        b2m = self.b(p1 - h, p2)[1]
        b1p = self.b(p1, p2 + h)[0]
        b1m = self.b(p1, p2 - h)[0]
        return (b2p - b2m) / (2 * h) - (b1p - b1m) / (2 * h)


class SkaterSystem(System):
    """The planar skater, Prop. 2 (eq. 2.5), with k_ij from skater_description.model."""

    def __init__(self, k, name: str = "") -> None:
        self.k = k
        self.name = name or getattr(k, "source", "") or "skater"

    def b(self, p1, p2):
        """(b1, b2) of eq. 2.5: dpsi3/dt = b1 u1 + b2 u2 (dimensionless)."""
        return self.k.b(p1, p2)

    def db(self, p1, p2):
        k = self.k
        a1, a2, a3 = k.a(p1, p2)
        v = 1.0 / (a1 + a2 + a3)
        s1, s2, s12 = np.sin(p1), np.sin(p2), np.sin(np.subtract(p1, p2))
        # App. E identities (checked): da1/dp1 = -k12 s1 - k13 s12, da1/dp2 = k13 s12,
        # da3/dp1 = -k13 s12, da3/dp2 = k13 s12 - k23 s2, dv/dp = -v^2 dS/dp
        da1_1, da1_2 = -k.k12 * s1 - k.k13 * s12, k.k13 * s12
        da3_1, da3_2 = -k.k13 * s12, k.k13 * s12 - k.k23 * s2
        dv_1 = 2 * v * v * (k.k12 * s1 + k.k13 * s12)
        dv_2 = 2 * v * v * (k.k23 * s2 - k.k13 * s12)
        db1 = (-(da1_1 * v + a1 * dv_1), -(da1_2 * v + a1 * dv_2))
        db2 = (-(da3_1 * v + a3 * dv_1), -(da3_2 * v + a3 * dv_2))
        return db1, db2

    def xi(self, p1, p2):
        """Eq. 3.2 (the memo's printed closed form; equal to db2/dp1 - db1/dp2) [1/rad]."""
        k = self.k
        a1, a2, a3 = k.a(p1, p2)
        v = 1.0 / (a1 + a2 + a3)
        return (
            2 * v * v * (a1 * k.k23 * np.sin(p2) - a3 * k.k12 * np.sin(p1) + a2 * k.k13 * np.sin(np.subtract(p1, p2)))
        )

    def grad_xi(self, p1, p2, h: float = 1e-6):
        """Gradient of xi (central differences of the closed form)."""
        return (
            (self.xi(p1 + h, p2) - self.xi(p1 - h, p2)) / (2 * h),
            (self.xi(p1, p2 + h) - self.xi(p1, p2 - h)) / (2 * h),
        )


class UnicycleSystem(System):
    """The unicycle of memo sec. 2.4 in shape coordinates (psi1, psi2) = (x, theta), psi3 = y.

    linear=True: Brockett's linearisation y' = theta x' (b = (theta, 0), xi = -1 constant);
    linear=False: y' = tan(theta) x' (xi = -sec^2 theta).  With eq. 3.1, xi = -1, so a
    counter-clockwise loop in the (x, theta) plane gives delta y = -area; the memo's "+1" is
    the determinant with the bracket taken the other way round.
    """

    def __init__(self, linear: bool = True) -> None:
        self.linear = linear
        self.name = "unicycle_linear" if linear else "unicycle"

    def b(self, p1, p2):
        p1 = np.asarray(p1, dtype=float)
        g = np.asarray(p2, dtype=float) if self.linear else np.tan(p2)
        return g + 0.0 * p1, np.zeros_like(p1 + g)

    def db(self, p1, p2):
        z = np.zeros_like(np.asarray(p1, dtype=float) + np.asarray(p2, dtype=float))
        d12 = z + 1.0 if self.linear else 1.0 / np.cos(p2) ** 2 + z
        return (z, d12), (z, z)


def wrap_angle(a: float) -> float:
    """Angle to (-pi, pi] (the shorter way round)."""
    r = math.remainder(a, 2 * math.pi)
    return math.pi if r == -math.pi else r
