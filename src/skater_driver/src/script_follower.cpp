// The script part of the reference (script_follower.h).
#include "skater_driver/script_follower.h"

namespace skater_driver
{
ScriptFollower::Phase ScriptFollower::evaluate(double t, const std::array<double, 2>& hold, Reference& r)
{
  if (t < t0_)
  {
    r = Reference();
    r.q = hold;
    return Phase::kWaiting;
  }
  started_ = true;
  r = script_->evaluate(script_->startTime() + (t - t0_));
  if (t - t0_ < script_->duration())
    return Phase::kRunning;
  r.qd = { { 0, 0 } };
  r.qdd = { { 0, 0 } };
  return Phase::kDone;
}

}  // namespace skater_driver
