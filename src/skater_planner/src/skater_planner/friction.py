"""Friction-aware prediction and planning for the rig (ROS-free).

The frictionless planner predicts psi3 from the geometric phase alone (eq. 3.3): with no torque
on the free joint the angular momentum about the pivot stays zero and psi3 follows the shape.
On the rig the free joint has Coulomb friction with stiction, viscous damping, a tether spring
and a slightly tilted shaft (skater_sim doc/sim.md), and then the momentum
    p = a1 psi1' + (a1 + a2 + a3) psi3' + a3 psi2'          (Prop. 2; p = 0 without friction)
changes at the rate of those torques,
    p' = -tau_c sign(psi3') - c psi3' - k_t (psi3 - psi3_n) + tau_tilt,
    tau_tilt = g sin(alpha) (X x d)_z,  X = sum_i m_i x_i (world),  d = downhill direction,
and psi3' = (p - a1 psi1' - a3 psi2') / (a1 + a2 + a3).  While the body sticks (Karnopp: |psi3'|
under stick_velocity) psi3' = 0 and p = a1 psi1' + a3 psi2', which needs the friction torque
(d/dt)(a1 psi1' + a3 psi2') + dV/dpsi3; it sticks while that is at most the break-away torque.

`BodyModel.simulate` integrates this one-degree-of-freedom system with the arms following the
script exactly (the driver's loops track to a few mrad), through the script and on until the
body has stopped after it.  `FrictionAwarePlanner` wraps the geometric planner: it asks it for
the target plus an offset and solves for the offset (secant on the simulated final psi3) so that
the simulated, not the geometric, final psi3 is the target; the script keeps the planner's shape
and limits, only the loops' phase changes.  The prediction it reports is the simulated one.

Parameters: `FreeJointParams`, named as skater_sim's `~physics/...` keys; `from_mapping` reads
them from a dict such as the one the sim node publishes under `~effective_physics` (the
simulator's own model) or one identified on a rig.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from .planner import Plan, PlanError, Planner

#: skater_sim physics keys -> FreeJointParams fields
PARAM_KEYS = {
    "free_joint/coulomb_torque": "coulomb_torque",
    "free_joint/static_torque": "static_torque",
    "free_joint/stick_velocity": "stick_velocity",
    "free_joint/damping": "damping",
    "free_joint/tether_stiffness": "tether_stiffness",
    "free_joint/tether_neutral": "tether_neutral",
    "free_joint/tilt_angle": "tilt_angle",
    "free_joint/tilt_direction": "tilt_direction",
    "motor/rotor_inertia": "rotor_inertia",
    "gravity": "gravity",
}

# (min, max) of each field, as skater_sim's PhysicsConfig::validate
_RANGES = {
    "coulomb_torque": (0.0, 1.0, "N m"),
    "static_torque": (0.0, 1.0, "N m"),
    "stick_velocity": (1e-12, 1.0, "rad/s"),
    "damping": (0.0, 1.0, "N m s/rad"),
    "tether_stiffness": (0.0, 1.0, "N m/rad"),
    "tether_neutral": (-1e4, 1e4, "rad"),
    "tilt_angle": (0.0, 0.2, "rad"),
    "tilt_direction": (-2 * math.pi, 2 * math.pi, "rad"),
    "rotor_inertia": (0.0, 1e-3, "kg m^2"),
    "gravity": (0.0, 20.0, "m/s^2"),
}


@dataclass
class FreeJointParams:
    """Torques on the free joint and the rotor inertia (all zero: the memo's ideal rig)."""

    coulomb_torque: float = 0.0   #: kinetic Coulomb friction [N m]
    static_torque: float = 0.0    #: break-away torque [N m], >= coulomb_torque
    stick_velocity: float = 1e-3  #: |psi3'| below this may stick [rad/s]
    damping: float = 0.0          #: viscous [N m s/rad]
    tether_stiffness: float = 0.0  #: [N m/rad] on the total winding
    tether_neutral: float = 0.0   #: winding of zero tether torque [rad]
    tilt_angle: float = 0.0       #: shaft tilt [rad]
    tilt_direction: float = 0.0   #: world azimuth of downhill [rad]
    rotor_inertia: float = 0.0    #: each motor's rotor, turning with its arm [kg m^2]
    gravity: float = 9.81         #: [m/s^2]

    def validate(self) -> "FreeJointParams":
        """@throw PlanError naming the key, the value and the allowed range."""
        keys = {v: k for k, v in PARAM_KEYS.items()}
        for f in fields(self):
            v = getattr(self, f.name)
            lo, hi, unit = _RANGES[f.name]
            if not isinstance(v, (int, float)) or not math.isfinite(v) or not (lo <= v <= hi):
                raise PlanError(f"friction parameter '{keys[f.name]}' = {v!r} must be in [{lo:g}, {hi:g}] {unit}")
        if self.static_torque < self.coulomb_torque:
            raise PlanError(f"friction parameter 'free_joint/static_torque' = {self.static_torque!r} must be at least "
                            f"'free_joint/coulomb_torque' = {self.coulomb_torque!r} N m")
        return self

    @staticmethod
    def from_mapping(m: Mapping[str, float], strict: bool = True) -> "FreeJointParams":
        """From skater_sim-style keys ('free_joint/coulomb_torque', ...; nested dicts are
        flattened).  strict: an unknown key is an error (the other sim keys are ignored when not)."""
        flat: Dict[str, object] = {}

        def walk(prefix, v):
            if isinstance(v, Mapping):
                for k2, v2 in v.items():
                    walk(f"{prefix}/{k2}" if prefix else str(k2), v2)
            else:
                flat[prefix] = v

        walk("", m)
        p = FreeJointParams()
        for k, v in flat.items():
            if k not in PARAM_KEYS:
                if strict:
                    raise PlanError(f"friction parameter '{k}' unknown; known: {sorted(PARAM_KEYS)}")
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise PlanError(f"friction parameter '{k}' = {v!r} must be a number")
            setattr(p, PARAM_KEYS[k], float(v))
        return p.validate()

    def as_mapping(self) -> Dict[str, float]:
        return {k: float(getattr(self, f)) for k, f in PARAM_KEYS.items()}


@dataclass
class BodyPrediction:
    """psi3 over a script and after it (the body coasting to rest)."""

    t: np.ndarray       #: [s] from the script start (grid of the integration)
    psi3: np.ndarray    #: [rad]
    momentum: np.ndarray  #: p about the pivot [N m s]
    duration: float     #: script duration [s]
    settle_time: float  #: after the script until the body stuck [s] (inf: still moving at the cap)
    friction_impulse: float  #: integral of the friction torque [N m s]

    @property
    def final_psi3(self) -> float:
        return float(self.psi3[-1])

    def at(self, t) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=float), self.t, self.psi3)


class BodyModel:
    """The free joint's equation of motion for prescribed arm motions (module docstring)."""

    def __init__(self, k, rig, params: FreeJointParams, step: float = 2e-4) -> None:
        """k: pinned skater_description KCoefficients; rig: skater_description Rig (masses and
        centres of mass for the tilt torque); step: integration step [s]."""
        self.params = params.validate()
        if not (1e-6 <= step <= 5e-3):
            raise PlanError(f"integration step = {step!r} s must be in [1e-6, 5e-3] s")
        self.step = float(step)
        jr = params.rotor_inertia
        # direct drive: each rotor turns with its arm (as skater_sim's RigDynamics)
        self.k = dataclasses.replace(k, k11=k.k11 + jr, k22=k.k22 - 2 * jr, k33=k.k33 + jr)
        self.rig = rig

    def a(self, p1, p2):
        """(a1, a2, a3) of Prop. 2 with the rotors [kg m^2]."""
        return self.k.a(p1, p2)

    def mass_moment(self, p1, p2):
        """sum_i m_i x_i in the middle body's frame (2, M) [kg m] (Rig.mass_moment)."""
        return self.rig.mass_moment(np.atleast_1d(p1), np.atleast_1d(p2))

    def simulate(self, script, psi3_0: float = 0.0, momentum_0: float = 0.0, max_settle: float = 30.0) -> BodyPrediction:
        """psi3 while the arms run `script` (skater_planner Script: eval(t) -> pos, vel, acc)
        from rest at psi3_0 (or with momentum_0), then with the arms held at the end until the
        body sticks (at most max_settle s)."""
        par, h = self.params, self.step
        T = float(script.duration)
        n = max(1, int(math.ceil(T / h)))
        ts = np.linspace(0.0, T, n + 1)
        pos, vel, _ = script.eval(ts)
        a1, a2, a3 = self.a(pos[0], pos[1])
        inertia = a1 + a2 + a3
        arm = a1 * vel[0] + a3 * vel[1]  # a1 psi1' + a3 psi2'
        X = self.mass_moment(pos[0], pos[1])
        # hold: arms at rest at the end shape
        a1e, a2e, a3e = self.a(pos[0, -1], pos[1, -1])
        Xe = X[:, -1]
        gs = par.gravity * math.sin(par.tilt_angle)
        dx, dy = math.cos(par.tilt_direction), math.sin(par.tilt_direction)
        tc, ts_, c, vs = par.coulomb_torque, par.static_torque, par.damping, par.stick_velocity
        kt, qn = par.tether_stiffness, par.tether_neutral
        has_tilt = gs > 0.0

        def tilt(psi3, xm, ym):
            if not has_tilt:
                return 0.0
            cs, sn = math.cos(psi3), math.sin(psi3)
            wx, wy = cs * xm - sn * ym, sn * xm + cs * ym  # world
            return gs * (wx * dy - wy * dx)

        psi, p = float(psi3_0), float(momentum_0)
        i0 = float(inertia[0])
        stuck = abs((p - arm[0]) / i0) < vs
        out_psi = np.empty(n + 1)
        out_p = np.empty(n + 1)
        out_psi[0], out_p[0] = psi, p
        impulse = 0.0
        arm_l, inertia_l, Xx, Xy = arm.tolist(), inertia.tolist(), X[0].tolist(), X[1].tolist()

        def advance(psi, p, stuck, L0, L1, I0, I1, xm, ym, dt):
            """One step; returns psi, p, stuck, friction impulse."""
            Im = 0.5 * (I0 + I1)
            Lm = 0.5 * (L0 + L1)
            w0 = (p - L0) / I0
            pm = psi + 0.5 * dt * w0  # potential forces at the predicted midpoint (2nd order)
            ext = -kt * (pm - qn) + tilt(pm, xm, ym)
            tried = False
            if stuck or abs(w0) < vs:
                tried = True
                lam = (L1 - p) - ext * dt  # friction impulse that keeps psi3' = 0 over the step
                if abs(lam) <= dt * ts_:
                    return psi, L1, True, lam
                d = -1.0 if lam > 0 else 1.0  # breaks away the way the other torques push
            else:
                d = 1.0 if w0 > 0 else -1.0
            # slip with kinetic friction -tc d; damping implicit (midpoint)
            # p1 = p + dt (ext - tc d - c ((p + p1)/2 - Lm) / Im)
            g = 0.5 * c * dt / Im
            p1 = (p + dt * (ext - tc * d) - g * (p - 2.0 * Lm)) / (1.0 + g)
            w1 = (p1 - L1) / I1
            if w1 * d < 0.0 and not tried:
                # kinetic friction would reverse the motion: it stops within this step
                lam = (L1 - p) - ext * dt
                if abs(lam) <= dt * ts_:
                    return psi, L1, True, lam  # as skater_sim: the stuck step has no increment
            wm = (0.5 * (p + p1) - Lm) / Im
            return psi + dt * wm, p1, False, -tc * d * dt

        for k in range(n):
            dt = ts[k + 1] - ts[k]
            psi, p, stuck, imp = advance(psi, p, stuck, arm_l[k], arm_l[k + 1], inertia_l[k], inertia_l[k + 1],
                                         0.5 * (Xx[k] + Xx[k + 1]), 0.5 * (Xy[k] + Xy[k + 1]), dt)
            impulse += imp
            out_psi[k + 1], out_p[k + 1] = psi, p
        # coast with the arms held until the body sticks
        Ie = float(a1e + a2e + a3e)
        extra_t, extra_psi, extra_p = [], [], []
        t, settle = T, math.inf
        m = int(math.ceil(max_settle / h))
        run = 0
        for j in range(m):
            psi, p, stuck, imp = advance(psi, p, stuck, 0.0, 0.0, Ie, Ie, float(Xe[0]), float(Xe[1]), h)
            impulse += imp
            t += h
            extra_t.append(t)
            extra_psi.append(psi)
            extra_p.append(p)
            run = run + 1 if stuck else 0
            if run >= 2:  # stuck with the arms at rest: stays stuck
                settle = t - T
                break
            if ts_ == 0.0 and abs(p) < 1e-15 and kt == 0.0 and not has_tilt:
                settle = t - T  # no friction to stick, nothing left to move it: at rest
                break
        return BodyPrediction(np.concatenate([ts, extra_t]), np.concatenate([out_psi, extra_psi]),
                              np.concatenate([out_p, extra_p]), T, settle, impulse)


class FrictionAwarePlanner:
    """The geometric planner with its loops' phase solved against `BodyModel` (module doc)."""

    def __init__(self, planner: Planner, body: BodyModel, tolerance: float = 5e-5, max_iterations: int = 10) -> None:
        if not (1e-9 <= tolerance <= 1e-2):
            raise PlanError(f"friction-aware tolerance = {tolerance!r} rad must be in [1e-9, 1e-2] rad")
        if not (isinstance(max_iterations, int) and 1 <= max_iterations <= 50):
            raise PlanError(f"friction-aware max_iterations = {max_iterations!r} must be an integer in [1, 50]")
        self.planner, self.body = planner, body
        self.tolerance, self.max_iterations = tolerance, max_iterations

    @property
    def system(self):
        return self.planner.system

    @property
    def config(self):
        return self.planner.config

    def _attach(self, plan: Plan, pred: BodyPrediction, goal: float, iters: int, offset: float) -> Plan:
        plan.prediction = pred
        plan.target_psi3 = goal
        plan.model = (plan.model or "pinned") + "+friction"
        plan.friction_iterations = iters
        plan.friction_offset = offset
        return plan

    def plan_reorient(self, start: Sequence[float], target_psi3: float, target_shape=None, method: Optional[str] = None,
                      relative: bool = False) -> Plan:
        """As Planner.plan_reorient, but the friction model's final psi3 (after the body comes to
        rest) is the target.  @throw PlanError as the planner, or when the solve fails."""
        base = self.planner.plan_reorient(start, target_psi3, target_shape, method, relative)
        goal = base.target_psi3
        psi30 = base.script.start_psi3
        pred = self.body.simulate(base.script, psi30)
        if base.loop_count == 0 or not math.isfinite(goal):
            return self._attach(base, pred, goal, 0, 0.0)
        # f(offset) = simulated final - goal, planning the absolute target goal + offset
        best = (abs(pred.final_psi3 - goal), base, pred, 0.0)
        x0, f0 = 0.0, pred.final_psi3 - goal
        x1 = -f0
        it = 0
        while best[0] > self.tolerance and it < self.max_iterations:
            it += 1
            try:
                # the same way round as the base plan (goal is its unwrapped target)
                # and with the base plan's loop count: the phase is then continuous in the offset
                plan = self.planner.plan_reorient(start, goal + x1, target_shape, method, relative=False,
                                                  shorter_way=False, loop_count=base.loop_count)
            except PlanError:
                x1 = 0.5 * (x0 + x1)  # too far (a loop too large): step back
                continue
            pr = self.body.simulate(plan.script, psi30)
            f1 = pr.final_psi3 - goal
            if abs(f1) < best[0]:
                best = (abs(f1), plan, pr, x1)
            if f1 == f0:
                break
            x0, f0, x1 = x1, f1, x1 - f1 * (x1 - x0) / (f1 - f0)
            if abs(x1) > 0.5 * math.pi:  # a friction offset is never this large: keep the step sane
                x1 = math.copysign(0.5 * math.pi, x1)
        err, plan, pr, off = best
        limit = 10 * self.tolerance
        if err > limit:
            raise PlanError(f"friction-aware planning did not converge: simulated final psi3 misses the target by "
                            f"{err:.3g} rad after {it} iterations (accepted up to {limit:g} rad = 10 x tolerance)")
        plan.target_psi3 = goal
        return self._attach(plan, pr, goal, it, off)

    def plan_correction(self, measured: Sequence[float], target_psi3: float, target_shape=None,
                        method: Optional[str] = None) -> Plan:
        plan = self.plan_reorient(measured, target_psi3, target_shape, method)
        plan.method = "correction"
        return plan

    def plan_move(self, start, shape) -> Plan:
        plan = self.planner.plan_move(start, shape)
        return self._attach(plan, self.body.simulate(plan.script, plan.script.start_psi3), math.nan, 0, 0.0)
