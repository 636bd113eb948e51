"""SO(3) toolkit for the 3-D planner: hat/vee, exponential and logarithm, geodesic distance,
validation of rotations, and two Lie-group integrators (Runge-Kutta-Munthe-Kaas RKMK4 and, for
rates known as functions of time, fourth-order Magnus) for body-frame kinematics
dR/dt = R (omega x)  (memo §2.3, eq. 2.4; §5.1.1 "R2' = R2 (omega2 x)").

Everything is vectorised over leading batch axes: a rotation batch is an array (..., 3, 3),
a vector batch (..., 3). The integrator never integrates matrix entries: each step is
R_{n+1} = R_n exp(Theta x) with Theta from classical RK4 on the Lie algebra, using the closed
form of dexp^-1 on so(3), so orthogonality holds to rounding (~1e-15 per step).
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np

#: tolerance on ||R^T R - I||_max for a matrix accepted as a rotation
ORTHO_TOL = 1e-9


class SpatialError(ValueError):
    """Bad input to the 3-D planner; the message names the value and the limit."""


def hat(w: np.ndarray) -> np.ndarray:
    """(w x) for w of shape (..., 3) -> (..., 3, 3)."""
    w = np.asarray(w, dtype=float)
    z = np.zeros(w.shape[:-1])
    x, y, zz = w[..., 0], w[..., 1], w[..., 2]
    return np.stack([np.stack([z, -zz, y], -1), np.stack([zz, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def vee(m: np.ndarray) -> np.ndarray:
    """Inverse of hat (antisymmetric part): (..., 3, 3) -> (..., 3)."""
    m = np.asarray(m, dtype=float)
    return 0.5 * np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1)


def expm(w: np.ndarray) -> np.ndarray:
    """exp((w x)) by Rodrigues' formula, rotation by |w| rad about w; (..., 3) -> (..., 3, 3)."""
    w = np.asarray(w, dtype=float)
    th2 = np.sum(w * w, axis=-1)
    th = np.sqrt(th2)
    small = th < 1e-4
    ths = np.where(small, 1.0, th)
    a = np.where(small, 1.0 - th2 / 6.0 + th2 * th2 / 120.0, np.sin(ths) / ths)
    b = np.where(small, 0.5 - th2 / 24.0 + th2 * th2 / 720.0, 2.0 * np.sin(0.5 * ths) ** 2 / (ths * ths))
    K = hat(w)
    eye = np.broadcast_to(np.eye(3), K.shape)
    return eye + a[..., None, None] * K + b[..., None, None] * (K @ K)


def logm(R: np.ndarray) -> np.ndarray:
    """Rotation vector w with exp(w x) = R, |w| in [0, pi]; (..., 3, 3) -> (..., 3).

    Robust near pi (uses the symmetric part there) and near 0 (series).
    """
    R = np.asarray(R, dtype=float)
    c = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    v = vee(R)  # = sin(th) * axis
    th = np.arctan2(np.linalg.norm(v, axis=-1), c)  # accurate at 0 and pi (arccos is not)
    out = np.empty(R.shape[:-2] + (3,))
    s = np.sin(th)
    near_pi = th > math.pi - 1e-3
    small = th < 1e-6
    gen = ~(near_pi | small)
    fac = np.where(gen, th / np.where(gen, s, 1.0), 1.0 + th * th / 6.0)
    out[...] = v * fac[..., None]
    if np.any(near_pi):
        Rp = R[near_pi]
        thp = th[near_pi]
        B = (Rp + np.swapaxes(Rp, -1, -2)) / 2.0 - np.cos(thp)[..., None, None] * np.eye(3)
        # B = (1 - cos th) a a^T: take the largest column
        idx = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = np.take_along_axis(B, idx[..., None, None].repeat(3, -2), axis=-1)[..., 0]
        a = col / np.linalg.norm(col, axis=-1, keepdims=True)
        vp = v[near_pi]
        sgn = np.sign(np.sum(a * vp, axis=-1))
        sgn = np.where(sgn == 0, 1.0, sgn)
        out[near_pi] = a * (sgn * thp)[..., None]
    return out


def geodesic_distance(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Angle [rad] of Ra^T Rb, the bi-invariant geodesic distance on SO(3), in [0, pi]."""
    M = np.swapaxes(Ra, -1, -2) @ Rb
    # atan2 form is accurate for small angles (arccos of the trace is not)
    s = np.linalg.norm(vee(M), axis=-1)
    c = (np.trace(M, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arctan2(s, c)


def rot(axis: np.ndarray, angle) -> np.ndarray:
    """Rotation by angle [rad] about the (normalised) axis."""
    axis = np.asarray(axis, dtype=float)
    n = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return expm(n * np.asarray(angle, dtype=float)[..., None])


def check_rotation(R, name: str = "rotation", tol: float = ORTHO_TOL) -> np.ndarray:
    """Validated copy of R (3x3 or a batch): finite, orthogonal to tol, det +1.

    @throw SpatialError naming the value and the violated limit.
    """
    try:
        A = np.array(R, dtype=float)
    except (TypeError, ValueError) as e:
        raise SpatialError(f"{name}: {R!r} is not a numeric matrix ({e})") from e
    if A.shape[-2:] != (3, 3):
        raise SpatialError(f"{name}: shape {A.shape} is not (3, 3)")
    if not np.all(np.isfinite(A)):
        raise SpatialError(f"{name}: non-finite entry in {A.tolist()}")
    err = np.abs(np.swapaxes(A, -1, -2) @ A - np.eye(3)).max(axis=(-2, -1))
    if np.any(err > tol):
        raise SpatialError(
            f"{name}: not orthogonal, max|R^T R - I| = {float(np.max(err)):.3g} exceeds {tol:g}"
            + (f" (matrix {A.tolist()})" if A.ndim == 2 else "")
        )
    det = np.linalg.det(A)
    if np.any(det < 0):
        raise SpatialError(f"{name}: det = {float(np.min(det)):.6g}, a reflection, not a rotation")
    return A


def check_vector(v, name: str, n: int = 3) -> np.ndarray:
    """Finite vector of length n, or SpatialError naming it."""
    try:
        a = np.array(v, dtype=float).reshape(-1)
    except (TypeError, ValueError) as e:
        raise SpatialError(f"{name}: {v!r} is not numeric ({e})") from e
    if a.size != n:
        raise SpatialError(f"{name}: {v!r} has {a.size} entries, expected {n}")
    if not np.all(np.isfinite(a)):
        raise SpatialError(f"{name}: non-finite entry in {a.tolist()}")
    return a


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (faster than np.cross for small batches)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], -1)


def dexpinv_neg(theta: np.ndarray, w: np.ndarray) -> np.ndarray:
    """theta' that makes d/dt exp(theta x) = exp(theta x)(w x), i.e. dexp^-1_{-theta}(w).

    Closed form on so(3): w + 1/2 theta x w + c(|theta|) theta x (theta x w),
    c(t) = (1 - (t/2) cot(t/2)) / t^2  (-> 1/12 as t -> 0).
    """
    t2 = np.sum(theta * theta, axis=-1)
    t = np.sqrt(t2)
    small = t < 1e-3
    ts = np.where(small, 1.0, t)
    c = np.where(small, 1.0 / 12.0 + t2 / 720.0, (1.0 - (ts / 2.0) / np.tan(ts / 2.0)) / (ts * ts))
    tw = cross(theta, w)
    return w + 0.5 * tw + c[..., None] * cross(theta, tw)


def rkmk4_step(R: np.ndarray, f: Callable[[float, np.ndarray], np.ndarray], t: float, h: float) -> np.ndarray:
    """One RKMK4 step of dR/dt = R (f(t, R) x); batch-friendly (R: (..., 3, 3))."""
    k1 = f(t, R)
    th = 0.5 * h * k1
    k2 = dexpinv_neg(th, f(t + 0.5 * h, R @ expm(th)))
    th = 0.5 * h * k2
    k3 = dexpinv_neg(th, f(t + 0.5 * h, R @ expm(th)))
    th = h * k3
    k4 = dexpinv_neg(th, f(t + h, R @ expm(th)))
    return R @ expm(h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4))


def integrate_body(
    R0: np.ndarray,
    omega: Callable[[float, np.ndarray], np.ndarray],
    t0: float,
    t1: float,
    steps: int,
    out: Optional[list] = None,
) -> np.ndarray:
    """Integrate dR/dt = R (omega(t, R) x) from t0 to t1 with `steps` RKMK4 steps.

    omega returns the body-frame angular velocity [rad/s] (..., 3). If `out` is a list, every
    intermediate R is appended.
    """
    if steps < 1:
        raise SpatialError(f"steps = {steps} must be >= 1")
    h = (t1 - t0) / steps
    R = np.array(R0, dtype=float)
    for k in range(steps):
        R = rkmk4_step(R, omega, t0 + k * h, h)
        if out is not None:
            out.append(R)
    return R


def orthogonality_error(R: np.ndarray) -> float:
    """max |R^T R - I| over a batch."""
    return float(np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)).max())


def random_rotations(n: int, rng: np.random.Generator) -> np.ndarray:
    """n rotations uniform on SO(3) (Haar), from uniform unit quaternions."""
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


_G1, _G2 = 0.5 - math.sqrt(3.0) / 6.0, 0.5 + math.sqrt(3.0) / 6.0


def magnus4_nodes(t0: float, t1: float, steps: int) -> np.ndarray:
    """The 2 * steps Gauss-Legendre nodes used by magnus4 (ordered step by step)."""
    h = (t1 - t0) / steps
    k = np.arange(steps)
    return (t0 + h * np.stack([k + _G1, k + _G2], 1)).reshape(-1)


def magnus4(R0: np.ndarray, w_nodes: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """Fourth-order Magnus integrator for dR/dt = R (w(t) x) when w depends on t only.

    w_nodes: body rates at magnus4_nodes(t0, t1, steps), shape (2 * steps, 3). Each step is
    R <- R exp(h/2 (w1 + w2) + sqrt(3)/12 h^2 (w1 x w2)) (Gauss-Legendre, order 4): a Lie-group
    method independent of RKMK4.
    """
    steps = w_nodes.shape[0] // 2
    h = (t1 - t0) / steps
    w1, w2 = w_nodes[0::2], w_nodes[1::2]
    E = expm(0.5 * h * (w1 + w2) + (math.sqrt(3.0) / 12.0) * h * h * np.cross(w1, w2))
    R = np.array(R0, float)
    for k in range(steps):
        R = R @ E[k]
    return R
