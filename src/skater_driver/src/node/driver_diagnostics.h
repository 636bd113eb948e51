// The driver's /diagnostics (driver_node.cpp): the loop (timing, SCHED_FIFO/mlockall), the CAN
// link (bus counters, the box's state, version, resets, strangers), the safety latch and the
// calibration in force; the start-up scheduling check's verdict with the loop. Reads the core's counters; no logic.
#pragma once

#include "skater_driver/calibration_procedure.h"
#include "skater_driver/config.h"
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"

#include <diagnostic_updater/diagnostic_updater.h>

#include <mutex>

namespace skater_driver
{
class DriverDiagnostics
{
public:
  /// Adds the four tasks to `updater`; every argument must outlive it.
  DriverDiagnostics(diagnostic_updater::Updater& updater, const DriverConfig& cfg, const RtLoop& loop,
                    const Recorder& recorder, const CalibrationProcedure& calibration);

  /// The start-up scheduling check's verdict (RtLoop::schedulingReport, once ready): the loop's
  /// status turns WARN when it says the scheduling cannot hold the loop's rate.
  void setScheduling(const SchedulingReport& r);

private:
  void loop(diagnostic_updater::DiagnosticStatusWrapper& s);
  void can(diagnostic_updater::DiagnosticStatusWrapper& s);
  void safety(diagnostic_updater::DiagnosticStatusWrapper& s);
  void calibration(diagnostic_updater::DiagnosticStatusWrapper& s);

  const DriverConfig& cfg_;
  const RtLoop& loop_;
  const Recorder& recorder_;
  const CalibrationProcedure& calibration_;
  std::mutex sched_mutex_;
  SchedulingReport sched_;  ///< !ready until setScheduling
};

}  // namespace skater_driver
