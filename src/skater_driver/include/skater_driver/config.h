// The driver's parameters, read once at start-up into one validated struct. The reading goes
// through the workspace's one reader, skater_params::ParamReader (the node flattens its private
// namespace; tests parse a map of strings), so every key's default, range and error message
// live here. A bad value throws ConfigError naming the
// resolved key, the value and the allowed range.
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/rt_loop.h"
#include "skater_driver/script_validator.h"

#include <skater_params/params.h>

#include <string>

namespace skater_driver
{
/// A bad parameter: the message names the resolved key, the value and the allowed range.
using ConfigError = skater_params::ParamError;

struct DriverConfig
{
  std::string bus = "udp://127.0.0.1:20001?local=20000";  ///< key "bus" (skater_can::openBus spec)
  LoopConfig loop;                                        ///< "clock", "rate", "sched_fifo", ...
  ControllerParams controller;
  ScriptLimits script;
  std::array<PotMap, 2> nominal_pot;             ///< "pot/gain", "pot/offset" (both arms alike)
  std::string calibration_file;                  ///< "calibration_file" ("" = nominal map)
  double joint_states_rate = 250.0;              ///< [Hz]
  double controller_state_rate = 50.0;           ///< [Hz]
  double progress_rate = 10.0;                   ///< [Hz]
  double record_seconds = 60.0;                  ///< history kept for save data [s]
  std::string data_dir;                          ///< default directory for save data ("" = $ROS_HOME)
  std::string script_topic = "/planner/script";  ///< JointScript input topic
  bool run_on_receive = true;  ///< run scripts from script_topic at once (not latched ones older than the driver)

  /// Reads every key (defaults for unset keys), validates ranges and cross-constraints.
  /// `rig` supplies the URDF limits (velocity/effort caps).
  /// @throw ConfigError naming the key, the value and the allowed range.
  static DriverConfig load(const skater_params::ParamReader& r, const skater_description::Rig& rig);
};

}  // namespace skater_driver
