"""Experiment bags -> arrays, and the figures computed from them (no ROS master needed).

Reads an experiment bag (skater_bringup experiment): the driver's full-rate samples
(/skater_driver/samples, 2500 Hz ControllerState; else the decimated /skater_driver/controller_state),
the planner's scripts (/planner/script), the simulator's ground truth (/sim/ground_truth) and the
summary (/experiment/summary).

Runs are matched to scripts through the summary, never by order: each script the experiment ran
has an entry there with the driver's `script_id`, the stamp of its /planner/script message
(`script_stamp`) and the cycles of its saved samples (`first_cycle`..`last_cycle`, `samples`).
A run is the samples of those cycles (script_time >= 0) with the script of that stamp.
`missing_records` names what the bag lacks of what its summary lists (the experiment checks its
bag with it; plot_experiment refuses a bag it finds incomplete).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

SAMPLES_TOPIC = "/skater_driver/samples"
SCRIPT_TOPIC = "/planner/script"
SUMMARY_TOPIC = "/experiment/summary"
#: keys of a summary's script entry that tie it to the bag (skater_bringup.experiment.ScriptResult)
RECORD_KEYS = ("script_id", "script_stamp", "first_cycle", "last_cycle", "samples")


@dataclass
class ScriptData:
    t: np.ndarray  #: knot times from the script start [s]
    pos: np.ndarray  #: (M, 2) knot positions [rad]
    vel: np.ndarray  #: (M, 2)
    psi3: np.ndarray  #: predicted psi3 at the knots [rad]
    loop_count: int
    phase_per_loop: float
    method: str
    target: float
    stamp: int = 0  #: header stamp of the /planner/script message [ns] (0: unknown)
    #: the script's predicted final psi3 [rad] (friction-aware: after the body has come to rest,
    #: which can be tens of mrad past psi3 at the last knot); nan: unknown, psi3[-1] stands in
    predicted_final: float = math.nan


@dataclass
class Run:
    """One script as run: samples of its block and the script."""

    script: ScriptData
    t: np.ndarray  #: bag time of each sample [s since the bag start]
    script_time: np.ndarray
    psi3: np.ndarray  #: encoder
    q: np.ndarray  #: (N, 2)
    number: int = 0  #: the experiment's script number (1, 2, ...: its log, samples_NN.bag)
    script_id: int = 0  #: the driver's script id
    entry: Optional[dict] = None  #: the summary's entry of this script


@dataclass
class Experiment:
    t0: float
    samples: Dict[str, np.ndarray]
    truth: Dict[str, np.ndarray]
    scripts: List[ScriptData]
    runs: List[Run] = field(default_factory=list)
    summary: Optional[dict] = None
    missing: List[str] = field(default_factory=list)  #: missing_records() of the bag against its summary


@dataclass
class RecordIndex:
    """What a bag holds of an experiment, as far as the completeness check needs it."""

    script_stamps: List[int]  #: header stamps [ns] of the /planner/script messages
    sample_cycles: np.ndarray  #: cycle numbers of the /skater_driver/samples messages
    summaries: List[dict]  #: the parsed /experiment/summary messages


def summary_scripts(summary: Optional[dict]) -> List[dict]:
    """The summary's script entries in the order they ran (step by step), numbered from 1 as the
    experiment numbers them: entry i - 1 is script i."""
    return [sc for st in (summary or {}).get("steps", []) for sc in st.get("scripts", [])]


def _label(n: int, e: dict) -> str:
    return f"script {n} ({e.get('kind', '?')}, driver script_id {e.get('script_id', '?')})"


def missing_records(index: RecordIndex, summary: Optional[dict] = None) -> List[str]:
    """What the bag lacks, one line per missing item ([] when complete): the summary itself, and
    for every script the summary lists as planned (script_stamp != 0) its /planner/script message
    and, when it ran (ok), all of its saved samples (`samples` of them within first_cycle..last_cycle).
    summary: the reference (the experiment passes the one it published); None = the bag's own."""
    missing: List[str] = []
    if not index.summaries:
        missing.append(f"the summary ({SUMMARY_TOPIC})")
    ref = summary if summary is not None else (index.summaries[-1] if index.summaries else None)
    if ref is None:
        missing.append("every script and sample block (no summary to list them)")
        return missing
    entries = summary_scripts(ref)
    if not entries:
        missing.append("every script (the summary lists none)")
    stamps = set(int(s) for s in index.script_stamps)
    cycles = np.unique(np.asarray(index.sample_cycles, dtype=np.uint64))
    for n, e in enumerate(entries, 1):
        if any(k not in e for k in RECORD_KEYS):
            missing.append(
                f"{_label(n, e)}: the summary has no {'/'.join(k for k in RECORD_KEYS if k not in e)} "
                "(written by an older experiment: its runs cannot be matched to its scripts)"
            )
            continue
        stamp = int(e["script_stamp"])
        if stamp == 0:
            continue  # never planned: nothing was published or run
        if stamp not in stamps:
            missing.append(f"{_label(n, e)}: its {SCRIPT_TOPIC} message (stamp {stamp * 1e-9:.9f} s)")
        if not e.get("ok", True):
            continue  # refused or not completed: what it saved is not required
        want = int(e["samples"])
        if want <= 0:
            missing.append(f"{_label(n, e)}: its samples (the experiment saved none: {e.get('message', '').strip()})")
            continue
        lo, hi = int(e["first_cycle"]), int(e["last_cycle"])
        have = int(np.searchsorted(cycles, hi, side="right") - np.searchsorted(cycles, lo, side="left"))
        if have < want:
            missing.append(
                f"{_label(n, e)}: {want - have} of its {want} samples (cycles {lo}..{hi}) on {SAMPLES_TOPIC}"
            )
    return missing


def match_runs(
    samples: Dict[str, np.ndarray], scripts: Sequence[ScriptData], summary: Optional[dict], min_samples: int = 10
) -> List[Run]:
    """Runs by the summary's entries: for each script entry, the samples with cycles in
    first_cycle..last_cycle and script_time >= 0, and the script whose stamp is the entry's
    script_stamp.  Entries missing either (see missing_records) give no run.
    samples: arrays "t", "cycle", "script_time", "psi3", "q" sorted by time."""
    by_stamp = {}
    for sc in scripts:
        by_stamp.setdefault(int(sc.stamp), sc)
    runs = []
    cyc = np.asarray(samples.get("cycle", []), dtype=np.uint64)
    for n, e in enumerate(summary_scripts(summary), 1):
        if any(k not in e for k in RECORD_KEYS) or int(e["script_stamp"]) == 0:
            continue
        sc = by_stamp.get(int(e["script_stamp"]))
        if sc is None or len(cyc) == 0:
            continue
        sel = (cyc >= np.uint64(e["first_cycle"])) & (cyc <= np.uint64(e["last_cycle"])) & (samples["script_time"] >= 0)
        idx = np.flatnonzero(sel)
        if len(idx) <= min_samples:
            continue
        runs.append(
            Run(
                sc,
                samples["t"][idx],
                samples["script_time"][idx],
                samples["psi3"][idx],
                samples["q"][idx],
                number=n,
                script_id=int(e["script_id"]),
                entry=e,
            )
        )
    return runs


def _script(msg) -> ScriptData:
    pts = msg.trajectory.points
    return ScriptData(
        np.array([p.time_from_start.to_sec() for p in pts]),
        np.array([p.positions[:2] for p in pts]),
        np.array([p.velocities[:2] for p in pts]),
        np.array(msg.predicted_psi3),
        int(msg.loop_count),
        float(msg.phase_per_loop),
        msg.method,
        float(msg.target_psi3),
        int(msg.header.stamp.to_nsec()),
        float(msg.predicted_final_psi3),
    )


def _raw_cycle(data: bytes) -> int:
    """ControllerState.cycle from the serialised message (Header: seq, stamp, frame_id; then cycle)."""
    (n,) = struct.unpack_from("<I", data, 12)
    (c,) = struct.unpack_from("<Q", data, 16 + n)
    return c


def index_bag(bag_path: str) -> RecordIndex:
    """RecordIndex of a bag (the samples read raw: no message is deserialised but the scripts
    and the summary).  @throw OSError / rosbag.ROSBagException when the bag cannot be read."""
    import rosbag
    import yaml

    stamps, cycles, summaries = [], [], []
    with rosbag.Bag(bag_path) as bag:
        for topic, m, _ in bag.read_messages(topics=[SAMPLES_TOPIC], raw=True):
            cycles.append(_raw_cycle(m[1]))
        for topic, m, _ in bag.read_messages(topics=[SCRIPT_TOPIC, SUMMARY_TOPIC]):
            if topic == SCRIPT_TOPIC:
                stamps.append(int(m.header.stamp.to_nsec()))
            else:
                summaries.append(yaml.safe_load(m.data))
    return RecordIndex(stamps, np.array(cycles, dtype=np.uint64), summaries)


def load(bag_path: str, summary_file: Optional[str] = None) -> Experiment:
    """The bag's data, its runs matched to their scripts through the summary, and what it lacks
    (Experiment.missing).  summary_file: the summary to check against when the bag has none
    (the experiment's summary.yaml).  @throw ValueError when the bag has no driver samples or
    controller state."""
    import os

    import rosbag
    import yaml

    cols = {k: [] for k in ("t", "cycle", "script_time", "psi3", "q", "qd_des", "q_des", "error", "tau")}
    cs = {k: [] for k in cols}
    truth = {k: [] for k in ("t", "psi3", "psi1", "psi2", "L")}
    scripts, summaries = [], []
    with rosbag.Bag(bag_path) as bag:
        t0 = bag.get_start_time()
        for topic, m, t in bag.read_messages(
            topics=[SAMPLES_TOPIC, "/skater_driver/controller_state", SCRIPT_TOPIC, "/sim/ground_truth", SUMMARY_TOPIC]
        ):
            if topic in (SAMPLES_TOPIC, "/skater_driver/controller_state"):
                d = cols if topic == SAMPLES_TOPIC else cs
                d["t"].append(m.header.stamp.to_sec() - t0)
                d["cycle"].append(m.cycle)
                d["script_time"].append(m.script_time)
                d["psi3"].append(m.psi3)
                d["q"].append(m.q)
                d["q_des"].append(m.q_desired)
                d["qd_des"].append(m.qd_desired)
                d["error"].append(m.error)
                d["tau"].append(m.tau)
            elif topic == SCRIPT_TOPIC:
                scripts.append(_script(m))
            elif topic == "/sim/ground_truth":
                truth["t"].append(m.header.stamp.to_sec() - t0)
                truth.setdefault("sim_time", []).append(m.sim_time)
                truth["psi3"].append(m.psi3)
                truth["psi1"].append(m.psi1)
                truth["psi2"].append(m.psi2)
                truth["L"].append(m.angular_momentum)
            elif topic == SUMMARY_TOPIC:
                summaries.append(yaml.safe_load(m.data))
    index = RecordIndex([sc.stamp for sc in scripts], np.array(cols["cycle"], dtype=np.uint64), summaries)
    summary = summaries[-1] if summaries else None
    if summary is None and summary_file and os.path.isfile(summary_file):
        with open(summary_file) as f:
            summary = yaml.safe_load(f)
    missing = missing_records(index, summary)
    src = cols if cols["t"] else cs
    if not src["t"]:
        raise ValueError(
            f"{bag_path}: no {SAMPLES_TOPIC} or /skater_driver/controller_state messages"
            + ("" if not missing else "; missing: " + "; ".join(missing))
        )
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
    ex = Experiment(t0, s, tr, scripts, summary=summary, missing=missing)
    ex.runs = match_runs(s, scripts, summary)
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
    d = np.linalg.norm(sc.pos[a : b + 1] - q, axis=1)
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
        out.append(
            {
                "loop": k + 1,
                "predicted": float(pp),
                "frictionless": float(run.script.phase_per_loop),
                "measured": float(pm),
            }
        )
    # what happens after the loops (return segment + coasting) counts too
    return out


class MeasuredArms:
    """A script view (duration, eval) of measured arm angles, for the body model.

    The pots' noise (0.6 count rms + a 1.45 mrad count on the simulated box) differentiated at
    2500 Hz is a velocity noise of ~1 rad/s, and Coulomb friction rectifies it: the model's body
    then turns several mrad less than on the clean path (even with a 10-sample moving average of
    the gradient; the unit test shows it).  So the samples are put on a uniform grid and
    low-passed without phase lag (Butterworth, order 2, forward and backward, at `cutoff` Hz)
    before the velocities are taken.  The scripts' own content is a few Hz; the filter rounds
    their acceleration steps, which moves a clean path's result more the lower the cutoff, while
    the noise bias left grows with it: bench/bench_measured_arms measures both per cutoff (figures
    on the results page, doc/results/README.md, "MeasuredArms low-pass")."""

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
            raise ValueError(
                f"measured arms: {len(grid)} samples at {dt * 1e3:.3g} ms cannot be low-passed at "
                f"{cutoff} Hz (need > 9 samples and cutoff < {0.5 / dt:.4g} Hz)"
            )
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
        final = r.script.predicted_final if math.isfinite(r.script.predicted_final) else r.script.psi3[-1]
        rows.append(
            {
                "script": r.number or i + 1,
                "truth": float(np.interp(t_end, t_tr, tp)) - psi0,
                "predicted": float(final - r.script.psi3[0]),
                "model_measured_arms": pr.final_psi3 - psi0,
            }
        )
    return rows


def measured_changes(ex: Experiment, half_count: float = 0.0) -> List[Optional[tuple]]:
    """Per run: (psi3 at its start, the change of psi3) [rad] the encoder saw, from its first
    sample of the run (+ half_count) to its summary entry's reading after the run (the
    experiment's measured_psi3, taken once the body had stopped); None where the entry lacks it."""
    out: List[Optional[tuple]] = []
    for r in ex.runs:
        m = (r.entry or {}).get("measured_psi3")
        start = float(r.psi3[0]) + half_count
        out.append((start, float(m) - start) if m is not None and math.isfinite(m) else None)
    return out


def identify_friction(
    ex: Experiment, make_body, measured: Sequence[Optional[tuple]], bounds=(0.05, 20.0)
) -> Dict[str, object]:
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

    def cost(ls):
        return float(np.sum((model(math.exp(ls)) - target) ** 2))

    res = optimize.minimize_scalar(
        cost, bounds=(math.log(bounds[0]), math.log(bounds[1])), method="bounded", options={"xatol": 1e-3}
    )
    scale = math.exp(res.x)
    fit, at_one = model(scale), model(1.0)
    rows = [
        {"script": r.number or i + 1, "measured": float(t), "model_prior": float(p0), "model_fit": float(f)}
        for (i, r, _), t, p0, f in zip(use, target, at_one, fit)
    ]
    return {
        "scale": scale,
        "rows": rows,
        "rms": float(np.sqrt(np.mean((fit - target) ** 2))),
        "rms_prior": float(np.sqrt(np.mean((at_one - target) ** 2))),
    }
