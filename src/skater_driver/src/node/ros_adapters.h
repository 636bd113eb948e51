// The driver node's adapters between ROS and the ROS-free core (driver_node.cpp): parameters
// (a ParamSource over a NodeHandle), the robot description, the messages to and from the core's
// types (CycleRecord -> ControllerState, ProgressReport -> ScriptProgress, JointScript -> Script)
// and the save_data bag of a recorded window. Conversion only.
#pragma once

#include "skater_driver/config.h"
#include "skater_driver/progress.h"
#include "skater_driver/recorder.h"
#include "skater_driver/script.h"

#include <ros/ros.h>
#include <skater_msgs/ControllerState.h>
#include <skater_msgs/JointScript.h>
#include <skater_msgs/ScriptProgress.h>

#include <functional>
#include <string>

namespace skater_driver
{
/// ros::NodeHandle (private) as a ParamSource.
class RosParamSource : public ParamSource
{
public:
  explicit RosParamSource(const ros::NodeHandle& nh) : nh_(nh) {}
  bool getDouble(const std::string& key, double& v) const override
  {
    XmlRpc::XmlRpcValue x;
    if (!nh_.getParam(key, x)) return false;
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v = static_cast<double>(x);
    else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v = static_cast<int>(x);
    else throw ConfigError("parameter '" + resolve(key) + "' must be a number");
    return true;
  }
  bool getInt(const std::string& key, int& v) const override
  {
    return get(key, XmlRpc::XmlRpcValue::TypeInt, "an integer", [&](XmlRpc::XmlRpcValue& x) { v = static_cast<int>(x); });
  }
  bool getBool(const std::string& key, bool& v) const override
  {
    return get(key, XmlRpc::XmlRpcValue::TypeBoolean, "true or false", [&](XmlRpc::XmlRpcValue& x) { v = static_cast<bool>(x); });
  }
  bool getString(const std::string& key, std::string& v) const override
  {
    return get(key, XmlRpc::XmlRpcValue::TypeString, "a string", [&](XmlRpc::XmlRpcValue& x) { v = static_cast<std::string>(x); });
  }
  std::string resolve(const std::string& key) const override { return nh_.resolveName(key); }

private:
  template <typename F>
  bool get(const std::string& key, XmlRpc::XmlRpcValue::Type type, const char* what, F&& take) const
  {
    XmlRpc::XmlRpcValue x;
    if (!nh_.getParam(key, x)) return false;
    if (x.getType() != type) throw ConfigError("parameter '" + resolve(key) + "' must be " + what);
    take(x);
    return true;
  }
  ros::NodeHandle nh_;
};

/// The rig from ~urdf_file, else the robot_description parameter (URDF XML).
/// @throw ConfigError naming the parameter, or skater_description's error
skater_description::Rig loadRig(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);

skater_msgs::ControllerState toMsg(const CycleRecord& r);
skater_msgs::ScriptProgress toMsg(const ProgressReport& p);
/// planner message -> core Script (no validation here). Velocities (accelerations) are passed on
/// as given if any point has them, so that a row of the wrong length is rejected by the
/// validator with its row number, never silently dropped with all the others.
Script toScript(const skater_msgs::JointScript& js);

/// Writes the window's records to the bag `path` as /skater_driver/samples (ControllerState,
/// header.seq = cycle), each stamped stamp(record). @throw rosbag's exception
void writeSamplesBag(const Recorder::Window& w, const std::string& path,
                     const std::function<ros::Time(const CycleRecord&)>& stamp);

}  // namespace skater_driver
