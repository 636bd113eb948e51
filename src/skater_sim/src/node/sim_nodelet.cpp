// The nodelet skater_sim/Sim: the simulator inside a nodelet manager, so that in lockstep it can
// share the driver's process (transport loopback://NAME: the box steps inside the driver's send,
// no datagram and no thread switch per cycle; sim_rig.launch in lockstep).
#include "sim_node.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace skater_sim
{
class SimNodelet : public nodelet::Nodelet
{
public:
  ~SimNodelet() override
  {
    if (node_)
      node_->shutdown();
  }

private:
  void onInit() override
  {
    node_ = std::make_unique<SimNode>(getMTNodeHandle(), getMTPrivateNodeHandle());
    try
    {
      node_->init();
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("sim: %s", e.what());
      node_->shutdown();
      throw;  // the manager reports the failed load (the loader exits with an error)
    }
  }
  std::unique_ptr<SimNode> node_;
};
}  // namespace skater_sim

PLUGINLIB_EXPORT_CLASS(skater_sim::SimNodelet, nodelet::Nodelet)
