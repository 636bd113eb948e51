"""The reorientation planner: the memo's four-step steering (sec. 3.3) and its options.

From any start (psi1, psi2, psi3) to any target psi3 (and shape):
  1. drive the shape straight to the target shape; the drift d1 = int b . dpsi (eq. 3.3);
  2. go straight to the loop start q;
  3. run n equal loops of phase Delta / n, Delta = the missing psi3 the shorter way round;
  4. come back along the same straight line (steps 2 and 4 enclose no area: they cancel).
The loop family is chosen by `method`:
  max_phase  -- option (a), the default: the Fourier loop shape of most phase inside the limits
                (99.9 % of the bound iint xi over one sign of xi), scaled; its turns are run with
                their time redistributed along the path (curves.Warped: quick on the straight
                stretches, slow in the corners);
  sinusoid   -- circles, the memo's u1 = k sin t, u2 = k cos t, of the radius k read from the
                phase-vs-amplitude table (Fig. 3.2), centred where a circle inside the limits
                gets the most phase (found from xi, not the memo's inconsistent centre);
  min_effort -- option (b): least-effort loops, free base point, limits (min_effort.py; Prop. 4).
Direction: the loop runs counter-clockwise when sign(Delta) = sign(xi) inside it (systems.py).
Every segment starts and ends at rest (script.py), so the script is C2; every point of every
loop and transfer stays in the joint-limit box shrunk by the margin (hard invariant, checked).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .curves import Curve, FourierLoop, Line, Warped
from .driver_limits import script_margin
from .loops import Box, best_circle, max_phase_loop
from .reconstruction import line_integral, loop_integral
from .script import Script, Segment, loop_speed_warp, time_segment
from .systems import System, wrap_angle

METHODS = ("sinusoid", "max_phase", "min_effort", "time_optimal")  # time_optimal: time_optimal.py


class PlanError(ValueError):
    """A request the planner refuses; the message names the bad value and the limit."""


@dataclass
class PlannerConfig:
    """Planner parameters (validated once).  Angles rad, velocities rad/s, accelerations rad/s^2."""

    lower: Tuple[float, float]  #: hard joint limits (arm1, arm2), from the URDF
    upper: Tuple[float, float]
    velocity_limit: Tuple[float, float] = (math.inf, math.inf)  #: URDF <limit velocity>
    effort_limit: Tuple[float, float] = (math.inf, math.inf)  #: URDF <limit effort> [N m] (time_optimal)
    #: every script sample keeps this far from the hard limits; default: the driver's
    #: script/position_margin (driver_limits: its one home)
    margin: float = field(default_factory=script_margin)
    max_velocity: float = 2.0
    max_acceleration: float = 8.0
    knot_tolerance: float = 1e-5  #: linear interpolation between knots reproduces the path to this
    max_knot_spacing: float = 0.01  #: [s]
    method: str = "max_phase"  #: the loop family (METHODS); max_phase: the most phase per loop (issue 16)
    max_loops: int = 200
    max_knots: int = 100000  #: a script needing more knots (duration / knot spacing) is refused

    def validate(self) -> "PlannerConfig":
        """@throw PlanError naming the key, the value and the allowed range."""
        for key in ("margin", "max_velocity", "max_acceleration", "knot_tolerance", "max_knot_spacing"):
            v = getattr(self, key)
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise PlanError(f"parameter '{key}' = {v!r} must be a finite number")
        for i in range(2):
            if not (math.isfinite(self.lower[i]) and math.isfinite(self.upper[i]) and self.lower[i] < self.upper[i]):
                raise PlanError(
                    f"joint limits of arm {i + 1}: [{self.lower[i]}, {self.upper[i]}] must be finite, lower < upper"
                )
        width = min(self.upper[i] - self.lower[i] for i in range(2))
        if not (0.0 <= self.margin < 0.5 * width):
            raise PlanError(
                f"parameter 'margin' = {self.margin} must be in [0, {0.5 * width:.4g}) rad "
                f"(half the narrowest joint range): limits leave no room for a loop"
            )
        vlim = min(self.velocity_limit)
        if not (0.0 < self.max_velocity <= vlim):
            raise PlanError(f"parameter 'max_velocity' = {self.max_velocity} must be in (0, {vlim}] rad/s (URDF limit)")
        if not (0.0 < self.max_acceleration <= 1e4):
            raise PlanError(f"parameter 'max_acceleration' = {self.max_acceleration} must be in (0, 1e4] rad/s^2")
        if not (1e-9 <= self.knot_tolerance <= 1e-2):
            raise PlanError(f"parameter 'knot_tolerance' = {self.knot_tolerance} must be in [1e-9, 1e-2] rad")
        if not (1e-4 <= self.max_knot_spacing <= 0.1):
            raise PlanError(f"parameter 'max_knot_spacing' = {self.max_knot_spacing} must be in [1e-4, 0.1] s")
        if self.method not in METHODS:
            raise PlanError(f"parameter 'method' = '{self.method}' must be one of {METHODS}")
        if not (isinstance(self.max_loops, int) and 1 <= self.max_loops <= 10000):
            raise PlanError(f"parameter 'max_loops' = {self.max_loops} must be an integer in [1, 10000]")
        if not (isinstance(self.max_knots, int) and 100 <= self.max_knots <= 10_000_000):
            raise PlanError(f"parameter 'max_knots' = {self.max_knots} must be an integer in [100, 1e7]")
        return self

    @staticmethod
    def from_rig(rig, **overrides) -> "PlannerConfig":
        """Limits from skater_description.model.Rig (the URDF), the rest from overrides."""
        a1, a2 = rig.limits[rig.joint_names[0]], rig.limits[rig.joint_names[1]]
        cfg = PlannerConfig(
            lower=(a1.lower, a2.lower),
            upper=(a1.upper, a2.upper),
            velocity_limit=(a1.velocity, a2.velocity),
            effort_limit=(a1.effort, a2.effort),
        )
        for k, v in overrides.items():
            if not hasattr(cfg, k):
                raise PlanError(f"unknown planner parameter '{k}'")
            if v is not None:  # None: the default
                setattr(cfg, k, v)
        return cfg.validate()

    @property
    def box(self) -> Box:
        m = self.margin
        return Box((self.lower[0] + m, self.lower[1] + m), (self.upper[0] - m, self.upper[1] - m))

    def knot_spacing(self) -> float:
        """Knot spacing so linear interpolation errs by <= h^2 a_max / 8 <= knot_tolerance [s]."""
        return min(self.max_knot_spacing, 0.95 * math.sqrt(8.0 * self.knot_tolerance / self.max_acceleration))


@dataclass
class Plan:
    """A planned script with the metadata of skater_msgs/JointScript."""

    script: Script
    method: str
    target_psi3: float = math.nan
    loop_count: int = 0
    loop_amplitude: float = 0.0
    phase_per_loop: float = 0.0
    model: str = ""
    knot_spacing: float = 0.01
    _effort: Optional[float] = None
    #: friction-aware plans (friction.FrictionAwarePlanner): the body model's psi3 over time;
    #: None: the geometric (frictionless) prediction
    prediction: Optional[object] = None
    friction_iterations: int = 0
    friction_offset: float = 0.0  #: extra phase asked of the loops to meet the friction model [rad]

    @property
    def geometric_final_psi3(self) -> float:
        """The frictionless prediction: start + the geometric phase of every segment."""
        return self.script.predicted_final_psi3

    @property
    def predicted_final_psi3(self) -> float:
        if self.prediction is not None:
            return self.prediction.final_psi3
        return self.script.predicted_final_psi3

    @property
    def effort(self) -> float:
        if self._effort is None:
            self._effort = self.script.effort()
        return self._effort

    def knots(self, system: System) -> Dict[str, np.ndarray]:
        """Knot times [s], positions/velocities/accelerations (M, 2), predicted psi3 (M)."""
        t = self.script.knot_times(self.knot_spacing)
        p, v, a = self.script.eval(t)
        psi3 = self.prediction.at(t) if self.prediction is not None else self.script.psi3_at(system, t)
        return {"t": t, "pos": p.T, "vel": v.T, "acc": a.T, "psi3": psi3}


class _Family:
    """A one-parameter family of loops, phase growing monotonically with the parameter up to
    its first maximum (tabulated once per model: the phase-vs-amplitude curve of Fig. 3.2)."""

    def __init__(self, system: System, make, amax: float, n: int = 256) -> None:
        self.system, self.make = system, make
        a = np.linspace(0.0, amax, n + 1)
        ph = np.array([0.0] + [line_integral(system, make(x)) for x in a[1:]])
        self.sign = 1.0 if ph[np.argmax(np.abs(ph))] > 0 else -1.0
        mag = self.sign * ph
        stop = int(np.argmax(mag))
        for i in range(1, stop + 1):  # first maximum
            if mag[i] < mag[i - 1]:
                stop = i - 1
                break
        self.amps, self.mags = a[: stop + 1], mag[: stop + 1]
        self.max_phase = float(self.mags[-1])

    def param_for(self, phase_mag: float) -> float:
        """Parameter whose loop has |phase| = phase_mag (exact to ~1e-15 by Brent)."""
        from scipy import optimize  # here, not at import: the input checks run without SciPy

        j = int(np.searchsorted(self.mags, phase_mag))
        j = min(max(j, 1), len(self.mags) - 1)

        def f(x):
            return self.sign * line_integral(self.system, self.make(x)) - phase_mag

        return optimize.brentq(f, self.amps[j - 1], self.amps[j], xtol=1e-15, rtol=1e-15, maxiter=200)

    def loop(self, phase: float, toward):
        """(loop with delta psi3 = phase, its amplitude parameter, False): run the family's
        loop the other way round when the sign of phase differs from the family's."""
        x = self.param_for(abs(phase))
        lp = self.make(x)
        if (phase > 0) != (self.sign > 0):
            lp = lp.reversed()
        return _start_nearest(lp, np.asarray(toward, dtype=float)), float(x), False


def _start_nearest(loop: FourierLoop, toward: np.ndarray, m: int = 128) -> FourierLoop:
    phis = 2 * np.pi * np.arange(m) / m
    pts = loop.d0(np.arange(m) / m)
    j = int(np.argmin(np.sum((pts - toward[:, None]) ** 2, axis=0)))
    return loop.shifted(phis[j])


class Planner:
    """Plans scripts for one system (skater model) and one validated config."""

    def __init__(self, system: System, config: PlannerConfig, model: str = "") -> None:
        self.system = system
        self.config = config.validate()
        self.box = config.box
        self.model = model or getattr(system, "name", "")
        self._fam: Dict[str, object] = {}
        self._bound: Optional[float] = None
        self._xi_max = math.inf

    # -- loop families, built once and cached --------------------------------------------------
    def family(self, method: str):
        if method in self._fam:
            return self._fam[method]
        if method == "sinusoid":
            c, r, _ = best_circle(self.system, self.box)
            fam = _Family(self.system, lambda x: FourierLoop.circle(c, x), r)
            fam.centre, fam.kind = c, "circle"
        elif method == "max_phase":
            shape = max_phase_loop(self.system, self.box)
            fam = _Family(self.system, lambda x: shape.scaled(x), 1.0)
            fam.centre, fam.kind, fam.shape = shape.c, "shape", shape
            fam.warp = True  # its corners would set the speed of the whole loop: _loop_segment
        elif method == "min_effort":
            fam = _MinEffortFamily(self)
        elif method == "time_optimal":
            raise PlanError(
                "method 'time_optimal' has no loop family: it plans whole frictionless reorientations "
                "(reorient), not loops of a given phase nor friction-aware plans"
            )
        else:
            raise PlanError(f"method '{method}' unknown; use one of {METHODS}")
        if fam.max_phase < 1e-6:
            raise PlanError(
                f"joint limits with margin {self.config.margin} rad leave no room for a loop "
                f"(largest phase per loop {fam.max_phase:.3g} rad)"
            )
        self._fam[method] = fam
        return fam

    # -- input checks -----------------------------------------------------------------------------
    def _check_shape(self, p, what: str, box: Box) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1)
        if p.size != 2:
            raise PlanError(f"{what} must have 2 values (arm1_joint, arm2_joint), got {p.size}")
        for i, name in enumerate(("arm1_joint", "arm2_joint")):
            if not math.isfinite(p[i]):
                raise PlanError(f"{what} {name} = {p[i]} is not finite")
            if not (box.lower[i] - 1e-12 <= p[i] <= box.upper[i] + 1e-12):
                raise PlanError(
                    f"{what} {name} = {p[i]:.6g} rad is outside [{box.lower[i]:.6g}, {box.upper[i]:.6g}] rad "
                    f"(joint limits{' with margin %.3g' % self.config.margin if box is self.box else ''})"
                )
        return p

    def _check_start(self, start) -> Tuple[np.ndarray, float]:
        s = np.asarray(start, dtype=float).reshape(-1)
        if s.size != 3:
            raise PlanError(f"start state must be (arm1_joint, arm2_joint, free_joint), got {s.size} values")
        if not math.isfinite(s[2]):
            raise PlanError(f"start free_joint = {s[2]} is not finite")
        hard = Box(tuple(self.config.lower), tuple(self.config.upper))
        return self._check_shape(s[:2], "start", hard), float(s[2])

    # -- segments --------------------------------------------------------------------------------
    def _seg(self, curve: Curve, kind: str) -> Optional[Segment]:
        seg = time_segment(curve, self.config.max_velocity, self.config.max_acceleration, kind)
        if seg is not None:
            if isinstance(curve, FourierLoop) and curve.A.shape[0] > 8:  # many harmonics (min_effort)
                seg.phase = loop_integral(self.system, curve)
            elif isinstance(curve, FourierLoop) and curve.turns > 1:  # a closed loop n times: n x one turn
                seg.phase = curve.turns * line_integral(self.system, curve.with_turns(1))
            else:
                seg.phase = line_integral(self.system, curve)
        return seg

    def _loop_segment(self, loop: FourierLoop, n: int) -> Optional[Segment]:
        """n turns of `loop` as one segment, their time redistributed along the path
        (curves.Warped with script.loop_speed_warp: fast on the straight stretches, slow in the
        bends) when that is quicker than the uniform parameterisation, else uniform.  The path,
        hence the phase (n times one turn's line integral), is the same either way."""
        c = self.config
        plain = time_segment(loop.with_turns(n), c.max_velocity, c.max_acceleration, "loop")
        if plain is None:
            return None
        warp = loop_speed_warp(loop, c.max_velocity, c.max_acceleration)
        seg = plain
        if warp is not None:
            warped = time_segment(Warped(loop.with_turns(n), warp), c.max_velocity, c.max_acceleration, "loop")
            if warped is not None and warped.duration < plain.duration:
                seg = warped
        seg.phase = n * line_integral(self.system, loop.with_turns(1))
        return seg

    def _plan(self, script: Script, method: str, **kw) -> Plan:
        h = self.config.knot_spacing()
        knots = script.duration / h
        if not knots <= self.config.max_knots:  # also catches inf/nan durations
            raise PlanError(
                f"the script lasts {script.duration:.6g} s: at the knot spacing {h:.3g} s it needs "
                f"{knots:.4g} knots, more than max_knots = {self.config.max_knots} (raise max_velocity "
                f"= {self.config.max_velocity}, max_acceleration = {self.config.max_acceleration} or "
                f"knot_tolerance = {self.config.knot_tolerance})"
            )
        return Plan(script, method, model=self.model, knot_spacing=h, **kw)

    def phase_bound(self) -> float:
        """An upper bound on |phase| of any simple loop inside the box [rad]: the larger of
        iint max(+-xi, 0) over the box (loops.positive_region_bound, coarse quadrature, plus 1 %
        for its error).  Cheap (~10 ms, no loop table): used to refuse impossible requests before
        a family is built; the family's own maximum is checked after."""
        if self._bound is None:
            from .loops import positive_region_bound

            self._bound = 1.01 * max(positive_region_bound(self.system, self.box, n=100))
            g1, g2 = (np.linspace(self.box.lower[i], self.box.upper[i], 101) for i in range(2))
            self._xi_max = 1.01 * float(np.max(np.abs(self.system.xi(*np.meshgrid(g1, g2)))))
        return self._bound

    def check_phase_request(self, delta: float, count: Optional[int] = None) -> None:
        """Refuse, before any table is built, a total phase `delta` [rad] (in `count` loops, or in
        as many as max_loops) that no loop inside the box can give.  @throw PlanError."""
        if not math.isfinite(delta):
            raise PlanError(f"phase {delta} rad is not finite")
        bound = self.phase_bound()
        if count is not None:
            if abs(delta) / count > bound:
                raise PlanError(
                    f"phase per loop {delta / count:.6g} rad exceeds {bound:.4g} rad, the most any "
                    f"loop inside the limits with margin {self.config.margin} can give"
                )
        elif abs(delta) > bound * self.config.max_loops:
            raise PlanError(
                f"phase {delta:.6g} rad needs more than max_loops = {self.config.max_loops} loops "
                f"(at most {bound:.4g} rad per loop inside the limits with margin {self.config.margin}: "
                f"|phase| <= {bound * self.config.max_loops:.6g} rad)"
            )
        # the loops' duration from below: |phase| <= max|xi| area <= max|xi| L^2 / (4 pi) (isoperimetric)
        # gives their length L; a rest-to-rest segment of length L takes >= max(L / v, 2 sqrt(L / a))
        c = self.config
        L = math.sqrt(4.0 * math.pi * abs(delta) / self._xi_max)
        t_min = max(L / c.max_velocity, 2.0 * math.sqrt(L / c.max_acceleration))
        if t_min / c.knot_spacing() > c.max_knots:
            raise PlanError(
                f"loops of {delta:.6g} rad in total last at least {t_min:.6g} s at max_velocity = "
                f"{c.max_velocity} rad/s, max_acceleration = {c.max_acceleration} rad/s^2: at the knot "
                f"spacing {c.knot_spacing():.3g} s more than max_knots = {c.max_knots} knots"
            )

    def _loops(self, script: Script, at: np.ndarray, delta: float, method: str, count: Optional[int] = None):
        """Steps 2-4 from shape `at`: transfer, loops giving `delta` in total, return."""
        self.check_phase_request(delta, count)
        fam = self.family(method)
        usable = fam.max_phase * (1.0 - 1e-6)
        n = count if count is not None else max(1, int(math.ceil(abs(delta) / usable)))
        if n > self.config.max_loops:
            raise PlanError(
                f"{n} loops needed for {delta:.6g} rad (max {fam.max_phase:.4g} rad per loop) "
                f"exceed max_loops = {self.config.max_loops}"
            )
        per = delta / n
        if abs(per) > usable:
            raise PlanError(
                f"phase per loop {per:.6g} rad exceeds the largest loop's {fam.max_phase:.6g} rad "
                f"inside the limits with margin {self.config.margin}"
            )
        tries = 6 if count is None else 1
        for attempt in range(tries):
            try:
                loop, amp, repeat_as_segments = fam.loop(per, at)
                break
            except PlanError:
                # a Prop. 4 extremal of this phase does not fit the box: more, smaller loops
                if attempt == tries - 1 or n + 1 > self.config.max_loops:
                    raise
                n += 1
                per = delta / n
        q = loop.start
        segs: List[Segment] = []
        tr = self._seg(Line(at, q), "transfer")
        if repeat_as_segments:
            one = self._seg(loop, "loop")
            segs += [one] * n
        elif getattr(fam, "warp", False):
            segs.append(self._loop_segment(loop, n))
        else:
            segs.append(self._seg(loop.with_turns(n), "loop"))
        back = self._seg(Line(q, at), "return")
        for s in [tr, *segs, back]:
            if s is not None:
                script.segments.append(s)
        phase_one = (
            loop_integral(self.system, loop)
            if isinstance(loop, FourierLoop) and loop.A.shape[0] > 8
            else line_integral(self.system, loop)
        )
        return n, amp, phase_one

    # -- public ----------------------------------------------------------------------------------
    def plan_move(self, start: Sequence[float], shape: Sequence[float]) -> Plan:
        """Step 1 alone: straight to `shape`; psi3 drifts by the predicted amount."""
        p0, psi30 = self._check_start(start)
        p1 = self._check_shape(shape, "target shape", self.box)
        script = Script(p0, psi30)
        seg = self._seg(Line(p0, p1), "move")
        if seg is not None:
            script.segments.append(seg)
        return self._plan(script, "move")

    def plan_reorient(
        self,
        start: Sequence[float],
        target_psi3: float,
        target_shape: Optional[Sequence[float]] = None,
        method: Optional[str] = None,
        relative: bool = False,
        shorter_way: bool = True,
        loop_count: Optional[int] = None,
    ) -> Plan:
        """Memo sec. 3.3 steps 1-4: start (psi1, psi2, psi3) [rad] to psi3 = target (absolute, or
        start + target if relative), ending in target_shape (default: the start shape); the
        shorter way round unless shorter_way is False (then exactly target - start); loop_count
        fixes the number of loops (default: as few as fit).
        @throw PlanError for a NaN/inf, a shape outside the limits, or no room for the loops."""
        method = method or self.config.method
        if method not in METHODS:
            raise PlanError(f"method '{method}' unknown; use one of {METHODS}")
        if method == "time_optimal":  # loops, their count and the time law together (time_optimal.py)
            from .time_optimal import plan_reorient as time_optimal_reorient

            return time_optimal_reorient(self, start, target_psi3, target_shape, relative, shorter_way, loop_count)
        p0, psi30 = self._check_start(start)
        if not math.isfinite(target_psi3):
            raise PlanError(f"target psi3 = {target_psi3} is not finite")
        target = psi30 + target_psi3 if relative else float(target_psi3)
        if target_shape is None:  # keep the start shape (pulled inside the margin if it is in the band)
            target_shape = np.clip(p0, self.box.lower, self.box.upper)
        p1 = self._check_shape(target_shape, "target shape", self.box)
        script = Script(p0, psi30)
        seg = self._seg(Line(p0, p1), "move")
        d1 = 0.0
        if seg is not None:
            script.segments.append(seg)
            d1 = seg.phase
        delta = wrap_angle(target - psi30 - d1) if shorter_way else target - psi30 - d1
        # the free joint is continuous: report the target as the equivalent angle actually reached
        reached = psi30 + d1 + delta
        target += 2 * math.pi * round((reached - target) / (2 * math.pi))
        plan_kw = dict(target_psi3=target)
        if abs(delta) > 1e-14:
            if loop_count is not None and not (
                isinstance(loop_count, int) and 1 <= loop_count <= self.config.max_loops
            ):
                raise PlanError(f"loop count {loop_count!r} must be an integer in [1, {self.config.max_loops}]")
            n, amp, per = self._loops(script, p1, delta, method, count=loop_count)
            plan_kw.update(loop_count=n, loop_amplitude=amp, phase_per_loop=per)
        return self._plan(script, method, **plan_kw)

    def plan_loops(
        self, start: Sequence[float], count: int, phase_per_loop: float, method: Optional[str] = None
    ) -> Plan:
        """`count` loops of `phase_per_loop` [rad] each from the start shape (steps 2-4 only)."""
        method = method or self.config.method
        p0, psi30 = self._check_start(start)
        p0 = self._check_shape(p0, "start shape", self.box)
        if not (isinstance(count, int) and count >= 1):
            raise PlanError(f"loop count {count!r} must be an integer >= 1")
        if not math.isfinite(phase_per_loop) or phase_per_loop == 0.0:
            raise PlanError(f"phase per loop {phase_per_loop} must be finite and non-zero")
        script = Script(p0, psi30)
        n, amp, per = self._loops(script, p0, phase_per_loop * count, method, count=count)
        return self._plan(
            script, "loops", target_psi3=psi30 + n * per, loop_count=n, loop_amplitude=amp, phase_per_loop=per
        )

    def plan_correction(
        self,
        measured: Sequence[float],
        target_psi3: float,
        target_shape: Optional[Sequence[float]] = None,
        method: Optional[str] = None,
    ) -> Plan:
        """Option (c): after a run, plan the residual from the measured (psi1, psi2, psi3)."""
        plan = self.plan_reorient(measured, target_psi3, target_shape, method)
        plan.method = "correction"
        return plan


class _MinEffortFamily:
    """Option (b): minimum-effort loops (1 s each) of any phase up to the max-phase family's, with
    a free base point and the joint limits (min_effort.PolygonMinEffort: a direct transcription
    solved by IPOPT; doc/planner.md says why IPOPT and how it compares).  Built once: solutions at
    `table` phases spaced geometrically from 1 % to 97 % of the max-phase family's maximum (each
    warm-started from the previous one, the first from the max-phase shape scaled to its phase);
    a new phase is warm-started from the nearest of them (and of the loops planned since), which
    takes one or two solves of a few IPOPT iterations.  Loops are cached per phase."""

    kind = "min_effort"

    def __init__(self, planner: Planner, table: int = 24) -> None:
        from .min_effort import MinEffortError, PolygonMinEffort

        self.p = planner
        self._mp = planner.family("max_phase")
        self.sign = self._mp.sign
        self.max_phase = self._mp.max_phase
        self.centre = self._mp.centre
        self._error = MinEffortError
        self._cache: Dict[float, tuple] = {}
        self._starts: List[object] = []  # MinEffortSolution, by phase
        try:
            self._solver = PolygonMinEffort(planner.system, planner.box)
            for f in np.geomspace(0.97, 0.01, table):  # from the largest: its corner structure first
                self._solve(self.sign * f * self.max_phase)
        except MinEffortError as e:
            raise PlanError(str(e)) from None

    def _solve(self, phase: float):
        same = [s for s in self._starts if (s.phase > 0) == (phase > 0)]
        if same:
            start = min(same, key=lambda s: abs(math.log(abs(s.phase / phase))))
            try:
                lp, effort, st = self._solver.solve(phase, start=start)
            except self._error:  # a warm start can fail where a cold one succeeds
                start = None
        if not same or start is None:
            guess, _, _ = self._mp.loop(phase, self.centre)
            lp, effort, st = self._solver.solve(phase, guess=guess)
        self._starts.append(st["solution"])
        self._last_iterations = st["iter_count"]
        return lp, effort, st

    def loop(self, phase: float, toward):
        key = round(phase, 15)
        if key not in self._cache:
            try:
                lp, effort, _ = self._solve(phase)
            except self._error as e:
                raise PlanError(
                    f"no minimum-effort loop of phase {phase:.6g} rad inside the limits with margin "
                    f"{self.p.config.margin}: {e}"
                ) from None
            amp = float(np.max(np.linalg.norm(lp.d0(np.linspace(0, 1, 401)) - lp.c[:, None], axis=0)))
            self._cache[key] = (lp, amp)
        lp, amp = self._cache[key]
        start = lp if toward is None else _start_nearest(lp, np.asarray(toward, dtype=float))
        return start, amp, False
