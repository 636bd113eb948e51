// The driver's parameters, read once at start-up into one validated struct. The reading goes
// through ParamSource (the node adapts ros::NodeHandle; tests use a map), so every key's
// default, range and error message live here. A bad value throws ConfigError naming the
// resolved key, the value and the allowed range.
#pragma once

#include "skater_driver/controller.h"
#include "skater_driver/rt_loop.h"
#include "skater_driver/script_validator.h"

#include <map>
#include <stdexcept>
#include <string>

namespace skater_driver
{
class ConfigError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Where parameters come from. get*() return false if the key is not set; throw ConfigError if
/// it is set with the wrong type.
class ParamSource
{
public:
  virtual ~ParamSource() = default;
  virtual bool getDouble(const std::string& key, double& v) const = 0;
  virtual bool getInt(const std::string& key, int& v) const = 0;
  virtual bool getBool(const std::string& key, bool& v) const = 0;
  virtual bool getString(const std::string& key, std::string& v) const = 0;
  /// The key as the user sees it in messages (e.g. "/skater_driver/gains/lambda").
  virtual std::string resolve(const std::string& key) const { return key; }
};

/// A map of strings, for tests and tools: values parsed on access.
class MapParamSource : public ParamSource
{
public:
  std::map<std::string, std::string> values;
  bool getDouble(const std::string& key, double& v) const override;
  bool getInt(const std::string& key, int& v) const override;
  bool getBool(const std::string& key, bool& v) const override;
  bool getString(const std::string& key, std::string& v) const override;
};

struct DriverConfig
{
  std::string bus = "udp://127.0.0.1:20001?local=20000";  ///< key "bus" (skater_can::openBus spec)
  LoopConfig loop;                                       ///< "clock", "rate", "sched_fifo", ...
  ControllerParams controller;
  ScriptLimits script;
  std::array<PotMap, 2> nominal_pot;    ///< "pot/gain", "pot/offset" (both arms alike)
  std::string calibration_file;          ///< "calibration_file" ("" = nominal map)
  double joint_states_rate = 250.0;      ///< [Hz]
  double controller_state_rate = 50.0;   ///< [Hz]
  double progress_rate = 10.0;           ///< [Hz]
  double record_seconds = 60.0;          ///< history kept for save data [s]
  std::string data_dir;                  ///< default directory for save data ("" = $ROS_HOME)

  /// Reads every key (defaults for unset keys), validates ranges and cross-constraints.
  /// `rig` supplies the URDF limits (velocity/effort caps).
  /// @throw ConfigError naming the key, the value and the allowed range.
  static DriverConfig load(const ParamSource& src, const skater_description::Rig& rig);
};

}  // namespace skater_driver
