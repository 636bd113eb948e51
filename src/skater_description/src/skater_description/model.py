"""Reduced inertia model of the planar skater, read from its URDF (no ROS needed).

Walsh & Sastry, UCB/ERL M91/35, Prop. 2 (eq. 2.5) and App. C: with angular momentum zero,

    a1 = k11 + k12 cos(psi1) + k13 cos(psi1 - psi2)
    a2 = k12 cos(psi1) + k22 + k23 cos(psi2)
    a3 = k13 cos(psi1 - psi2) + k23 cos(psi2) + k33
    b1 = -a1 / (a1 + a2 + a3),   b2 = -a3 / (a1 + a2 + a3)
    dpsi3/dt = b1 u1 + b2 u2

where the k_ij are the constant coefficients of the mass matrix in the absolute angles
theta = (theta1, theta2, theta3):  M_ii = k_ii, M_12 = k12 cos(psi1), M_23 = k23 cos(psi2),
M_13 = k13 cos(psi1 - psi2), and kinetic energy T = 1/2 theta_dot' M theta_dot.

Two situations (doc/model.md derives both):
  * ``pinned`` -- the rig: middle body on the free joint, linear momentum not conserved.
  * ``free``   -- floating in the plane with zero linear momentum (reduced masses
                  eps_ij = m_i m_j / m, memo App. A/C).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Tuple

import numpy as np

#: Joint names of the rig (URDF): free joint = psi3, arm1 = psi1 (body 1), arm2 = psi2 (body 3).
FREE_JOINT = "free_joint"
ARM1_JOINT = "arm1_joint"
ARM2_JOINT = "arm2_joint"
MODES = ("pinned", "free")
_COLLINEAR_TOL = 1e-9  # [m] App. C assumes all centres of mass on the x axis at home


class ModelError(ValueError):
    """A robot description that the planar skater model cannot use; names the element."""


@dataclass(frozen=True)
class PlanarBody:
    """One rigid body of the skater, lumped over its fixed-joint children.

    All vectors are planar (x, y) in the middle body's frame, at the home configuration.
    """

    name: str
    mass: float  #: [kg]
    com: np.ndarray  #: centre of mass relative to this body's pivot [m]
    izz: float  #: moment of inertia about the body's own centre of mass, vertical axis [kg m^2]
    pivot: np.ndarray = field(default_factory=lambda: np.zeros(2))  #: pivot, middle frame [m]


@dataclass(frozen=True)
class JointLimits:
    lower: float  #: [rad]
    upper: float  #: [rad]
    velocity: float  #: [rad/s]
    effort: float  #: [N m]


@dataclass(frozen=True)
class FreeJointDynamics:
    friction: float  #: Coulomb torque [N m]
    damping: float  #: viscous coefficient [N m s/rad]


@dataclass(frozen=True)
class Rig:
    """The three planar bodies and the joint data of the skater, from a URDF."""

    arm1: PlanarBody  #: body 1
    middle: PlanarBody  #: body 2 (pivot = the free joint, at the origin)
    arm2: PlanarBody  #: body 3
    limits: Dict[str, JointLimits]
    free_joint: FreeJointDynamics
    joint_names: Tuple[str, str, str] = (ARM1_JOINT, ARM2_JOINT, FREE_JOINT)

    @property
    def total_mass(self) -> float:
        return self.arm1.mass + self.middle.mass + self.arm2.mass

    def mass_moment(self, psi1, psi2) -> np.ndarray:
        """sum_i m_i x_i of the three bodies in the middle body's frame [kg m] at shape
        (psi1, psi2): (2,) for scalars, (2, M) for arrays of M shapes.  Its length times
        g sin(tilt) is the gravity torque of a tilted shaft (skater_sim doc/sim.md, "Shaft tilt");
        zero on the balanced shapes."""
        p1, p2 = np.asarray(psi1, dtype=float), np.asarray(psi2, dtype=float)
        col = (2,) + (1,) * np.broadcast(p1, p2).ndim
        tot = self.middle.mass * np.asarray(self.middle.com, dtype=float).reshape(col)
        for body, a in ((self.arm1, p1), (self.arm2, p2)):
            c, s = np.cos(a), np.sin(a)
            com = np.asarray(body.com, dtype=float)
            tot = tot + body.mass * (
                np.asarray(body.pivot, dtype=float).reshape(col)
                + np.array([c * com[0] - s * com[1], s * com[0] + c * com[1]])
            )
        return tot


@dataclass(frozen=True)
class KCoefficients:
    """The memo's k_ij [kg m^2] (Prop. 2) and the functions of shape built from them."""

    k11: float
    k12: float
    k13: float
    k22: float
    k23: float
    k33: float
    source: str = ""

    def as_dict(self) -> Dict[str, float]:
        return {k: getattr(self, k) for k in ("k11", "k12", "k13", "k22", "k23", "k33")}

    def a(self, psi1, psi2):
        """(a1, a2, a3) of Prop. 2; array-friendly."""
        c1, c2, c12 = np.cos(psi1), np.cos(psi2), np.cos(np.subtract(psi1, psi2))
        a1 = self.k11 + self.k12 * c1 + self.k13 * c12
        a2 = self.k12 * c1 + self.k22 + self.k23 * c2
        a3 = self.k13 * c12 + self.k23 * c2 + self.k33
        return a1, a2, a3

    def b(self, psi1, psi2):
        """(b1, b2) of Prop. 2, eq. 2.5: dpsi3/dt = b1 u1 + b2 u2."""
        a1, a2, a3 = self.a(psi1, psi2)
        v = 1.0 / (a1 + a2 + a3)
        return -a1 * v, -a3 * v

    def with_rotors(self, rotor_inertia: float) -> "KCoefficients":
        """These k_ij with each motor's rotor (inertia J_r [kg m^2], >= 0) turning with its arm
        (direct drive), where the URDF lumps the whole motor into the middle body:
        k11 + J_r, k33 + J_r, k22 - 2 J_r (skater_sim doc/sim.md, "DC motors")."""
        jr = float(rotor_inertia)
        if not (math.isfinite(jr) and jr >= 0.0):
            raise ModelError(f"rotor inertia {rotor_inertia!r} kg m^2 must be finite and >= 0")
        return dataclasses.replace(self, k11=self.k11 + jr, k22=self.k22 - 2.0 * jr, k33=self.k33 + jr)

    def mass_matrix(self, psi1: float, psi2: float) -> np.ndarray:
        """3x3 mass matrix in (theta1, theta2, theta3): T = 1/2 theta_dot' M theta_dot."""
        m12 = self.k12 * math.cos(psi1)
        m23 = self.k23 * math.cos(psi2)
        m13 = self.k13 * math.cos(psi1 - psi2)
        return np.array([[self.k11, m12, m13], [m12, self.k22, m23], [m13, m23, self.k33]])


# --------------------------------------------------------------------------------------------
# URDF loading


def _rpy_matrix(rpy: Iterable[float]) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _origin(obj) -> Tuple[np.ndarray, np.ndarray]:
    o = getattr(obj, "origin", None)
    if o is None:
        return np.zeros(3), np.eye(3)
    xyz = np.array(o.xyz if o.xyz is not None else [0, 0, 0], dtype=float)
    rpy = o.rpy if o.rpy is not None else [0, 0, 0]
    return xyz, _rpy_matrix(rpy)


def _link_inertial(link) -> Tuple[float, np.ndarray, np.ndarray]:
    """(mass, com in link frame, inertia tensor about com in link frame); validated."""
    ine = link.inertial
    if ine is None:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    m = float(ine.mass)
    if not math.isfinite(m) or m <= 0.0:
        raise ModelError(f"link '{link.name}': <mass value=\"{ine.mass}\"> must be > 0 and finite")
    i = ine.inertia
    I = np.array([[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]], dtype=float)
    if not np.all(np.isfinite(I)):
        raise ModelError(f"link '{link.name}': <inertia> has a non-finite entry")
    ev = np.linalg.eigvalsh(I)
    if ev.min() <= 0.0:
        raise ModelError(f"link '{link.name}': <inertia> is not positive definite (eigenvalues {ev.tolist()})")
    # principal moments must satisfy the triangle inequality of a real body
    s = np.sort(ev)
    if s[0] + s[1] < s[2] * (1 - 1e-12):
        raise ModelError(
            f"link '{link.name}': <inertia> violates the triangle inequality "
            f"(principal moments {s.tolist()}): no physical body has it"
        )
    xyz, R = _origin(ine)
    return m, xyz, R @ I @ R.T


def _lump(robot, link_name: str) -> Tuple[float, np.ndarray, np.ndarray]:
    """Mass, com and inertia (about com) of a link plus all links fixed to it, in its frame."""
    parts: List[Tuple[float, np.ndarray, np.ndarray]] = []

    def visit(name: str, R: np.ndarray, p: np.ndarray) -> None:
        m, c, I = _link_inertial(robot.link_map[name])
        if m > 0:
            parts.append((m, R @ c + p, R @ I @ R.T))
        for jname, child in robot.child_map.get(name, []):
            j = robot.joint_map[jname]
            if j.type == "fixed":
                xyz, Rj = _origin(j)
                visit(child, R @ Rj, R @ xyz + p)

    visit(link_name, np.eye(3), np.zeros(3))
    if not parts:
        raise ModelError(f"link '{link_name}': no <inertial> on it or on links fixed to it")
    mass = sum(m for m, _, _ in parts)
    com = sum(m * c for m, c, _ in parts) / mass
    I = np.zeros((3, 3))
    for m, c, Ic in parts:
        d = c - com
        I += Ic + m * (d @ d * np.eye(3) - np.outer(d, d))
    return mass, com, I


def _joint(robot, name: str, kinds: Tuple[str, ...]):
    j = robot.joint_map.get(name)
    if j is None:
        raise ModelError(f"joint '{name}' is missing from the robot description")
    if j.type not in kinds:
        raise ModelError(f"joint '{name}': type '{j.type}' but the skater needs {' or '.join(kinds)}")
    axis = np.array(j.axis if j.axis is not None else [1, 0, 0], dtype=float)
    if np.linalg.norm(axis - np.array([0, 0, 1])) > 1e-9:
        raise ModelError(f"joint '{name}': <axis xyz=\"{' '.join(map(str, axis))}\"> must be 0 0 1")
    return j


def _check_planar(R: np.ndarray, what: str) -> None:
    if abs(R[2, 2] - 1.0) > 1e-9:
        raise ModelError(f"{what}: origin is tilted out of the plane (roll/pitch must be 0)")


def load_rig(urdf: str, joint_names: Tuple[str, str, str] = (ARM1_JOINT, ARM2_JOINT, FREE_JOINT)) -> Rig:
    """Parse a URDF (a file path or the XML text) into the planar skater's bodies.

    @throw ModelError naming the element: missing joint, non-positive mass, inertia not positive
    definite, joint limits outside (0, 2 pi), a centre of mass off the home x axis.
    """
    from urdf_parser_py.urdf import URDF  # PyPI urdf_parser_py (scripts/pydeps.sh)

    text = urdf
    if not urdf.lstrip().startswith("<"):
        with open(urdf, "r", encoding="utf-8") as f:
            text = f.read()
    try:
        robot = URDF.from_xml_string(text)
    except Exception as e:  # urdf_parser_py raises assorted types
        raise ModelError(f"robot description does not parse as URDF: {e}") from e

    arm1_name, arm2_name, free_name = joint_names
    jf = _joint(robot, free_name, ("continuous", "revolute"))
    ja = [_joint(robot, arm1_name, ("revolute",)), _joint(robot, arm2_name, ("revolute",))]
    middle = jf.child
    for j in ja:
        if j.parent != middle:
            raise ModelError(f"joint '{j.name}': parent is '{j.parent}' but must be '{middle}'")

    limits: Dict[str, JointLimits] = {}
    for j in ja:
        lim = j.limit
        if lim is None:
            raise ModelError(f"joint '{j.name}': <limit> is missing")
        lo, hi = float(lim.lower), float(lim.upper)
        if not (0.0 < lo < hi < 2.0 * math.pi):
            raise ModelError(
                f'joint \'{j.name}\': <limit lower="{lo}" upper="{hi}"> must satisfy '
                f"0 < lower < upper < 2 pi (the memo's angles from the folded home)"
            )
        if not (float(lim.velocity) > 0.0 and float(lim.effort) > 0.0):
            raise ModelError(f"joint '{j.name}': <limit velocity/effort> must be > 0")
        limits[j.name] = JointLimits(lo, hi, float(lim.velocity), float(lim.effort))

    dyn = jf.dynamics
    fr = float(dyn.friction or 0.0) if dyn is not None else 0.0
    da = float(dyn.damping or 0.0) if dyn is not None else 0.0
    if not (fr >= 0.0 and da >= 0.0 and math.isfinite(fr) and math.isfinite(da)):
        raise ModelError(f'joint \'{free_name}\': <dynamics friction="{fr}" damping="{da}"> must be >= 0')

    def planar(name: str, R: np.ndarray, p: np.ndarray, pivot: np.ndarray) -> PlanarBody:
        m, c, I = _lump(robot, name)
        com = R @ c  # in the middle frame at home, relative to the body's pivot
        Iw = R @ I @ R.T
        return PlanarBody(name, m, com[:2].copy(), float(Iw[2, 2]), pivot[:2].copy())

    mid = planar(middle, np.eye(3), np.zeros(3), np.zeros(3))
    arms = []
    for j in ja:
        xyz, R = _origin(j)
        _check_planar(R, f"joint '{j.name}'")
        arms.append(planar(j.child, R, xyz, xyz))
    for b in (mid, *arms):
        for label, v in (("centre of mass", b.com), ("pivot", b.pivot)):
            if abs(v[1]) > _COLLINEAR_TOL:
                raise ModelError(
                    f"link '{b.name}': {label} at y = {v[1]:.3g} m off the home x axis; the planar "
                    f"model (memo App. C) needs every centre of mass on it at home"
                )
    return Rig(arms[0], mid, arms[1], limits, FreeJointDynamics(fr, da), tuple(joint_names))


# --------------------------------------------------------------------------------------------
# k_ij (derivation: doc/model.md)


def inertia_coefficients(rig: Rig, mode: str = "pinned") -> KCoefficients:
    """The k_ij of Prop. 2 for the rig pinned on its free joint or floating freely.

    pinned: T = 1/2 sum_i (I_i th_i'^2 + m_i |x_i'|^2), body 2 turning about the pivot:
        k11 = I1 + m1 |d1|^2,  k33 = I3 + m3 |d3|^2,  k22 = I2 + m2 |c2|^2 + m1 |r1|^2 + m3 |r3|^2
        k12 = m1 r1.d1,  k23 = m3 r3.d3,  k13 = 0
    free (zero linear momentum, eps_ij = m_i m_j / m, memo App. A):
        k11 = I1 + (e12 + e13) |d1|^2,  k33 = I3 + (e23 + e13) |d3|^2
        k22 = I2 + e12 |r1 - c2|^2 + e23 |r3 - c2|^2 + e13 |z|^2,   z = r1 - r3  (eq. 2.2)
        k12 = d1.(e12 (r1 - c2) + e13 z),  k23 = d3.(e23 (r3 - c2) - e13 z),  k13 = -e13 d1.d3
    with r_i the arm pivots, d_i the arms' centres of mass from their pivots and c2 the middle
    body's centre of mass, all at home in the middle body's frame.
    """
    if mode not in MODES:
        raise ModelError(f"inertia mode '{mode}' unknown; use one of {MODES}")
    b1, b2, b3 = rig.arm1, rig.middle, rig.arm2
    r1, r3, d1, d3, c2 = b1.pivot, b3.pivot, b1.com, b3.com, b2.com
    m1, m2, m3 = b1.mass, b2.mass, b3.mass
    if mode == "pinned":
        return KCoefficients(
            k11=b1.izz + m1 * d1 @ d1,
            k12=m1 * r1 @ d1,
            k13=0.0,
            k22=b2.izz + m2 * c2 @ c2 + m1 * r1 @ r1 + m3 * r3 @ r3,
            k23=m3 * r3 @ d3,
            k33=b3.izz + m3 * d3 @ d3,
            source="urdf:pinned",
        )
    m = m1 + m2 + m3
    e12, e13, e23 = m1 * m2 / m, m1 * m3 / m, m2 * m3 / m
    z = r1 - r3
    return KCoefficients(
        k11=b1.izz + (e12 + e13) * d1 @ d1,
        k12=d1 @ (e12 * (r1 - c2) + e13 * z),
        k13=-e13 * d1 @ d3,
        k22=b2.izz + e12 * (r1 - c2) @ (r1 - c2) + e23 * (r3 - c2) @ (r3 - c2) + e13 * z @ z,
        k23=d3 @ (e23 * (r3 - c2) - e13 * z),
        k33=b3.izz + (e23 + e13) * d3 @ d3,
        source="urdf:free",
    )


def k_from_mapping(values: Dict[str, float], source: str = "override") -> KCoefficients:
    """k_ij given directly (e.g. the memo's printed parameter set, config/memo_*.yaml)."""
    keys = ("k11", "k12", "k13", "k22", "k23", "k33")
    missing = [k for k in keys if k not in values]
    if missing:
        raise ModelError(f"k_ij override lacks {missing}")
    vals = {k: float(values[k]) for k in keys}
    bad = [k for k, v in vals.items() if not math.isfinite(v)]
    if bad:
        raise ModelError(f"k_ij override: {bad} not finite")
    k = KCoefficients(**vals, source=source)
    # the mass matrix must be positive definite at every shape (sampled)
    for p1 in np.linspace(0, 2 * math.pi, 25):
        for p2 in np.linspace(0, 2 * math.pi, 25):
            if np.linalg.eigvalsh(k.mass_matrix(p1, p2)).min() <= 0:
                raise ModelError(
                    f"k_ij override ({source}): mass matrix not positive definite at psi = ({p1:.3f}, {p2:.3f})"
                )
    return k


def load_k(urdf: Optional[str] = None, mode: str = "pinned", override: Optional[str] = None) -> KCoefficients:
    """Convenience: k_ij from a URDF (mode pinned/free) or from a YAML override file."""
    if override:
        import yaml

        with open(override, "r", encoding="utf-8") as f:
            data = yaml.safe_load(f)
        return k_from_mapping(data.get("k", data), source=f"override:{override}")
    if urdf is None:
        raise ModelError("load_k needs a URDF or an override file")
    return inertia_coefficients(load_rig(urdf), mode)
