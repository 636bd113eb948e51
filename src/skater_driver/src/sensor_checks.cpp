// Potentiometer plausibility: jumps and stuck readings (sensor_checks.h).
#include "skater_driver/sensor_checks.h"

#include <cmath>

namespace skater_driver
{
void SensorChecks::reset()
{
  w_ = {};
  have_prev_ = { { false, false } };
}

bool SensorChecks::jump(int j, double counts, double rad_per_count, double dt, double v, double tau_max, double inertia)
{
  const bool had = have_prev_[j];
  const double prev = prev_[j];
  have_prev_[j] = true;
  prev_[j] = counts;
  if (!had || !(rad_per_count > 0.0) || !(inertia > 0.0) || !(dt > 0.0))
    return false;
  const double c = rad_per_count;
  const double carried = v * dt / c;  // counts the arm's velocity carries it
  const double accel = 0.5 * std::abs(tau_max) / inertia * dt * dt / c;
  const double dev = std::abs(counts - prev - carried);
  return !(dev <= accel + p_.jump_slack_counts);
}

bool SensorChecks::stuck(int j, double counts, double rad_per_count, double dt, double tau, double v, double inertia)
{
  Window& w = w_[j];
  if (!(std::abs(v) <= p_.rest_velocity))
  {
    w.open = false;  // moving: a reading that changes is no evidence either way
    return false;
  }
  if (!w.open || std::abs(counts - w.anchor) >= 2.0)
  {
    w.open = true;
    w.anchor = counts;
    w.v0 = v;
    w.p = 0.0;
    w.d = 0.0;
    return false;
  }
  if (!(inertia > 0.0) || !(rad_per_count > 0.0) || !(dt > 0.0))
    return false;
  const double a = std::abs(tau) - p_.stuck_torque_floor;
  const double tau_eff = a > 0.0 ? std::copysign(a, tau) : 0.0;
  // trapezoid on the momentum, then on the displacement
  const double p0 = w.p;
  w.p += tau_eff * dt;
  w.d += (w.v0 + 0.5 * (p0 + w.p) / inertia) * dt;
  return std::abs(w.d) > p_.stuck_counts * rad_per_count && std::abs(counts - w.anchor) <= 1.0;
}

}  // namespace skater_driver
