"""An independent reference for min_effort (issue 16 part 3): direct multiple shooting (states
and piecewise-constant controls, Simpson phase quadrature, 320 intervals: 2.5x the planner's grid)
solved by IPOPT, sharing nothing with min_effort.py but the formula of b (eq. 2.5, written out
again here).  Used by test/test_min_effort.py and bench/bench_planner."""

import numpy as np


def reference_effort(system, box, phase, guess, N=320):
    """Direct multiple shooting: psi_k (k < N, closed), u_k constant on [k/N, (k+1)/N],
    psi_{k+1} = psi_k + u_k / N; phase = sum of Simpson's rule of b . u over each interval;
    cost sum |u_k|^2 / N; psi_k in the box.  Free base point.  Returns IPOPT's optimal cost."""
    import casadi as ca

    k = system.k

    def b(p1, p2):
        c1, c2, c12 = ca.cos(p1), ca.cos(p2), ca.cos(p1 - p2)
        a1 = k.k11 + k.k12 * c1 + k.k13 * c12
        a2 = k.k12 * c1 + k.k22 + k.k23 * c2
        a3 = k.k13 * c12 + k.k23 * c2 + k.k33
        return -a1 / (a1 + a2 + a3), -a3 / (a1 + a2 + a3)

    P = ca.MX.sym("P", 2, N)
    U = ca.MX.sym("U", 2, N)
    Pn = ca.horzcat(P[:, 1:], P[:, 0])
    dyn = Pn - P - U / N
    pa, pb, u = ca.SX.sym("a", 2), ca.SX.sym("b", 2), ca.SX.sym("u", 2)
    pm = 0.5 * (pa + pb)
    f = [b(q[0], q[1]) for q in (pa, pm, pb)]
    simpson = sum(wt * (fi[0] * u[0] + fi[1] * u[1]) for wt, fi in zip((1, 4, 1), f)) / (6.0 * N)
    F = ca.Function("F", [pa, pb, u], [simpson]).map(N)
    phase_expr = ca.sum2(F(P, Pn, U))
    x = ca.vertcat(ca.vec(P), ca.vec(U))
    nlp = {"x": x, "f": ca.sumsqr(U) / N, "g": ca.vertcat(ca.vec(dyn), phase_expr - phase)}
    s = ca.nlpsol(
        "ref",
        "ipopt",
        nlp,
        {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-10, "ipopt.max_iter": 1000},
    )
    t = np.arange(N) / N
    P0 = guess.d0(t)
    U0 = (np.roll(P0, -1, axis=1) - P0) * N
    lo = np.r_[np.tile(box.lower, N), -np.inf * np.ones(2 * N)]
    hi = np.r_[np.tile(box.upper, N), np.inf * np.ones(2 * N)]
    r = s(x0=np.r_[P0.T.ravel(), U0.T.ravel()], lbx=lo, ubx=hi, lbg=0.0, ubg=0.0)
    assert s.stats()["success"], s.stats()["return_status"]
    return float(r["f"])
