// The calibration motion (calibration_motion.h).
#include "skater_driver/calibration_motion.h"

#include <algorithm>
#include <cmath>

namespace skater_driver
{
void CalibrationMotion::start(uint32_t id, double t, const std::array<double, 2>& q)
{
  arm_ = 0;
  stop_ = 0;
  ref_ = q[0];
  t0_ = t;
  rest_ = 0;
  anchor_ = q[0];
  id_ = id;
  for (auto& a : data_.n)
    a = { { 0, 0 } };
}

void CalibrationMotion::next(double t, double q)
{
  ref_ = q;
  t0_ = t;
  rest_ = 0;
  anchor_ = q;
}

void CalibrationMotion::seek(double t, double q, uint16_t pot, Reference& r, std::array<double, 2>& tau_max)
{
  const int a = arm_;
  const double dir = stop_ == 0 ? -1.0 : 1.0;
  // reference runs toward the stop at `speed`, never more than 1.5 stall_error ahead of the arm
  const double ahead = dir * (ref_ - q);
  if (ahead < 1.5 * p_.stall_error)
    ref_ += dir * p_.speed * period_;
  r.q[a] = ref_;
  r.qd[a] = ahead < 1.5 * p_.stall_error ? dir * p_.speed : 0.0;
  tau_max[a] = std::min(tau_max[a], p_.torque);
  int& n = data_.n[a][stop_];
  // blocked: the reference is well ahead and the arm has not moved (beyond pot noise) for a while.
  // An arm that moves again was not at its stop: the readings taken so far at this stop go.
  if (std::abs(q - anchor_) > p_.stall_motion || ahead <= p_.stall_error)
  {
    anchor_ = q;
    rest_ = 0;
    n = 0;
  }
  else
  {
    ++rest_;
  }
  if (rest_ <= p_.settle_cycles)
    return;
  if (n < kMaxCalSamples)
    data_.counts[a][stop_][n++] = pot;
  if (n >= std::min(p_.samples, kMaxCalSamples))
  {
    ++stop_;
    next(t, q);
  }
}

bool CalibrationMotion::centre(double q, Reference& r)
{
  // back to the middle of the travel (in the present calibration's angles), 3x the seek speed
  const int a = arm_;
  const double mid = 0.5 * (limits_[a].lower + limits_[a].upper);
  const double step = 3.0 * p_.speed * period_;
  const double d = mid - ref_;
  ref_ += std::abs(d) <= step ? d : (d > 0 ? step : -step);
  r.q[a] = ref_;
  r.qd[a] = std::abs(d) <= step ? 0.0 : (d > 0 ? 3.0 * p_.speed : -3.0 * p_.speed);
  return std::abs(d) <= step && std::abs(q - mid) < 0.05;
}

CalibrationMotion::Status CalibrationMotion::step(double t, const std::array<double, 2>& q,
                                                  const std::array<uint16_t, 2>& pot, std::array<double, 2>& hold,
                                                  Reference& r, std::array<double, 2>& tau_max)
{
  const int a = arm_;
  r = Reference();
  r.q = hold;
  if (t - t0_ > p_.timeout)
    return Status::kFailed;
  if (stop_ < 2)
  {
    seek(t, q[a], pot[a], r, tau_max);
    return Status::kRunning;
  }
  if (!centre(q[a], r))
    return Status::kRunning;
  hold[a] = 0.5 * (limits_[a].lower + limits_[a].upper);
  if (a == 1)
    return Status::kDone;
  arm_ = 1;
  stop_ = 0;
  next(t, q[1]);
  return Status::kRunning;
}

}  // namespace skater_driver
