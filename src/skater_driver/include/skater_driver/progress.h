// The script's progress as the driver reports it (~script_progress, get_state): which state the
// script is in and the tracking error so far, from the loop's per-cycle records. The state
// numbers are skater_msgs/ScriptProgress's STATE_* (the node converts field by field). ROS-free;
// thread-safe (one internal mutex, for the record pump, the event thread and the services).
#pragma once

#include "skater_driver/controller.h"

#include <array>
#include <cstdint>
#include <mutex>
#include <string>

namespace skater_driver
{
struct ProgressReport
{
  enum State : uint8_t
  {
    kNone = 0,     ///< no script loaded (or the last one was refused: message says why)
    kLoaded = 1,   ///< validated, not running
    kWaiting = 2,  ///< run requested, waiting for its start time
    kRunning = 3,
    kDone = 4,
    kAborted = 5,  ///< aborted or stopped by a fault
  };
  State state = kNone;
  uint32_t script_id = 0;
  double duration = 0.0;                        ///< [s]
  double elapsed = 0.0;                         ///< [s] into the script (its last running record)
  double fraction = 0.0;                        ///< elapsed / duration in [0, 1] (1 once done)
  std::array<double, 2> rms_error{ { 0, 0 } };  ///< RMS of e = q_d - q over the run so far [rad]
  std::array<double, 2> max_error{ { 0, 0 } };  ///< max |e| [rad]
  double psi3_start = 0.0;                      ///< free joint at the first running record [rad]
  double psi3 = 0.0;                            ///< free joint at the last record [rad]
  std::string message;
};

/// "none", "loaded", "waiting", "running", "done", "aborted".
const char* progressStateName(ProgressReport::State s);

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
