// A script's progress as the driver reports it (ProgressTracker, progress.h) and as the monitor
// reads it back from ~script_progress: one struct for both, and the one field list that copies
// it to and from skater_msgs/ScriptProgress (copyProgress; the state numbers are the message's
// STATE_*). Header-only, no dependencies beyond the standard library.
#pragma once

#include <array>
#include <cstdint>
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

/// "none", "loaded", "waiting", "running", "done", "aborted" ("?" for another value).
inline const char* progressStateName(ProgressReport::State s)
{
  static const char* const names[] = { "none", "loaded", "waiting", "running", "done", "aborted" };
  return s <= ProgressReport::kAborted ? names[s] : "?";
}

/// The run's tracking summary (elapsed, RMS/max error per arm, psi3 at the start and now) from
/// `from` to `to`: ProgressReport, skater_msgs::ScriptProgress and FollowScriptResult share them.
template <class From, class To>
void copyTrackingSummary(const From& from, To& to)
{
  to.elapsed = from.elapsed;
  for (int j = 0; j < 2; ++j)
  {
    to.rms_error[j] = from.rms_error[j];
    to.max_error[j] = from.max_error[j];
  }
  to.psi3_start = from.psi3_start;
  to.psi3 = from.psi3;
}

/// Every field of a progress report from `from` to `to`, between ProgressReport and
/// skater_msgs::ScriptProgress (the same names) either way.
template <class From, class To>
void copyProgress(const From& from, To& to)
{
  to.state = static_cast<decltype(to.state)>(from.state);
  to.script_id = from.script_id;
  to.duration = from.duration;
  to.fraction = from.fraction;
  copyTrackingSummary(from, to);
  to.message = from.message;
}

}  // namespace skater_driver
