// The driver node's adapters between ROS and the ROS-free core (driver_node.cpp): parameters
// (skater_params/ros_params.h reads them), the robot description, the messages to and from the core's
// types (CycleRecord -> ControllerState, ProgressReport -> ScriptProgress, JointScript -> Script)
// and the save_data bag of a recorded window. Conversion only.
#pragma once

#include "skater_driver/config.h"
#include "skater_driver/progress.h"
#include "skater_driver/recorder.h"
#include "skater_driver/script.h"

#include <ros/ros.h>
#include <skater_params/ros_params.h>
#include <skater_msgs/ControllerState.h>
#include <skater_msgs/JointScript.h>
#include <skater_msgs/ScriptProgress.h>

#include <functional>
#include <string>

namespace skater_driver
{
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

/// save_data's two files for a window: its samples (writeSamplesBag, stamped stamp(record)) and
/// its frames (writeCandump, on another thread: each takes about as long, and the gated clock
/// stands still while an experiment saves), each written as NAME.partial and then renamed, so a
/// complete file appears under its name. @throw std::runtime_error naming the file
void writeWindow(const Recorder::Window& w, const SavePaths& to, const std::string& iface,
                 const std::function<ros::Time(const CycleRecord&)>& stamp);

}  // namespace skater_driver
