"""General model of three linked rigid bodies floating in space (memo §2.1-2.3, Prop. 1, App. A).

Bodies 1 and 3 hang on 3-DOF shoulders of the middle body 2. All data are taken at the *home*
configuration (all body frames aligned with body 2's):

  r1, r3   shoulder positions from body 2's centre of mass, body-2 frame [m]
  d1, d3   centre of mass of body 1 (3) from its shoulder, in its own frame [m]
  J_i      inertia tensor of body i about its centre of mass, own frame [kg m^2]
  eps_ij = m_i m_j / m  (reduced masses), z = r1 - r3 (eq. 2.2)

Lagrangian (App. A, zero linear momentum): T = 1/2 w^T J(R12, R13, R23) w with w = (w1, w2, w3)
the body-frame angular velocities and the blocks (derived in doc/spatial.md, checked against an
independent kinetic energy in test/spatial/test_model.py):

  J11 = M11 = J_1 + (eps12 + eps13) (d1x)^T (d1x)
  J22 = M22 = J_2 + eps12 (r1x)^T(r1x) + eps23 (r3x)^T(r3x) + eps13 (zx)^T(zx)
  J33 = M33 = J_3 + (eps23 + eps13) (d3x)^T (d3x)
  J12 = M12 R12 K12,  M12 = (d1x)^T,                 K12 = ((eps12 r1 + eps13 z) x)
  J13 = M13 R13 K13,  M13 = (d1x),                   K13 = eps13 (d3x)
  J23 = M23 R23 K23,  M23 = ((eps23 r3 - eps13 z)x)^T, K23 = (d3x)

(the memo prints J23 with the factors in the other order and K23 with the wrong sign of the
eps13 term; see doc/spatial.md). Shape coordinates: S1 = R2^T R1 (= R12^T) and S3 = R2^T R3
(= R23); shoulder velocities u1, u2 in the child's frame: dS1/dt = S1 (u1 x), dS3/dt = S3 (u2 x),
so w1 = S1^T w2 + u1, w3 = S3^T w2 + u2. Zero total angular momentum, in body-2 coordinates,
  h = A1 w1 + A2 w2 + A3 w3 = 0,   A_i = sum_j R_2j J_ji   (the memo's A_i with frames),
gives eq. 2.3 with frames:  w2 = -V (A1 u1 + A3 u2),  V = (A1 S1^T + A2 + A3 S3^T)^-1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

import numpy as np

from .so3 import SpatialError, check_rotation, check_vector, hat

#: smallest |det| / scale^3 accepted for the locked inertia before V is called singular
SINGULAR_RCOND = 1e-12


@dataclass(frozen=True)
class Body:
    """One rigid body: mass [kg] and inertia tensor about its centre of mass, own frame [kg m^2]."""

    name: str
    mass: float
    inertia: np.ndarray

    def validate(self) -> "Body":
        if not (isinstance(self.mass, (int, float)) and math.isfinite(self.mass) and self.mass > 0):
            raise SpatialError(f"body '{self.name}': mass = {self.mass!r} must be finite and > 0 kg")
        I = np.asarray(self.inertia, dtype=float)
        if I.shape != (3, 3) or not np.all(np.isfinite(I)):
            raise SpatialError(f"body '{self.name}': inertia {I.tolist()} must be a finite 3x3 matrix")
        if np.abs(I - I.T).max() > 1e-9 * max(1.0, np.abs(I).max()):
            raise SpatialError(f"body '{self.name}': inertia {I.tolist()} is not symmetric")
        ev = np.sort(np.linalg.eigvalsh(I))
        if ev[0] <= 0:
            raise SpatialError(f"body '{self.name}': inertia eigenvalues {ev.tolist()} must be > 0 (positive definite)")
        if ev[0] + ev[1] < ev[2] * (1 - 1e-9):
            raise SpatialError(
                f"body '{self.name}': principal moments {ev.tolist()} violate the triangle "
                f"inequality I1 + I2 >= I3 of a real body"
            )
        return self


def cylinder_inertia(mass: float, radius: float, length: float, axis: str = "z") -> np.ndarray:
    """Solid homogeneous cylinder about its centre of mass [kg m^2], symmetry axis x, y or z."""
    ia = 0.5 * mass * radius**2
    it = mass * (3.0 * radius**2 + length**2) / 12.0
    k = "xyz".index(axis)
    d = [it, it, it]
    d[k] = ia
    return np.diag(d)


@dataclass(frozen=True)
class ShoulderLimits:
    """Joint limits of a 3-DOF shoulder: max rotation angle from the home (extended) pose [rad]."""

    max_angle: float = 2.0

    def validate(self) -> "ShoulderLimits":
        if not (math.isfinite(self.max_angle) and 0.0 < self.max_angle < math.pi):
            raise SpatialError(f"limits.shoulder_max_angle = {self.max_angle!r} rad must be in (0, pi)")
        return self


@dataclass(frozen=True)
class ThreeBodyModel:
    """Constants of Prop. 1 computed from the bodies (App. A). Construct with `build`."""

    name: str
    bodies: Tuple[Body, Body, Body]
    r1: np.ndarray
    r3: np.ndarray
    d1: np.ndarray
    d3: np.ndarray
    limits: ShoulderLimits = field(default_factory=ShoulderLimits)
    # derived
    eps12: float = 0.0
    eps13: float = 0.0
    eps23: float = 0.0
    M: Dict[str, np.ndarray] = field(default_factory=dict)
    K: Dict[str, np.ndarray] = field(default_factory=dict)

    @staticmethod
    def build(
        name: str,
        bodies: Tuple[Body, Body, Body],
        r1,
        r3,
        d1,
        d3,
        limits: Optional[ShoulderLimits] = None,
    ) -> "ThreeBodyModel":
        """Validate the inputs and compute eps_ij, M_ij, K_ij (App. A)."""
        for b in bodies:
            b.validate()
        r1, r3 = check_vector(r1, "r1"), check_vector(r3, "r3")
        d1, d3 = check_vector(d1, "d1"), check_vector(d3, "d3")
        m1, m2, m3 = (b.mass for b in bodies)
        m = m1 + m2 + m3
        e12, e13, e23 = m1 * m2 / m, m1 * m3 / m, m2 * m3 / m
        z = r1 - r3
        sq = lambda v: hat(v).T @ hat(v)  # noqa: E731  (v x)^T (v x) = |v|^2 I - v v^T
        J1, J2, J3 = (np.asarray(b.inertia, dtype=float) for b in bodies)
        M = {
            "11": J1 + (e12 + e13) * sq(d1),
            "22": J2 + e12 * sq(r1) + e23 * sq(r3) + e13 * sq(z),
            "33": J3 + (e23 + e13) * sq(d3),
            "12": hat(d1).T,
            "13": hat(d1),
            "23": hat(e23 * r3 - e13 * z).T,
        }
        K = {"12": hat(e12 * r1 + e13 * z), "13": e13 * hat(d3), "23": hat(d3)}
        return ThreeBodyModel(
            name,
            tuple(bodies),
            r1,
            r3,
            d1,
            d3,
            (limits or ShoulderLimits()).validate(),
            e12,
            e13,
            e23,
            M,
            K,
        )

    # ---------------------------------------------------------------- Prop. 1
    @property
    def z(self) -> np.ndarray:
        """Shoulder-to-shoulder vector z = r1 - r3 (eq. 2.2), body-2 frame [m]."""
        return self.r1 - self.r3

    @property
    def b0(self) -> np.ndarray:
        """b0 = z / |z| (§5.2), the axis hardest to rotate about, body-2 frame."""
        n = np.linalg.norm(self.z)
        if n < 1e-12:
            raise SpatialError(f"z = r1 - r3 = {self.z.tolist()} is zero: b0 is undefined (§5.2)")
        return self.z / n

    def blocks(self, S1: np.ndarray, S3: np.ndarray):
        """The 3x3 blocks J_ij (i <= j) of J(R12, R13, R23) at shape (S1, S3); batch-friendly."""
        M, K = self.M, self.K
        R12 = np.swapaxes(S1, -1, -2)
        R23 = S3
        R13 = R12 @ S3
        J12 = M["12"] @ R12 @ K["12"]
        J13 = M["13"] @ R13 @ K["13"]
        J23 = M["23"] @ R23 @ K["23"]
        return M["11"], M["22"], M["33"], J12, J13, J23

    def J(self, S1: np.ndarray, S3: np.ndarray) -> np.ndarray:
        """The 9x9 matrix of Prop. 1 with T = 1/2 w^T J w (App. A; Prop. 1 drops the 1/2)."""
        J11, J22, J33, J12, J13, J23 = self.blocks(np.asarray(S1, float), np.asarray(S3, float))
        T = lambda a: np.swapaxes(a, -1, -2)  # noqa: E731
        rows = [[J11, J12, J13], [T(J12), J22, J23], [T(J13), T(J23), J33]]
        shp = np.broadcast_shapes(np.shape(J12), np.shape(J13), np.shape(J23))
        rows = [[np.broadcast_to(b, shp) for b in r] for r in rows]
        return np.concatenate([np.concatenate(r, axis=-1) for r in rows], axis=-2)

    def kinetic_energy(self, S1, S3, w1, w2, w3) -> np.ndarray:
        """T = 1/2 w^T J w [J] with body-frame angular velocities [rad/s]."""
        w = np.concatenate([w1, w2, w3], axis=-1)
        Jm = self.J(S1, S3)
        return 0.5 * np.einsum("...i,...ij,...j->...", w, Jm, w)

    def momentum_terms(self, S1: np.ndarray, S3: np.ndarray):
        """(A1, A2, A3) with h = A1 w1 + A2 w2 + A3 w3 the total angular momentum in body-2
        coordinates (§2.2 momentum map, with the frame rotations R_2j that the memo omits)."""
        J11, J22, J33, J12, J13, J23 = self.blocks(S1, S3)
        T = lambda a: np.swapaxes(a, -1, -2)  # noqa: E731
        A1 = S1 @ J11 + T(J12) + S3 @ T(J13)
        A2 = S1 @ J12 + J22 + S3 @ T(J23)
        A3 = S1 @ J13 + J23 + S3 @ J33
        return A1, A2, A3

    def momentum_body2(self, S1, S3, w1, w2, w3) -> np.ndarray:
        """Total angular momentum about the system's centre of mass, body-2 frame [kg m^2/s].
        The spatial (inertial) value is R2 @ this (the momentum map of §2.2)."""
        A1, A2, A3 = self.momentum_terms(S1, S3)
        mv = lambda A, x: np.einsum("...ij,...j->...i", A, x)  # noqa: E731
        return mv(A1, w1) + mv(A2, w2) + mv(A3, w3)

    def locked_inertia(self, S1, S3) -> np.ndarray:
        """V^-1 = A1 S1^T + A2 + A3 S3^T [kg m^2] (§2.3)."""
        A1, A2, A3 = self.momentum_terms(S1, S3)
        return A1 @ np.swapaxes(S1, -1, -2) + A2 + A3 @ np.swapaxes(S3, -1, -2)

    def V(self, S1, S3) -> np.ndarray:
        """V = (A1 + A2 + A3)^-1 of §2.3 (frames included). @throw SpatialError if singular."""
        L = self.locked_inertia(S1, S3)
        scale = np.abs(L).max(axis=(-2, -1))
        det = np.linalg.det(L)
        bad = ~(np.abs(det) > SINGULAR_RCOND * scale**3)
        if np.any(bad):
            raise SpatialError(
                f"locked inertia A1+A2+A3 is singular (det = {float(np.min(np.abs(det))):.3g} "
                f"<= {SINGULAR_RCOND:g} * scale^3): V does not exist"
            )
        return np.linalg.inv(L)

    def omega2(self, S1, S3, u1, u2) -> np.ndarray:
        """Body-2 angular velocity [rad/s] from shoulder rates u1, u2 [rad/s] (eq. 2.3):
        w2 = -V (A1 u1 + A3 u2)."""
        A1, A2, A3 = self.momentum_terms(S1, S3)
        L = A1 @ np.swapaxes(S1, -1, -2) + A2 + A3 @ np.swapaxes(S3, -1, -2)
        rhs = np.einsum("...ij,...j->...i", A1, u1) + np.einsum("...ij,...j->...i", A3, u2)
        return -np.linalg.solve(L, rhs[..., None])[..., 0]

    def omegas(self, S1, S3, u1, u2):
        """(w1, w2, w3) body-frame angular velocities (eq. 2.3 and the hinge relations)."""
        w2 = self.omega2(S1, S3, u1, u2)
        T = lambda a: np.swapaxes(a, -1, -2)  # noqa: E731
        w1 = np.einsum("...ij,...j->...i", T(S1), w2) + u1
        w3 = np.einsum("...ij,...j->...i", T(S3), w2) + u2
        return w1, w2, w3

    def check(self) -> None:
        """Sanity of the model: V exists at home (§2.3 assumption)."""
        self.V(np.eye(3), np.eye(3))

    # ---------------------------------------------------------- planar restriction (§2.4/§5.2)
    def planar_k(self, n: np.ndarray, tol: float = 1e-9) -> Dict[str, float]:
        """k_ij of Prop. 2 for motions of all bodies about the body-2 axis n (unit, n . b0 = 0).

        k_ii = n^T M_ii n and k_ij = n^T J_ij n at the home shape; a relative angle alpha about n
        multiplies k_ij by cos(alpha) exactly when the n^T J_ij n terms in sin(alpha) vanish, which
        is checked (App. C's assumption that the centres of mass lie on one line).
        psi = 0 is the home, i.e. the fully extended configuration.
        @throw SpatialError naming the offending k_ij.
        """
        n = np.asarray(n, float) / np.linalg.norm(n)
        I3 = np.eye(3)
        J11, J22, J33, J12, J13, J23 = self.blocks(I3, I3)
        k = {
            "k11": float(n @ J11 @ n),
            "k22": float(n @ J22 @ n),
            "k33": float(n @ J33 @ n),
            "k12": float(n @ J12 @ n),
            "k13": float(n @ J13 @ n),
            "k23": float(n @ J23 @ n),
        }
        from .so3 import rot

        for a in (0.7, 2.1):
            S = rot(n, a)
            _, _, _, J12a, J13a, J23a = self.blocks(S, S.T)
            # S1 = rot(n, a), S3 = rot(n, -a): psi1 - psi2 = 2a
            for key, Ja, c in (("k12", J12a, math.cos(a)), ("k13", J13a, math.cos(2 * a)), ("k23", J23a, math.cos(a))):
                val = float(n @ Ja @ n)
                scale = max(1.0, abs(k[key]))
                if abs(val - k[key] * c) > tol * scale:
                    raise SpatialError(
                        f"planar restriction about n = {n.tolist()}: {key}(alpha={a}) = {val:.6g} "
                        f"is not {key} cos(alpha) = {k[key] * c:.6g}; the centres of mass are not "
                        f"collinear at home (App. C)"
                    )
        return k

    def check_planar_axis(self, n: np.ndarray, tol: float = 1e-9) -> None:
        """Check that rotating both shoulders about n keeps w2 parallel to n (exact planar
        restriction, §5.2); otherwise the 3-D system leaves the plane. @throw SpatialError."""
        from .so3 import rot

        n = np.asarray(n, float) / np.linalg.norm(n)
        rng = np.random.default_rng(0)
        a = rng.uniform(-2, 2, size=(6, 2))
        S1, S3 = rot(n, a[:, 0]), rot(n, a[:, 1])
        u = rng.normal(size=(6, 2))
        w2 = self.omega2(S1, S3, u[:, :1] * n, u[:, 1:] * n)
        off = np.linalg.norm(w2 - (w2 @ n)[:, None] * n, axis=-1).max()
        scale = max(1e-12, np.abs(w2).max())
        if off > tol * scale:
            raise SpatialError(
                f"planar motions about n = {np.round(n, 6).tolist()} are not planar in 3-D: the body "
                f"turns off that axis by |w2_perp| = {off:.3g} rad/s per rad/s (needs n a principal "
                f"axis of every body with the centres of mass in the plane, §5.2)"
            )

    def planar_axes(self) -> Tuple[np.ndarray, np.ndarray]:
        """Two orthonormal body-2 axes nA, nB perpendicular to b0 (nA x nB = b0) about which the
        planar restriction is exact (§5.2). @throw SpatialError if there are none."""
        b0 = self.b0
        # candidates: eigenvectors of the home locked inertia restricted to the plane perp b0
        e = np.eye(3)[np.argmin(np.abs(b0))]
        t1 = np.cross(b0, e)
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(b0, t1)
        P = np.stack([t1, t2], 1)
        L = self.locked_inertia(np.eye(3), np.eye(3))
        _, vec = np.linalg.eigh(P.T @ (0.5 * (L + L.T)) @ P)
        nA = P @ vec[:, 0]
        nB = np.cross(b0, nA)
        for n in (nA, nB):
            self.check_planar_axis(n)
            self.planar_k(n)
        return nA, nB


# ------------------------------------------------------------------------------ loading


def _body_from_yaml(name: str, d: dict) -> Body:
    if not isinstance(d, dict):
        raise SpatialError(f"bodies.{name}: expected a mapping, got {d!r}")
    if "mass" not in d:
        raise SpatialError(f"bodies.{name}.mass is missing")
    try:
        mass = float(d["mass"])
    except (TypeError, ValueError):
        raise SpatialError(f"bodies.{name}.mass = {d['mass']!r} is not a number") from None
    if not (math.isfinite(mass) and mass > 0):
        raise SpatialError(f"bodies.{name}.mass = {mass!r} must be finite and > 0 kg")
    if "inertia" in d:
        I = np.array(d["inertia"], dtype=float)
        if I.shape == (3,):
            I = np.diag(I)
    elif d.get("shape") == "cylinder":
        for key in ("radius", "length"):
            v = d.get(key)
            if not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise SpatialError(f"bodies.{name}.{key} = {v!r} must be finite and > 0 m")
        axis = d.get("axis", "z")
        if axis not in ("x", "y", "z"):
            raise SpatialError(f"bodies.{name}.axis = {axis!r} must be x, y or z")
        I = cylinder_inertia(mass, float(d["radius"]), float(d["length"]), axis)
    else:
        raise SpatialError(f"bodies.{name}: give 'inertia' (3x3 or diagonal) or shape: cylinder")
    return Body(name, mass, I).validate()


def model_from_dict(data: dict, source: str = "yaml") -> ThreeBodyModel:
    """ThreeBodyModel from the YAML layout of config/spatial_example_satellite_1.yaml."""
    if not isinstance(data, dict):
        raise SpatialError(f"{source}: top level must be a mapping")
    bodies = data.get("bodies", {})
    for key in ("arm1", "body", "arm2"):
        if key not in bodies:
            raise SpatialError(f"{source}: bodies.{key} is missing")
    b = tuple(_body_from_yaml(k, bodies[k]) for k in ("arm1", "body", "arm2"))
    joints = data.get("joints", {})
    vec = {}
    for key in ("r1", "r3", "d1", "d3"):
        if key not in joints:
            raise SpatialError(f"{source}: joints.{key} is missing")
        vec[key] = check_vector(joints[key], f"joints.{key}")
    lim = data.get("limits", {}) or {}
    ma = lim.get("shoulder_max_angle", ShoulderLimits().max_angle)
    try:
        ma = float(ma)
    except (TypeError, ValueError):
        raise SpatialError(f"limits.shoulder_max_angle = {ma!r} is not a number") from None
    m = ThreeBodyModel.build(
        str(data.get("name", source)),
        b,
        vec["r1"],
        vec["r3"],
        vec["d1"],
        vec["d3"],
        ShoulderLimits(ma),
    )
    m.check()
    return m


def load_model(path: str) -> ThreeBodyModel:
    """Load a YAML model file (bodies + joint offsets) or a URDF with ball shoulders."""
    with open(path, "r", encoding="utf-8") as f:
        text = f.read()
    if text.lstrip().startswith("<"):
        from .urdf_io import model_from_urdf

        return model_from_urdf(text, source=path)
    import yaml

    return model_from_dict(yaml.safe_load(text), source=path)


def shape_check(S, name: str) -> np.ndarray:
    """A shoulder rotation validated as a rotation."""
    return check_rotation(S, name)
