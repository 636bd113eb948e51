"""Time-optimal reorientation (issue 16 part 4): turn psi3 by a given angle in the least time the
motors allow, choosing loop shape, size, count and time law together.  ROS-free; IPOPT via CasADi.

Model (memo Prop. 2; skater_sim's physics.h with the free joint undriven and frictionless): in
q = (psi3, psi1, psi2), L = 1/2 q'^T Mq(psi) q', Mq = S^T M_theta S (skater_description.model's
k_ij).  The body starts at rest, so p_psi3 = a1 psi1' + (a1 + a2 + a3) psi3' + a3 psi2' = 0 for
ever (eq. 2.5: psi3' = b . psi') and, by Routh's reduction at zero momentum, the arm torques are

    tau = Mr(psi) psi'' + d/dt(Mr) psi' - 1/2 grad_psi(psi'^T Mr psi'),
    Mr = [[k11, k13 c12], [k13 c12, k33]] - (a1, a3)^T (a1, a3) / (a1 + a2 + a3)

(the arms' mass matrix with psi3 eliminated).  Motor (skater_sim physics.cpp Physics::forces and
setDacCounts with skater_description's MotorParams, which the driver inverts too): quasi-static
current, so the torque at the joint is  tau = n K_t (V - K_e n omega) / R  with |V| <= V_max =
min(supply, amp_gain * the largest DAC set-point of the box protocol) (24 V), n the gear ratio
(1: direct drive, memo 4.1); i.e.

    -V_max <= R tau / (n K_t) + n K_e omega <= V_max,   |tau| <= URDF effort,   |omega| <= URDF velocity

(back-EMF: less torque the faster the arm turns the way it pushes, more when it brakes).

Method: direct transcription with free final time T over the whole path from the start shape to
the end shape (at rest at both): N equal intervals of piecewise-constant joint acceleration (the
position a quadratic, the velocity linear in each: the double integrator integrated exactly), the
phase int b . psi' dt by 3-point Gauss per interval (then the 8-point phase made exact by a secant
on the phase asked), torque/voltage limits at both ends of each interval (both sides of every
acceleration jump), the joint box (limits less the planner's margin, less `guard`) at its quarter
points, velocity and acceleration limits exact (linear/constant per interval).  Minimise T (plus
1e-7 of a penalty on acceleration jumps, against chattering controls on singular arcs).  The loop
count is not a variable of a smooth problem: each count n is started from the max-phase script of
n loops time-scaled by TOPP (below) and the fastest result kept.  Afterwards the plan is checked
every 0.2 ms and just inside both ends of every interval (the box exactly: each quadratic's
extremum) and, if a limit is exceeded between the NLP's points, stretched in time by the least
factor that puts it inside (t -> f t divides velocity by f, acceleration and torque by f^2).  If
every solve fails, the fastest TOPP-timed script is the plan (`TimeOptimalResult.fallback`).

Baseline (`topp_script`): the geometric planner's script (its curves fixed) re-timed to the same
limits by a time-optimal path parameterisation (TOPP-RA, Pham & Pham 2018: controllable sets
backwards, greedy forwards, x = s'^2 piecewise linear in s; back-EMF by a fixed-point on x),
rest-to-rest per segment as the geometric planner's segments are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .curves import Curve, Line
from .loops import Box
from .optional import casadi_for
from .reconstruction import line_integral
from .script import Script, Segment


class TimeOptimalError(ValueError):
    """A request the time-optimal planner refuses or cannot solve; names the value and the limit."""


def _casadi():
    return casadi_for("time_optimal", TimeOptimalError)


# ------------------------------------------------------------------------------------------------
# Motor and limits


def _motor(key: str) -> float:
    """The motor constant `key` from skater_description.rig_physics (config/rig_physics.yaml)."""
    from skater_description.rig_physics import load

    return load().motor["motor/" + key]


@dataclass(frozen=True)
class MotorModel:
    """DC servo + voltage amplifier of one arm: skater_description's MotorParams (motor.h, the one
    home the simulator and the driver share; skater_sim doc/sim.md sec. 4; driver.yaml), keys as
    skater_sim's ~physics options (`from_params`); the DAC's range is the box protocol's
    (box_protocol.setpoint_max_voltage: the DBC)."""

    # defaults: skater_description/config/rig_physics.yaml's motor: section (their one home)
    torque_constant: float = field(default_factory=lambda: _motor("torque_constant"))  #: K_t [N m/A]
    back_emf: float = field(default_factory=lambda: _motor("back_emf"))  #: K_e [V s/rad]
    resistance: float = field(default_factory=lambda: _motor("resistance"))  #: [ohm]
    amp_gain: float = field(default_factory=lambda: _motor("amp_gain"))  #: [V/V]
    supply_voltage: float = field(default_factory=lambda: _motor("supply_voltage"))  #: amplifier saturation [V]
    dac_max_voltage: Optional[float] = None  #: largest set-point [V]; None: the box protocol's (DBC)
    gear_ratio: float = 1.0  #: motor turns per arm turn (1: direct drive, memo 4.1)

    KEYS = ("torque_constant", "back_emf", "resistance", "amp_gain", "supply_voltage")

    @staticmethod
    def from_params(values: Mapping[str, float], prefix: str = "motor/") -> "MotorModel":
        """From skater_sim's option names (`motor/torque_constant`, ...; e.g. sim_prescribed's '#'
        lines or /sim/effective_physics flattened); other keys ignored, missing ones default."""
        kw = {k: float(values[prefix + k]) for k in MotorModel.KEYS if prefix + k in values}
        return MotorModel(**kw).validate()

    def validate(self) -> "MotorModel":
        for key in ("torque_constant", "resistance", "amp_gain", "supply_voltage", "gear_ratio", "dac_max_voltage"):
            v = getattr(self, key)
            if v is None and key == "dac_max_voltage":
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise TimeOptimalError(f"motor parameter '{key}' = {v!r} must be a finite number > 0")
        if not (math.isfinite(self.back_emf) and self.back_emf >= 0):
            raise TimeOptimalError(f"motor parameter 'back_emf' = {self.back_emf!r} must be finite and >= 0")
        return self

    @property
    def max_voltage(self) -> float:
        """Largest |V| at the winding [V]: the supply, or the amplified DAC's largest set-point
        (skater_sim's Physics::setDacCounts: clamp(amp_gain * V_dac, +-supply))."""
        dac = self.dac_max_voltage
        if dac is None:
            from .box_protocol import setpoint_max_voltage

            dac = setpoint_max_voltage()
        return min(self.supply_voltage, self.amp_gain * dac)

    def voltage(self, tau, omega):
        """Winding voltage that gives joint torque tau [N m] at joint speed omega [rad/s]."""
        n = self.gear_ratio
        return self.resistance * np.asarray(tau) / (n * self.torque_constant) + n * self.back_emf * np.asarray(omega)

    def torque_bounds(self, omega, effort: float = math.inf):
        """(lowest, highest) joint torque [N m] available at speed omega [rad/s]."""
        n, g = self.gear_ratio, self.gear_ratio * self.torque_constant / self.resistance
        w = np.asarray(omega, dtype=float)
        return (
            np.maximum(-effort, g * (-self.max_voltage - self.back_emf * n * w)),
            np.minimum(effort, g * (self.max_voltage - self.back_emf * n * w)),
        )


@dataclass(frozen=True)
class ActuatorLimits:
    """What the arms can do: URDF <limit effort velocity> per joint, the motor model, an optional
    acceleration limit and a share of the voltage kept back (1: all of it)."""

    effort: Tuple[float, float]  #: [N m]
    velocity: Tuple[float, float]  #: [rad/s]
    motor: MotorModel = field(default_factory=MotorModel)
    max_acceleration: float = math.inf  #: [rad/s^2]
    voltage_fraction: float = 1.0  #: plan with this share of max_voltage

    @staticmethod
    def from_rig(rig, motor: Optional[MotorModel] = None, **overrides) -> "ActuatorLimits":
        """Effort and velocity limits from skater_description.model.Rig (the URDF)."""
        a1, a2 = rig.limits[rig.joint_names[0]], rig.limits[rig.joint_names[1]]
        lim = ActuatorLimits((a1.effort, a2.effort), (a1.velocity, a2.velocity), motor or MotorModel())
        return replace(lim, **overrides).validate()

    def validate(self) -> "ActuatorLimits":
        self.motor.validate()
        for key in ("effort", "velocity"):
            for i, v in enumerate(getattr(self, key)):
                if not (math.isfinite(v) and v > 0):
                    raise TimeOptimalError(f"{key} limit of arm {i + 1} = {v!r} must be finite and > 0 (URDF <limit>)")
        if not (self.max_acceleration > 0):
            raise TimeOptimalError(f"max_acceleration = {self.max_acceleration!r} must be > 0 rad/s^2 (inf: none)")
        if not (0.0 < self.voltage_fraction <= 1.0):
            raise TimeOptimalError(f"voltage_fraction = {self.voltage_fraction!r} must be in (0, 1]")
        return self

    @property
    def voltage(self) -> float:
        """The voltage the plan may use [V]."""
        return self.voltage_fraction * self.motor.max_voltage


# ------------------------------------------------------------------------------------------------
# Reduced arm dynamics


class ArmDynamics:
    """Arm torques of the skater with psi3 eliminated at zero momentum (module doc), as CasADi
    expressions and vectorised numerically.  rotor_inertia: skater_sim's direct-drive rotor
    (RigDynamics: k11 += J_r, k33 += J_r, k22 -= 2 J_r; 0 in memo-ideal mode)."""

    def __init__(self, k, rotor_inertia: float = 0.0) -> None:
        ca = _casadi()
        self.k = k.with_rotors(rotor_inertia) if rotor_inertia else k
        psi, om, u = ca.SX.sym("psi", 2), ca.SX.sym("om", 2), ca.SX.sym("u", 2)
        self.tau_fn = ca.Function("tau", [psi, om, u], [self.tau_expr(ca, psi, om, u)])
        self._maps: Dict[int, object] = {}

    def mass(self, ca, psi):
        """Mr(psi), CasADi 2x2."""
        k = self.k
        c1, c2, c12 = ca.cos(psi[0]), ca.cos(psi[1]), ca.cos(psi[0] - psi[1])
        a1 = k.k11 + k.k12 * c1 + k.k13 * c12
        a2 = k.k12 * c1 + k.k22 + k.k23 * c2
        a3 = k.k13 * c12 + k.k23 * c2 + k.k33
        m = ca.vertcat(a1, a3)
        A = ca.vertcat(ca.horzcat(k.k11, k.k13 * c12), ca.horzcat(k.k13 * c12, k.k33))
        return A - (m @ m.T) / (a1 + a2 + a3)

    def tau_expr(self, ca, psi, om, u):
        """Routh's reduced Euler-Lagrange equations (module doc) for SX symbols psi, om, u."""
        M = self.mass(ca, psi)
        p = M @ om
        return M @ u + ca.jacobian(p, psi) @ om - ca.gradient(0.5 * ca.dot(om, p), psi)

    def tau(self, psi: np.ndarray, om: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Arm torques (2, M) [N m] at positions, velocities, accelerations (each (2, M))."""
        psi, om, u = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (psi, om, u))
        m = psi.shape[1]
        if m not in self._maps:
            self._maps[m] = self.tau_fn.map(m)
        return np.asarray(self._maps[m](psi, om, u))


# ------------------------------------------------------------------------------------------------
# Trajectories as script segments


class QuadraticPath(Curve):
    """Piecewise-quadratic psi(t) on node times t_k (piecewise-constant acceleration u_k), as a
    curve in s = t / T (T = t_N): d1 = T psi', d2 = T^2 psi''.  Run by a Segment with ramp 0
    (s = t / duration) it reproduces psi(t) exactly; stretched by f, velocity / f and
    acceleration / f^2, as stretching time does."""

    closed = False

    def __init__(self, t: np.ndarray, psi: np.ndarray, om: np.ndarray, u: np.ndarray) -> None:
        self.t = np.asarray(t, dtype=float)  # (N + 1,)
        self.psi = np.asarray(psi, dtype=float)  # (2, N + 1)
        self.om = np.asarray(om, dtype=float)  # (2, N + 1)
        self.u = np.asarray(u, dtype=float)  # (2, N)
        self.T = float(self.t[-1])

    def _local(self, s):
        t = np.clip(np.atleast_1d(np.asarray(s, dtype=float)) * self.T, 0.0, self.T)
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.u.shape[1] - 1)
        return k, t - self.t[k]

    def state(self, t):
        """(psi, psi', psi'') each (2, M) at times t [s] (clamped to [0, T])."""
        k, d = self._local(np.asarray(t, dtype=float) / self.T)
        u = self.u[:, k]
        return self.psi[:, k] + self.om[:, k] * d + 0.5 * u * d * d, self.om[:, k] + u * d, u

    def d0(self, s):
        k, d = self._local(s)
        return self.psi[:, k] + self.om[:, k] * d + 0.5 * self.u[:, k] * d * d

    def d1(self, s):
        k, d = self._local(s)
        return self.T * (self.om[:, k] + self.u[:, k] * d)

    def d2(self, s):
        k, _ = self._local(s)
        return self.T * self.T * self.u[:, k]

    def panels(self) -> int:
        return self.u.shape[1]

    def bounds(self, m: int = 0):
        """Exact (min, max) per coordinate: the nodes and each quadratic's extremum inside its interval."""
        lo, hi = self.psi.min(axis=1), self.psi.max(axis=1)
        h = np.diff(self.t)
        with np.errstate(divide="ignore", invalid="ignore"):
            ts = -self.om[:, :-1] / self.u
        inside = np.isfinite(ts) & (ts > 0) & (ts < h[None, :])
        ext = self.psi[:, :-1] - 0.5 * self.om[:, :-1] ** 2 / np.where(inside, self.u, 1.0)
        for i in range(2):
            if np.any(inside[i]):
                lo[i] = min(lo[i], ext[i][inside[i]].min())
                hi[i] = max(hi[i], ext[i][inside[i]].max())
        return lo, hi

    def phase(self, system, order: int = 8) -> float:
        """int b(psi) . psi' dt, Gauss-Legendre of `order` points per interval (the integrand is
        smooth in each interval) [rad]."""
        x, w = np.polynomial.legendre.leggauss(order)
        x, w = 0.5 * (x + 1.0), 0.5 * w
        h = np.diff(self.t)
        d = h[:, None] * x[None, :]  # (N, G)
        p = self.psi[:, :-1, None] + self.om[:, :-1, None] * d + 0.5 * self.u[:, :, None] * d * d
        v = self.om[:, :-1, None] + self.u[:, :, None] * d
        b1, b2 = system.b(p[0], p[1])
        return float(np.sum((b1 * v[0] + b2 * v[1]) * w[None, :] * h[:, None]))


def quadratic_segment(path: QuadraticPath, phase: float, kind: str = "time_optimal") -> Segment:
    return Segment(path, path.T, 0.0, kind, phase)


class ToppSegment(Segment):
    """A curve run with a TOPP time law: s on a grid s_i, x_i = s'^2, constant s'' = a_i between
    (x piecewise linear in s); sigma(t) exact for that law."""

    def __init__(self, curve: Curve, s: np.ndarray, x: np.ndarray, kind: str, phase: float) -> None:
        self.s, self.x = np.asarray(s, float), np.maximum(np.asarray(x, float), 0.0)
        ds = np.diff(self.s)
        self.a = np.diff(self.x) / (2.0 * ds)
        sd = np.sqrt(self.x)
        self.sd = sd
        dt = 2.0 * ds / np.maximum(sd[:-1] + sd[1:], 1e-300)
        self.t = np.concatenate([[0.0], np.cumsum(dt)])
        super().__init__(curve, float(self.t[-1]), 0.0, kind, phase)

    def sigma(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.a.size - 1)
        d = t - self.t[k]
        a = self.a[k]
        return np.minimum(self.s[k] + self.sd[k] * d + 0.5 * a * d * d, 1.0), self.sd[k] + a * d, a

    def stretched(self, f: float) -> "ToppSegment":
        return ToppSegment(self.curve, self.s, self.x / (f * f), self.kind, self.phase)


# ------------------------------------------------------------------------------------------------
# Limits at fine resolution


@dataclass
class LimitReport:
    """Largest use of each limit along a script (1 = at the limit): voltage |V| / V_plan, torque
    |tau| / effort, speed |omega| / velocity, |psi''| / max_acceleration, and the least distance
    to the box [rad] (negative: outside)."""

    voltage: float
    torque: float
    velocity: float
    acceleration: float
    box_distance: float
    samples: int
    max_torque: float = 0.0  #: [N m]
    max_speed: float = 0.0  #: [rad/s]
    max_accel: float = 0.0  #: [rad/s^2]

    def within(self, tol: float = 1e-9) -> bool:
        worst = max(self.voltage, self.torque, self.velocity, self.acceleration)
        return worst <= 1.0 + tol and self.box_distance >= -tol


def sample_times(script: Script, dt: float = 2e-4) -> np.ndarray:
    """Times covering the script at spacing <= dt plus, for every piecewise-quadratic interval, its
    ends (just inside, on both sides of an acceleration jump) and `dt`-spaced points inside."""
    ts = [np.linspace(0.0, script.duration, max(2, int(math.ceil(script.duration / dt)) + 1))]
    off = script.offsets
    for i, seg in enumerate(script.segments):
        c = seg.curve
        if isinstance(c, QuadraticPath) and seg.ramp == 0.0:
            f = seg.duration / c.T
            nodes = off[i] + f * c.t
            eps = 1e-9 * max(1.0, seg.duration)
            ts += [nodes[:-1] + eps, nodes[1:] - eps]
        elif isinstance(seg, ToppSegment):
            ts += [off[i] + seg.t[:-1] + 1e-12, off[i] + seg.t[1:] - 1e-12]
    t = np.unique(np.clip(np.concatenate(ts), 0.0, script.duration))
    return t


def check_limits(
    script: Script, dyn: ArmDynamics, limits: ActuatorLimits, box: Box, t: Optional[np.ndarray] = None
) -> LimitReport:
    """Every limit at the sample times (sample_times by default) and the box exactly (QuadraticPath
    extrema; other curves densely sampled)."""
    t = sample_times(script) if t is None else t
    p, v, a = script.eval(t)
    tau = dyn.tau(p, v, a)
    volt = limits.motor.voltage(tau, v)
    lo, hi = np.array(box.lower), np.array(box.upper)
    dist = float(np.min(np.minimum(p - lo[:, None], hi[:, None] - p)))
    for seg in script.segments:
        blo, bhi = seg.curve.bounds()
        dist = min(dist, float(np.min(np.minimum(blo - lo, hi - bhi))))
    eff, vel = np.asarray(limits.effort)[:, None], np.asarray(limits.velocity)[:, None]
    return LimitReport(
        voltage=float(np.max(np.abs(volt)) / limits.voltage),
        torque=float(np.max(np.abs(tau) / eff)),
        velocity=float(np.max(np.abs(v) / vel)),
        acceleration=float(np.max(np.abs(a)) / limits.max_acceleration),
        box_distance=dist,
        samples=int(t.size),
        max_torque=float(np.max(np.abs(tau))),
        max_speed=float(np.max(np.abs(v))),
        max_accel=float(np.max(np.abs(a))),
    )


def stretch_factor(
    script: Script, dyn: ArmDynamics, limits: ActuatorLimits, t: Optional[np.ndarray] = None, headroom: float = 1e-6
) -> float:
    """Least f >= 1 such that the script run f times slower is within every torque, voltage,
    speed and acceleration limit at the sample times, with `headroom` (relative) to spare.  Under
    t -> f t: omega / f, psi'' / f^2, tau / f^2 (tau is quadratic in (omega, psi'')), so the
    winding voltage is R tau / (n K_t f^2) + n K_e omega / f, a parabola in y = 1/f through 0:
    its allowed y form one interval [0, y_max] unless the back-EMF alone could exceed the limit
    at y < 1 (B^2 / 4 |A| > V_max with B = n K_e omega ~ 0.35 V here), so f by bisection."""
    t = sample_times(script) if t is None else t
    p, v, a = script.eval(t)
    tau = dyn.tau(p, v, a)
    m = limits.motor
    A = m.resistance * tau / (m.gear_ratio * m.torque_constant)
    B = m.gear_ratio * m.back_emf * v
    eff, vel = np.asarray(limits.effort)[:, None], np.asarray(limits.velocity)[:, None]
    s = 1.0 - headroom

    def ok(f):
        y = 1.0 / f
        return (
            np.all(np.abs(A * y * y + B * y) <= s * limits.voltage)
            and np.all(np.abs(tau) * y * y <= s * eff)
            and np.all(np.abs(v) * y <= s * vel)
            and np.all(np.abs(a) * y * y <= s * limits.max_acceleration)
        )

    if ok(1.0):
        return 1.0
    lo, hi = 1.0, 2.0
    while not ok(hi):
        lo, hi = hi, 2.0 * hi
        if hi > 1e6:
            raise TimeOptimalError("no time scaling puts the script within the actuator limits (static torque?)")
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


def stretch_script(script: Script, f: float) -> Script:
    return Script(script.start, script.start_psi3, [s.stretched(f) for s in script.segments]) if f != 1.0 else script


# ------------------------------------------------------------------------------------------------
# TOPP (baseline and initial guesses)


def topp_segment(
    curve: Curve,
    dyn: ArmDynamics,
    limits: ActuatorLimits,
    kind: str = "move",
    phase: float = 0.0,
    grid: int = 2000,
    emf_iterations: int = 3,
) -> Optional[ToppSegment]:
    """The curve rest-to-rest in the least time within the limits (TOPP-RA on `grid` intervals).
    Constraints, linear in (a = s'', x = s'^2) at each grid point:  |p'_j s'' + p''_j x| <= a_max,
    x p'_j^2 <= v_j^2, |alpha_j s'' + beta_j x| <= effort_j and the voltage  -V - e_j <=
    R/(n K_t) (alpha_j s'' + beta_j x) <= V - e_j,  alpha = Mr p', beta = Mr p'' + c(p, p')
    (tau = alpha s'' + beta x: the Coriolis terms are quadratic in the velocity), e_j = n K_e p'_j
    sqrt(x_hat) the back-EMF at the previous pass's x (a fixed point; the result is checked and
    stretched by the caller).  None for a zero-length curve."""
    s = np.linspace(0.0, 1.0, grid + 1)
    d1, d2 = curve.d12(s)
    p = curve.d0(s)
    if float(np.max(np.abs(d1))) < 1e-15:
        return None
    alpha = dyn.tau(p, np.zeros_like(d1), d1)  # Mr p'
    beta = dyn.tau(p, d1, d2)  # Mr p'' + c(p, p')
    m = limits.motor
    cv = m.resistance / (m.gear_ratio * m.torque_constant)
    eff = np.asarray(limits.effort)[:, None]
    V = limits.voltage
    with np.errstate(divide="ignore"):
        xvel = np.min((np.asarray(limits.velocity)[:, None] / np.maximum(np.abs(d1), 1e-300)) ** 2, axis=0)
    ds = 1.0 / grid
    x = np.zeros(grid + 1)
    for _ in range(max(1, emf_iterations)):
        e = m.gear_ratio * m.back_emf * d1 * np.sqrt(x)[None, :]
        # rows: lo <= A a + B x <= hi, (C, grid + 1)
        A = np.vstack([d1, alpha, cv * alpha])
        Bc = np.vstack([d2, beta, cv * beta])
        amax = limits.max_acceleration if math.isfinite(limits.max_acceleration) else 1e12
        lo = np.vstack([-amax * np.ones_like(d1), -eff * np.ones_like(d1), -V - e])
        hi = np.vstack([amax * np.ones_like(d1), eff * np.ones_like(d1), V - e])
        x = _topp_ra(A, Bc, lo, hi, xvel, ds)
    return ToppSegment(curve, s, x, kind, phase)


def _topp_ra(A, B, lo, hi, xmax, ds):
    """x_i = s'^2 at the grid points, rest at both ends, for constraints lo <= A a + B x <= hi."""
    n = A.shape[1]
    eps = 1e-12
    pos, neg = A > eps, A < -eps
    safeA = np.where(pos | neg, A, 1.0)
    # u >= l0 + l1 x  and  u <= u0 + u1 x  from each row (sign of A); rows with A ~ 0 bound x alone
    l0 = np.where(pos, lo / safeA, np.where(neg, hi / safeA, -np.inf))
    l1 = np.where(pos | neg, -B / safeA, 0.0)
    u0 = np.where(pos, hi / safeA, np.where(neg, lo / safeA, np.inf))
    u1 = l1
    # x-only rows: lo <= B x <= hi
    xcap = xmax.copy()
    zero = ~(pos | neg)
    with np.errstate(divide="ignore", invalid="ignore"):
        cap = np.where(zero & (B > 0), hi / B, np.where(zero & (B < 0), lo / B, np.inf))
    xcap = np.minimum(xcap, np.min(cap, axis=0))
    # static pairs: l(x) <= u(x) for every lower/upper pair, plus u >= -x / (2 ds) (x stays >= 0)
    L0 = np.vstack([l0, np.zeros(n)])
    L1 = np.vstack([l1, -np.ones(n) / (2 * ds)])
    coef = L1[:, None, :] - u1[None, :, :]  # (Cl, Cu, n)
    rhs = u0[None, :, :] - L0[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.where(coef > 0, rhs / coef, np.inf)
    xcap = np.minimum(xcap, np.nanmin(up.reshape(-1, n), axis=0))
    xcap = np.maximum(xcap, 0.0)
    # backward: K_i = [0, kmax_i] with the reach u <= (kmax_{i+1} - x) / (2 ds)
    kmax = np.zeros(n)
    kmax[-1] = 0.0
    inv = 1.0 / (2 * ds)
    for i in range(n - 2, -1, -1):
        # l_c(x) <= (kmax_{i+1} - x) inv  ->  (L1_c + inv) x <= kmax_{i+1} inv - L0_c
        c = L1[:, i] + inv
        r = kmax[i + 1] * inv - L0[:, i]
        with np.errstate(divide="ignore", invalid="ignore"):
            bound = np.where(c > 0, r / c, np.where(r >= 0, np.inf, -np.inf))
        kmax[i] = max(0.0, min(xcap[i], float(np.min(bound))))
    # forward: greedy largest u inside the next controllable set
    x = np.zeros(n)
    for i in range(n - 1):
        xi = x[i]
        umax = min(float(np.min(u0[:, i] + u1[:, i] * xi)), (kmax[i + 1] - xi) * inv)
        x[i + 1] = min(max(0.0, xi + 2 * ds * umax), kmax[i + 1])
    return x


def topp_script(script: Script, dyn: ArmDynamics, limits: ActuatorLimits, grid_per_rad: float = 200.0) -> Script:
    """Every segment of a script re-timed by topp_segment (the geometry and phases unchanged),
    then stretched exactly into the limits if a check between grid points asks for it."""
    segs = []
    for seg in script.segments:
        lo, hi = seg.curve.bounds()
        length = float(np.sum(np.linalg.norm(np.diff(seg.curve.d0(np.linspace(0, 1, 4097)), axis=1), axis=0)))
        g = int(min(40000, max(400, grid_per_rad * length)))
        ts = topp_segment(seg.curve, dyn, limits, seg.kind, seg.phase, grid=g)
        if ts is not None:
            segs.append(ts)
    out = Script(script.start, script.start_psi3, segs)
    return stretch_script(out, stretch_factor(out, dyn, limits))


# ------------------------------------------------------------------------------------------------
# The transcription


_GX = np.array([0.5 - math.sqrt(15.0) / 10.0, 0.5, 0.5 + math.sqrt(15.0) / 10.0])
_GW = np.array([5.0, 8.0, 5.0]) / 18.0


@dataclass
class Solution:
    """One solved transcription: the path, its final time, IPOPT's status and iterations."""

    path: QuadraticPath
    T: float
    status: str
    iterations: int
    intervals: int
    loops: int  #: loop count of the initial guess
    phase: float  #: the path's phase by 8-point Gauss per interval [rad]
    winding: float = 0.0  #: turns of the path about the guess's loop centre


class Transcription:
    """The NLP of the module doc for one interval count N, built once; solve() per (start, end,
    delta, initial guess)."""

    def __init__(
        self,
        system,
        dyn: ArmDynamics,
        limits: ActuatorLimits,
        box: Box,
        N: int,
        guard: float = 1e-4,
        regularisation: float = 1e-7,
        max_iter: int = 3000,
        torque_points: Sequence[float] = (0.0, 1.0),
    ) -> None:
        ca = _casadi()
        from .min_effort import skater_b_casadi

        self.N, self.box, self.guard, self.limits = N, box, guard, limits
        k = system.k
        m = limits.motor
        cv = m.resistance / (m.gear_ratio * m.torque_constant)
        ce = m.gear_ratio * m.back_emf
        V = limits.voltage
        eff = np.asarray(limits.effort, dtype=float)
        xk, uk, xn, h = ca.SX.sym("x", 4), ca.SX.sym("u", 2), ca.SX.sym("xn", 4), ca.SX.sym("h")
        psi, om = xk[:2], xk[2:]
        defect = ca.vertcat(xn[:2] - psi - h * om - 0.5 * h * h * uk, xn[2:] - om - h * uk)
        ph = 0
        for g, w in zip(_GX, _GW):
            d = g * h
            pg, vg = psi + d * om + 0.5 * d * d * uk, om + d * uk
            b1, b2 = skater_b_casadi(ca, k, pg[0], pg[1])
            ph = ph + w * h * (b1 * vg[0] + b2 * vg[1])
        lim = []
        for f in torque_points:
            d = f * h
            pg, vg = psi + d * om + 0.5 * d * d * uk, om + d * uk
            tau = dyn.tau_fn(pg, vg, uk)
            lim += [(cv * tau + ce * vg) / V, tau / ca.DM(eff)]
        pos = [psi + (f * h) * om + 0.5 * (f * h) ** 2 * uk for f in (0.25, 0.5, 0.75)]
        F = ca.Function("interval", [xk, uk, xn, h], [defect, ph, ca.vertcat(*lim), ca.vertcat(*pos)])
        Fm = F.map(N)
        # MX with the interval function mapped, not expanded (expanding took a minute at N = 232;
        # solving unexpanded is about as fast)
        X = ca.MX.sym("X", 4, N + 1)
        U = ca.MX.sym("U", 2, N)
        # one step length per interval, chained equal: T = sum h_k without a variable that every
        # interval shares (its dense Hessian row made the derivative set-up O(N^2): 100 s at N = 232)
        H = ca.MX.sym("H", 1, N)
        dfc, phs, lims, poss = Fm(X[:, :-1], U, X[:, 1:], H)
        z = ca.vertcat(ca.vec(X), ca.vec(U), ca.vec(H))
        self.nz = z.shape[0]
        T = ca.sum2(H)
        # smoothness: a small penalty on acceleration jumps (bang-bang optima are flat in some
        # directions; without it IPOPT's controls chatter on singular arcs), in (100 rad/s^2)^2 s
        dU = U[:, 1:] - U[:, :-1]
        obj = T + regularisation * ca.sum2(ca.sum1(dU * dU) * H[:, 1:]) / 100.0**2
        p = ca.MX.sym("p")  # the phase asked
        g = ca.vertcat(ca.vec(dfc), ca.sum2(phs) - p, ca.vec(lims), ca.vec(poss), ca.vec(H[:, 1:] - H[:, :-1]))
        self.ng = (4 * N, 1, 4 * len(torque_points) * N, 6 * N, N - 1)
        opts = {
            "ipopt.print_level": 0,
            "print_time": 0,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-9,
            "ipopt.constr_viol_tol": 1e-10,
            "ipopt.max_iter": max_iter,
            "ipopt.mu_strategy": "adaptive",
        }
        self.solver = ca.nlpsol("time_optimal", "ipopt", {"x": z, "p": p, "f": obj, "g": g}, opts)

    def bounds(self, start, end, guard: Optional[float] = None):
        N = self.N
        guard = self.guard if guard is None else guard
        lo = np.asarray(self.box.lower) + guard
        hi = np.asarray(self.box.upper) - guard
        vel = np.asarray(self.limits.velocity)
        am = self.limits.max_acceleration if math.isfinite(self.limits.max_acceleration) else 1e5
        xl = np.tile(np.r_[lo, -vel], N + 1).reshape(N + 1, 4).T.copy()
        xu = np.tile(np.r_[hi, vel], N + 1).reshape(N + 1, 4).T.copy()
        xl[:, 0] = xu[:, 0] = np.r_[start, 0.0, 0.0]
        xl[:, -1] = xu[:, -1] = np.r_[end, 0.0, 0.0]
        ul, uu = -am * np.ones((2, N)), am * np.ones((2, N))
        lbx = np.r_[xl.T.ravel(), ul.T.ravel(), 1e-6 * np.ones(N)]
        ubx = np.r_[xu.T.ravel(), uu.T.ravel(), 10.0 * np.ones(N)]
        nd, _, nl, npos, nh = self.ng
        lbg = np.r_[np.zeros(nd), 0.0, -np.ones(nl), np.tile(lo, npos // 2), np.zeros(nh)]
        ubg = np.r_[np.zeros(nd), 0.0, np.ones(nl), np.tile(hi, npos // 2), np.zeros(nh)]
        return lbx, ubx, lbg, ubg

    def pack(self, X: np.ndarray, U: np.ndarray, T: float) -> np.ndarray:
        return np.r_[X.T.ravel(), U.T.ravel(), np.full(self.N, T / self.N)]

    def unpack(self, z: np.ndarray):
        N = self.N
        X = z[: 4 * (N + 1)].reshape(N + 1, 4).T
        U = z[4 * (N + 1) : 4 * (N + 1) + 2 * N].reshape(N, 2).T
        return X, U, float(np.sum(z[4 * (N + 1) + 2 * N :]))

    def solve(self, start, end, delta: float, z0: np.ndarray, guard: Optional[float] = None):
        """IPOPT from z0 for the phase delta [rad], the box `guard` [rad] inside the margin box at
        the nodes and quarter points (default: the transcription's).  (z, IPOPT's stats)."""
        lbx, ubx, lbg, ubg = self.bounds(start, end, guard)
        z0 = np.clip(z0, lbx, ubx)
        r = self.solver(x0=z0, p=delta, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        st = self.solver.stats()
        return np.asarray(r["x"]).ravel(), st


def guess_from_script(script: Script, N: int) -> Tuple[np.ndarray, np.ndarray, float]:
    """(X (4, N+1), U (2, N), T) sampled from any timed script at N equal intervals."""
    T = script.duration
    t = np.linspace(0.0, T, N + 1)
    p, v, _ = script.eval(t)
    v[:, 0] = v[:, -1] = 0.0
    h = T / N
    U = np.diff(v, axis=1) / h
    return np.vstack([p, v]), U, T


def path_from_solution(X: np.ndarray, U: np.ndarray, T: float) -> QuadraticPath:
    """The exact double-integrator path of the controls U from X[:, 0] (the NLP's defects are
    ~1e-10: the nodes re-integrated so that position, velocity and acceleration agree exactly)."""
    N = U.shape[1]
    h = T / N
    t = np.linspace(0.0, T, N + 1)
    psi = np.empty((2, N + 1))
    om = np.empty((2, N + 1))
    psi[:, 0], om[:, 0] = X[:2, 0], 0.0
    for k in range(N):  # small N: a loop is clearer than a cumulative formula
        psi[:, k + 1] = psi[:, k] + h * om[:, k] + 0.5 * h * h * U[:, k]
        om[:, k + 1] = om[:, k] + h * U[:, k]
    return QuadraticPath(t, psi, om, U)


def winding(path: QuadraticPath, centre) -> float:
    """Signed turns of the path about `centre` (its total polar angle / 2 pi)."""
    t = np.linspace(0.0, path.T, 20 * path.u.shape[1] + 1)
    p = path.state(t)[0] - np.asarray(centre, dtype=float)[:, None]
    ang = np.unwrap(np.arctan2(p[1], p[0]))
    return float((ang[-1] - ang[0]) / (2 * math.pi))


@dataclass
class TimeOptimalResult:
    """The chosen plan and what was compared: script (one time_optimal segment), the candidates per
    loop count (count -> time [s] before the check, or None: IPOPT's status in `statuses`), the
    TOPP-timed max-phase script of each count (count -> time [s]).  `fallback`: why the script is
    the fastest of those TOPP-timed scripts instead (every solve failed; "" normally)."""

    script: Script
    loops: int
    candidates: Dict[int, Optional[float]]
    baseline: Dict[int, float]
    solution: Optional[Solution]
    stretch: float
    limits: LimitReport
    statuses: Dict[int, str] = field(default_factory=dict)
    fallback: str = ""


class TimeOptimalPlanner:
    """Least-time reorientation for one Planner (model, box, margin) and one set of actuator limits.

    plan(start_shape, end_shape, delta) tries loop counts n_min, n_min + 1, ... n_min + extra (n_min:
    as few max-phase loops as give delta), stopping at the first count slower than a smaller one
    (unless not stop_when_slower), and keeps the fastest; intervals = per_loop * n + 40."""

    def __init__(
        self,
        planner,
        limits: ActuatorLimits,
        per_loop: int = 64,
        extra_counts: int = 2,
        guard: float = 1e-4,
        phase_tolerance: float = 1e-9,
        max_iter: int = 3000,
        stop_when_slower: bool = True,
    ) -> None:
        self.planner = planner
        self.system = planner.system
        if not hasattr(self.system, "k"):
            raise TimeOptimalError("time_optimal needs a SkaterSystem (k_ij)")
        self.limits = limits.validate()
        self.dyn = ArmDynamics(self.system.k)
        self.box = planner.box
        self.per_loop, self.extra, self.guard = per_loop, extra_counts, guard
        self.phase_tolerance, self.max_iter, self.stop_when_slower = phase_tolerance, max_iter, stop_when_slower
        self._nlp: Dict[int, Transcription] = {}

    def transcription(self, N: int) -> Transcription:
        if N not in self._nlp:
            self._nlp[N] = Transcription(
                self.system, self.dyn, self.limits, self.box, N, self.guard, max_iter=self.max_iter
            )
        return self._nlp[N]

    def baseline(self, start_shape, end_shape, delta: float, loops: Optional[int] = None, method: str = "max_phase"):
        """(geometric plan, its script re-timed by TOPP) for `loops` loops (default: as few as fit)."""
        from .planner import PlanError

        s = np.asarray(start_shape, dtype=float)
        try:
            plan = self.planner.plan_reorient(
                [s[0], s[1], 0.0], delta, end_shape, method=method, relative=True, shorter_way=False, loop_count=loops
            )
        except PlanError as e:
            raise TimeOptimalError(str(e)) from None
        return plan, topp_script(plan.script, self.dyn, self.limits)

    def solve_count(
        self, start, end, delta: float, n: int, N: Optional[int] = None, family: str = "max_phase"
    ) -> Tuple[Solution, Script]:
        """The transcription from the TOPP-timed script of n loops of `family`; (solution, that
        TOPP-timed script)."""
        plan, base = self.baseline(start, end, delta, n, method=family)
        N = N or self.per_loop * n + 40
        nlp = self.transcription(N)
        X, U, T = guess_from_script(base, N)
        target, guard = delta, self.guard
        z0 = nlp.pack(X, U, T)
        iters = 0
        lo_b, hi_b = np.asarray(self.box.lower), np.asarray(self.box.upper)
        for _ in range(5):
            for _ in range(4):  # the 3-point phase to the 8-point one: a secant on the phase asked
                z, st = nlp.solve(start, end, target, z0, guard)
                iters += int(st.get("iter_count", 0))
                Xs, Us, Ts = nlp.unpack(z)
                path = path_from_solution(Xs, Us, Ts)
                ph = path.phase(self.system)
                z0 = z
                if abs(ph - delta) <= self.phase_tolerance or not st.get("success", False):
                    break
                target += delta - ph
            # the box is held at the quarter points of each interval: a quadratic's extremum between
            # them can stick out by up to |psi''| (h/4)^2 / 8, unknown before the solve.  If it does,
            # again from this solution with the guard grown by twice the overshoot
            lo, hi = path.bounds()
            dist = float(min(np.min(lo - lo_b), np.min(hi_b - hi)))
            if dist >= 0.0 or not st.get("success", False):
                break
            guard += 2.0 * (-dist)
        centre = self.planner.family("max_phase").centre
        sol = Solution(path, Ts, str(st.get("return_status")), iters, N, n, ph, winding(path, centre))
        return sol, base

    def plan(self, start_shape, end_shape, delta: float, counts: Optional[Sequence[int]] = None) -> TimeOptimalResult:
        """Least-time path from start_shape (at rest, inside the margin box) to end_shape (at rest)
        turning psi3 by delta [rad].  @throw TimeOptimalError if no count gives a plan."""
        start, end = np.asarray(start_shape, float), np.asarray(end_shape, float)
        if not math.isfinite(delta) or delta == 0.0:
            raise TimeOptimalError(f"phase {delta!r} rad must be finite and non-zero")
        for name, p in (("start", start), ("end", end)):
            if not self.box.contains(p, -self.guard):
                raise TimeOptimalError(
                    f"{name} shape ({p[0]:.6g}, {p[1]:.6g}) rad is not inside the joint limits less "
                    f"the margin {self.planner.config.margin} and the guard {self.guard} rad: "
                    f"[{self.box.lower[0] + self.guard:.6g}, "
                    f"{self.box.upper[0] - self.guard:.6g}] rad"
                )
        if counts is None:
            usable = self.planner.family("max_phase").max_phase * (1.0 - 1e-6)
            n0 = max(1, int(math.ceil(abs(delta) / usable)))
            counts = range(n0, n0 + self.extra + 1)
        best, cands, base, scripts, status = None, {}, {}, {}, {}
        for n in counts:
            try:
                sol, scripts[n] = self.solve_count(start, end, delta, n)
            except TimeOptimalError as e:  # no geometric plan of n loops (the baseline): not this count
                cands[n], status[n] = None, str(e)
                continue
            base[n] = scripts[n].duration
            lo, hi = sol.path.bounds()
            inside = bool(np.all(lo >= np.asarray(self.box.lower)) and np.all(hi <= np.asarray(self.box.upper)))
            good = sol.status == "Solve_Succeeded" and abs(sol.phase - delta) <= 1e-6 and inside
            cands[n], status[n] = (sol.T if good else None), sol.status + ("" if inside else " (outside the box)")
            if good and best is not None and sol.T > best.T and self.stop_when_slower:
                break  # a count slower than a smaller one: more loops only add turns (doc/planner.md)
            if good and (best is None or sol.T < best.T):
                best = sol
        if best is None:
            if not scripts:
                raise TimeOptimalError(
                    f"no plan of {delta:.6g} rad with {list(counts)} loops: "
                    + "; ".join(f"{n}: {m}" for n, m in status.items())
                )
            # every solve failed: the fastest TOPP-timed geometric script (within the limits: topp_script)
            n = min(base, key=base.get)
            why = "IPOPT: " + ", ".join(f"{k} loops {v}" for k, v in status.items())
            script = Script(start, 0.0, list(scripts[n].segments))
            rep = check_limits(script, self.dyn, self.limits, self.box)
            return TimeOptimalResult(script, n, cands, base, None, 1.0, rep, status, why)
        script = Script(start, 0.0, [quadratic_segment(best.path, best.phase)])
        f = stretch_factor(script, self.dyn, self.limits)
        script = stretch_script(script, f)
        rep = check_limits(script, self.dyn, self.limits, self.box)
        return TimeOptimalResult(script, best.loops, cands, base, best, f, rep, status)


# ------------------------------------------------------------------------------------------------
# Planner glue: Planner.plan_reorient(method="time_optimal")


def limits_for(planner) -> ActuatorLimits:
    """The limits a Planner plans time-optimal reorientations with: `planner.actuator_limits` if
    set, else the URDF's effort and velocity limits (PlannerConfig) and skater_sim's motor model."""
    lim = getattr(planner, "actuator_limits", None)
    if lim is None:
        c = planner.config
        lim = ActuatorLimits(tuple(c.effort_limit), tuple(c.velocity_limit), MotorModel())
    return lim.validate()


def time_optimal_planner(planner) -> TimeOptimalPlanner:
    """The TimeOptimalPlanner of a Planner for its current limits (built once, cached on it)."""
    lim = limits_for(planner)
    cached = getattr(planner, "_time_optimal", None)
    if cached is None or cached.limits != lim:
        cached = TimeOptimalPlanner(planner, lim)
        planner._time_optimal = cached
    return cached


def plan_reorient(
    planner,
    start,
    target_psi3: float,
    target_shape=None,
    relative: bool = False,
    shorter_way: bool = True,
    loop_count: Optional[int] = None,
):
    """Planner.plan_reorient for method time_optimal: the same arguments and checks (start in the
    hard limits, target shape in the margin box, the target the shorter way round unless not
    `shorter_way`); one least-time path from the start shape (a TOPP-timed straight move into
    the margin box first if it starts outside it) to the target shape.  loop_count: only that
    count (default: TimeOptimalPlanner's comparison).  @throw PlanError."""
    from .planner import Plan, PlanError
    from .systems import wrap_angle

    p0, psi30 = planner._check_start(start)
    if not math.isfinite(target_psi3):
        raise PlanError(f"target psi3 = {target_psi3} is not finite")
    if loop_count is not None and not (isinstance(loop_count, int) and 1 <= loop_count <= planner.config.max_loops):
        raise PlanError(f"loop count {loop_count!r} must be an integer in [1, {planner.config.max_loops}]")
    target = psi30 + target_psi3 if relative else float(target_psi3)
    box = planner.box
    if target_shape is None:
        target_shape = np.clip(p0, box.lower, box.upper)
    p1 = planner._check_shape(target_shape, "target shape", box)
    delta = wrap_angle(target - psi30) if shorter_way else target - psi30
    planner.check_phase_request(delta)
    target = psi30 + delta
    try:
        tp = time_optimal_planner(planner)
        g = tp.guard
        inner = Box(tuple(np.asarray(box.lower) + g), tuple(np.asarray(box.upper) - g))
        q, p1 = np.clip(p0, inner.lower, inner.upper), np.clip(p1, inner.lower, inner.upper)
        segs: List[Segment] = []
        if np.any(q != p0):  # from the band between the limits and the margin: straight in first
            line = Line(p0, q)
            pre = topp_segment(line, tp.dyn, limits_for(planner), "move", line_integral(planner.system, line))
            segs.append(pre.stretched(stretch_factor(Script(p0, 0.0, [pre]), tp.dyn, tp.limits)))
        rest = delta - sum(s.phase for s in segs)
        n, per, res = 0, 0.0, None
        if abs(rest) > 1e-12 or np.any(q != p1):
            res = tp.plan(q, p1, rest, counts=None if loop_count is None else [loop_count])
            segs += res.script.segments
            n, per = res.loops, rest / res.loops
    except TimeOptimalError as e:
        raise PlanError(str(e)) from None
    script = Script(p0, psi30, segs)
    amax = max([1e-9] + [float(np.max(np.abs(script.eval(sample_times(script, 1e-3))[2])))])
    h = min(planner.config.max_knot_spacing, 0.95 * math.sqrt(8.0 * planner.config.knot_tolerance / amax))
    if script.duration / h > planner.config.max_knots:
        raise PlanError(
            f"the script lasts {script.duration:.6g} s: at the knot spacing {h:.3g} s it needs "
            f"{script.duration / h:.4g} knots, more than max_knots = {planner.config.max_knots}"
        )
    amp = 0.0
    if segs:
        pts = script.eval(np.linspace(0.0, script.duration, 2001))[0]
        amp = float(np.max(np.linalg.norm(pts - p1[:, None], axis=0)))
    plan = Plan(
        script,
        "time_optimal",
        target_psi3=target,
        loop_count=n,
        loop_amplitude=amp,
        phase_per_loop=per,
        model=planner.model,
        knot_spacing=h,
    )
    plan.time_optimal = res  # what was compared (TimeOptimalResult; its `fallback` says if IPOPT failed)
    return plan
