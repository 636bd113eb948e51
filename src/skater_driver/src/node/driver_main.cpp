// rosrun skater_driver driver: the driver as its own process (driver_node.h).
#include "driver_node.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help")
    {
      std::fputs(skater_driver::driverUsage(), stdout);
      return 0;
    }
  ros::init(argc, argv, "skater_driver");
  // loopback:// is the bus of one nodelet manager: in a process of its own no box can be beside
  // the driver, so say so at once instead of waiting for one
  // (one handle held: the last NodeHandle going away shuts ROS, and its logging, down)
  const ros::NodeHandle pnh("~");
  std::string bus;
  if (pnh.getParam("bus", bus) && bus.rfind("loopback://", 0) == 0)
  {
    ROS_FATAL("skater_driver: parameter '%s' = '%s' is the in-process bus of a nodelet manager: the driver in "
              "its own process has no box beside it. Load skater_driver/Driver into the simulator's manager "
              "(sim_rig.launch, transport:=in_process) or use udp://... or a CAN interface",
              pnh.resolveName("bus").c_str(), bus.c_str());
    return 1;
  }
  skater_driver::DriverRosNode node{ ros::NodeHandle(), ros::NodeHandle("~") };
  try
  {
    node.init();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("skater_driver: %s", e.what());
    node.shutdown();
    return 1;
  }
  ros::AsyncSpinner spinner(4);
  spinner.start();
  ros::waitForShutdown();
  node.shutdown();
  return 0;
}
