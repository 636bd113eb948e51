"""The reorientation experiment's closed loop, free of ROS (the node wires it to the planner's
action, the driver and the encoder).

For each step (a relative change of psi3, e.g. +pi/2 then -pi/4): run the open-loop script the
planner makes for it, read psi3 from the encoder, and while |error| >= tolerance and fewer than
max_corrections correction scripts ran, plan the residual from the measured state (the planner's
correction step: the same four-step plan, from the measured psi3 to the step's absolute target)
and run it.  `execute(kind, target_mode, target)` runs one script and returns a ScriptResult.

Corrections (option `adaptive`, the default of the experiment) use a two-parameter model of the
rig identified on the run itself, achieved ~ g requested + b, on top of whatever the planner
predicts (on rig physics the planner is friction-aware, skater_planner.friction, so g ~ 1):
  g = sum of the achieved / sum of the requested changes of psi3 over the step's scripts so far
      (weighted by size, so the open-loop script dominates and a tiny correction that stiction
      swallowed does not; clamped to GAIN_RANGE);
  b = mean of achieved - g requested over the step's correction scripts so far (0 before the
      first; clamped to +-OFFSET_MAX): what every script adds whatever it asks, e.g. the body's
      creep while the arms are held between the reading and the next script's end (the held arms'
      sensor-noise dither lets the tether and any residual tilt torque through the stiction);
the next correction asks the planner for (residual - b) / g.  The planner is unchanged by it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

RELATIVE, ABSOLUTE = 0, 1


def wrap(a: float) -> float:
    """a wrapped to (-pi, pi] [rad]."""
    return math.remainder(a, 2 * math.pi)


@dataclass
class ScriptResult:
    """One script as planned and as run.  Angles [rad], times [s]."""

    kind: str  #: "open" or "correction"
    target_psi3: float  #: absolute target (the step's, once run_step has it)
    start_psi3: float  #: measured at the start
    predicted_psi3: float  #: planner's predicted final psi3
    measured_psi3: float  #: encoder after the script and the settle time
    true_psi3: float = math.nan  #: simulator's ground truth (NaN on the real rig)
    duration: float = 0.0
    loop_count: int = 0
    phase_per_loop: float = 0.0
    loop_amplitude: float = 0.0
    min_limit_distance: float = math.nan  #: smallest distance of any knot to the hard joint limits
    within_limits: bool = True
    rms_tracking: List[float] = field(default_factory=list)
    samples_bag: str = ""
    script_id: int = 0  #: the driver's id of the script (its ScriptProgress); 0 = none
    script_stamp: int = 0  #: header stamp of its /planner/script message [ns]; 0 = never planned
    first_cycle: int = 0  #: first and last driver cycle of the samples saved after it (~save_data)
    last_cycle: int = 0
    samples: int = 0  #: samples saved (0 = none)
    message: str = ""
    ok: bool = True  #: the script was planned, accepted and run to its end
    requested: float = math.nan  #: change of psi3 asked of the planner [rad]
    gain: float = math.nan  #: identified achieved/requested gain used for this request
    offset: float = math.nan  #: identified offset used for this request [rad]

    @property
    def error(self) -> float:
        return wrap(self.measured_psi3 - self.target_psi3)

    @property
    def true_error(self) -> float:
        return wrap(self.true_psi3 - self.target_psi3) if math.isfinite(self.true_psi3) else math.nan

    @property
    def open_loop_error(self) -> float:
        """Measured minus predicted: what the model missed [rad]."""
        return wrap(self.measured_psi3 - self.predicted_psi3)

    def as_dict(self) -> Dict[str, object]:
        d = asdict(self)
        d.update(error=self.error, true_error=self.true_error, open_loop_error=self.open_loop_error)
        return d


@dataclass
class StepResult:
    delta: float  #: requested change of psi3 [rad]
    target_psi3: float  #: absolute target [rad]
    scripts: List[ScriptResult]
    tolerance: float

    @property
    def final(self) -> ScriptResult:
        return self.scripts[-1]

    @property
    def converged(self) -> bool:
        return self.final.ok and abs(self.final.error) < self.tolerance

    @property
    def corrections(self) -> int:
        return sum(1 for s in self.scripts if s.kind == "correction")

    def as_dict(self) -> Dict[str, object]:
        return {
            "delta": self.delta,
            "target_psi3": self.target_psi3,
            "tolerance": self.tolerance,
            "converged": self.converged,
            "corrections": self.corrections,
            "final_error": self.final.error,
            "final_true_error": self.final.true_error,
            "open_loop_error": self.scripts[0].error,
            "open_loop_true_error": self.scripts[0].true_error,
            "scripts": [s.as_dict() for s in self.scripts],
        }


def check_config(deltas: Sequence[float], tolerance: float, max_corrections: int) -> None:
    """@throw ValueError naming the bad value and the allowed range."""
    if len(deltas) == 0:
        raise ValueError("no steps given: need at least one delta psi3")
    for d in deltas:
        if not (math.isfinite(d) and 0.0 < abs(d) <= 100.0):
            raise ValueError(f"step delta psi3 = {d} rad must be finite with 0 < |delta| <= 100 rad")
    if not (math.isfinite(tolerance) and 0.0 < tolerance <= 1.0):
        raise ValueError(f"tolerance = {tolerance} rad must be in (0, 1]")
    if not (isinstance(max_corrections, int) and 0 <= max_corrections <= 20):
        raise ValueError(f"max_corrections = {max_corrections!r} must be an integer in [0, 20]")


GAIN_RANGE = (0.5, 2.0)
OFFSET_MAX = 0.05  #: [rad]


def identified_gain(scripts: Sequence[ScriptResult]) -> float:
    """sum achieved / sum requested change of psi3 (unwrapped, encoder) over `scripts`, the sign
    of each request folded in, clamped to GAIN_RANGE (1 if undefined)."""
    num = den = 0.0
    for r in scripts:
        if math.isfinite(r.requested) and abs(r.requested) > 1e-9 and math.isfinite(r.measured_psi3):
            sgn = 1.0 if r.requested > 0 else -1.0
            num += sgn * (r.measured_psi3 - r.start_psi3)
            den += abs(r.requested)
    if den <= 0.0 or not math.isfinite(num):
        return 1.0
    return min(max(num / den, GAIN_RANGE[0]), GAIN_RANGE[1])


def identified_offset(scripts: Sequence[ScriptResult], gain: float) -> float:
    """mean of achieved - gain * requested (unwrapped, encoder) over the correction scripts among
    `scripts`, clamped to +-OFFSET_MAX (0 if there is none)."""
    res = [
        (r.measured_psi3 - r.start_psi3) - gain * r.requested
        for r in scripts
        if r.kind == "correction" and math.isfinite(r.requested) and math.isfinite(r.measured_psi3)
    ]
    if not res or not all(math.isfinite(x) for x in res):
        return 0.0
    return min(max(sum(res) / len(res), -OFFSET_MAX), OFFSET_MAX)


def run_step(
    delta: float,
    execute: Callable[[str, int, float], ScriptResult],
    tolerance: float,
    max_corrections: int,
    log: Optional[Callable[[str], None]] = None,
    adaptive: bool = True,
) -> StepResult:
    """One step: open loop, then corrections until |error| < tolerance or the try limit.
    adaptive: corrections ask for (residual - identified offset) / identified gain (RELATIVE);
    else the planner's plain correction (ABSOLUTE target from the measured state)."""
    first = execute("open", RELATIVE, delta)
    first.requested = delta
    step = StepResult(delta, first.target_psi3, [first], tolerance)
    if log:
        log(f"step {delta:+.4f} rad: open loop -> error {first.error:+.5f} rad {first.message}")
    while step.final.ok and abs(step.final.error) >= tolerance and step.corrections < max_corrections:
        residual = -step.final.error
        if adaptive:
            g = identified_gain(step.scripts)
            b = identified_offset(step.scripts, g)
            ask = (residual - b) / g
            r = execute("correction", RELATIVE, ask)
            r.requested, r.gain, r.offset = ask, g, b
        else:
            r = execute("correction", ABSOLUTE, step.target_psi3)
            r.requested, r.gain = residual, 1.0
        r.target_psi3 = step.target_psi3
        step.scripts.append(r)
        if log:
            log(f"step {delta:+.4f} rad: correction {step.corrections} -> error {r.error:+.5f} rad {r.message}")
    return step


def run_experiment(
    deltas: Sequence[float],
    execute: Callable[[str, int, float], ScriptResult],
    tolerance: float,
    max_corrections: int,
    log: Optional[Callable[[str], None]] = None,
    adaptive: bool = True,
) -> List[StepResult]:
    check_config(deltas, tolerance, max_corrections)
    steps = []
    for d in deltas:
        s = run_step(d, execute, tolerance, max_corrections, log, adaptive)
        steps.append(s)
        if not s.final.ok:
            break
    return steps


def knot_limit_distance(positions: Sequence[Sequence[float]], lower: Sequence[float], upper: Sequence[float]) -> float:
    """Smallest signed distance [rad] of any knot (arm1, arm2) to the box [lower, upper] (< 0: outside)."""
    best = math.inf
    for p in positions:
        for j in range(2):
            best = min(best, p[j] - lower[j], upper[j] - p[j])
    return best


def balanced_shape(rig, near, lower, upper, grid: int = 21):
    """The shape nearest `near` (inside [lower, upper]) whose centre of mass is on the pivot:
    there a tilted shaft exerts no torque for any heading, so the body stays where the script
    left it.  For this rig (equal arms, pivots symmetric) it is the diagonal psi1 = psi2, a curve
    on which the two equations X(psi) = sum m_i x_i = 0 have a Jacobian of rank 1 (an SQP with
    both as constraints fails there); for a rig without that symmetry, isolated points.  So:
    Gauss-Newton with least-norm steps (pseudo-inverse) onto X = 0 from `near` and the box
    centre (and a grid x grid grid if neither gets there); the nearest of the points reached;
    then steps along the set (the Jacobian's null space) towards `near`, each projected back.
    NumPy only.
    @throw ValueError when no such shape exists inside the box."""
    import numpy as np

    near = np.asarray(near, dtype=float)
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    ml = max(
        1e-9, sum(b.mass * (np.linalg.norm(b.pivot) + np.linalg.norm(b.com)) for b in (rig.arm1, rig.middle, rig.arm2))
    )

    def X(P):  # (2, M) -> (2, M), dimensionless
        return np.asarray(rig.mass_moment(P[0], P[1]), dtype=float).reshape(2, -1) / ml

    def jac(P):  # (M, 2, 2): d X_i / d psi_j by central differences
        h = 1e-6
        cols = [(X(P + h * e[:, None]) - X(P - h * e[:, None])) / (2 * h) for e in np.eye(2)]
        return np.stack(cols, axis=-1).transpose(1, 0, 2)

    def project(P):
        P = np.clip(P, lo[:, None], hi[:, None])
        for _ in range(60):
            F = X(P)
            if np.max(np.abs(F)) < 1e-14:
                break
            step = np.einsum("mij,jm->im", np.linalg.pinv(jac(P), rcond=1e-8), F)
            P = np.clip(P - step, lo[:, None], hi[:, None])
        return P

    P = project(np.hstack([near[:, None], 0.5 * (lo + hi)[:, None]]))
    ok = np.linalg.norm(X(P), axis=0) < 1e-10
    if not np.any(ok):  # the grid only when neither reaches the set
        G1, G2 = np.meshgrid(*(np.linspace(lo[i], hi[i], grid) for i in range(2)))
        P = project(np.vstack([G1.ravel(), G2.ravel()]))
        ok = np.linalg.norm(X(P), axis=0) < 1e-10
    if not np.any(ok):
        raise ValueError(f"no shape with the centre of mass on the pivot inside [{list(lower)}, {list(upper)}] rad")
    d = np.sum((P - near[:, None]) ** 2, axis=0)
    d[~ok] = np.inf
    p = P[:, int(np.argmin(d))]
    for _ in range(100):  # along the set towards `near` (nothing to do at an isolated point)
        _, S, Vt = np.linalg.svd(jac(p[:, None])[0])
        null = Vt[S < 1e-6 * max(S[0], 1e-300)]
        if not len(null):
            break
        q = project((p - null.T @ (null @ (p - near)))[:, None])[:, 0]
        if np.linalg.norm(X(q[:, None])) >= 1e-10 or np.sum((q - near) ** 2) >= np.sum((p - near) ** 2):
            break
        done = np.linalg.norm(q - p) < 1e-13
        p = q
        if done:
            break
    return [float(p[0]), float(p[1])]


def recorder_not_ready(
    recorder: str,
    topics: Sequence[str],
    subscribers: Mapping[str, Sequence[str]],
    publishers: Mapping[str, Sequence[str]],
    publisher_uris: Mapping[str, Optional[str]],
    connections: Iterable[Tuple[str, str]],
) -> List[str]:
    """What the recorder node `recorder` still lacks before it records every one of `topics`
    ([] = ready): a topic the master does not list it as a subscriber of, and a live publisher of
    a topic it has no connection from (a message published before the connection is up is lost).
    subscribers, publishers: topic -> node names (the master's getSystemState);
    publisher_uris: node name -> its XML-RPC URI, None for a node that does not answer (a stale
    registration: nothing to connect to); connections: (topic, publisher URI) of the recorder's
    established inbound connections (its getBusInfo)."""
    conn = set(connections)
    out = []
    for t in topics:
        if recorder not in subscribers.get(t, ()):
            out.append(f"{t}: not subscribed")
            continue
        for node in publishers.get(t, ()):
            uri = publisher_uris.get(node)
            if node != recorder and uri is not None and (t, uri) not in conn:
                out.append(f"{t}: not connected to its publisher {node} ({uri})")
    return out
