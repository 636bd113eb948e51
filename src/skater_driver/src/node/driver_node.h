// The driver's ROS shell (driver_node.cpp), shared by the executable (`rosrun skater_driver
// driver`, driver_main.cpp) and the nodelet skater_driver/Driver (driver_nodelet.cpp), which runs
// beside the simulator's nodelet in one process for the in-process lockstep rig.
#pragma once

#include <ros/ros.h>

#include <memory>

namespace skater_driver
{
class DriverNode;

/// Reads the parameters once, opens ~bus, runs the real-time loop and wires it to the services,
/// topics and diagnostics (doc/driver.md).
class DriverRosNode
{
public:
  DriverRosNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~DriverRosNode();
  /// @throw std::exception naming the bad parameter, file or bus.
  void init();
  /// Stops the loop and the node's threads (idempotent).
  void shutdown();

private:
  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<DriverNode> node_;
};

/// The executable's --help text.
const char* driverUsage();

}  // namespace skater_driver
