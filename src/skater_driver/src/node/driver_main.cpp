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
