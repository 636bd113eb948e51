"""Checks of planned scripts against skater_sim's C++ physics and against the full Lagrangian
(issue 16 part 4; ROS-free).

* `run_prescribed`: skater_sim's `sim_prescribed` tool (tools/sim_prescribed.cpp) with the arms
  following the script exactly; for a script of piecewise-quadratic segments the samples include
  every node, so the tool's cubic Hermite interpolation between samples is the script itself.
* `chord_rule_bound`: how far the simulator's psi3 may be from the exact int b . dpsi.  With no
  torque on the free joint its midpoint rule keeps p_psi3 = 0 at the substep midpoint exactly
  (doc/sim.md sec. 2), so each substep adds b(psi_bar) . (psi1 - psi0), psi_bar the chord's midpoint.
  Against the exact increment over the arc: (Green) the arc minus its chord encloses an area
  <= (2/3) |dpsi| (|psi''| h^2 / 8) (a parabola's segment), weighted by at most max|xi|; and the
  midpoint rule on the chord errs by <= |dpsi|^3 max|D^2 b| / 24.  Summed over the substeps.
* `stick_slip_bound`: how far a first-order stick-slip integrator of the free joint (the
  planner's BodyModel, the simulator's Karnopp stick-slip) may be from the exact motion, from the
  transitions of a run; `inertia_min` is the I it needs.
* `lagrangian_torques`: arm torques from L = 1/2 q'^T Mq q' (q = (psi3, psi1, psi2),
  Mq = S^T M_theta S from skater_description's mass matrix) by finite differences of L: d/dt of
  dL/dq' (in time, along the path) minus dL/dq (in q) - shares no code with
  time_optimal.ArmDynamics (Routh's reduced form, CasADi).
"""

from __future__ import annotations

import os
import subprocess
from typing import Dict, List, Optional, Sequence

import numpy as np

from .script import Script

S = np.array([[1.0, 1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0]])  # theta = S q, q = (psi3, psi1, psi2)


def command_period() -> float:
    """The box's (and the simulator's) control cycle [s]: box_protocol.command_period (the DBC)."""
    from .box_protocol import command_period as period

    return period()


def find_sim_prescribed() -> Optional[str]:
    """Path of skater_sim's sim_prescribed under CMAKE_PREFIX_PATH (devel/setup.bash), or None."""
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        p = os.path.join(d, "lib", "skater_sim", "sim_prescribed")
        if d and os.access(p, os.X_OK):
            return p
    return None


def sample_times(script: Script, dt: float = 1e-3) -> np.ndarray:
    """Times at spacing <= dt that include every node of the script's piecewise-quadratic
    segments and every segment boundary (so that Hermite interpolation reproduces them)."""
    from .time_optimal import QuadraticPath

    off = script.offsets
    out: List[np.ndarray] = []
    for i, seg in enumerate(script.segments):
        c = seg.curve
        if isinstance(c, QuadraticPath) and seg.ramp == 0.0:
            nodes = off[i] + c.t * (seg.duration / c.T)
        else:
            nodes = np.array([off[i], off[i + 1]])
        h = np.diff(nodes)
        m = np.maximum(1, np.ceil(h / dt).astype(int))
        out += [nodes[k] + h[k] * np.arange(m[k]) / m[k] for k in range(h.size)]
    out.append(np.array([script.duration]))
    return np.unique(np.concatenate(out))


def run_prescribed(
    exe: str,
    urdf: str,
    mode: str,
    script: Script,
    hold: float = 0.5,
    options: Sequence[str] = (),
    dt: float = 1e-3,
    timeout: float = 600.0,
):
    """(physics {key: value} as the tool prints it, rows (M, 4): t, psi3 (from 0), p_psi3, stuck)."""
    t = sample_times(script, dt)
    p, v, _ = script.eval(t)
    text = "\n".join(f"{a:.9f} {b:.12f} {c:.12f} {d:.12f} {e:.12f}" for a, b, c, d, e in zip(t, p[0], p[1], v[0], v[1]))
    out = subprocess.run(
        [exe, urdf, mode, repr(float(hold)), *options], input=text, capture_output=True, text=True, timeout=timeout
    )
    if out.returncode != 0:
        raise RuntimeError(f"sim_prescribed failed ({out.returncode}): {out.stderr.strip()}")
    physics: Dict[str, float] = {}
    rows = []
    for line in out.stdout.splitlines():
        if line.startswith("#"):
            key, val = line[1:].split()
            physics[key] = val if key == "inertia" else float(val)
        else:
            rows.append([float(x) for x in line.split()])
    return physics, np.array(rows)


def chord_rule_bound(system, box, script: Script, substep: float, grid: int = 121) -> float:
    """Upper bound [rad] on |simulator psi3 - exact int b . dpsi| for the script (module doc);
    max|xi| and max (sum_j |D^2 b_j|_F^2)^(1/2) over the box by a grid (D^2 b by central
    differences), |psi'|, |psi''| at every substep."""
    g1, g2 = (np.linspace(box.lower[i], box.upper[i], grid) for i in range(2))
    P1, P2 = np.meshgrid(g1, g2, indexing="ij")
    xi_max = float(np.max(np.abs(system.xi(P1, P2))))
    e = 1e-4
    hess = 0.0
    for j in range(2):
        f = lambda a, b: system.b(a, b)[j]  # noqa: E731
        h11 = (f(P1 + e, P2) - 2 * f(P1, P2) + f(P1 - e, P2)) / e**2
        h22 = (f(P1, P2 + e) - 2 * f(P1, P2) + f(P1, P2 - e)) / e**2
        h12 = (f(P1 + e, P2 + e) - f(P1 + e, P2 - e) - f(P1 - e, P2 + e) + f(P1 - e, P2 - e)) / (4 * e * e)
        hess = hess + h11**2 + h22**2 + 2 * h12**2
    d2b = 1.05 * float(np.sqrt(np.max(hess)))  # 5 % for the grid between its points
    t0 = np.arange(0.0, script.duration, substep)
    _, v0, a0 = script.eval(t0)
    _, v1, a1 = script.eval(np.minimum(t0 + substep, script.duration))
    vmax = np.maximum(np.linalg.norm(v0, axis=0), np.linalg.norm(v1, axis=0))
    amax = np.maximum(np.linalg.norm(a0, axis=0), np.linalg.norm(a1, axis=0))
    ds = vmax * substep + 0.5 * amax * substep**2  # chord length bound
    area = (2.0 / 3.0) * ds * amax * substep**2 / 8.0
    return float(np.sum(xi_max * area + ds**3 * d2b / 24.0))


def inertia_min(k, script: Script, n: int = 2001) -> float:
    """The least inertia of the body about the free joint along the script, arms locked:
    a1 + a2 + a3 of the k_ij (the rotors only add to it) [kg m^2]."""
    pos = script.eval(np.linspace(0.0, script.duration, n))[0]
    a1, a2, a3 = k.a(pos[0], pos[1])
    return float(np.min(a1 + a2 + a3))


def stick_slip_bound(run, par, inertia: float, at: Optional[np.ndarray] = None):
    """A bound of a stick-slip integrator's error in psi3 [rad] along `run` (a friction
    BodyPrediction at step h), at its end or at the times `at`.

    Between transitions the error of one step is second order, negligible here.  A transition is
    placed at the step in which it happens: up to h from the exact time.  A break-away placed h off
    leaves a velocity error of (static - Coulomb torque) / I h, a reversal (slipping the other way
    without sticking) one of 2 Coulomb / I h; either lasts until the body sticks again, which
    removes it, and moves psi3 by that velocity times the time it lasts.  A stick placed h off
    moves psi3 by at most stick_velocity h.  The transitions are read from the run itself: a step
    that keeps psi3 exactly is a stuck one (BodyModel.advance returns psi unchanged), the sign of
    a step is the slip's way.  Worst case: every transition a full step off, all the same way.
    `par`: FreeJointParams; `inertia`: a lower bound of I (inertia_min)."""
    h = float(np.max(np.diff(run.t)))
    way = np.sign(np.diff(run.psi3))
    t = run.t[1:]
    end = float(t[-1])
    times = np.array([end]) if at is None else np.asarray(at, dtype=float)
    break_away = (par.static_torque - par.coulomb_torque) / inertia
    reversal = 2.0 * par.coulomb_torque / inertia
    bound = np.zeros_like(times)
    pending = []  # (time, velocity error per unit h) of the transitions since the last stick
    for i in np.nonzero(way[1:] != way[:-1])[0] + 1:
        if way[i] == 0.0:  # sticks: the velocity errors end here
            for t0, dv in pending:
                bound += h * dv * np.clip(times - t0, 0.0, t[i] - t0)
            bound += np.where(times >= t[i], par.stick_velocity * h, 0.0)
            pending = []
        else:
            pending.append((t[i], break_away if way[i - 1] == 0.0 else reversal))
    for t0, dv in pending:
        bound += h * dv * np.clip(times - t0, 0.0, end - t0)
    return float(bound[0]) if at is None else bound


def mass_q(k, psi1: np.ndarray, psi2: np.ndarray) -> np.ndarray:
    """Mq (M, 3, 3) = S^T M_theta S from skater_description's KCoefficients.mass_matrix."""
    return np.array(
        [S.T @ k.mass_matrix(float(a), float(b)) @ S for a, b in zip(np.atleast_1d(psi1), np.atleast_1d(psi2))]
    )


def _lagrangian(k, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    M = mass_q(k, q[1], q[2])
    return 0.5 * np.einsum("mi,mij,mj->m", qd.T, M, qd.T)


def psi3_rate(k, psi: np.ndarray, om: np.ndarray, p0: Optional[np.ndarray] = None) -> np.ndarray:
    """psi3' from the momentum about the pivot p_psi3 = (Mq q')_0 (0 unless given) at the arms'
    positions and velocities (2, M)."""
    M = mass_q(k, psi[0], psi[1])
    p0 = np.zeros(psi.shape[1]) if p0 is None else np.asarray(p0, dtype=float)
    return (p0 - M[:, 0, 1] * om[0] - M[:, 0, 2] * om[1]) / M[:, 0, 0]


def lagrangian_torques(k, state, t: np.ndarray, dt: float = 1e-5, dq: float = 1e-6) -> np.ndarray:
    """Generalized forces (3, M) on (psi3, psi1, psi2) [N m] at times t from the Euler-Lagrange
    equations with finite differences of L: d/dt dL/dq' by central differences in time (t +- dt;
    keep t at least dt from a jump of the acceleration) of dL/dq' (central differences in q',
    step 1e-3 rad/s: exact for L quadratic in q'), minus dL/dq (central differences in q).
    `state(t)` -> (q (3, M), q' (3, M)) of the motion."""

    def momentum(tt):
        q, qd = state(tt)
        out = np.empty_like(qd)
        for j in range(3):
            e = np.zeros((3, 1))
            e[j] = 1e-3
            out[j] = (_lagrangian(k, q, qd + e) - _lagrangian(k, q, qd - e)) / 2e-3
        return out

    dpdt = (momentum(t + dt) - momentum(t - dt)) / (2 * dt)
    q, qd = state(t)
    dLdq = np.empty_like(q)
    for j in range(3):
        e = np.zeros((3, 1))
        e[j] = dq
        dLdq[j] = (_lagrangian(k, q + e, qd) - _lagrangian(k, q - e, qd)) / (2 * dq)
    return dpdt - dLdq


def plan_state(k, script: Script):
    """state(t) for lagrangian_torques along a script with zero momentum about the pivot (psi3'
    from it; psi3 itself does not enter L)."""

    def state(t):
        p, v, _ = script.eval(np.asarray(t, dtype=float))
        q = np.vstack([np.zeros(p.shape[1]), p])
        return q, np.vstack([psi3_rate(k, p, v), v])

    return state


def sim_state(k, script: Script, rows: np.ndarray):
    """state(t) for lagrangian_torques along what the simulator ran: the arms as the script,
    psi3' from the simulator's p_psi3 (rows' third column, linear between its samples)."""

    def state(t):
        t = np.asarray(t, dtype=float)
        p, v, _ = script.eval(t)
        p0 = np.interp(t, rows[:, 0], rows[:, 2])
        q = np.vstack([np.interp(t, rows[:, 0], rows[:, 1]), p])
        return q, np.vstack([psi3_rate(k, p, v, p0), v])

    return state
