// Filtered differentiator for the joint velocities (doc/control.md, "velocity estimate").
//
// Continuous prototype H(s) = wc s / (s + wc): a differentiator below the cut-off wc, a gain of
// wc (not growing with frequency) above it. Discretised with the bilinear (Tustin) map
// s = (2/T)(z-1)/(z+1), with T the actual time between the two samples (so a missed frame, two
// periods apart, is handled without a spike):
//
//   v_k = ((2 - wc T) v_{k-1} + 2 wc (x_k - x_{k-1})) / (2 + wc T)
//
// Properties (tested): a ramp x = r t gives v = r exactly in steady state (H(1) has the
// differentiator's DC slope), at a frequency w the gain is |H(j (2/T) tan(w T / 2))|, and white
// quantisation noise is attenuated compared with the raw difference (x_k - x_{k-1}) / T.
// Stable for any wc T > 0; wc T < 2 keeps the impulse response non-oscillating.
#pragma once

#include <cmath>

namespace skater_driver
{
class VelocityEstimator
{
public:
  /// @param cutoff_hz filter cut-off wc / (2 pi) [Hz], > 0.
  explicit VelocityEstimator(double cutoff_hz = 150.0) : wc_(2.0 * M_PI * cutoff_hz)
  {
  }

  /// Start from position x [rad] at rest.
  void reset(double x)
  {
    x_prev_ = x;
    v_ = 0.0;
    primed_ = true;
  }

  /// Feed the position x [rad] measured dt [s] after the previous one; returns the velocity
  /// estimate [rad/s]. The first call after construction only primes the filter (returns 0).
  /// dt <= 0 or non-finite input leaves the state unchanged.
  double update(double x, double dt)
  {
    if (!primed_)
    {
      reset(x);
      return v_;
    }
    if (!(dt > 0.0) || !std::isfinite(x) || !std::isfinite(dt))
      return v_;
    const double a = wc_ * dt;
    v_ = ((2.0 - a) * v_ + 2.0 * wc_ * (x - x_prev_)) / (2.0 + a);
    x_prev_ = x;
    return v_;
  }

  double velocity() const
  {
    return v_;
  }
  double cutoffRadPerSec() const
  {
    return wc_;
  }

  /// Closed-form gain |H| of the discrete filter at angular frequency w [rad/s], period T [s].
  static double gain(double wc, double w, double T)
  {
    const double wa = 2.0 / T * std::tan(w * T / 2.0);  // pre-warped frequency
    return wc * wa / std::sqrt(wa * wa + wc * wc);
  }

private:
  double wc_;
  double x_prev_ = 0.0;
  double v_ = 0.0;
  bool primed_ = false;
};

}  // namespace skater_driver
