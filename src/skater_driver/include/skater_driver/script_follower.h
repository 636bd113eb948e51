// The script part of the controller's reference (doc/control.md §6): a script handed in by the
// non-real-time side (ScriptStore, script_store.h: it stays the store's, the loop only borrows
// it), held at its start until the start time, then followed to its end. ROS-free, RT-safe.
#pragma once

#include "skater_driver/script.h"

#include <array>
#include <cstdint>

namespace skater_driver
{
class ScriptFollower
{
public:
  enum class Phase : uint8_t
  {
    kWaiting,  ///< before the start time: the hold reference
    kRunning,
    kDone,  ///< the last sample was reached this cycle: hand the script back
  };

  /// Follow `script` (borrowed until release()) from loop time t0 [s]; request id `id`.
  void start(const ScriptInterpolator* script, uint32_t id, double t0)
  {
    script_ = script;
    id_ = id;
    t0_ = t0;
    started_ = false;
  }
  /// The reference at loop time t (`hold` before the start). At kDone r is the last sample at
  /// rest. Precondition: active().
  Phase evaluate(double t, const std::array<double, 2>& hold, Reference& r);
  /// Stop borrowing: @return the script to hand back (nullptr if none).
  const ScriptInterpolator* release()
  {
    const ScriptInterpolator* s = script_;
    script_ = nullptr;
    return s;
  }
  bool active() const
  {
    return script_ != nullptr;
  }
  /// Time into the script at loop time t [s]; -1 before it started.
  double elapsed(double t) const
  {
    return started_ ? t - t0_ : -1.0;
  }
  uint32_t id() const
  {
    return id_;
  }

private:
  const ScriptInterpolator* script_ = nullptr;
  uint32_t id_ = 0;
  double t0_ = 0.0;
  bool started_ = false;
};

}  // namespace skater_driver
