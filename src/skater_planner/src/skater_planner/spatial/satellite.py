"""The satellite with two momentum wheels (memo §5.1): kinematics, the shape space S^2,
the geometric phase as enclosed spherical area (Prop. 6), the two-step planner and the
minimum-effort circle.

Kinematics (§5.1.1, sign derived in doc/spatial.md; the memo drops the minus sign):
    h = (M11 + M22 + M33) w2 + M11 n1 th1' + M33 n3 th2' = 0
    w2 = b1 th1' + b2 th2',   b1 = -V^-1 M11 n1,  b2 = -V^-1 M33 n3,  V = M11 + M22 + M33
with the rotors' M_ii their inertia tensors (d1 = d3 = 0, joints at the satellite's centre of
mass). Shape space: S^2 via R2 -> R2 b0, b0 = b1 x b2 / |b1 x b2| (§5.1.2).

A plan is a list of segments; on segment k the body-frame angular velocity is
    w2(t) = Rot(b0, kappa_k t) w0_k,   0 <= t <= T_k,   w0_k perpendicular to b0,
(kappa = 0: a great-circle arc with constant rotor rates; kappa != 0: a circle on S^2 driven by
sinusoidal rotor rates). The rotor rates are th' = B^+ w2 (exact: w2 lies in span(b1, b2)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Tuple

import numpy as np

from .so3 import SpatialError, check_rotation, check_vector, expm, rkmk4_step, rot, vee

TWO_PI = 2.0 * math.pi


def wrap(a):
    """Angle(s) wrapped to (-pi, pi]."""
    return -((-np.asarray(a, float) + math.pi) % TWO_PI - math.pi)


@dataclass
class SatellitePlan:
    """Segments of a satellite manoeuvre (see module doc) plus bookkeeping."""

    w0: np.ndarray  #: (S, 3) initial body rate of each segment [rad/s]
    kappa: np.ndarray  #: (S,) rotation rate of w2 about b0 [rad/s]
    T: np.ndarray  #: (S,) durations [s]
    method: str
    twist: float  #: residual twist about b0 removed by step 2 [rad]
    labels: List[str]

    @property
    def duration(self) -> float:
        return float(np.sum(self.T))


class RotorSatellite:
    """Rigid body with two symmetric rotors (Assumptions 1 and 2 of §5.1)."""

    def __init__(self, body_inertia, rotor_inertias, axes, name: str = "satellite", max_rate: float = 1.0):
        self.name = name
        J2 = np.array(body_inertia, dtype=float)
        Jr = [np.array(j, dtype=float) for j in rotor_inertias]
        if len(Jr) != 2 or len(axes) != 2:
            raise SpatialError(f"{name}: need exactly two rotors and two axes, got {len(Jr)}/{len(axes)}")
        for label, J in (("body_inertia", J2), ("rotor1.inertia", Jr[0]), ("rotor2.inertia", Jr[1])):
            if J.shape == (3,):
                J = np.diag(J)
            if J.shape != (3, 3) or not np.all(np.isfinite(J)):
                raise SpatialError(f"{name}.{label} = {J.tolist()} must be a finite 3x3 matrix")
            ev = np.linalg.eigvalsh(0.5 * (J + J.T))
            if ev.min() <= 0:
                raise SpatialError(f"{name}.{label} eigenvalues {ev.tolist()} must be > 0")
        J2 = np.diag(J2) if J2.shape == (3,) else J2
        Jr = [np.diag(j) if j.shape == (3,) else j for j in Jr]
        n = []
        for i, a in enumerate(axes):
            v = check_vector(a, f"{name}.rotor{i + 1}.axis")
            if np.linalg.norm(v) < 1e-12:
                raise SpatialError(f"{name}.rotor{i + 1}.axis = {v.tolist()} is zero")
            n.append(v / np.linalg.norm(v))
        # Assumption 1: rotor symmetric about its spin axis
        for i, (J, ni) in enumerate(zip(Jr, n)):
            Jn = J @ ni
            lam = ni @ Jn
            perp = np.linalg.norm(Jn - lam * ni)
            P = np.eye(3) - np.outer(ni, ni)
            evp = np.sort(np.linalg.eigvalsh(P @ J @ P))[1:]
            if perp > 1e-9 * np.abs(J).max() or abs(evp[1] - evp[0]) > 1e-9 * np.abs(J).max():
                raise SpatialError(
                    f"{name}.rotor{i + 1}: inertia {J.tolist()} is not symmetric about its axis "
                    f"{ni.tolist()} (Assumption 1, §5.1)"
                )
        c = np.linalg.norm(np.cross(n[0], n[1]))
        if c < 1e-6:
            raise SpatialError(
                f"{name}: rotor axes {n[0].tolist()} and {n[1].tolist()} are collinear "
                f"(|n1 x n2| = {c:.3g} < 1e-6; Assumption 2, §5.1)"
            )
        if not (math.isfinite(max_rate) and max_rate > 0):
            raise SpatialError(f"{name}.max_rate = {max_rate!r} must be finite and > 0 rad/s")
        self.J2, self.Jr, self.n = J2, Jr, n
        self.max_rate = float(max_rate)
        self.Vinv = Jr[0] + J2 + Jr[1]  # the memo's V := M11 + M22 + M33 (its inverse in §2.3)
        self.b1 = -np.linalg.solve(self.Vinv, Jr[0] @ n[0])
        self.b2 = -np.linalg.solve(self.Vinv, Jr[1] @ n[1])
        cr = np.cross(self.b1, self.b2)
        if np.linalg.norm(cr) < 1e-9 * np.linalg.norm(self.b1) * np.linalg.norm(self.b2):
            raise SpatialError(f"{name}: b1 = {self.b1.tolist()} and b2 = {self.b2.tolist()} collinear")
        self.b0 = cr / np.linalg.norm(cr)
        self.B = np.stack([self.b1, self.b2], 1)  # 3x2
        self.Bpinv = np.linalg.pinv(self.B)
        e1 = self.b1 / np.linalg.norm(self.b1)
        self.e1, self.e2 = e1, np.cross(self.b0, e1)

    @staticmethod
    def from_dict(d: dict, name: str = "satellite") -> "RotorSatellite":
        def inertia(k, r):
            if "inertia" in r:
                return r["inertia"]
            a = check_vector(r["axis"], f"{name}.rotors[{k}].axis")
            a = a / np.linalg.norm(a)
            ax, tr = float(r["axial"]), float(r["transverse"])
            return tr * np.eye(3) + (ax - tr) * np.outer(a, a)

        try:
            r = d["rotors"]
            return RotorSatellite(
                d["body_inertia"],
                [inertia(0, r[0]), inertia(1, r[1])],
                [r[0]["axis"], r[1]["axis"]],
                name=str(d.get("name", name)),
                max_rate=float(d.get("max_rate", 1.0)),
            )
        except (KeyError, IndexError, TypeError) as e:
            raise SpatialError(f"{name}: satellite model needs body_inertia and rotors[2].inertia/axis ({e})") from e

    @property
    def identical_orthogonal(self) -> bool:
        """Both b_i orthogonal and of equal length: the effort metric is the sphere's (§5.1.2)."""
        n1, n2 = np.linalg.norm(self.b1), np.linalg.norm(self.b2)
        return abs(self.b1 @ self.b2) < 1e-9 * n1 * n2 and abs(n1 - n2) < 1e-9 * n1

    def omega2(self, th1dot, th2dot) -> np.ndarray:
        """w2 = b1 th1' + b2 th2' [rad/s] (§5.1.1)."""
        return np.multiply.outer(th1dot, self.b1) + np.multiply.outer(th2dot, self.b2)

    def rotor_rates(self, w2: np.ndarray) -> np.ndarray:
        """th' = B^+ w2 for w2 perpendicular to b0 [rad/s], (..., 2)."""
        return np.einsum("ij,...j->...i", self.Bpinv, w2)

    # -------------------------------------------------------------- planning (§5.1.2)
    def plan(self, R_start, R_target, method: str = "arcs") -> SatellitePlan:
        """Two-step planner: (1) great circle taking R2 b0 to R_target b0, (2) remove the twist
        about b0: method 'arcs' = the memo's parallel park (three great-circle arcs: 90 deg, twist,
        90 deg back), 'circle' = one circle on S^2 of enclosed area = twist (minimum effort for
        identical orthogonal rotors). Durations use max_rate on the faster rotor.
        @throw SpatialError on non-rotation inputs or an unknown method.
        """
        R0 = check_rotation(R_start, "R_start")
        R1 = check_rotation(R_target, "R_target")
        if method not in ("arcs", "circle"):
            raise SpatialError(f"method = {method!r}: use 'arcs' or 'circle'")
        w, k, T, labels, tw = self._plan_batch(R0[None], R1[None], method)
        return SatellitePlan(w[0], k[0], T[0], method, float(tw[0]), labels)

    def _plan_batch(self, R0: np.ndarray, R1: np.ndarray, method: str):
        """Vectorised planner: R0, R1 (N, 3, 3) -> (w0 (N,S,3), kappa (N,S), T (N,S), labels, twist)."""
        b0, e1, e2 = self.b0, self.e1, self.e2
        N = R0.shape[0]
        q = np.einsum("nji,njk,k->ni", R0, R1, b0)  # target projection in current body frame
        ax = np.cross(b0, q)
        s = np.linalg.norm(ax, axis=-1)
        phi = np.arctan2(s, q @ b0)
        ax = np.where((s > 1e-12)[:, None], ax / np.where(s > 1e-12, s, 1.0)[:, None], e1)
        G = rot(ax, phi)  # step 1 rotation (body frame)
        X = np.einsum("nji,nkj,nkl->nil", G, R0, R1)  # residual: G^T R0^T R1 = Rot(b0, tau)
        tau = np.arctan2(vee(X) @ b0, (np.trace(X, axis1=-2, axis2=-1) - 1.0) / 2.0)
        W, K, T, labels = [ax * phi[:, None]], [np.zeros(N)], [], ["great circle to target projection"]
        if method == "arcs":
            # Rot(e1, pi/2) Rot(e2, tau) Rot(e1, -pi/2) = Rot(b0, tau)   (§5.1.2, Fig. 5.3)
            W += [
                np.broadcast_to(e1 * math.pi / 2, (N, 3)),
                e2[None] * tau[:, None],
                np.broadcast_to(-e1 * math.pi / 2, (N, 3)),
            ]
            K += [np.zeros(N)] * 3
            labels += ["arc 90 deg", "arc along the equator by the twist", "arc 90 deg back"]
        else:
            # w2 = Rot(b0, kappa t) w0 over t in [0, 1]: R(1) = R(0) exp(Omega) Rot(b0, -kappa),
            # exp(Omega) = I for |Omega| = 2 pi (Omega = w0 + kappa b0); twist = -kappa == tau.
            c = np.sign(tau) * (1.0 - np.abs(tau) / TWO_PI)
            kap = TWO_PI * c
            w0 = TWO_PI * np.sqrt(np.maximum(0.0, 1.0 - c * c))[:, None] * e1
            W += [w0]
            K += [kap]
            labels += ["circle enclosing the twist"]
        W = np.stack(W, 1)
        Kp = np.stack(K, 1)
        # durations: the faster rotor at max_rate (kappa segments: peak of |B^+ w2(t)|)
        T = self._durations(W, Kp)
        Kp = np.where(T > 0, Kp / np.where(T > 0, T, 1.0), 0.0)
        W = np.where((T > 0)[..., None], W / np.where(T > 0, T, 1.0)[..., None], 0.0)
        return W, Kp, T, labels, tau

    def _durations(self, W: np.ndarray, Kp: np.ndarray) -> np.ndarray:
        """Durations [s] making the peak rotor rate max_rate, for unit-time segments W, Kp."""
        ts = np.linspace(0, 1, 33)
        Rb = rot(np.broadcast_to(self.b0, Kp.shape + (33, 3)), Kp[..., None] * ts)
        w = np.einsum("...tij,...j->...ti", Rb, W)
        peak = np.abs(self.rotor_rates(w)).max(axis=(-1, -2))
        return peak / self.max_rate

    # -------------------------------------------------------------- evaluation
    def rates(self, plan: SatellitePlan, t: np.ndarray) -> np.ndarray:
        """Rotor rates th'(t) [rad/s], (len(t), 2)."""
        t = np.asarray(t, float)
        edges = np.concatenate([[0.0], np.cumsum(plan.T)])
        k = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, len(plan.T) - 1)
        tl = t - edges[k]
        w = np.einsum("tij,tj->ti", rot(np.broadcast_to(self.b0, (len(t), 3)), plan.kappa[k] * tl), plan.w0[k])
        return self.rotor_rates(w)

    def angles(self, plan: SatellitePlan, t: np.ndarray) -> np.ndarray:
        """Rotor angles th(t) [rad] from 0, closed form of the integral of the rates."""
        t = np.asarray(t, float)
        edges = np.concatenate([[0.0], np.cumsum(plan.T)])

        # angle increment of each whole segment
        def incr(w0, kap, tl):
            small = np.abs(kap * tl) < 1e-9
            ks = np.where(small, 1.0, kap)
            a = np.where(small, tl, np.sin(ks * tl) / ks)
            b = np.where(small, 0.5 * kap * tl * tl, (1 - np.cos(ks * tl)) / ks)
            v = a[..., None] * w0 + b[..., None] * np.cross(self.b0, w0)
            return self.rotor_rates(v)

        seg = incr(plan.w0, plan.kappa, plan.T)
        base = np.concatenate([np.zeros((1, 2)), np.cumsum(seg, 0)])
        k = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, len(plan.T) - 1)
        return base[k] + incr(plan.w0[k], plan.kappa[k], np.minimum(t - edges[k], plan.T[k]))

    def effort(self, plan: SatellitePlan, samples: int = 400) -> float:
        """Control effort int |th'|^2 dt [rad^2/s] (trapezoid per segment)."""
        tot = 0.0
        for w0, kap, T in zip(plan.w0, plan.kappa, plan.T):
            if T <= 0:
                continue
            ts = np.linspace(0, T, samples)
            w = np.einsum("tij,j->ti", rot(np.broadcast_to(self.b0, (samples, 3)), kap * ts), w0)
            r = np.sum(self.rotor_rates(w) ** 2, -1)
            tot += float(np.trapz(r, ts))
        return tot

    def integrate(self, R0, w0, kappa, T, steps: int = 64) -> np.ndarray:
        """Integrate R2' = R2 (w2 x), w2 = b1 th1' + b2 th2' along the planned rotor rates by
        RKMK4 (batch: R0 (N,3,3), w0 (N,S,3), kappa and T (N,S)); each segment in its own time
        s in [0, 1], t = s T. Independent of the planner's closed-form composition."""
        R = np.array(R0, float)
        b0 = np.broadcast_to(self.b0, w0.shape[:1] + (3,))
        for j in range(w0.shape[1]):
            wj, kj, Tj = w0[:, j], kappa[:, j], T[:, j]

            def f(s, _R, wj=wj, kj=kj, Tj=Tj):
                w = np.einsum("nij,nj->ni", rot(b0, kj * s * Tj), wj)
                r = self.rotor_rates(w)  # the rotor rates the plan commands
                return self.omega2(r[:, 0], r[:, 1]) * Tj[:, None]

            n = steps if np.any(kj != 0) else 4
            for i in range(n):
                R = rkmk4_step(R, f, i / n, 1.0 / n)
        return R


def twist_about(R: np.ndarray, b0: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    """Signed angle of R = Rot(b0, a), a in (-pi, pi]; @throw SpatialError if R moves b0."""
    R = np.asarray(R, float)
    moved = np.linalg.norm(R @ b0 - b0, axis=-1)
    if np.any(moved > tol):
        raise SpatialError(f"rotation moves b0 by {float(np.max(moved)):.3g} > {tol:g}: not a twist about b0")
    return np.arctan2(vee(R) @ b0, (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0)


def polygon_segments(b0: np.ndarray, R0: np.ndarray, verts: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Segments (w0 (N,S,3), R at end) driving R2 b0 along great-circle arcs through the
    vertices verts (N, V, 3) (unit vectors, inertial frame) and back to verts[:, 0].
    Assumes R0 b0 = verts[:, 0]. Each arc rotates about the body axis b0 x q (no twist)."""
    N, V, _ = verts.shape
    R = np.array(R0, float)
    W = []
    order = list(range(1, V)) + [0]
    for j in order:
        q = np.einsum("nji,nj->ni", R, verts[:, j])
        ax = np.cross(b0, q)
        s = np.linalg.norm(ax, axis=-1)
        phi = np.arctan2(s, q @ b0)
        ax = ax / np.where(s > 0, s, 1.0)[:, None]
        W.append(ax * phi[:, None])
        R = R @ expm(W[-1])
    return np.stack(W, 1), R


def spherical_polygon_area(verts: np.ndarray) -> np.ndarray:
    """Signed area [sr] of closed spherical polygons (N, V, 3) by fan triangulation from
    vertex 0 (Van Oosterom-Strackee: tan(E/2) = a.(b x c) / (1 + a.b + b.c + c.a)).
    Positive for counter-clockwise seen from outside."""
    a = verts[:, :1]
    b, c = verts[:, 1:-1], verts[:, 2:]
    num = np.einsum("nki,nki->nk", np.broadcast_to(a, b.shape), np.cross(b, c))
    den = 1 + np.sum(a * b, -1) + np.sum(b * c, -1) + np.sum(c * a, -1)
    return np.sum(2 * np.arctan2(num, den), -1)
