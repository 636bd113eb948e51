"""Input/output helpers of the 3-D planner: rotations from YAML/CLI text, rpy angles of the
URDF's three-revolute shoulders, quaternions for tf, trajectory files and the S^2 path PNG."""

from __future__ import annotations

import math
from typing import Dict, Sequence

import numpy as np

from .so3 import SpatialError, check_rotation, expm


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF convention R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_rpy(R: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll); batch (..., 3, 3) -> (..., 3)."""
    R = np.asarray(R, float)
    pitch = np.arcsin(np.clip(-R[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    gl = np.abs(np.cos(pitch)) < 1e-9
    if np.any(gl):  # gimbal lock: put everything in yaw
        roll = np.where(gl, 0.0, roll)
        yaw = np.where(gl, np.arctan2(-R[..., 0, 1], R[..., 1, 1]), yaw)
    return np.stack([roll, pitch, yaw], -1)


def quaternion(R: np.ndarray) -> np.ndarray:
    """(x, y, z, w) of rotation matrices (..., 3, 3) (Shepperd's method)."""
    R = np.asarray(R, float)
    tr = np.trace(R, axis1=-2, axis2=-1)
    cand = np.stack([tr, R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]], -1)
    k = np.argmax(cand, -1)
    q = np.empty(R.shape[:-2] + (4,))
    for i in range(4):
        m = k == i
        if not np.any(m):
            continue
        Rm = R[m]
        if i == 0:
            s = np.sqrt(1.0 + np.trace(Rm, axis1=-2, axis2=-1)) * 2
            q[m] = np.stack(
                [
                    (Rm[:, 2, 1] - Rm[:, 1, 2]) / s,
                    (Rm[:, 0, 2] - Rm[:, 2, 0]) / s,
                    (Rm[:, 1, 0] - Rm[:, 0, 1]) / s,
                    0.25 * s,
                ],
                -1,
            )
        else:
            a = i - 1
            b, c = (a + 1) % 3, (a + 2) % 3
            s = np.sqrt(1.0 + Rm[:, a, a] - Rm[:, b, b] - Rm[:, c, c]) * 2
            v = np.empty((len(Rm), 4))
            v[:, a] = 0.25 * s
            v[:, b] = (Rm[:, b, a] + Rm[:, a, b]) / s
            v[:, c] = (Rm[:, c, a] + Rm[:, a, c]) / s
            v[:, 3] = (Rm[:, c, b] - Rm[:, b, c]) / s
            q[m] = v
    return q


def rotation_from_spec(spec, name: str) -> np.ndarray:
    """A rotation from YAML/CLI: a 3x3 matrix, {rpy: [r, p, y]}, {rotvec: [x, y, z]} or
    {quaternion: [x, y, z, w]} (must be unit). @throw SpatialError naming `name` and the value."""
    if isinstance(spec, dict):
        if "rpy" in spec:
            v = np.array(spec["rpy"], dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise SpatialError(f"{name}.rpy = {spec['rpy']!r} must be 3 finite angles [rad]")
            return rpy_matrix(*v)
        if "rotvec" in spec:
            v = np.array(spec["rotvec"], dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise SpatialError(f"{name}.rotvec = {spec['rotvec']!r} must be 3 finite numbers [rad]")
            return expm(v)
        if "quaternion" in spec:
            q = np.array(spec["quaternion"], dtype=float)
            if q.shape != (4,) or not np.all(np.isfinite(q)) or abs(np.linalg.norm(q) - 1) > 1e-9:
                raise SpatialError(
                    f"{name}.quaternion = {spec['quaternion']!r} must be a finite unit "
                    f"quaternion (x, y, z, w), |q| = 1 within 1e-9"
                )
            x, y, z, w = q
            return np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                ]
            )
        raise SpatialError(f"{name}: give a 3x3 matrix or one of rpy, rotvec, quaternion (got {spec!r})")
    return check_rotation(spec, name)


def configuration_from_spec(d: Dict, name: str):
    """(R2, S1, S3) from a mapping {attitude:, shoulder1:, shoulder2:} (missing = identity)."""
    if d is None:
        d = {}
    if not isinstance(d, dict):
        raise SpatialError(f"{name}: expected a mapping with attitude/shoulder1/shoulder2, got {d!r}")
    unknown = set(d) - {"attitude", "shoulder1", "shoulder2"}
    if unknown:
        raise SpatialError(f"{name}: unknown keys {sorted(unknown)} (use attitude, shoulder1, shoulder2)")
    out = []
    for key in ("attitude", "shoulder1", "shoulder2"):
        out.append(check_rotation(rotation_from_spec(d.get(key, np.eye(3).tolist()), f"{name}.{key}"), f"{name}.{key}"))
    return tuple(out)


SHOULDER_JOINTS = (
    "arm1_yaw_joint",
    "arm1_pitch_joint",
    "arm1_roll_joint",
    "arm2_yaw_joint",
    "arm2_pitch_joint",
    "arm2_roll_joint",
)


def shoulder_joint_angles(S1: np.ndarray, S3: np.ndarray) -> np.ndarray:
    """URDF joint angles (yaw, pitch, roll per shoulder) of shoulder rotations, unwrapped in
    time so joint_states are continuous: (N, 6) in SHOULDER_JOINTS order."""
    a = matrix_rpy(S1)[:, ::-1]
    b = matrix_rpy(S3)[:, ::-1]
    return np.unwrap(np.concatenate([a, b], 1), axis=0)


def plot_sphere_path(path, png: str, title: str, extra: Sequence = ()) -> None:
    """PNG of a path (N, 3) on the unit sphere (with the sphere's wireframe)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(111, projection="3d")
    u, v = np.mgrid[0 : 2 * np.pi : 36j, 0 : np.pi : 18j]
    ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.85", lw=0.5)
    p = np.asarray(path)
    ax.plot(p[:, 0], p[:, 1], p[:, 2], "b-", lw=1.5, label="R2 b0")
    ax.scatter(*p[0], color="g", s=40, label="start")
    ax.scatter(*p[-1], color="r", s=40, label="end")
    for lab, q in extra:
        ax.scatter(*q, marker="x", s=60, label=lab)
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    fig.savefig(png, dpi=100)
    plt.close(fig)
