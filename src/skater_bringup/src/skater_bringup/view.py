"""ROS-free helpers of the rviz view: the desired-pose ghost and the heading trail.

The ghost is the robot at the controller's desired arm angles (ControllerState.q_desired) with
its middle body at the planner's predicted psi3 (JointScript.predicted_psi3, interpolated at the
script time) while a script runs, and at the measured psi3 otherwise.  The trail is the tip of
the middle body's heading, psi3 unwrapped, drawn as a spiral whose radius grows with the turns
made so that repeated passes stay apart.
"""

from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

import numpy as np


class PredictedHeading:
    """psi3 predicted by a planner script as a function of the time into the script [s]."""

    def __init__(self, times: Sequence[float], psi3: Sequence[float]) -> None:
        t, p = np.asarray(times, dtype=float), np.asarray(psi3, dtype=float)
        if t.size == 0 or t.size != p.size:
            raise ValueError(f"script has {t.size} knot times and {p.size} predicted psi3 values: need equal, > 0")
        if np.any(np.diff(t) <= 0):
            raise ValueError("script knot times must be strictly increasing")
        self.t, self.p = t, p

    def at(self, script_time: float) -> float:
        """Predicted psi3 [rad] at script_time [s] (held at the ends)."""
        return float(np.interp(script_time, self.t, self.p))


def ghost_joint_state(
    q_desired: Sequence[float], psi3_measured: float, script_time: float, prediction: Optional[PredictedHeading]
) -> Tuple[float, float, float]:
    """(arm1, arm2, free_joint) of the ghost [rad]."""
    psi3 = psi3_measured
    if prediction is not None and script_time >= 0.0:
        psi3 = prediction.at(script_time)
    return float(q_desired[0]), float(q_desired[1]), float(psi3)


class HeadingTrail:
    """Points (x, y) [m] of the heading trail: radius r0 + dr per turn, a new point every min_step rad."""

    def __init__(self, r0: float = 0.32, dr_per_turn: float = 0.02, min_step: float = 0.01, max_points: int = 20000):
        if not (r0 > 0 and dr_per_turn >= 0 and min_step > 0 and max_points >= 2):
            raise ValueError(
                f"trail: r0 = {r0} > 0, dr_per_turn = {dr_per_turn} >= 0, min_step = {min_step} > 0, "
                f"max_points = {max_points} >= 2 required"
            )
        self.r0, self.dr, self.step, self.max_points = r0, dr_per_turn, min_step, max_points
        self.start: Optional[float] = None
        self.last: Optional[float] = None
        self.points: List[Tuple[float, float]] = []

    def add(self, psi3: float) -> bool:
        """Add the heading psi3 [rad] (unwrapped); True if a point was appended."""
        if not math.isfinite(psi3):
            return False
        if self.start is None:
            self.start = psi3
        if self.last is not None and abs(psi3 - self.last) < self.step:
            return False
        self.last = psi3
        r = self.r0 + self.dr * abs(psi3 - self.start) / (2 * math.pi)
        self.points.append((r * math.cos(psi3), r * math.sin(psi3)))
        if len(self.points) > self.max_points:
            del self.points[: len(self.points) - self.max_points]
        return True
