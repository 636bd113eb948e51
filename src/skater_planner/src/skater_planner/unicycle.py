"""The unicycle of memo sec. 2.4 / 3.4 through the planner's machinery: parallel parking.

Shape space (x, theta), fibre y.  With Brockett's linearisation y' = theta x' the bracket density
is constant, xi = -1 (systems.UnicycleSystem), so the geometric phase of a loop is minus its
signed area: a clockwise loop of area S in the (x, theta) plane moves the car sideways by +S.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .curves import FourierLoop, polygon
from .reconstruction import area_integral, line_integral
from .script import Script, time_segment
from .systems import UnicycleSystem


def parking_loop(dy: float, shape: str = "square", at: Sequence[float] = (0.0, 0.0), linear: bool = True):
    """A closed (x, theta) path starting at `at` whose phase is dy (linear unicycle: area |dy|).

    square: side sqrt(|dy|), corner at `at` (Fig. 3.4); circle: radius sqrt(|dy| / pi) through
    `at`.  Clockwise for dy > 0 (xi = -1).
    """
    a = np.asarray(at, dtype=float)
    if shape == "square":
        s = math.sqrt(abs(dy))
        pts = [a, a + (s, 0), a + (s, s), a + (0, s)]
        path = polygon(pts)  # counter-clockwise
        if dy > 0:
            path = polygon(pts[::-1])
        return path
    if shape == "circle":
        r = math.sqrt(abs(dy) / math.pi)
        return FourierLoop.circle(a + (r, 0.0), r, ccw=dy < 0, start_angle=math.pi)
    raise ValueError(f"parking shape '{shape}' unknown; use square or circle")


def parallel_park(dy: float, shape: str = "square", vmax: float = 1.0, amax: float = 2.0, linear: bool = True):
    """Script of the parking loop (same timing layer as the skater) and its two phase checks:
    (script, line integral, area integral)."""
    sysm = UnicycleSystem(linear)
    path = parking_loop(dy, shape, linear=linear)
    pieces = path.pieces if hasattr(path, "pieces") else [path]
    sc = Script(path.start, 0.0)
    for pc in pieces:  # every edge of the square from rest to rest: no velocity step at corners
        seg = time_segment(pc, vmax, amax, "loop")
        seg.phase = line_integral(sysm, pc)
        sc.segments.append(seg)
    return sc, line_integral(sysm, path), area_integral(sysm, path)
