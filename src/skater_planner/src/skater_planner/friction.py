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

import copy
import ctypes
import math
from dataclasses import dataclass, field
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from .curves import Line
from .planner import Plan, PlanError, Planner
from .reconstruction import line_integral
from .script import Script, time_segment

#: the compiled step loop (src/body_loop.c, a shared library of this package, found on the
#: library path that the workspace's setup.bash sets): loaded on first use, None if not built
_LIB_NAME = "libskater_planner_body.so"
_LIB_ABI = 1
_lib_loop = False  # not looked for yet


def _compiled_loop():
    """The C function skater_planner_body_loop, or None when the library is not built (or is
    of another ABI): then BodyModel runs the same loop in Python (slower, the same result)."""
    global _lib_loop
    if _lib_loop is False:
        _lib_loop = None
        try:
            lib = ctypes.CDLL(_LIB_NAME)
            if lib.skater_planner_body_abi() == _LIB_ABI:
                f = lib.skater_planner_body_loop
                arr = np.ctypeslib.ndpointer(dtype=np.float64, ndim=1, flags="C_CONTIGUOUS")
                dbl, lng = ctypes.c_double, ctypes.c_long
                f.restype = lng
                f.argtypes = [arr, arr, arr, arr, lng, dbl, dbl, lng, dbl, dbl, dbl, arr, arr, arr, arr, arr, arr]
                _lib_loop = f
        except (OSError, AttributeError):
            pass
    return _lib_loop


def compiled_loop_available() -> bool:
    """True if BodyModel.simulate runs the compiled loop (libskater_planner_body.so built)."""
    return _compiled_loop() is not None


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


def _ranges():
    """The allowed range of each parameter: skater_description's config/rig_physics.yaml, the file
    skater_sim's PhysicsConfig::validate checks against too (read once)."""
    from skater_description import rig_physics

    return rig_physics.load()


@dataclass
class FreeJointParams:
    """Torques on the free joint and the rotor inertia (all zero: the memo's ideal rig)."""

    coulomb_torque: float = 0.0  #: kinetic Coulomb friction [N m]
    static_torque: float = 0.0  #: break-away torque [N m], >= coulomb_torque
    #: |psi3'| below this may stick [rad/s] (both skater_sim modes: config/rig_physics.yaml)
    stick_velocity: float = field(default_factory=lambda: _ranges().rig["free_joint/stick_velocity"])
    damping: float = 0.0  #: viscous [N m s/rad]
    tether_stiffness: float = 0.0  #: [N m/rad] on the total winding
    tether_neutral: float = 0.0  #: winding of zero tether torque [rad]
    tilt_angle: float = 0.0  #: shaft tilt [rad]
    tilt_direction: float = 0.0  #: world azimuth of downhill [rad]
    rotor_inertia: float = 0.0  #: each motor's rotor, turning with its arm [kg m^2]
    gravity: float = field(default_factory=lambda: _ranges().rig["gravity"])  #: [m/s^2]

    def validate(self) -> "FreeJointParams":
        """@throw PlanError naming the key, the value and the allowed range."""
        from skater_description.rig_physics import RigPhysicsError

        phys, values = _ranges(), {k: getattr(self, f) for k, f in PARAM_KEYS.items()}
        for key, value in values.items():
            try:
                phys.check(key, value, values)
            except RigPhysicsError as e:
                raise PlanError(f"friction parameter {e}") from None
        return self

    @staticmethod
    def for_rig(rig) -> "FreeJointParams":
        """skater_sim's "rig" mode: Coulomb torque and damping from the URDF's free joint
        (skater_description Rig), the rest from skater_description's config/rig_physics.yaml."""
        return FreeJointParams.from_mapping(_ranges().rig_mode(rig.free_joint.friction, rig.free_joint.damping))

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

    t: np.ndarray  #: [s] from the script start (grid of the integration)
    psi3: np.ndarray  #: [rad]
    momentum: np.ndarray  #: p about the pivot [N m s]
    duration: float  #: script duration [s]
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
        # direct drive: each rotor turns with its arm (as skater_sim's RigDynamics)
        self.k = k.with_rotors(params.rotor_inertia)
        self.rig = rig
        #: run the compiled step loop when it is built (False: the Python loop; the same result)
        self.compiled = True

    def a(self, p1, p2):
        """(a1, a2, a3) of Prop. 2 with the rotors [kg m^2]."""
        return self.k.a(p1, p2)

    def mass_moment(self, p1, p2):
        """sum_i m_i x_i in the middle body's frame (2, M) [kg m] (Rig.mass_moment)."""
        return self.rig.mass_moment(np.atleast_1d(p1), np.atleast_1d(p2))

    def _script_samples(self, script):
        """(duration T, the n + 1 grid times, step dt = T / n, the arms' momentum a1 psi1' + a3 psi2',
        the inertia a1 + a2 + a3, the mass moment X (2, n + 1), the end shape) of `script` on the
        integration grid."""
        T = float(script.duration)
        n = max(1, int(math.ceil(T / self.step)))
        ts = np.linspace(0.0, T, n + 1)
        if isinstance(script, Script):  # no accelerations needed
            pos, vel = script.eval(ts, accelerations=False)
        else:  # any script view: eval(t) -> pos, vel, acc
            pos, vel = script.eval(ts)[:2]
        a1, a2, a3 = self.a(pos[0], pos[1])
        return T, ts, T / n, a1 * vel[0] + a3 * vel[1], a1 + a2 + a3, self.mass_moment(pos[0], pos[1]), pos[:, -1]

    def advance(
        self,
        psi: float,
        p: float,
        stuck: bool,
        L0: float,
        L1: float,
        I0: float,
        I1: float,
        xm: float,
        ym: float,
        dt: float,
    ):
        """One step of the free joint from (psi [rad], p [N m s], stuck) over dt [s], the arms'
        momentum a1 psi1' + a3 psi2' going L0 -> L1 and the inertia I0 -> I1, the mass moment
        (xm, ym) at the midpoint; returns (psi, p, stuck, friction impulse [N m s]).  The
        definition of the scheme: `simulate` runs the same arithmetic inlined (the hot loop)."""
        kt, qn, vs, ts_, tc, c, gs, dx, dy = self._loop_params()
        Im = 0.5 * (I0 + I1)
        Lm = 0.5 * (L0 + L1)
        w0 = (p - L0) / I0
        pm = psi + 0.5 * dt * w0  # potential forces at the predicted midpoint (2nd order)
        ext = -kt * (pm - qn)
        if gs > 0.0:  # tilt: g sin(alpha) (X x d)_z with X in the world frame
            cs, sn = math.cos(pm), math.sin(pm)
            ext += gs * ((cs * xm - sn * ym) * dy - (sn * xm + cs * ym) * dx)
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

    def simulate(
        self, script, psi3_0: float = 0.0, momentum_0: float = 0.0, max_settle: float = 30.0
    ) -> BodyPrediction:
        """psi3 while the arms run `script` (skater_planner Script: eval(t) -> pos, vel, acc)
        from rest at psi3_0 (or with momentum_0), then with the arms held at the end until the
        body sticks (at most max_settle s).  Every step is `advance`'s, run by the compiled loop
        (src/body_loop.c) when it is built and `self.compiled`, else by the same loop in Python:
        the same floating-point operations in the same order either way, so the result is bit
        for bit that of calling `advance` (test_friction)."""
        par, h = self.params, self.step
        T, ts, dt, arm, inertia, X, end = self._script_samples(script)
        a1e, a2e, a3e = self.a(end[0], end[1])  # hold: arms at rest at the end shape
        hold = (float(a1e + a2e + a3e), float(X[0, -1]), float(X[1, -1]), h, int(math.ceil(max_settle / h)))
        psi, p = float(psi3_0), float(momentum_0)
        stuck = abs((p - arm[0]) / float(inertia[0])) < par.stick_velocity
        loop = _compiled_loop() if self.compiled else None
        run = self._run_compiled if loop is not None else self._run
        out_psi, out_p, hold_psi, hold_p, impulse, rested = run(arm, inertia, X, dt, hold, psi, p, stuck)
        k = len(hold_psi)
        # the times T + h + h + ... of the hold: a running sum, as a step loop adds them (cumsum is sequential)
        hold_t = np.cumsum(np.concatenate([[T], np.full(k, h)]))[1:]
        settle = float(hold_t[-1]) - T if rested else math.inf
        return BodyPrediction(
            np.concatenate([ts, hold_t]),
            np.concatenate([out_psi, hold_psi]),
            np.concatenate([out_p, hold_p]),
            T,
            settle,
            impulse,
        )

    def _loop_params(self):
        par = self.params
        return (
            par.tether_stiffness,
            par.tether_neutral,
            par.stick_velocity,
            par.static_torque,
            par.coulomb_torque,
            par.damping,
            par.gravity * math.sin(par.tilt_angle),
            math.cos(par.tilt_direction),
            math.sin(par.tilt_direction),
        )

    def _run_compiled(self, arm, inertia, X, dt, hold, psi, p, stuck):
        """`_run` by src/body_loop.c."""
        Ie, xe, ye, h, m = hold
        n = arm.size - 1
        state = np.array([psi, p, 1.0 if stuck else 0.0, 0.0, 0.0])
        out_psi, out_p, hold_psi, hold_p = np.empty(n + 1), np.empty(n + 1), np.empty(m), np.empty(m)
        c = np.ascontiguousarray
        k = _compiled_loop()(
            c(arm, dtype=float),
            c(inertia, dtype=float),
            c(X[0], dtype=float),
            c(X[1], dtype=float),
            n,
            dt,
            h,
            m,
            Ie,
            xe,
            ye,
            np.array(self._loop_params()),
            state,
            out_psi,
            out_p,
            hold_psi,
            hold_p,
        )
        return out_psi, out_p, hold_psi[:k], hold_p[:k], float(state[3]), bool(state[4])

    def _run(self, arm, inertia, X, dt, hold, psi, p, stuck):
        """The step loop: the script's n = arm.size - 1 steps of dt (`advance` with L0, L1 = arm[k],
        arm[k + 1], I0, I1 = inertia[k], inertia[k + 1] and the midpoint mass moment), then the
        hold = (Ie, xe, ye, h, m): `advance` with L0 = L1 = 0, I0 = I1 = Ie (so Im = Ie and Lm = 0
        exactly), the mass moment (xe, ye), in steps of h until the body has stuck two steps in a
        row (or, with nothing to stick or move it, has no momentum left), at most m steps.
        Returns psi and p over the script (n + 1) and the hold, the friction impulse and whether
        the body came to rest.  `advance` inlined and specialised: the terms that do not depend on
        the state are computed first, elementwise with the same operations (Lm, Im, g = 0.5 c dt
        / Im, 1 + g, 2 Lm exactly, the midpoint mass moment); with d = +-1, tc d and tc dt d are
        +-tc and +-tc dt exactly, (p1 - L1) d < 0 is the sign test of p1 - L1, -kt (pm - qn) is
        mkt (pm - qn)."""
        kt, qn, vs, ts_, tc, c, gs, dx, dy = self._loop_params()
        has_tilt = gs > 0.0
        mkt = -kt
        impulse = 0.0
        cos, sin = math.cos, math.sin
        Lm_a = 0.5 * (arm[:-1] + arm[1:])
        Im_a = 0.5 * (inertia[:-1] + inertia[1:])
        g_a = 0.5 * c * dt / Im_a
        steps = zip(
            arm[:-1].tolist(),
            arm[1:].tolist(),
            inertia[:-1].tolist(),
            Im_a.tolist(),
            Lm_a.tolist(),
            (2.0 * Lm_a).tolist(),
            g_a.tolist(),
            (1.0 + g_a).tolist(),
            (0.5 * (X[0, :-1] + X[0, 1:])).tolist(),
            (0.5 * (X[1, :-1] + X[1, 1:])).tolist(),
        )
        hdt, tsdt, tcdt = 0.5 * dt, dt * ts_, tc * dt
        psis, ps = [psi], [p]
        add_psi, add_p = psis.append, ps.append
        for L0, L1, I0, Im, Lm, Lm2, g, g1, xm, ym in steps:
            w0 = (p - L0) / I0
            pm = psi + hdt * w0
            ext = mkt * (pm - qn)
            if has_tilt:
                cs, sn = cos(pm), sin(pm)
                ext += gs * ((cs * xm - sn * ym) * dy - (sn * xm + cs * ym) * dx)
            if stuck or -vs < w0 < vs:
                lam = (L1 - p) - ext * dt
                if -tsdt <= lam <= tsdt:
                    p, stuck = L1, True
                    impulse += lam
                    add_psi(psi)
                    add_p(p)
                    continue
                if lam > 0:  # breaks away backwards: d = -1
                    p1 = (p + dt * (ext + tc) - g * (p - Lm2)) / g1
                    impulse += tcdt
                else:  # d = +1
                    p1 = (p + dt * (ext - tc) - g * (p - Lm2)) / g1
                    impulse -= tcdt
            elif w0 > 0:  # slipping forwards: d = +1
                p1 = (p + dt * (ext - tc) - g * (p - Lm2)) / g1
                if p1 - L1 < 0.0:  # friction would reverse the motion: it stops within this step
                    lam = (L1 - p) - ext * dt
                    if -tsdt <= lam <= tsdt:
                        p, stuck = L1, True
                        impulse += lam
                        add_psi(psi)
                        add_p(p)
                        continue
                impulse -= tcdt
            else:  # d = -1
                p1 = (p + dt * (ext + tc) - g * (p - Lm2)) / g1
                if p1 - L1 > 0.0:
                    lam = (L1 - p) - ext * dt
                    if -tsdt <= lam <= tsdt:
                        p, stuck = L1, True
                        impulse += lam
                        add_psi(psi)
                        add_p(p)
                        continue
                impulse += tcdt
            psi += dt * ((0.5 * (p + p1) - Lm) / Im)
            p, stuck = p1, False
            add_psi(psi)
            add_p(p)
        Ie, xe, ye, h, m = hold
        gh = 0.5 * c * h / Ie
        gh1 = 1.0 + gh
        hh, tsh, tch = 0.5 * h, h * ts_, tc * h
        at_rest_free = ts_ == 0.0 and kt == 0.0 and not has_tilt
        run, rested = 0, False
        hold_psi, hold_p = [], []
        add_psi, add_p = hold_psi.append, hold_p.append
        for _ in range(m):
            w0 = p / Ie
            pm = psi + hh * w0
            ext = mkt * (pm - qn)
            if has_tilt:
                cs, sn = cos(pm), sin(pm)
                ext += gs * ((cs * xe - sn * ye) * dy - (sn * xe + cs * ye) * dx)
            held = False
            if stuck or -vs < w0 < vs:
                lam = -p - ext * h
                if -tsh <= lam <= tsh:
                    held = True
                elif lam > 0:
                    p1 = (p + h * (ext + tc) - gh * p) / gh1
                    impulse += tch
                else:
                    p1 = (p + h * (ext - tc) - gh * p) / gh1
                    impulse -= tch
            elif w0 > 0:
                p1 = (p + h * (ext - tc) - gh * p) / gh1
                if p1 < 0.0:
                    lam = -p - ext * h
                    held = -tsh <= lam <= tsh
                if not held:
                    impulse -= tch
            else:
                p1 = (p + h * (ext + tc) - gh * p) / gh1
                if p1 > 0.0:
                    lam = -p - ext * h
                    held = -tsh <= lam <= tsh
                if not held:
                    impulse += tch
            if held:
                p = 0.0
                impulse += lam
                stuck, run = True, run + 1
            else:
                psi += h * (0.5 * (p + p1) / Ie)
                p, stuck, run = p1, False, 0
            add_psi(psi)
            add_p(p)
            if run >= 2 or (at_rest_free and abs(p) < 1e-15):  # stuck with the arms at rest: stays stuck
                rested = True
                break
        return psis, ps, hold_psi, hold_p, impulse, rested


class Unreachable(PlanError):
    """The target cannot be reached under the friction model; `reason` is 'hold' (the tilt +
    tether torque at the target, `torque` [N m], exceeds the break-away torque: the body cannot
    rest there), 'slide' (it exceeds the Coulomb torque and no loop count stopped the body
    there) or 'short' (max_loops loops of the largest phase fall short under friction)."""

    def __init__(self, message: str, reason: str, torque: float) -> None:
        super().__init__(message)
        self.reason, self.torque = reason, torque


class NotConverged(PlanError):
    """The friction-aware solve found no plan within its tolerance for any loop count or route."""


class _Tries:
    """The plans and body simulations of one friction-aware request, each computed once.  The
    search asks for some more than once (the plan without offset in the loop count and in the
    solve, the coarse root again on the model itself); both are deterministic functions of their
    arguments, so a repeat is the same object, looked up, not recomputed.  One per request (the
    node may plan a service call and an action goal at once)."""

    def __init__(self) -> None:
        self._plans: Dict[tuple, Plan] = {}
        self._sims: Dict[tuple, tuple] = {}

    def plan(self, key: tuple, build) -> Plan:
        """build() once per key (a PlanError is not kept: raised again by the next build)."""
        if key not in self._plans:
            self._plans[key] = build()
        return self._plans[key]

    def simulate(self, body: BodyModel, plan: Plan, psi30: float) -> BodyPrediction:
        key = (id(body), id(plan), psi30)  # the plan is kept with its prediction: its id stays unique
        if key not in self._sims:
            self._sims[key] = (plan, body.simulate(plan.script, psi30))
        return self._sims[key][1]


class FrictionAwarePlanner:
    """The geometric planner with its loops' phase solved against `BodyModel` (module doc)."""

    def __init__(
        self, planner: Planner, body: BodyModel, tolerance: float = 5e-5, max_iterations: int = 12, extra_loops: int = 2
    ) -> None:
        if not (1e-9 <= tolerance <= 1e-2):
            raise PlanError(f"friction-aware tolerance = {tolerance!r} rad must be in [1e-9, 1e-2] rad")
        if not (isinstance(max_iterations, int) and 1 <= max_iterations <= 50):
            raise PlanError(f"friction-aware max_iterations = {max_iterations!r} must be an integer in [1, 50]")
        self.planner, self.body = planner, body
        if not (isinstance(extra_loops, int) and 0 <= extra_loops <= 50):
            raise PlanError(f"friction-aware extra_loops = {extra_loops!r} must be an integer in [0, 50]")
        self.tolerance, self.max_iterations, self.extra_loops = tolerance, max_iterations, extra_loops
        #: the balanced route's last move, as fractions of the velocity limit (the first is tried
        #: with the direct route, the others after both)
        self.final_speeds = (0.2, 0.35)
        # the search runs on the same model at a 5x coarser step (5x cheaper), then finishes on the
        # model itself from the coarse root (a few steps: the map is near one-for-one there)
        self.coarse = copy.copy(body)
        self.coarse.step = min(5.0 * body.step, 5e-3)
        self.stretches = (1.0, 1.13, 1.29)  #: loop time stretches tried when the map jumps over the goal
        self._grid = None
        self.trace: Optional[list] = None  #: set to a list to record (loops, offset, miss) of every try
        #: families tried, in order, when the default family's loops do not reach (plan_reorient)
        self.fallbacks: Dict[str, Sequence[str]] = {"max_phase": ("sinusoid",)}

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

    def external_torque(self, psi3: float, shape) -> float:
        """Tilt + tether torque on the free joint at rest [N m] with the arms held at `shape`."""
        par = self.body.params
        X = self.body.mass_moment(shape[0], shape[1])[:, 0]
        c, s = math.cos(psi3), math.sin(psi3)
        wx, wy = c * X[0] - s * X[1], s * X[0] + c * X[1]
        tilt = (
            par.gravity
            * math.sin(par.tilt_angle)
            * (wx * math.sin(par.tilt_direction) - wy * math.cos(par.tilt_direction))
        )
        return tilt - par.tether_stiffness * (psi3 - par.tether_neutral)

    def plan_reorient(
        self,
        start: Sequence[float],
        target_psi3: float,
        target_shape=None,
        method: Optional[str] = None,
        relative: bool = False,
        shorter_way: bool = True,
    ) -> Plan:
        """As Planner.plan_reorient (shorter_way as there), but the friction model's final psi3 (after the body comes to
        rest) is the target within `tolerance` (_plan_family).  Without `method` (the planner's
        default family) the families of `fallbacks` are tried in turn when the default's loops do
        not reach the target under the model (Unreachable 'short' or 'slide', or NotConverged):
        the max-phase loops swing the body furthest, and under Coulomb friction their phase
        saturates after a few loops (from the balanced shape at 5 rad/s, 60 rad/s^2 no count of
        them gives +3.14 rad; seven circles do).  The plan's `method` says which family it used.
        @throw the default family's error when no family reaches the target; 'hold' (the body
        cannot rest there) at once, as no loop can change it."""
        if method is not None:
            return self._plan_family(start, target_psi3, target_shape, method, relative, shorter_way)
        first = self.config.method
        try:
            return self._plan_family(start, target_psi3, target_shape, first, relative, shorter_way)
        except (Unreachable, NotConverged) as e:
            if isinstance(e, Unreachable) and e.reason == "hold":
                raise
            error = e
        for other in self.fallbacks.get(first, ()):
            try:
                return self._plan_family(start, target_psi3, target_shape, other, relative, shorter_way)
            except (Unreachable, NotConverged):
                continue
        raise error

    def _plan_family(
        self,
        start: Sequence[float],
        target_psi3: float,
        target_shape,
        method: str,
        relative: bool,
        shorter_way: bool = True,
    ) -> Plan:
        """plan_reorient with the loops of `method`: the friction model's final psi3 (after the
        body comes to rest) is the target within `tolerance`.  The loop count is chosen with friction in the
        model: the fewest loops whose largest phase carries the body past the goal (_count_for),
        then up to `extra_loops` more; per count the loops' extra phase is solved by a safeguarded
        secant (bisection inside a sign change, so a jump of the stick-slip map cannot stall it;
        a jump over the goal is retried with slower loops).  Off balance the loops run at a
        balanced shape first (route 'balanced'), else at the end shape ('direct'); the other
        route follows if the first fails.  @throw Unreachable when the body cannot rest at the
        target with the arms at the end shape (tilt + tether torque above the break-away torque),
        when no loop count reaches it and that torque exceeds the Coulomb torque (the body slides
        on whenever it arrives moving downhill), or when max_loops loops fall short; PlanError as
        the planner, or when the solve fails."""
        base = self.planner.plan_reorient(start, target_psi3, target_shape, method, relative, shorter_way)
        goal = base.target_psi3
        psi30 = base.script.start_psi3
        pred = self.body.simulate(base.script, psi30)
        if not math.isfinite(goal):
            return self._attach(base, pred, goal, 0, 0.0)
        end = base.script.end
        par = self.body.params
        ext = self.external_torque(goal, end)
        if abs(ext) > par.static_torque:
            raise Unreachable(
                f"psi3 = {goal:.6g} rad is unreachable with the arms ending at ({end[0]:.4g}, {end[1]:.4g}) "
                f"rad: the tilt + tether torque there, {ext:.4g} N m, exceeds the break-away torque "
                f"{par.static_torque:.4g} N m, so the body cannot rest there (choose another target shape)",
                "hold",
                ext,
            )
        if abs(pred.final_psi3 - goal) <= self.tolerance:
            return self._attach(base, pred, goal, 0, 0.0)
        fam = self.planner.family(method or self.config.method)
        usable = fam.max_phase * (1.0 - 1e-6)
        nb = max(1, base.loop_count)
        amp = self.tilt_amplitude
        tc = par.coulomb_torque
        off = max(amp(end), amp(base.script.start)) > 0.5 * tc
        balanced = self.balanced_shape(end)
        routes = [("direct", None), ("balanced", self.final_speeds[0])]
        if off:
            routes.reverse()  # off balance: loops and slides there cost phase; stop at a balanced shape first
        routes += [("balanced", v) for v in self.final_speeds[1:]]  # last resorts: another last move
        if balanced is None or amp(balanced) >= amp(end):
            routes = [r for r in routes if r[0] != "balanced"]
        tried, iters, best = [], 0, None
        tries = _Tries()
        for route, speed in routes:
            n_star = self._count_for(
                self._route(tries, route, start, goal, target_shape, method, balanced, end, 1.0, speed),
                tries,
                goal,
                psi30,
                usable,
                nb,
            )
            if n_star is None:
                continue  # even max_loops loops of the largest phase fall short on this route
            for n in range(n_star, min(n_star + self.extra_loops, self.config.max_loops) + 1):
                for stretch in self.stretches:
                    make = self._route(tries, route, start, goal, target_shape, method, balanced, end, stretch, speed)
                    res, k, jumped = self._solve_count(
                        make, tries, goal, n, psi30, usable, self.coarse, 0.0, max(self.tolerance, 2e-4)
                    )
                    iters += k
                    if self.coarse.step != self.body.step:  # only the model's own result counts
                        if res is not None:
                            res, k, jumped = self._solve_count(
                                make, tries, goal, n, psi30, usable, self.body, res[3], self.tolerance
                            )
                            iters += k
                    tried.append(n)
                    if res is not None and (best is None or res[0] < best[0]):
                        best = res
                    if best is not None and best[0] <= self.tolerance:
                        err, plan, pr, off_x = best
                        return self._attach(plan, pr, goal, iters, off_x)
                    if not jumped:
                        break  # slower loops only move a jump of the stick-slip map
        miss = best[0] if best is not None else math.inf
        if not tried:
            raise Unreachable(
                f"psi3 = {goal:.6g} rad is out of reach: even {self.config.max_loops} loops (max_loops) of "
                f"the largest phase per loop ({usable:.4g} rad) do not carry the body there under the "
                f"friction model",
                "short",
                ext,
            )
        counts = f"{min(tried)}..{max(tried)}" if len(tried) > 1 else str(tried[0])
        if abs(ext) > par.coulomb_torque:
            raise Unreachable(
                f"psi3 = {goal:.6g} rad not reached with {counts} loops (best miss {miss:.3g} rad > tolerance "
                f"{self.tolerance:g} rad): with the arms ending at ({end[0]:.4g}, {end[1]:.4g}) rad the tilt + "
                f"tether torque there, {ext:.4g} N m, exceeds the Coulomb torque {par.coulomb_torque:.4g} N m, "
                f"so the body slides on past it unless it stops there moving uphill (choose a more balanced "
                f"target shape)",
                "slide",
                ext,
            )
        raise NotConverged(
            f"friction-aware planning did not converge: simulated final psi3 misses the target by {miss:.3g} rad "
            f"(tolerance {self.tolerance:g} rad) with {counts} loops after {iters} iterations"
        )

    def tilt_amplitude(self, shape) -> float:
        """Largest tilt torque over psi3 with the arms held at `shape`: g sin(alpha) |X| [N m]."""
        par = self.body.params
        X = self.body.mass_moment(shape[0], shape[1])[:, 0]
        return par.gravity * math.sin(par.tilt_angle) * float(np.hypot(X[0], X[1]))

    def balanced_shape(self, near) -> Optional[np.ndarray]:
        """The shape inside the margin box nearest to `near` whose tilt amplitude is at most a
        quarter of the Coulomb torque (the most balanced one if none is), on a 61 x 61 grid."""
        if self._grid is None:
            box = self.planner.box
            g1, g2 = (np.linspace(box.lower[i], box.upper[i], 61) for i in range(2))
            P1, P2 = np.meshgrid(g1, g2)
            P = np.vstack([P1.ravel(), P2.ravel()])
            par = self.body.params
            X = self.body.mass_moment(P[0], P[1])
            self._grid = (P, par.gravity * math.sin(par.tilt_angle) * np.hypot(X[0], X[1]))
        P, A = self._grid
        if not np.any(A > 0):
            return None
        ok = A <= 0.25 * self.body.params.coulomb_torque
        if not np.any(ok):
            return P[:, int(np.argmin(A))]
        d = np.sum((P - np.asarray(near, float)[:, None]) ** 2, axis=0)
        d[~ok] = np.inf
        return P[:, int(np.argmin(d))]

    def _route(self, tries, route, start, goal, target_shape, method, balanced, end, stretch=1.0, speed=None):
        """make(x, n): the plan of the loops' extra phase x with n loops on this route: 'direct'
        (the planner's steps 1-4 at the end shape), or 'balanced' (steps 1-4 at the balanced
        shape, then a gentle move to the end shape: at `speed` of the planner's velocity limit and
        its square of the acceleration limit);
        the loops run `stretch` times slower (a jump of the stick-slip map moves with it).
        Each plan is built once per request (`tries`: the same plan for the same x and n)."""

        def slow(plan):
            if stretch != 1.0:
                plan.script.segments = [s.stretched(stretch) if s.kind == "loop" else s for s in plan.script.segments]
            return plan

        if route == "direct":
            return lambda x, n: tries.plan(
                (route, speed, stretch, x, n),
                lambda: slow(
                    self.planner.plan_reorient(
                        start, goal + x, target_shape, method, relative=False, shorter_way=False, loop_count=n
                    )
                ),
            )
        c = self.config
        tail = time_segment(Line(balanced, end), speed * c.max_velocity, speed**2 * c.max_acceleration, "move")
        if tail is not None:
            tail.phase = line_integral(self.system, tail.curve)

        def build(x, n):
            plan = self.planner.plan_reorient(
                start,
                goal + x - (tail.phase if tail else 0.0),
                balanced,
                method,
                relative=False,
                shorter_way=False,
                loop_count=n,
            )
            slow(plan)
            if tail is not None:
                plan.script.segments.append(tail)
            return plan

        return lambda x, n: tries.plan((route, speed, stretch, x, n), lambda: build(x, n))

    def _count_for(self, make, tries, goal, psi30, usable, n0) -> Optional[int]:
        """The fewest loops (>= n0) that can reach the goal under the (coarse) model: those whose
        largest phase per loop carries the body past the goal (the miss changes sign from the
        plan without offset).  Growing by 1.5x, then bisection; None if max_loops cannot."""
        body = self.coarse
        try:
            g0 = make(0.0, n0).phase_per_loop * n0  # the loops' total phase without offset (any n)
            f0 = tries.simulate(body, make(0.0, n0), psi30).final_psi3 - goal
        except PlanError:
            return n0
        if abs(f0) <= self.tolerance:
            return n0
        sign = -math.copysign(1.0, f0)  # more phase the way the body falls short

        def reaches(n):
            try:
                plan = make(sign * n * usable * (1.0 - 1e-4) - g0, n)
            except PlanError:
                return False
            f = tries.simulate(body, plan, psi30).final_psi3 - goal
            return (f > 0) != (f0 > 0) or abs(f) <= self.tolerance

        lo, n = n0 - 1, n0
        while not reaches(n):
            if n >= self.config.max_loops:
                return None
            lo, n = n, min(self.config.max_loops, int(math.ceil(1.5 * n)) + 1)
        while n - lo > 1:
            mid = (lo + n) // 2
            if reaches(mid):
                n = mid
            else:
                lo = mid
        return n

    def _solve_count(self, make, tries, goal, n, psi30, usable, body, x0, tolerance):
        """Offset x of the loops' total phase with n loops so that `body`'s final psi3 is the goal
        within `tolerance`, from x0: a secant until the miss changes sign, then a secant kept inside the
        bracket (halving when it would not shrink it by 10 %).  Returns ((|miss|, plan, prediction, x) of the best
        try or None, iterations, True if the bracket closed on a jump of the stick-slip map)."""
        try:
            geo = make(0.0, n).phase_per_loop * n
        except PlanError:
            geo = 0.0
        lo, hi = -n * usable - geo, n * usable - geo  # the loops' total phase geo + x within n x usable
        best, k, pts, good, a, b = None, 0, [], x0, None, None
        x = x0
        while k < self.max_iterations:
            k += 1
            try:
                plan = make(x, n)
                pr = tries.simulate(body, plan, psi30)
                fx = pr.final_psi3 - goal
            except PlanError:
                fx = None
            if self.trace is not None:
                self.trace.append((n, x, fx))
            if fx is None:  # a loop too large for the family: back towards the last good offset
                if abs(x - good) < 1e-12:
                    break
                x = 0.5 * (x + good)
                continue
            good = x
            if best is None or abs(fx) < best[0]:
                best = (abs(fx), plan, pr, x)
            if abs(fx) <= tolerance:
                return best, k, False
            if a is None:
                opp = [p for p in pts if (p[1] > 0) != (fx > 0)]
                if opp:  # the nearest earlier try of the other sign brackets the root with this one
                    o = min(opp, key=lambda p: abs(p[0] - x))
                    a, b = (o, (x, fx)) if o[1] < 0 else ((x, fx), o)
            elif fx < 0:
                a = (x, fx)
            else:
                b = (x, fx)
            pts.append((x, fx))
            if a is not None:
                (xa, fa), (xb, fb) = a, b
                if abs(xa - xb) <= 1e-9 * max(1.0, abs(xa)):
                    return best, k, True  # a jump of the stick-slip map over the goal
                xs = xa - fa * (xb - xa) / (fb - fa)
                lo_b, hi_b = min(xa, xb), max(xa, xb)
                w = hi_b - lo_b
                x = xs if lo_b + 0.1 * w < xs < hi_b - 0.1 * w else 0.5 * (xa + xb)
                continue
            if k >= 5 and best[0] > 100 * tolerance:
                break  # no sign change and far off: leave it to another loop count or route
            if len(pts) >= 2 and pts[-1][1] != pts[-2][1]:
                (x0, f0), (x1, f1) = pts[-2], pts[-1]
                xn = x1 - f1 * (x1 - x0) / (f1 - f0)
            else:
                xn = x - fx  # unit slope: the loops' phase moves psi3 one for one without friction
            xn = min(max(xn, lo), hi)
            if any(abs(xn - p[0]) < 1e-12 for p in pts):
                break  # no new point to try (at the end of the range)
            x = xn
        return best, k, a is not None  # a bracket that did not close in the budget: a jump, or steep

    def plan_correction(
        self, measured: Sequence[float], target_psi3: float, target_shape=None, method: Optional[str] = None
    ) -> Plan:
        plan = self.plan_reorient(measured, target_psi3, target_shape, method)
        plan.method = "correction"
        return plan

    def plan_move(self, start, shape) -> Plan:
        plan = self.planner.plan_move(start, shape)
        return self._attach(plan, self.body.simulate(plan.script, plan.script.start_psi3), math.nan, 0, 0.0)
