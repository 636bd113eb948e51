// The quiet hold (quiet_hold.h).
#include "skater_driver/quiet_hold.h"

#include <algorithm>
#include <cmath>

namespace skater_driver
{
void QuietHold::wake()
{
  quiet_ = { { false, false } };
  count_ = { { 0, 0 } };
}

void QuietHold::apply(bool holding, const Reference& r, const std::array<double, 2>& q_lp,
                      const std::array<double, 2>& v_slow, const std::array<double, 2>& inertia,
                      const std::array<double, 2>& tau_max, std::array<SlidingModeOutput, 2>& out)
{
  for (int j = 0; j < 2; ++j)
  {
    const double e_lp = r.q[j] - q_lp[j], e = std::abs(e_lp);
    if (!holding || !(p_.quiet_band > 0.0) || (quiet_[j] && e > p_.wake_band))
    {
      quiet_[j] = false;
      count_[j] = 0;
    }
    else if (!quiet_[j])
    {
      const bool settled = e < p_.quiet_band && std::abs(v_slow[j]) < p_.quiet_velocity;
      count_[j] = settled ? count_[j] + 1 : 0;
      quiet_[j] = settled && count_[j] >= std::max(1, p_.settle_cycles);
    }
    if (!quiet_[j])
      continue;
    out[j].tau_eq = 0.0;
    out[j].tau_fb = inertia[j] * (p_.stiffness * e_lp - p_.damping * v_slow[j]);
    out[j].tau = std::max(-tau_max[j], std::min(tau_max[j], out[j].tau_fb));
    out[j].saturated = false;
  }
}

}  // namespace skater_driver
