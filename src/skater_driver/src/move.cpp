// The minimum-jerk move and its feasibility check (move.h).
#include "skater_driver/move.h"

#include <algorithm>
#include <cstdio>

namespace skater_driver
{
bool MoveReference::evaluate(double t, Reference& r) const
{
  const double x = std::max(0.0, std::min(1.0, (t - t0_) / T_));
  const double sp = MinJerk::position(x);
  const double sv = MinJerk::velocity(x) / T_;
  const double sa = MinJerk::acceleration(x) / (T_ * T_);
  for (int j = 0; j < 2; ++j)
  {
    const double d = to_[j] - from_[j];
    r.q[j] = from_[j] + d * sp;
    r.qd[j] = d * sv;
    r.qdd[j] = d * sa;
  }
  if (x < 1.0)
    return false;
  r = Reference();
  r.q = to_;
  return true;
}

MoveCheck checkMove(const ScriptLimits& lim, const std::array<double, 2>& from, const std::array<double, 2>& target,
                    double duration)
{
  MoveCheck c;
  if (!(std::isfinite(duration) && duration > 0.0))
  {
    c.code = MoveCheck::kBadDuration;
    return c;
  }
  for (int j = 0; j < 2; ++j)
  {
    c.joint = j;
    c.target = target[j];
    c.lo = lim.joint[j].lower + lim.position_margin;
    c.hi = lim.joint[j].upper - lim.position_margin;
    if (!(std::isfinite(target[j]) && target[j] >= c.lo && target[j] <= c.hi))
    {
      c.code = MoveCheck::kOutsideBand;
      return c;
    }
    c.distance = std::abs(target[j] - from[j]);
    c.peak_velocity = MinJerk::kPeakVelocity * c.distance / duration;
    c.peak_acceleration = MinJerk::peakAcceleration() * c.distance / (duration * duration);
    if (!(c.peak_velocity <= lim.max_velocity && c.peak_acceleration <= lim.max_acceleration))
    {
      c.code = MoveCheck::kTooFast;
      return c;
    }
  }
  c = MoveCheck();
  return c;
}

std::string describe(const MoveCheck& c, const ScriptLimits& lim, double duration)
{
  static const char* names[2] = { "arm1_joint", "arm2_joint" };
  char buf[320];
  switch (c.code)
  {
    case MoveCheck::kOk:
      return "";
    case MoveCheck::kBadDuration:
      std::snprintf(buf, sizeof buf, "duration = %g s must be finite and > 0", duration);
      return buf;
    case MoveCheck::kOutsideBand:
      std::snprintf(buf, sizeof buf,
                    "target %s = %g rad outside [lower + script/position_margin, upper - script/position_margin] = "
                    "[%.4f, %.4f] rad",
                    names[c.joint], c.target, c.lo, c.hi);
      return buf;
    case MoveCheck::kTooFast:
      std::snprintf(buf, sizeof buf,
                    "move of %s by %.4f rad in %.3f s needs peak velocity %.3f rad/s (limit %.3f) and acceleration "
                    "%.3f rad/s^2 (limit %.3f): make it longer",
                    names[c.joint], c.distance, duration, c.peak_velocity, lim.max_velocity, c.peak_acceleration,
                    lim.max_acceleration);
      return buf;
  }
  return "?";
}

}  // namespace skater_driver
