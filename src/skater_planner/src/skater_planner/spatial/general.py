"""The general three-body planner (memo §5.2-5.3, five steps) and its independent verification.

State: body-2 attitude R2 and the shoulder rotations S1 = R2^T R1, S3 = R2^T R3 (see model.py).
  Step 1  geodesic shape path (constant shoulder rates) from the start shape to the target shape;
          integrate R2 along it: the attitude error E = R2_target R2^T remains (six dims fixed).
  Step 2  geodesic to the fully extended configuration (S1 = S3 = I); the body turns by G.
  Step 3  planar-skater manoeuvres about body axes nA, nB perpendicular to b0 (exact planar
          restrictions, §5.2) taking R2 b0 onto the target's projection on Sh2 = S^2.
  Step 4  the three satellite-style arcs (§5.1.2): Rot(nA, pi/2) Rot(nB, tau) Rot(nA, -pi/2)
          = Rot(b0, tau) removes the twist about b0.
  Step 5  retrace step 2 (the body turns by G^-1).
Steps 3-4 must realise X = G^T R2a^T R2_target G in the extended configuration (R2a: after step 1).
method 'euler' replaces steps 3-4 by X = Rot(nA, a) Rot(nB, b) Rot(nA, c) (three manoeuvres).

Each segment of a plan is stored uniformly: for shoulder i in (1, 3)
    S_i(s) = P_i exp(h_i(s) (v_i x)),   h_i(s) = al + be s + ga cos(2 pi s) + de sin(2 pi s),
    u_i(s) = h_i'(s) v_i  (rate per unit s), s in [0, 1], duration T (constant joint speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from .model import ThreeBodyModel
from .planar import PlanarLoops
from .so3 import SpatialError, check_rotation, expm, geodesic_distance, logm, magnus4, magnus4_nodes, rot

TWO_PI = 2.0 * math.pi


@dataclass
class Segment:
    P: np.ndarray  #: (2, 3, 3)
    v: np.ndarray  #: (2, 3) unit axes
    c: np.ndarray  #: (2, 4) coefficients al, be, ga, de
    T: float  #: [s]
    step: int
    label: str
    length: float  #: joint-space path length [rad]
    script: object = None  #: issue-3 script segment (planar, about axis v[0]) instead of h(s)
    effort: float = math.nan  #: int |u1|^2 + |u2|^2 dt [rad^2/s]

    def __post_init__(self):
        if math.isnan(self.effort):
            self.effort = self.length**2 / self.T if self.T > 0 else 0.0

    def shapes_rates(self, s: np.ndarray):
        """S (K, 2, 3, 3) and u = dS/ds rates (K, 2, 3) at parameters s (K,) in [0, 1]."""
        s = np.asarray(s, float)
        if self.script is None:
            S = segment_shapes(self.P[None], self.v[None], self.c[None], s[:, None])
            u = _dh(self.c[None], s[:, None])[..., None] * self.v[None]
            return S, u
        p, v, _ = self.script.eval(s * self.T)
        n = self.v[0]
        S = np.stack([rot(n, p[0]), rot(n, p[1])], 1)
        u = (np.asarray(v).T * self.T)[..., None] * n
        return S, u


@dataclass
class GeneralPlan:
    segments: List[Segment]
    predicted_R2: np.ndarray  #: attitude the plan predicts at the end
    predicted_error: float  #: geodesic distance predicted_R2 <-> target [rad]
    manoeuvres: int  #: planar-skater manoeuvres (steps 3-4)
    loops: int  #: planar loops in total
    effort: float  #: int |u1|^2 + |u2|^2 dt [rad^2/s]
    method: str
    target: Tuple[np.ndarray, np.ndarray, np.ndarray] = field(default=None)

    @property
    def duration(self) -> float:
        return float(sum(s.T for s in self.segments))

    def arrays(self, pad_to: Optional[int] = None):
        """Stacked segment arrays (P, v, c, T), zero-padded (no motion) to pad_to segments."""
        S = len(self.segments)
        n = pad_to or S
        P = np.broadcast_to(np.eye(3), (n, 2, 3, 3)).copy()
        v = np.zeros((n, 2, 3))
        v[..., 2] = 1.0
        c = np.zeros((n, 2, 4))
        T = np.zeros(n)
        for j, s in enumerate(self.segments):
            P[j], v[j], c[j], T[j] = s.P, s.v, s.c, s.T
        return P, v, c, T


def _h(c, s):
    w = TWO_PI * s
    return c[..., 0] + c[..., 1] * s + c[..., 2] * np.cos(w) + c[..., 3] * np.sin(w)


def _dh(c, s):
    w = TWO_PI * s
    return c[..., 1] + TWO_PI * (-c[..., 2] * np.sin(w) + c[..., 3] * np.cos(w))


def segment_shapes(seg_P, seg_v, seg_c, s):
    """S_i(s) for stacked segments (..., 2, ...) at a scalar or broadcast s."""
    h = _h(seg_c, s)
    return seg_P @ expm(seg_v * h[..., None])


def _geodesic_segment(
    Sa: Tuple[np.ndarray, np.ndarray], Sb: Tuple[np.ndarray, np.ndarray], step: int, label: str, speed: float
) -> Segment:
    P, v, c = np.zeros((2, 3, 3)), np.zeros((2, 3)), np.zeros((2, 4))
    L2 = 0.0
    for i in range(2):
        w = logm(Sa[i].T @ Sb[i])
        a = float(np.linalg.norm(w))
        P[i] = Sa[i]
        v[i] = w / a if a > 0 else np.array([0.0, 0.0, 1.0])
        c[i, 1] = a
        L2 += a * a
    L = math.sqrt(L2)
    return Segment(P, v, c, L / speed, step, label, L)


class GeneralPlanner:
    """Five-step planner for a ThreeBodyModel (cached planar loop data per axis)."""

    def __init__(
        self, model: ThreeBodyModel, speed: float = 1.0, margin: float = 0.05, steps: int = 256, planar: str = "local"
    ):
        if not (math.isfinite(speed) and speed > 0):
            raise SpatialError(f"speed = {speed!r} rad/s must be finite and > 0")
        self.model = model
        self.speed = float(speed)
        self.steps = int(steps)
        model.check()
        self.b0 = model.b0
        self.nA, self.nB = model.planar_axes()
        psi_max = model.limits.max_angle - margin
        if psi_max <= 0:
            raise SpatialError(
                f"limits.shoulder_max_angle = {model.limits.max_angle} leaves no room for loops with margin {margin}"
            )
        self.loops = {
            "A": PlanarLoops(model.planar_k(self.nA), psi_max),
            "B": PlanarLoops(model.planar_k(self.nB), psi_max),
        }
        if planar not in ("local", "issue3"):
            raise SpatialError(
                f"planar = {planar!r}: use 'local' (circles of planar.py) or 'issue3' (skater_planner.planner scripts)"
            )
        self.planar = planar
        if planar == "issue3":
            from skater_planner.planner import Planner, PlannerConfig

            lim = model.limits.max_angle
            cfg = PlannerConfig(lower=(-lim, -lim), upper=(lim, lim), margin=margin, max_velocity=speed).validate()
            self.issue3 = {a: Planner(pl.system, cfg, model=f"{model.name}:planar_{a}") for a, pl in self.loops.items()}

    # ------------------------------------------------------------------ helpers
    def _check_shape(self, S, name):
        S = check_rotation(S, name)
        ang = float(np.linalg.norm(logm(S)))
        lim = self.model.limits.max_angle
        if ang > lim:
            raise SpatialError(
                f"{name}: shoulder rotation {ang:.6g} rad exceeds the joint limit "
                f"limits.shoulder_max_angle = {lim:g} rad"
            )
        return S

    @staticmethod
    def _max_angle(seg: Segment, samples: int = 65) -> float:
        S = segment_shapes(seg.P[None], seg.v[None], seg.c[None], np.linspace(0, 1, samples)[:, None])
        return float(np.linalg.norm(logm(S), axis=-1).max())

    def _integrate_R2(self, R2, seg: Segment, steps: int) -> np.ndarray:
        """R2 along one segment with w2 from eq. 2.3 (the planner's own prediction).

        The shapes are known in closed form along the segment, so w2 depends on s only and the
        fourth-order Magnus method applies (all w2 evaluated in one vectorised call)."""
        s = magnus4_nodes(0.0, 1.0, steps)
        S = segment_shapes(seg.P[None], seg.v[None], seg.c[None], s[:, None])
        u = _dh(seg.c[None], s[:, None])[..., None] * seg.v[None]
        w2 = self.model.omega2(S[:, 0], S[:, 1], u[:, 0], u[:, 1])
        return magnus4(R2, w2, 0.0, 1.0)

    def _manoeuvre_issue3(self, axis: str, phi: float, step: int, label: str):
        """The same manoeuvre as a smooth timed script of the issue-3 planner (memo §3.3)."""
        n = self.nA if axis == "A" else self.nB
        if abs(phi) < 1e-15:
            return [], 0.0, 0
        plan = self.issue3[axis].plan_reorient((0.0, 0.0, 0.0), phi, target_shape=(0.0, 0.0))
        segs = []
        P = np.broadcast_to(np.eye(3), (2, 3, 3)).copy()
        v = np.stack([n, n])
        for sc in plan.script.segments:
            t = np.linspace(0.0, sc.duration, 401)
            _, vel, _ = sc.eval(t)
            sp = np.sum(np.asarray(vel) ** 2, 0)
            length = float(np.trapz(np.sqrt(sp), t))
            segs.append(
                Segment(
                    P,
                    v,
                    np.zeros((2, 4)),
                    float(sc.duration),
                    step,
                    f"{label}: {sc.kind}",
                    length,
                    script=sc,
                    effort=float(np.trapz(sp, t)),
                )
            )
        return segs, float(plan.predicted_final_psi3), int(plan.loop_count)

    def _manoeuvre(self, axis: str, phi: float, step: int, label: str):
        """Segments of one planar manoeuvre about nA/nB turning the system by phi (body frame)."""
        pl = self.loops[axis]
        n = self.nA if axis == "A" else self.nB
        man = pl.plan(phi)
        segs: List[Segment] = []
        if man.n_loops == 0:
            return segs, man
        P = np.broadcast_to(np.eye(3), (2, 3, 3)).copy()
        v = np.stack([n, n])
        start = man.centre + np.array([man.rho, 0.0])
        L = float(np.linalg.norm(start))
        c = np.zeros((2, 4))
        c[:, 1] = start
        segs.append(Segment(P, v, c, L / self.speed, step, f"{label}: transfer out", L))
        cl = np.zeros((2, 4))
        cl[0, 0], cl[0, 2] = man.centre[0], man.rho
        cl[1, 0], cl[1, 3] = man.centre[1], man.direction * man.rho
        Ll = TWO_PI * man.rho
        for j in range(man.n_loops):
            segs.append(Segment(P, v, cl, Ll / self.speed, step, f"{label}: loop {j + 1}/{man.n_loops}", Ll))
        cb = np.zeros((2, 4))
        cb[:, 0], cb[:, 1] = start, -start
        segs.append(Segment(P, v, cb, L / self.speed, step, f"{label}: transfer back", L))
        return segs, man

    #: decompose() may leave out a manoeuvre (or the twist arcs of step 4) when the rotation it
    #: would add is this small [rad]; the plan then misses X by at most this (predicted_error).
    SNAP_TOL = 1e-10

    def decompose(self, X: np.ndarray, method: str) -> List[Tuple[str, float, int, str]]:
        """Planar rotations (axis 'A'/'B', angle, step, label) whose product is X (body frame).

        memo: X = Rot(nA, alpha) Rot(nB, beta) Rot(b0, tau), step 4 realising Rot(b0, tau) by
        three arcs.  At beta = +-pi/2 (X b0 = +-nA) only alpha -+ tau is defined: alpha from
        atan2 of the two vanishing components of X b0 would be rounding noise, and step 4 would
        then undo it (5 manoeuvres where one suffices).  So the decomposition without step 4
        (tau = 0, alpha fitted to the whole of X) is taken whenever it reproduces X to SNAP_TOL,
        and angles below SNAP_TOL are dropped; beta comes from atan2 (asin loses half the digits
        near +-pi/2)."""
        nA, nB, b0 = self.nA, self.nB, self.b0
        Pm = np.stack([nA, nB, b0], 1)
        Y = Pm.T @ X @ Pm  # X in the (nA, nB, b0) frame
        if method == "memo":
            e1, e2, e3 = np.eye(3)
            q = Y[:, 2]  # X b0 in that frame
            beta = math.atan2(q[0], math.hypot(q[1], q[2]))
            alpha = math.atan2(-q[1], q[2])
            Z = rot(e2, beta).T @ rot(e1, alpha).T @ Y
            tau = math.atan2(Z[1, 0] - Z[0, 1], Z[0, 0] + Z[1, 1])
            # the same without the twist: Rot(e1, a) closest to Y Rot(e2, beta)^T
            M = Y @ rot(e2, beta).T
            a0 = math.atan2(M[2, 1] - M[1, 2], M[1, 1] + M[2, 2])
            cands = [
                [("A", a0, 3), ("B", beta, 3)],
                [("A", alpha, 3), ("B", beta, 3), ("A", math.pi / 2, 4), ("B", tau, 4), ("A", -math.pi / 2, 4)],
            ]
            labels = {3: {"A": "step 3: planar about nA", "B": "step 3: planar about nB"}}
            best = None
            for c in cands:
                if len(c) == 5 and abs(tau) <= self.SNAP_TOL:
                    c = c[:2]
                c = [m for m in c if abs(m[1]) > self.SNAP_TOL]
                R = np.eye(3)
                for axis, ang, _ in c:
                    R = R @ rot(e1 if axis == "A" else e2, ang)
                err = float(geodesic_distance(R, Y))
                if err <= self.SNAP_TOL and (best is None or len(c) < len(best)):
                    best = c
            if best is None:  # not reached: the exact decomposition reproduces X to rounding
                best = cands[1]
            out = []
            for axis, ang, step in best:
                if step == 3:
                    out.append((axis, ang, 3, labels[3][axis]))
                else:
                    out.append(
                        (
                            axis,
                            ang,
                            4,
                            "step 4: arc by the twist"
                            if axis == "B"
                            else "step 4: arc 90 deg"
                            if ang > 0
                            else "step 4: arc 90 deg back",
                        )
                    )
            return out
        if method == "euler":
            b = math.acos(max(-1.0, min(1.0, Y[0, 0])))
            if math.sin(b) > 1e-9:
                a = math.atan2(Y[1, 0], -Y[2, 0])
                cc = math.atan2(Y[0, 1], Y[0, 2])
            else:
                a = math.atan2(Y[2, 1], Y[1, 1]) if b < 1 else math.atan2(Y[2, 1], Y[1, 1])
                cc = 0.0
            return [
                ("A", a, 3, "euler: planar about nA"),
                ("B", b, 3, "euler: planar about nB"),
                ("A", cc, 4, "euler: planar about nA"),
            ]
        raise SpatialError(f"method = {method!r}: use 'memo' or 'euler'")

    # ------------------------------------------------------------------ the planner
    def plan(self, R2_start, S1_start, S3_start, R2_target, S1_target, S3_target, method: str = "memo") -> GeneralPlan:
        """Joint paths from (R2, S1, S3) to the target (memo §5.3). Rotations validated.
        @throw SpatialError naming a bad input (non-rotation, shape outside the joint limits)."""
        R2a = check_rotation(R2_start, "R2_start")
        Rt = check_rotation(R2_target, "R2_target")
        S0 = (self._check_shape(S1_start, "S1_start"), self._check_shape(S3_start, "S3_start"))
        St = (self._check_shape(S1_target, "S1_target"), self._check_shape(S3_target, "S3_target"))
        I3 = np.eye(3)
        segs: List[Segment] = []
        # step 1: one geodesic (constant rates) if it stays inside the limits, else two
        # geodesics through the home shape (the limit ball is not geodesically convex beyond
        # pi/2); always two slots, the second possibly motionless, to keep plans aligned
        s1 = _geodesic_segment(S0, St, 1, "step 1: shape to target shape", self.speed)
        if self._max_angle(s1) <= self.model.limits.max_angle:
            s1b = _geodesic_segment(St, St, 1, "step 1: (no second leg)", self.speed)
        else:
            s1 = _geodesic_segment(S0, (I3, I3), 1, "step 1a: shape via home", self.speed)
            s1b = _geodesic_segment((I3, I3), St, 1, "step 1b: home to target shape", self.speed)
        for sg in (s1, s1b):
            segs.append(sg)
            R2a = self._integrate_R2(R2a, sg, self.steps)  # after step 1: E = Rt R2a^T
        s2 = _geodesic_segment(St, (I3, I3), 2, "step 2: to fully extended", self.speed)
        segs.append(s2)
        R2b = self._integrate_R2(R2a, s2, self.steps)
        G = R2a.T @ R2b
        X = G.T @ R2a.T @ Rt @ G
        achieved = I3.copy()
        n_man = n_loops = 0
        for axis, ang, step, label in self.decompose(X, method):
            if self.planar == "issue3":
                ms, ach, nl = self._manoeuvre_issue3(axis, ang, step, label)
            else:
                ms, man = self._manoeuvre(axis, ang, step, label)
                ach, nl = man.achieved, man.n_loops
            segs += ms
            n = self.nA if axis == "A" else self.nB
            achieved = achieved @ rot(n, ach)
            if ms:
                n_man += 1
                n_loops += nl
        s5 = _geodesic_segment((I3, I3), St, 5, "step 5: retrace step 2", self.speed)
        segs.append(s5)
        pred = R2a @ G @ achieved @ G.T
        err = float(geodesic_distance(pred, Rt))
        effort = sum(s.effort for s in segs)
        return GeneralPlan(
            segs,
            pred,
            err,
            n_man,
            n_loops,
            effort,
            method if self.planar == "local" else f"{method}+issue3",
            (Rt, St[0], St[1]),
        )


# ---------------------------------------------------------------------- verification


def momentum_omega2(model: ThreeBodyModel, S1, S3, u1, u2) -> np.ndarray:
    """w2 solving the zero-momentum equation assembled from the 9x9 J of Prop. 1 (a second code
    path, independent of ThreeBodyModel.omega2):  T^T J T w2 = -T^T J (E1 u1 + E3 u2),
    T = [S1^T; I; S3^T] (w1 = S1^T w2 + u1, w3 = S3^T w2 + u2)."""
    Jm = model.J(S1, S3)
    eye = np.broadcast_to(np.eye(3), S1.shape)
    Tm = np.concatenate([np.swapaxes(S1, -1, -2), eye, np.swapaxes(S3, -1, -2)], axis=-2)
    L = np.swapaxes(Tm, -1, -2) @ Jm @ Tm
    uu = np.concatenate([u1, np.zeros_like(u1), u2], axis=-1)
    rhs = np.einsum("...ki,...k->...i", Tm, np.einsum("...ij,...j->...i", Jm, uu))
    return -np.linalg.solve(L, rhs[..., None])[..., 0]


def integrate_plans(model: ThreeBodyModel, R2_0, S1_0, S3_0, P, v, c, steps_geo: int = 64, steps_loop: int = 64):
    """Integrate the full 3-D kinematics (eq. 2.3) along stacked plans (N, nseg, ...).

    Independent of the planner: only the commanded shoulder rates u_i(s) = h_i'(s) v_i are used.
    The shoulders follow from the rates (S_i <- S_i exp((h_i(s) - h_i(0)) v_i x), the rotation
    about a fixed axis that a constant-axis rate produces), chained from the *start* state, never
    from the plan's stored shapes; w2 solves the momentum equation built from the 9x9 J
    (momentum_omega2); R2 is integrated by RKMK4 over every segment, loops included (the
    planner instead predicted loops with the planar reconstruction).
    Returns (R2, S1, S3) at the end.
    """
    N, nseg = c.shape[:2]
    R2 = np.array(R2_0, float)
    S = np.stack([np.array(S1_0, float), np.array(S3_0, float)], 1)  # (N, 2, 3, 3)
    for j in range(nseg):
        vj, cj = v[:, j], c[:, j]  # (N, 2, 3), (N, 2, 4)
        if not np.abs(cj[..., 1:]).max() > 0:
            continue
        n = steps_loop if np.abs(cj[..., 2:]).max() > 0 else steps_geo
        s = np.arange(2 * n + 1) / (2 * n)  # step nodes and midpoints
        dh = _h(cj[:, None], s[None, :, None]) - _h(cj, 0.0)[:, None]  # (N, K, 2)
        Sk = S[:, None] @ expm(vj[:, None] * dh[..., None])  # (N, K, 2, 3, 3)
        u = _dh(cj[:, None], s[None, :, None])[..., None] * vj[:, None]  # (N, K, 2, 3)
        w = momentum_omega2(model, Sk[:, :, 0], Sk[:, :, 1], u[:, :, 0], u[:, :, 1])  # (N, K, 3)
        for k in range(n):
            R2 = _rkmk4_nodes(R2, w[:, 2 * k], w[:, 2 * k + 1], w[:, 2 * k + 2], 1.0 / n)
        S = Sk[:, -1]
    return R2, S[:, 0], S[:, 1]


def integrate_segments(
    model: ThreeBodyModel, R2_0, S1_0, S3_0, segments: List[Segment], steps_per_rad: float = 40.0, min_steps: int = 64
):
    """integrate_plans for one plan whose segments may be issue-3 scripts (same method: shoulders
    propagated from the start state by the commanded rates' increments, w2 from the 9x9 J,
    RKMK4 on R2 with steps proportional to the segment's joint-path length)."""
    R2 = np.array(R2_0, float)
    S = np.stack([np.array(S1_0, float), np.array(S3_0, float)])
    for seg in segments:
        if seg.length <= 0:
            continue
        n = max(min_steps, int(math.ceil(steps_per_rad * seg.length)))
        s = np.arange(2 * n + 1) / (2 * n)
        Sk, u = seg.shapes_rates(s)
        # increments of the commanded motion applied to the propagated shoulders
        dS = np.swapaxes(Sk[:1], -1, -2) @ Sk
        Sk = S[None] @ dS
        w = momentum_omega2(model, Sk[:, 0], Sk[:, 1], u[:, 0], u[:, 1])
        for k in range(n):
            R2 = _rkmk4_nodes(R2, w[2 * k], w[2 * k + 1], w[2 * k + 2], 1.0 / n)
        S = Sk[-1]
    return R2, S[0], S[1]


def _rkmk4_nodes(R, w0, wm, w1, h):
    """RKMK4 step for dR/ds = R (w(s) x) with w known at s, s + h/2, s + h (see so3.rkmk4_step)."""
    from .so3 import dexpinv_neg

    k1 = w0
    k2 = dexpinv_neg(0.5 * h * k1, wm)
    k3 = dexpinv_neg(0.5 * h * k2, wm)
    k4 = dexpinv_neg(h * k3, w1)
    return R @ expm(h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4))


def stack_plans(plans: List[GeneralPlan]):
    """Stack plans into arrays (N, nseg, ...) with aligned slots: [step 1 (two), step 2, planar
    segments..., zero padding..., step 5], so every slot holds one kind of segment."""
    nmid = max(len(p.segments) - 4 for p in plans)
    out = []
    for p in plans:
        P, v, c, T = p.arrays()
        k = len(p.segments) - 4
        pad = nmid - k

        def padded(a, fill):
            z = np.broadcast_to(fill, (pad,) + a.shape[1:]) if pad else a[:0]
            return np.concatenate([a[: 3 + k], z, a[3 + k :]])

        vfill = np.zeros((2, 3))
        vfill[:, 2] = 1.0
        out.append(
            (
                padded(P, np.broadcast_to(np.eye(3), (2, 3, 3))),
                padded(v, vfill),
                padded(c, np.zeros((2, 4))),
                padded(T, 0.0),
            )
        )
    return tuple(np.stack([o[i] for o in out]) for i in range(4))


def verify_plans(model: ThreeBodyModel, starts, plans: List[GeneralPlan], **kw) -> Dict[str, np.ndarray]:
    """Attitude and shape errors [rad] of plans by integrate_plans; starts = (R2, S1, S3) batches."""
    if any(sg.script is not None for p in plans for sg in p.segments):
        out = [
            integrate_segments(model, starts[0][i], starts[1][i], starts[2][i], p.segments) for i, p in enumerate(plans)
        ]
        R2, S1, S3 = (np.stack([o[k] for o in out]) for k in range(3))
    else:
        P, v, c, _ = stack_plans(plans)
        R2, S1, S3 = integrate_plans(model, *starts, P, v, c, **kw)
    Rt = np.stack([p.target[0] for p in plans])
    S1t = np.stack([p.target[1] for p in plans])
    S3t = np.stack([p.target[2] for p in plans])
    return {
        "attitude": geodesic_distance(R2, Rt),
        "shape": np.maximum(geodesic_distance(S1, S1t), geodesic_distance(S3, S3t)),
        "R2": R2,
    }


def random_configs(model: ThreeBodyModel, n: int, rng: np.random.Generator, frac: float = 0.9):
    """n random (R2, S1, S3): Haar attitudes, shoulders uniform in angle up to frac * limit."""
    from .so3 import random_rotations

    R2 = random_rotations(n, rng)
    out = [R2]
    for _ in range(2):
        ax = rng.normal(size=(n, 3))
        ax /= np.linalg.norm(ax, axis=1, keepdims=True)
        ang = frac * model.limits.max_angle * rng.uniform(0, 1, size=n) ** (1 / 3)
        out.append(expm(ax * ang[:, None]))
    return tuple(out)


def sample_plan(model: ThreeBodyModel, plan: GeneralPlan, R2_start, dt: float = 0.05, steps_per_sample: int = 8):
    """Time samples of a plan: t [s], S1, S3, R2 (Magnus4 between samples, eq. 2.3).
    Every segment contributes its end point, so the last sample is the plan's end."""
    S0, _ = plan.segments[0].shapes_rates(np.zeros(1))
    ts, S1s, S3s, R2s = [0.0], [S0[0, 0]], [S0[0, 1]], [np.array(R2_start, float)]
    R2 = np.array(R2_start, float)
    t0 = 0.0
    for seg in plan.segments:
        if seg.T <= 0:
            continue
        n = max(1, int(math.ceil(seg.T / dt)))
        for k in range(n):
            s0, s1 = k / n, (k + 1) / n
            s = magnus4_nodes(s0, s1, steps_per_sample)
            Sk, u = seg.shapes_rates(s)
            w = model.omega2(Sk[:, 0], Sk[:, 1], u[:, 0], u[:, 1])
            R2 = magnus4(R2, w, s0, s1)
            Se, _ = seg.shapes_rates(np.array([s1]))
            ts.append(t0 + s1 * seg.T)
            S1s.append(Se[0, 0])
            S3s.append(Se[0, 1])
            R2s.append(R2)
        t0 += seg.T
    return np.array(ts), np.array(S1s), np.array(S3s), np.array(R2s)
