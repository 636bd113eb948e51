// The simulator's ROS shell (sim_node.cpp), shared by the executable (`rosrun skater_sim sim`,
// sim_main.cpp) and the nodelet (skater_sim/Sim, sim_nodelet.cpp: the in-process rig).
#pragma once

#include <ros/ros.h>

#include <memory>

namespace skater_sim
{
class SimNodeImpl;

/// Reads the parameters once, opens ~transport, runs the box (its own loop thread, or - lockstep
/// on a loopback:// transport - synchronously inside the driver's send: in-process rig), and
/// serves ~reset, ~set_physics, ~inject_fault, ~ground_truth, ~effective_physics.
class SimNode
{
public:
  SimNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);
  ~SimNode();
  /// @throw std::exception naming the bad parameter, URDF or transport (nothing keeps running).
  void init();
  /// Stops the box and the publishing thread (idempotent).
  void shutdown();

private:
  std::unique_ptr<SimNodeImpl> impl_;
};

/// The executable's --help text.
const char* simUsage();

}  // namespace skater_sim
