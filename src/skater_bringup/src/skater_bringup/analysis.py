"""Experiment bags -> arrays, and the figures computed from them (no ROS master needed).

Reads an experiment bag (skater_bringup experiment): the driver's full-rate samples
(/skater_driver/samples, 2500 Hz ControllerState; else the decimated /skater_driver/controller_state),
the planner's scripts (/planner/script), the simulator's ground truth (/sim/ground_truth) and the
summary (/experiment/summary).  Script runs are found in the samples as contiguous blocks of
script_time >= 0 and matched to the scripts in order.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np


@dataclass
class ScriptData:
    t: np.ndarray            #: knot times from the script start [s]
    pos: np.ndarray          #: (M, 2) knot positions [rad]
    vel: np.ndarray          #: (M, 2)
    psi3: np.ndarray         #: predicted psi3 at the knots [rad]
    loop_count: int
    phase_per_loop: float
    method: str
    target: float


@dataclass
class Run:
    """One script as run: samples of its block and the script."""

    script: ScriptData
    t: np.ndarray            #: bag time of each sample [s since the bag start]
    script_time: np.ndarray
    psi3: np.ndarray         #: encoder
    q: np.ndarray            #: (N, 2)


@dataclass
class Experiment:
    t0: float
    samples: Dict[str, np.ndarray]
    truth: Dict[str, np.ndarray]
    scripts: List[ScriptData]
    runs: List[Run] = field(default_factory=list)
    summary: Optional[dict] = None


def _script(msg) -> ScriptData:
    pts = msg.trajectory.points
    return ScriptData(np.array([p.time_from_start.to_sec() for p in pts]),
                      np.array([p.positions[:2] for p in pts]), np.array([p.velocities[:2] for p in pts]),
                      np.array(msg.predicted_psi3), int(msg.loop_count), float(msg.phase_per_loop), msg.method,
                      float(msg.target_psi3))


def load(bag_path: str) -> Experiment:
    """@throw ValueError when the bag has no driver samples or controller state."""
    import rosbag
    import yaml
    cols = {k: [] for k in ("t", "cycle", "script_time", "psi3", "q", "qd_des", "q_des", "error", "tau")}
    cs = {k: [] for k in cols}
    truth = {k: [] for k in ("t", "psi3", "psi1", "psi2", "L")}
    scripts, summary = [], None
    with rosbag.Bag(bag_path) as bag:
        t0 = bag.get_start_time()
        for topic, m, t in bag.read_messages(topics=["/skater_driver/samples", "/skater_driver/controller_state",
                                                     "/planner/script", "/sim/ground_truth", "/experiment/summary"]):
            if topic in ("/skater_driver/samples", "/skater_driver/controller_state"):
                d = cols if topic == "/skater_driver/samples" else cs
                d["t"].append(m.header.stamp.to_sec() - t0)
                d["cycle"].append(m.cycle)
                d["script_time"].append(m.script_time)
                d["psi3"].append(m.psi3)
                d["q"].append(m.q)
                d["q_des"].append(m.q_desired)
                d["qd_des"].append(m.qd_desired)
                d["error"].append(m.error)
                d["tau"].append(m.tau)
            elif topic == "/planner/script":
                scripts.append(_script(m))
            elif topic == "/sim/ground_truth":
                truth["t"].append(m.header.stamp.to_sec() - t0)
                truth.setdefault("sim_time", []).append(m.sim_time)
                truth["psi3"].append(m.psi3)
                truth["psi1"].append(m.psi1)
                truth["psi2"].append(m.psi2)
                truth["L"].append(m.angular_momentum)
            elif topic == "/experiment/summary":
                summary = yaml.safe_load(m.data)
    src = cols if cols["t"] else cs
    if not src["t"]:
        raise ValueError(f"{bag_path}: no /skater_driver/samples or /skater_driver/controller_state messages")
    s = {k: np.array(v) for k, v in src.items()}
    order = np.argsort(s["t"], kind="stable")
    s = {k: v[order] for k, v in s.items()}
    tr = {k: np.array(v) for k, v in truth.items()}
    if len(tr.get("sim_time", [])):
        # the sim node stamps with its ROS clock, which lags the driver's /clock by up to seconds
        # in lockstep; the box's own time is exact: put it on the driver's clock (constant offset;
        # the least-lagged stamp bounds it to a few ms)
        tr["t"] = tr["sim_time"] + float(np.max(tr["t"] - tr["sim_time"]))
        tr["t"] = tr["t"] + clock_offset(tr["t"], tr["psi3"], s["t"], s["psi3"])
    ex = Experiment(t0, s, tr, scripts, summary=summary)
    ex.runs = split_runs(s, scripts)
    return ex


def clock_offset(t_truth, psi_truth, t_enc, psi_enc, span: float = 2.0, step: float = 2e-3) -> float:
    """Shift [s] to add to t_truth that best lines the truth up with the encoder (least squares of
    the difference over the encoder samples, grid of `step` within +-span): the encoder is on the
    driver's clock, exact to the cycle; 0 when there is too little motion to tell."""
    t_truth, psi_truth = np.asarray(t_truth, float), np.asarray(psi_truth, float)
    t_enc, psi_enc = np.asarray(t_enc, float), np.asarray(psi_enc, float)
    if len(t_truth) < 10 or len(t_enc) < 10 or np.ptp(psi_enc) < 0.01:
        return 0.0
    sel = slice(None, None, max(1, len(t_enc) // 20000))
    te, pe = t_enc[sel], psi_enc[sel]
    best, arg = math.inf, 0.0
    for d in np.arange(-span, span + step / 2, step):
        r = np.interp(te, t_truth + d, psi_truth) - pe
        v = float(np.mean((r - np.median(r)) ** 2))  # the encoder's floor offset is a constant
        if v < best:
            best, arg = v, float(d)
    return arg


def split_runs(s: Dict[str, np.ndarray], scripts: List[ScriptData]) -> List[Run]:
    """Blocks of script_time >= 0 (a new block when script_time falls back or the gap exceeds 0.1 s)."""
    on = s["script_time"] >= 0
    runs, i, n, k = [], 0, len(on), 0
    while i < n and k < len(scripts):
        if not on[i]:
            i += 1
            continue
        j = i + 1
        while j < n and on[j] and s["script_time"][j] >= s["script_time"][j - 1] and s["t"][j] - s["t"][j - 1] < 0.1:
            j += 1
        if j - i > 10:
            runs.append(Run(scripts[k], s["t"][i:j], s["script_time"][i:j], s["psi3"][i:j], s["q"][i:j]))
            k += 1
        i = j
    return runs


def loop_boundaries(sc: ScriptData) -> np.ndarray:
    """Script times [s] at which each loop starts and the last ends (n + 1 values; empty if no loops).

    Every segment starts and ends at rest; the loop segment is the one between the transfer to
    the loop start q and the return from it, and its turns pass through q."""
    if sc.loop_count < 1 or len(sc.t) < 3:
        return np.array([])
    speed = np.linalg.norm(sc.vel, axis=1)
    rest = np.where(speed < 1e-9)[0]
    # segment boundaries: first index of each run of rest knots
    bounds = [rest[0]] + [rest[k] for k in range(1, len(rest)) if rest[k] != rest[k - 1] + 1]
    bounds_end = [rest[k] for k in range(len(rest) - 1) if rest[k + 1] != rest[k] + 1] + [rest[-1]]
    segs = list(zip(bounds_end[:-1], bounds[1:]))
    if not segs:
        return np.array([])
    # the loop segment: the longest one (transfer, loops, return; loops take longest)
    a, b = max(segs, key=lambda ab: sc.t[ab[1]] - sc.t[ab[0]])
    q = sc.pos[a]
    d = np.linalg.norm(sc.pos[a:b + 1] - q, axis=1)
    mins = [a]
    for k in range(1, len(d) - 1):
        if d[k] <= d[k - 1] and d[k] < d[k + 1] and d[k] < 0.05:
            mins.append(a + k)
    mins.append(b)
    times = np.array([sc.t[m] for m in mins])
    times = np.unique(np.round(times, 9))
    if len(times) != sc.loop_count + 1:
        # fall back to equal division of the loop segment
        times = np.linspace(sc.t[a], sc.t[b], sc.loop_count + 1)
    return times


def per_loop_phases(run: Run) -> List[Dict[str, float]]:
    """Loop by loop [rad]: the planner's prediction (the script's predicted psi3: friction-aware
    when the planner is), the frictionless geometric phase of the loop (phase_per_loop) and the
    measured one (encoder)."""
    tb = loop_boundaries(run.script)
    out = []
    for k in range(len(tb) - 1):
        pp = np.interp(tb[k + 1], run.script.t, run.script.psi3) - np.interp(tb[k], run.script.t, run.script.psi3)
        pm = np.interp(tb[k + 1], run.script_time, run.psi3) - np.interp(tb[k], run.script_time, run.psi3)
        out.append({"loop": k + 1, "predicted": float(pp), "frictionless": float(run.script.phase_per_loop),
                    "measured": float(pm)})
    # what happens after the loops (return segment + coasting) counts too
    return out


class MeasuredArms:
    """A script view (duration, eval) of measured arm angles, for the body model.

    The pots' noise (0.6 count rms + a 1.45 mrad count on the simulated box) differentiated at
    2500 Hz is a velocity noise of ~1 rad/s, and Coulomb friction rectifies it: the model's body
    then turns several mrad less than on the clean path (a 10-sample moving average of the
    gradient: -9 mrad on a +90 deg script; the unit test shows it).  So the samples are put on a
    uniform grid and low-passed without phase lag (Butterworth, order 2, forward and backward,
    at `cutoff` Hz) before the velocities are taken.  The scripts' own content is a few Hz; the
    filter rounds their acceleration steps, which moved a clean +90 deg path's result by 0.4 mrad
    at 30 Hz (1.1 at 10 Hz, 0.1 at 60 Hz), while the noise bias left was 0.4-0.6 mrad at 30 Hz
    (2 at 10 Hz, 4 at 60 Hz): measured with the unit test's setup over 5 noise draws."""

    def __init__(self, t: np.ndarray, q: np.ndarray, cutoff: float = 30.0) -> None:
        from scipy import signal
        t = np.asarray(t, dtype=float) - float(np.asarray(t, dtype=float)[0])
        q = np.asarray(q, dtype=float).reshape(len(t), 2).T
        if len(t) < 3 or np.any(np.diff(t) <= 0):
            raise ValueError("measured arms need at least 3 samples at increasing times")
        if not cutoff > 0.0:
            raise ValueError(f"cutoff {cutoff} Hz: must be > 0")
        n = int(round(t[-1] / float(np.median(np.diff(t))))) + 1
        grid = np.linspace(0.0, t[-1], max(n, 3))
        dt = float(grid[1] - grid[0])
        qg = np.array([np.interp(grid, t, x) for x in q])
        wn = cutoff * 2.0 * dt  # of Nyquist
        if not (wn < 1.0 and len(grid) > 9):
            raise ValueError(f"measured arms: {len(grid)} samples at {dt * 1e3:.3g} ms cannot be low-passed at "
                             f"{cutoff} Hz (need > 9 samples and cutoff < {0.5 / dt:.4g} Hz)")
        sos = signal.butter(2, wn, output="sos")
        # pad by reflection about the end values (the arms are at rest there)
        qg = signal.sosfiltfilt(sos, qg, axis=1, padtype="odd", padlen=min(len(grid) - 1, int(3.0 / (cutoff * dt))))
        self.t, self.q = grid, qg
        self.v = np.gradient(qg, grid, axis=1)
        self.duration = float(grid[-1])

    def eval(self, tt):
        tt = np.atleast_1d(np.asarray(tt, dtype=float))
        p = np.array([np.interp(tt, self.t, self.q[0]), np.interp(tt, self.t, self.q[1])])
        v = np.array([np.interp(tt, self.t, self.v[0]), np.interp(tt, self.t, self.v[1])])
        return p, v, np.zeros_like(p)


def model_on_measured_arms(ex: Experiment, body) -> List[Dict[str, float]]:
    """Per script run with simulator truth: the change of psi3 [rad] that the truth shows (from the
    run's start to the time the model's body comes to rest after it), the script's own prediction,
    and `body` (skater_planner.friction.BodyModel) driven by the *measured* arm angles from the
    truth at the start.  The last minus the truth is what the body model misses with the arms'
    tracking taken out (creep, the pots' errors)."""
    rows = []
    if len(ex.truth.get("t", [])) < 2:
        return rows
    tt, tp = ex.truth["t"], ex.truth["psi3"]
    for i, r in enumerate(ex.runs):
        if len(r.t) < 3:
            continue
        # the truth's clock is good to ~0.2 s only (the sim node's stamps): read it where the body
        # is at rest, just before the run and once the model's body has stopped after it
        t_tr = tt
        psi0 = float(np.interp(r.t[0] - 0.2, t_tr, tp))
        pr = body.simulate(MeasuredArms(r.t, r.q), psi0)
        t_end = r.t[0] + pr.duration + (pr.settle_time if math.isfinite(pr.settle_time) else 0.0) + 0.2
        if i + 1 < len(ex.runs):
            t_end = min(t_end, ex.runs[i + 1].t[0])
        rows.append({"script": i + 1, "truth": float(np.interp(t_end, t_tr, tp)) - psi0,
                     "predicted": float(r.script.psi3[-1] - r.script.psi3[0]),
                     "model_measured_arms": pr.final_psi3 - psi0})
    return rows


def measured_changes(ex: Experiment, half_count: float = 0.0) -> List[Optional[tuple]]:
    """Per run: (psi3 at its start, the change of psi3) [rad] the encoder saw, from its first
    sample of the run (+ half_count) to the summary's reading after the run (the experiment's
    measured_psi3, taken once the body had stopped); None where the summary lacks it."""
    scripts = [sc for st in (ex.summary or {}).get("steps", []) for sc in st.get("scripts", [])]
    out: List[Optional[tuple]] = []
    for i, r in enumerate(ex.runs):
        m = scripts[i].get("measured_psi3") if i < len(scripts) else None
        start = float(r.psi3[0]) + half_count
        out.append((start, float(m) - start) if m is not None and math.isfinite(m) else None)
    return out


def identify_friction(ex: Experiment, make_body, measured: Sequence[Optional[tuple]],
                      bounds=(0.05, 20.0)) -> Dict[str, object]:
    """One-parameter fit of the free joint's friction from a recorded run: the scale s on the
    Coulomb and break-away torques (their ratio kept) for which the body model driven by the
    measured arm angles, from each script's measured start (the tether and tilt torques depend on
    the heading), best reproduces the measured change of psi3 of every script (least squares).
    make_body(s) -> BodyModel; measured: measured_changes().  Returns scale, per-script rows, the
    rms residual at the fit and at s = 1."""
    from scipy import optimize
    use = [(i, r, m) for i, (r, m) in enumerate(zip(ex.runs, measured)) if m is not None and len(r.t) >= 3]
    if not use:
        raise ValueError("no script run with a measured change of psi3 to fit")
    arms = [MeasuredArms(r.t, r.q) for _, r, _ in use]
    starts = [m[0] for _, _, m in use]
    target = np.array([m[1] for _, _, m in use])

    def model(scale):
        body = make_body(scale)
        return np.array([body.simulate(a, p0).final_psi3 - p0 for a, p0 in zip(arms, starts)])

    cost = lambda ls: float(np.sum((model(math.exp(ls)) - target) ** 2))
    res = optimize.minimize_scalar(cost, bounds=(math.log(bounds[0]), math.log(bounds[1])), method="bounded",
                                   options={"xatol": 1e-3})
    scale = math.exp(res.x)
    fit, at_one = model(scale), model(1.0)
    rows = [{"script": i + 1, "measured": float(t), "model_prior": float(p0), "model_fit": float(f)}
            for (i, _, _), t, p0, f in zip(use, target, at_one, fit)]
    return {"scale": scale, "rows": rows, "rms": float(np.sqrt(np.mean((fit - target) ** 2))),
            "rms_prior": float(np.sqrt(np.mean((at_one - target) ** 2)))}
