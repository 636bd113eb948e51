"""The verification sweep (shared by test_sweep.py and the benchmark): random start/target
pairs, including targets of +-pi and target shapes on the singular set, planned, then checked
by the independent integrator (verify.integrate_many) and sampled against the joint limits."""

from __future__ import annotations

import math
import time
from typing import Dict

import numpy as np

from .figures import singular_set
from .planner import Planner
from .systems import wrap_angle
from .verify import integrate_many


def random_cases(planner: Planner, n: int, seed: int = 0):
    """n (start (3,), target_psi3, target_shape (2,)) cases inside the margin box."""
    rng = np.random.default_rng(seed)
    box = planner.box
    lo, hi = np.asarray(box.lower), np.asarray(box.upper)
    sing = singular_set(planner.system, n=91)
    sing = sing[np.all((sing >= lo) & (sing <= hi), axis=1)]
    cases = []
    for i in range(n):
        start = np.r_[rng.uniform(lo, hi), rng.uniform(-math.pi, math.pi)]
        kind = i % 10
        if kind == 0:
            target = start[2] + math.pi  # the two ways round are equal: +-pi
        elif kind == 1:
            target = start[2] - math.pi
        elif kind == 2:
            target = start[2] + rng.uniform(-1e-3, 1e-3)  # tiny corrections
        else:
            target = rng.uniform(-math.pi, math.pi)
        if kind in (3, 4) and len(sing):
            shape = sing[rng.integers(len(sing))] + rng.normal(scale=1e-4, size=2)  # near xi = 0
            shape = np.clip(shape, lo, hi)
        else:
            shape = rng.uniform(lo, hi)
        cases.append((start, float(target), shape))
    return cases


def run_sweep(
    planner: Planner, n: int = 1000, seed: int = 0, method: str = "sinusoid", check_samples: bool = True
) -> Dict[str, object]:
    """Plan n cases; returns errors, plan times and the limit check."""
    cases = random_cases(planner, n, seed)
    plans, times = [], []
    for start, target, shape in cases:
        t0 = time.perf_counter()
        plans.append(planner.plan_reorient(start, target, shape, method=method))
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    fin = integrate_many(planner.system, [p.script for p in plans])
    t_verify = time.perf_counter() - t0
    psi_err = np.array([abs(wrap_angle(f - c[1])) for f, c in zip(fin, cases)])
    shape_err = np.array(
        [np.max(np.abs(p.script.eval(np.array([p.script.duration]))[0][:, 0] - c[2])) for p, c in zip(plans, cases)]
    )
    pred_err = np.array([abs(f - p.predicted_final_psi3) for f, p in zip(fin, plans)])
    box = planner.box
    lo, hi = np.asarray(box.lower)[:, None], np.asarray(box.upper)[:, None]
    worst = math.inf  # smallest distance of any sample to the margin box edge (negative: outside)
    n_samples = 0
    if check_samples:
        for p in plans:
            q = p.script.eval(p.script.knot_times(p.knot_spacing))[0]
            n_samples += q.shape[1]
            worst = min(worst, float(np.min(q - lo)), float(np.min(hi - q)))
    return {
        "cases": cases,
        "plans": plans,
        "psi3_error": psi_err,
        "shape_error": shape_err,
        "prediction_error": pred_err,
        "plan_times": np.array(times),
        "verify_time": t_verify,
        "min_margin_distance": worst,
        "samples": n_samples,
        "loops": np.array([p.loop_count for p in plans]),
    }
