// The script's progress as the driver reports it (~script_progress, get_state): which state the
// script is in and the tracking error so far, from the loop's per-cycle records. The state
// numbers are skater_msgs/ScriptProgress's STATE_* (the node converts field by field). ROS-free;
// thread-safe (one internal mutex, for the record pump, the event thread and the services).
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/progress_report.h"

#include <array>
#include <cstdint>
#include <mutex>
#include <string>

namespace skater_driver
{
/// Where one run stands for whoever follows it (the FollowScript action).
enum class RunOutcome : uint8_t
{
  kPending,    ///< waiting for its start or running
  kSucceeded,  ///< ran to its end
  kAborted,    ///< aborted or stopped by a fault (the report's message says which)
  kReplaced,   ///< another script was loaded meanwhile (the report is that script's)
};
/// The outcome of the run of script `script_id` as `report` shows it.
RunOutcome runOutcome(uint32_t script_id, const ProgressReport& report);

class ProgressTracker
{
public:
  /// A new script was loaded: everything starts again.
  void loaded(uint32_t script_id, double duration);
  /// A script could not be loaded (state none, `why` as the message).
  void refused(const std::string& why);
  /// The loop accepted the run: waiting for its start (delayed) or starting now.
  void starting(bool delayed);
  /// One cycle's record, in cycle order. A run is the cycles with script_time >= 0: its first
  /// one restarts the statistics (state running, psi3_start).
  void add(const CycleRecord& r);
  /// The loop reported the script's end (Event::kScriptDone).
  void done();
  /// A waiting or running script ended early (abort, fault): state aborted with `why`.
  /// @return true if it was waiting or running (publish at once), false if nothing changed.
  bool abort(const std::string& why);

  ProgressReport snapshot() const;
  ProgressReport::State state() const;

private:
  mutable std::mutex m_;
  ProgressReport p_;
  std::array<double, 2> sum_sq_{ { 0, 0 } };
  uint64_t n_ = 0;
  bool in_run_ = false;
};

}  // namespace skater_driver
