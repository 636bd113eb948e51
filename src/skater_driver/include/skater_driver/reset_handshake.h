// The fault-clearing handshake with the box (doc/control.md §7): at start-up and on every reset
// the driver sends clear_fault (with enable off) for clear_fault_cycles, so that the box's own
// latch clears too; a reset while a fault is latched is answered only when the driver's latch
// clears (no cause present, the box reports no fault) or, failing that, when the clearing ends.
// ROS-free, RT-safe.
#pragma once

#include "skater_driver/faults.h"

#include <cstdint>

namespace skater_driver
{
class ResetHandshake
{
public:
  enum class Outcome : uint8_t
  {
    kNone,      ///< nothing to answer this cycle
    kAccepted,  ///< the latch cleared: answer reset id() with success
    kRejected,  ///< the clearing ended with a cause present: answer id() with causes()
  };

  /// Starts with the start-up clearing.
  explicit ResetHandshake(int clear_fault_cycles) : cycles_(clear_fault_cycles), left_(clear_fault_cycles)
  {
  }

  /// A reset with nothing latched: only the box's latch is cleared.
  void clearBox()
  {
    left_ = cycles_;
  }
  /// A reset of a latched fault (request id): answered by settle().
  void request(uint32_t id)
  {
    pending_ = true;
    id_ = id;
    left_ = cycles_;
  }

  /// After this cycle's safety update: clears the latch if it can. box_fault: the box reports a
  /// fault now.
  Outcome settle(bool box_fault, SafetyMonitor& safety);
  /// The command's clear_fault bit this cycle (motors disabled, no e-stop sent), counting the
  /// clearing down.
  bool clearFaultBit(bool enable, bool estop);

  /// The box's fault report is believed: start-up clearing over and no clearing under way.
  bool trustBox() const
  {
    return !startup_ && left_ == 0;
  }
  bool pending() const
  {
    return pending_;
  }
  bool clearing() const
  {
    return left_ > 0;
  }
  uint32_t id() const
  {
    return id_;
  }
  /// The causes a rejection names (the monitor's and the box's).
  uint32_t causes() const
  {
    return causes_;
  }

private:
  int cycles_;
  int left_;
  bool startup_ = true;
  bool pending_ = false;
  uint32_t id_ = 0;
  uint32_t causes_ = 0;
};

}  // namespace skater_driver
