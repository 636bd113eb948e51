// The fault-clearing handshake (reset_handshake.h).
#include "skater_driver/reset_handshake.h"

namespace skater_driver
{
ResetHandshake::Outcome ResetHandshake::settle(bool box_fault, SafetyMonitor& safety)
{
  if (!pending_)
    return Outcome::kNone;
  if (!box_fault && safety.reset())
  {
    pending_ = false;
    return Outcome::kAccepted;
  }
  if (left_ > 0)
    return Outcome::kNone;
  pending_ = false;
  causes_ = safety.causes() | (box_fault ? fault::kBoxFault : 0U);
  return Outcome::kRejected;
}

bool ResetHandshake::clearFaultBit(bool enable, bool estop)
{
  const bool bit = !enable && !estop && left_ > 0;
  if (left_ > 0)
    --left_;
  if (left_ == 0)
    startup_ = false;
  return bit;
}

}  // namespace skater_driver
