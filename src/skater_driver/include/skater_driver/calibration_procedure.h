// The calibrate service's procedure (doc/driver.md), on the non-real-time side: ask the loop to
// calibrate (CalibrationMotion: both stops of each arm), wait for its readings, fit both arms'
// pot maps (fitPotentiometer, calibration.h), hand them to the loop, keep them as the calibration
// in force and save them as YAML. One procedure at a time; the controller does not write the
// readings again until the next calibration it accepts. Also the calibration in force at start-up.
// ROS-free.
#pragma once

#include "skater_driver/calibration.h"
#include "skater_driver/calibration_motion.h"
#include "skater_driver/controller.h"
#include "skater_driver/loop_client.h"

#include <array>
#include <mutex>
#include <string>

namespace skater_driver
{
/// Both arms' maps from the stop readings; the stops' angles are the URDF limits.
/// @throw std::invalid_argument (fitPotentiometer) naming what is wrong with the readings
PotCalibration fitCalibration(const CalibrationData& d, const std::array<skater_description::JointLimits, 2>& limits,
                              const std::string& stamp);

/// The calibration at start-up: the file if it exists (a bad one throws, naming the key), else the
/// nominal maps (fitted = false). `note` says which, for the log.
/// @throw std::runtime_error (PotCalibration::loadYaml)
PotCalibration startupCalibration(const std::string& file, const std::array<PotMap, 2>& nominal, std::string& note);

struct CalibrationOutcome
{
  bool success = false;
  std::string message;   ///< the fit (gains, offsets, residuals) or why it failed
  bool applied = false;  ///< the fit is in force in the controller (it may still not be saved)
  PotCalibration cal;    ///< the fitted maps (once fitted)
  std::string saved_to;  ///< the file written ("" if none)
};

class CalibrationProcedure
{
public:
  /// @param initial the calibration in force now (startupCalibration)
  /// @param stop_timeout the controller's calibration/timeout per stop [s]
  CalibrationProcedure(LoopClient& client, const Controller& controller, const PotCalibration& initial,
                       double stop_timeout);

  /// Runs the whole procedure (blocks for the calibration's duration; another caller meanwhile is
  /// refused). file: where to save ("" = not saved); stamp: free text written into it.
  CalibrationOutcome run(const std::string& file, const std::string& stamp);
  /// The calibration in force (the start-up one until a run succeeds).
  PotCalibration current() const;

private:
  LoopClient& client_;
  const Controller& controller_;
  double stop_timeout_;
  std::mutex run_mutex_;
  mutable std::mutex m_;
  PotCalibration current_;
};

}  // namespace skater_driver
