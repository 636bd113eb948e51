"""ROS-free core of the rviz playback: a validated planned trajectory (from `scripter3d general
--out`) sampled at any time: shoulder joint angles (linear interpolation between samples) and the
body attitude (normalised linear interpolation of unit quaternions, sign-aligned)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np

from .io import SHOULDER_JOINTS
from .so3 import SpatialError


@dataclass
class Trajectory:
    joint_names: List[str]
    t: np.ndarray  #: (N,) [s], strictly increasing from 0
    positions: np.ndarray  #: (N, J) [rad]
    attitude: np.ndarray  #: (N, 4) unit quaternions (x, y, z, w), world <- body

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @staticmethod
    def from_dict(d: dict, source: str = "trajectory") -> "Trajectory":
        """@throw SpatialError naming the key and the bad value."""
        if not isinstance(d, dict):
            raise SpatialError(f"{source}: expected a mapping from scripter3d general --out")
        for key in ("joint_names", "t", "positions", "attitude_xyzw"):
            if key not in d:
                raise SpatialError(f"{source}: key '{key}' is missing")
        names = [str(n) for n in d["joint_names"]]
        if names != list(SHOULDER_JOINTS):
            raise SpatialError(f"{source}: joint_names {names} must be {list(SHOULDER_JOINTS)} (the URDF's)")
        t = np.asarray(d["t"], float)
        p = np.asarray(d["positions"], float)
        q = np.asarray(d["attitude_xyzw"], float)
        if t.ndim != 1 or len(t) < 2:
            raise SpatialError(f"{source}: 't' needs at least 2 samples (got shape {t.shape})")
        if p.shape != (len(t), len(names)) or q.shape != (len(t), 4):
            raise SpatialError(f"{source}: positions {p.shape} / attitude_xyzw {q.shape} must be "
                               f"({len(t)}, {len(names)}) / ({len(t)}, 4)")
        for key, a in (("t", t), ("positions", p), ("attitude_xyzw", q)):
            if not np.all(np.isfinite(a)):
                i = int(np.argwhere(~np.isfinite(a))[0][0])
                raise SpatialError(f"{source}: '{key}' has a non-finite value at sample {i}")
        if abs(t[0]) > 1e-12 or np.any(np.diff(t) <= 0):
            raise SpatialError(f"{source}: 't' must start at 0 and increase strictly")
        nq = np.linalg.norm(q, axis=1)
        if np.abs(nq - 1).max() > 1e-6:
            i = int(np.argmax(np.abs(nq - 1)))
            raise SpatialError(f"{source}: attitude_xyzw[{i}] has norm {nq[i]:.9g}, must be 1 (1e-6)")
        # sign-align consecutive quaternions for interpolation
        for i in range(1, len(q)):
            if q[i] @ q[i - 1] < 0:
                q[i] = -q[i]
        return Trajectory(names, t, p, q)

    def sample(self, t: float) -> Tuple[np.ndarray, np.ndarray]:
        """(joint positions, attitude quaternion xyzw) at time t [s], clamped to [0, duration]."""
        if not math.isfinite(t):
            raise SpatialError(f"playback time {t!r} is not finite")
        t = min(max(t, 0.0), self.duration)
        k = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        a = (t - self.t[k]) / (self.t[k + 1] - self.t[k])
        p = (1 - a) * self.positions[k] + a * self.positions[k + 1]
        q = (1 - a) * self.attitude[k] + a * self.attitude[k + 1]
        return p, q / np.linalg.norm(q)
