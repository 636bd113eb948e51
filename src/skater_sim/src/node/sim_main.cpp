// rosrun skater_sim sim: the simulator as its own process (sim_node.h).
#include "sim_node.h"

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help")
    {
      std::fputs(skater_sim::simUsage(), stdout);
      return 0;
    }
  ros::init(argc, argv, "sim");
  skater_sim::SimNode node{ ros::NodeHandle(), ros::NodeHandle("~") };
  try
  {
    node.init();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(1);  // services
  spinner.start();
  ros::waitForShutdown();
  spinner.stop();
  node.shutdown();
  return 0;
}
