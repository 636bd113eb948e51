"""ROS-free core of the rviz playback: a validated planned trajectory (from `scripter3d general
--out`) sampled at any time: shoulder joint angles (linear interpolation between samples) and the
body attitude (normalised linear interpolation of unit quaternions, sign-aligned)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, List, Tuple

import numpy as np

from .io import SHOULDER_JOINTS
from .so3 import SpatialError


def _number(key: str, value: Any, lo: float, hi: float, lo_open: bool = False) -> float:
    """value as a float in [lo, hi] ((lo, hi] if lo_open). @throw SpatialError naming key and value."""
    if isinstance(value, bool):
        raise SpatialError(f"parameter '{key}' = {value!r} must be a number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SpatialError(f"parameter '{key}' = {value!r} is not a number") from None
    ok = (lo < v if lo_open else lo <= v) and v <= hi
    if not (math.isfinite(v) and ok):
        raise SpatialError(f"parameter '{key}' = {value!r} must be in {'(' if lo_open else '['}{lo:g}, {hi:g}]")
    return v


@dataclass
class PlaybackConfig:
    """The parameters of nodes/spatial_playback, read once and validated."""

    trajectory: str = ""  #: YAML from `scripter3d general --out`; "" = plan a demo manoeuvre
    rate: float = 50.0  #: publishing rate [Hz], 1..1000
    speedup: float = 10.0  #: playback speed factor, (0, 1000]
    loop: bool = True
    frame_id: str = "world"
    child_frame: str = "sat_body"
    seed: int = 1  #: demo manoeuvre seed

    @staticmethod
    def from_params(get: Callable[[str, Any], Any], prefix: str = "~") -> "PlaybackConfig":
        """Read every parameter with get(name, default) (rospy.get_param) and validate.
        @throw SpatialError naming the resolved key, the bad value and the allowed range."""
        d = PlaybackConfig()
        k = lambda n: prefix + n  # noqa: E731
        traj = get(k("trajectory"), d.trajectory)
        if not isinstance(traj, str):
            raise SpatialError(f"parameter '{k('trajectory')}' = {traj!r} must be a file name (string)")
        rate = _number(k("rate"), get(k("rate"), d.rate), 1.0, 1000.0)
        speedup = _number(k("speedup"), get(k("speedup"), d.speedup), 0.0, 1000.0, lo_open=True)
        loop = get(k("loop"), d.loop)
        if isinstance(loop, int) and loop in (0, 1):  # _loop:=1 on a command line is an int
            loop = bool(loop)
        if not isinstance(loop, bool):
            raise SpatialError(f"parameter '{k('loop')}' = {loop!r} must be true or false")
        names = []
        for n in ("frame_id", "child_frame"):
            v = get(k(n), getattr(d, n))
            if not isinstance(v, str) or not v.strip():
                raise SpatialError(f"parameter '{k(n)}' = {v!r} must be a non-empty frame name")
            names.append(v)
        seed = get(k("seed"), d.seed)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise SpatialError(f"parameter '{k('seed')}' = {seed!r} must be an integer >= 0")
        return PlaybackConfig(traj, rate, speedup, loop, names[0], names[1], seed)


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
            raise SpatialError(
                f"{source}: positions {p.shape} / attitude_xyzw {q.shape} must be "
                f"({len(t)}, {len(names)}) / ({len(t)}, 4)"
            )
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
