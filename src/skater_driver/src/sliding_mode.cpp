// Sliding-mode joint law (doc/control.md).
#include "skater_driver/sliding_mode.h"

namespace skater_driver
{
const char* SlidingModeGains::check() const
{
  if (!(std::isfinite(lambda) && lambda > 0.0))
    return "lambda must be finite and > 0 [1/s]";
  if (!(std::isfinite(phi) && phi > 0.0))
    return "phi must be finite and > 0 [rad/s]";
  if (!(std::isfinite(k_switch) && k_switch >= 0.0))
    return "k_switch must be finite and >= 0 [rad/s^2]";
  if (!(std::isfinite(k_pe) && k_pe >= 0.0))
    return "k_pe must be finite and >= 0 [1/s^2]";
  if (!(std::isfinite(tau_max) && tau_max > 0.0))
    return "tau_max must be finite and > 0 [N m]";
  return "";
}

SlidingModeOutput slidingModeLaw(const SlidingModeGains& g, double q_d, double qd_d, double q, double qd, double tau_eq,
                                 double inertia)
{
  SlidingModeOutput o;
  o.e = q_d - q;
  o.e_dot = qd_d - qd;
  o.s = o.e_dot + g.lambda * o.e;
  o.tau_eq = tau_eq;
  o.tau_fb = inertia * (g.k_switch * sat(o.s / g.phi) + g.k_pe * o.e);
  double tau = o.tau_eq + o.tau_fb;
  if (!std::isfinite(tau))
  {
    o.tau = 0.0;
    o.saturated = true;
    return o;
  }
  if (tau > g.tau_max)
  {
    tau = g.tau_max;
    o.saturated = true;
  }
  else if (tau < -g.tau_max)
  {
    tau = -g.tau_max;
    o.saturated = true;
  }
  o.tau = tau;
  return o;
}

}  // namespace skater_driver
