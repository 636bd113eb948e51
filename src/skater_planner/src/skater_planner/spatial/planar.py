"""Planar-skater loops for step 3/4 of the 3-D planner (memo §5.2-5.3, §3.3).

The planar restriction of the three-body system about a body-2 axis n (perpendicular to b0) is a
planar skater whose k_ij come from the 3-D bodies (ThreeBodyModel.planar_k; psi = 0 is the fully
extended configuration). A manoeuvre turns the whole system about n by delta psi3 = phi:
  (0,0) -> straight to the loop start -> N circles -> straight back to (0,0).
The straight transfers are retraced, so their phase cancels exactly; each circle
psi(s) = c + rho (cos 2 pi s, +-sin 2 pi s) contributes the line integral of b . dpsi (eq. 3.3),
computed by the periodic trapezoid rule (spectrally accurate). N and rho are chosen so that N equal
circles give exactly phi, all inside |psi_i| <= psi_max (joint limits).

This is the minimal planar loop the 3-D planner needs. b(psi) comes from the planar planner's
SkaterSystem on skater_description.model.KCoefficients (Prop. 2): no second copy of the formulas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict

import numpy as np
from scipy.optimize import brentq
from skater_description.model import KCoefficients

from ..systems import SkaterSystem
from .so3 import SpatialError

TWO_PI = 2.0 * math.pi


def planar_coefficients(k: Dict[str, float]) -> KCoefficients:
    """The planar restriction's k_ij (ThreeBodyModel.planar_k) as skater_description's
    KCoefficients, whose a(), b() and mass_matrix() are the one implementation of Prop. 2."""
    keys = ("k11", "k12", "k13", "k22", "k23", "k33")
    missing = [key for key in keys if key not in k]
    if missing:
        raise SpatialError(f"planar restriction k_ij lacks {missing}")
    return KCoefficients(**{key: float(k[key]) for key in keys}, source="spatial:planar_restriction")


def make_system(k: Dict[str, float]) -> SkaterSystem:
    """The Prop. 2 system (skater_planner.systems.SkaterSystem) of these k_ij."""
    return SkaterSystem(planar_coefficients(k), name="planar_restriction")


@dataclass(frozen=True)
class Manoeuvre:
    """N equal circles of radius rho about centre c, direction +1 (counter-clockwise) or -1."""

    phi: float  #: requested delta psi3 [rad]
    achieved: float  #: delta psi3 of the planned loops [rad]
    centre: np.ndarray
    rho: float
    n_loops: int
    direction: int


class PlanarLoops:
    """Loop steering of one planar restriction inside |psi_i| <= psi_max."""

    def __init__(self, k: Dict[str, float], psi_max: float, n_quad: int = 256):
        if not (math.isfinite(psi_max) and 0 < psi_max < math.pi):
            raise SpatialError(f"planar psi_max = {psi_max!r} rad must be in (0, pi)")
        self.k = k
        self.system = make_system(k)
        self.psi_max = float(psi_max)
        self.n_quad = n_quad
        s = np.arange(n_quad) / n_quad
        self._c, self._s = np.cos(TWO_PI * s), np.sin(TWO_PI * s)
        # loop centre and radius with the largest phase per loop (coarse search then refine)
        best = (0.0, None, 0.0)
        grid = np.linspace(-0.9, 0.9, 19) * psi_max
        for c1 in grid:
            for c2 in grid:
                rho = psi_max - max(abs(c1), abs(c2))
                if rho <= 1e-3:
                    continue
                ph = self.loop_phase(np.array([c1, c2]), rho)
                if abs(ph) > abs(best[0]):
                    best = (ph, np.array([c1, c2]), rho)
        if best[1] is None or abs(best[0]) < 1e-9:
            raise SpatialError(f"no loop inside |psi| <= {psi_max} gives a phase (xi = 0 everywhere?)")
        self.phase_max, self.centre, self.rho_max = best

    def loop_phase(self, c: np.ndarray, rho, direction: int = 1):
        """delta psi3 of one circle (eq. 3.3 line integral), vectorised over rho [rad]."""
        rho = np.asarray(rho, float)[..., None]
        p1 = c[0] + rho * self._c
        p2 = c[1] + direction * rho * self._s
        d1 = -TWO_PI * rho * self._s
        d2 = direction * TWO_PI * rho * self._c
        b1, b2 = self.system.b(p1, p2)
        return np.mean(b1 * d1 + b2 * d2, axis=-1)

    def plan(self, phi: float) -> Manoeuvre:
        """Circles giving delta psi3 = phi exactly (to 1e-13 rad)."""
        if not math.isfinite(phi):
            raise SpatialError(f"planar manoeuvre angle phi = {phi!r} is not finite")
        if abs(phi) < 1e-15:
            return Manoeuvre(phi, 0.0, self.centre, 0.0, 0, 1)
        direction = 1 if phi * self.phase_max > 0 else -1
        n = int(math.ceil(abs(phi) / abs(self.phase_max) * (1 - 1e-12)))
        per = abs(phi) / n
        f = lambda r: abs(float(self.loop_phase(self.centre, r))) - per  # noqa: E731
        rho = brentq(f, 0.0, self.rho_max, xtol=1e-15, rtol=1e-15)
        ach = n * float(self.loop_phase(self.centre, rho, direction))
        return Manoeuvre(phi, ach, self.centre, rho, n, direction)
