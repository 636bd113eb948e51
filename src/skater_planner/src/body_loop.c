/* The free joint's stick-slip integration loop of skater_planner.friction.BodyModel.simulate,
 * compiled (libskater_planner_body.so, loaded with ctypes; the Python loop is the fallback).
 *
 * It is the Python loop statement for statement: the same IEEE-754 double operations in the same
 * order (built with -ffp-contract=off and without the sin/cos builtins, so no fused multiply-add
 * and no sincos: cos() and sin() are the C library's, as Python's math.cos/math.sin), so its
 * output is the Python loop's bit for bit (test_friction.py checks it).  The scheme (one step) is
 * BodyModel.advance, doc/planner.md "Friction-aware planning":
 *   w0 = (p - L0) / I0, pm = psi + dt/2 w0, ext = -kt (pm - qn) + tilt(pm),
 *   stick while |(L1 - p) - ext dt| <= dt ts, else slip: kinetic friction -tc d, damping c
 *   implicit (midpoint), p1 = (p + dt (ext - tc d) - g (p - 2 Lm)) / (1 + g), g = c dt / (2 Im).
 * No allocation, no I/O: the caller owns every array.
 */
#include <math.h>

/* Bumped whenever the signature or the meaning of an argument changes (checked by the loader). */
int skater_planner_body_abi(void) { return 1; }

/* Script part over n steps of dt (arm[k] = a1 psi1' + a3 psi2', inertia[k] = a1 + a2 + a3 and the
 * mass moment (x0[k], x1[k]) at t = k dt, k = 0..n), then the hold with the arms at rest (inertia
 * ie, mass moment (xe, ye)) in steps of h until the body has stuck two steps in a row, the free
 * case (no stiction, tether or tilt) has no momentum left, or m steps have run.
 * par = {kt, qn, vs, ts, tc, c, gs, dx, dy} (tether stiffness and neutral, stick velocity,
 * static and Coulomb torque, damping, g sin(tilt), cos and sin of the tilt direction).
 * state in: {psi, p, stuck, -, -}; out: {psi, p, stuck, friction impulse, 1 if it came to rest}.
 * psi_out, p_out: n + 1 values; psi_hold, p_hold: up to m.  Returns the hold steps run. */
long skater_planner_body_loop(const double *arm, const double *inertia, const double *x0, const double *x1,
                              long n, double dt, double h, long m, double ie, double xe, double ye,
                              const double *par, double *state, double *psi_out, double *p_out,
                              double *psi_hold, double *p_hold)
{
  const double kt = par[0], qn = par[1], vs = par[2], ts = par[3], tc = par[4], c = par[5];
  const double gs = par[6], dx = par[7], dy = par[8];
  const int has_tilt = gs > 0.0;
  const double mkt = -kt;
  double psi = state[0], p = state[1], impulse = 0.0;
  int stuck = state[2] != 0.0;

  const double hdt = 0.5 * dt, tsdt = dt * ts, tcdt = tc * dt;
  psi_out[0] = psi;
  p_out[0] = p;
  for (long k = 0; k < n; ++k) {
    const double L0 = arm[k], L1 = arm[k + 1], I0 = inertia[k];
    const double im = 0.5 * (inertia[k] + inertia[k + 1]);
    const double lm = 0.5 * (arm[k] + arm[k + 1]);
    const double g = 0.5 * c * dt / im;
    const double g1 = 1.0 + g, lm2 = 2.0 * lm;
    const double w0 = (p - L0) / I0;
    const double pm = psi + hdt * w0;
    double ext = mkt * (pm - qn);
    double p1 = 0.0, lam = 0.0;
    int hold = 0;
    if (has_tilt) {
      const double xm = 0.5 * (x0[k] + x0[k + 1]), ym = 0.5 * (x1[k] + x1[k + 1]);
      const double cs = cos(pm), sn = sin(pm);
      ext += gs * ((cs * xm - sn * ym) * dy - (sn * xm + cs * ym) * dx);
    }
    if (stuck || (-vs < w0 && w0 < vs)) {
      lam = (L1 - p) - ext * dt;
      if (-tsdt <= lam && lam <= tsdt) {
        hold = 1;
      } else if (lam > 0) { /* breaks away backwards: d = -1 */
        p1 = (p + dt * (ext + tc) - g * (p - lm2)) / g1;
        impulse += tcdt;
      } else { /* d = +1 */
        p1 = (p + dt * (ext - tc) - g * (p - lm2)) / g1;
        impulse -= tcdt;
      }
    } else if (w0 > 0) { /* slipping forwards: d = +1 */
      p1 = (p + dt * (ext - tc) - g * (p - lm2)) / g1;
      if (p1 - L1 < 0.0) { /* friction would reverse the motion: it stops within this step */
        lam = (L1 - p) - ext * dt;
        hold = -tsdt <= lam && lam <= tsdt;
      }
      if (!hold) impulse -= tcdt;
    } else { /* d = -1 */
      p1 = (p + dt * (ext + tc) - g * (p - lm2)) / g1;
      if (p1 - L1 > 0.0) {
        lam = (L1 - p) - ext * dt;
        hold = -tsdt <= lam && lam <= tsdt;
      }
      if (!hold) impulse += tcdt;
    }
    if (hold) {
      p = L1;
      stuck = 1;
      impulse += lam;
    } else {
      psi += dt * ((0.5 * (p + p1) - lm) / im);
      p = p1;
      stuck = 0;
    }
    psi_out[k + 1] = psi;
    p_out[k + 1] = p;
  }

  /* hold: L0 = L1 = 0, I0 = I1 = ie (then Im = ie, Lm = 0 exactly) */
  const double gh = 0.5 * c * h / ie, gh1 = 1.0 + gh;
  const double hh = 0.5 * h, tsh = h * ts, tch = tc * h;
  const int at_rest_free = ts == 0.0 && kt == 0.0 && !has_tilt;
  long run = 0, j = 0;
  int rested = 0;
  while (j < m) {
    const double w0 = p / ie;
    const double pm = psi + hh * w0;
    double ext = mkt * (pm - qn);
    double p1 = 0.0, lam = 0.0;
    int held = 0;
    if (has_tilt) {
      const double cs = cos(pm), sn = sin(pm);
      ext += gs * ((cs * xe - sn * ye) * dy - (sn * xe + cs * ye) * dx);
    }
    if (stuck || (-vs < w0 && w0 < vs)) {
      lam = -p - ext * h;
      if (-tsh <= lam && lam <= tsh) {
        held = 1;
      } else if (lam > 0) {
        p1 = (p + h * (ext + tc) - gh * p) / gh1;
        impulse += tch;
      } else {
        p1 = (p + h * (ext - tc) - gh * p) / gh1;
        impulse -= tch;
      }
    } else if (w0 > 0) {
      p1 = (p + h * (ext - tc) - gh * p) / gh1;
      if (p1 < 0.0) {
        lam = -p - ext * h;
        held = -tsh <= lam && lam <= tsh;
      }
      if (!held) impulse -= tch;
    } else {
      p1 = (p + h * (ext + tc) - gh * p) / gh1;
      if (p1 > 0.0) {
        lam = -p - ext * h;
        held = -tsh <= lam && lam <= tsh;
      }
      if (!held) impulse += tch;
    }
    if (held) {
      p = 0.0;
      impulse += lam;
      stuck = 1;
      ++run;
    } else {
      psi += h * (0.5 * (p + p1) / ie);
      p = p1;
      stuck = 0;
      run = 0;
    }
    psi_hold[j] = psi;
    p_hold[j] = p;
    ++j;
    if (run >= 2 || (at_rest_free && fabs(p) < 1e-15)) { /* stuck with the arms at rest: stays */
      rested = 1;
      break;
    }
  }
  state[0] = psi;
  state[1] = p;
  state[2] = stuck;
  state[3] = impulse;
  state[4] = rested;
  return j;
}
