// The nodelet skater_driver/Driver: the driver inside a nodelet manager. With ~bus
// loopback://NAME and the simulator's nodelet (skater_sim/Sim, ~transport loopback://NAME) in the
// same manager, the box steps inside the driver's Command send: a lockstep cycle costs no
// datagram and no thread switch (sim_rig.launch in lockstep; doc/driver.md).
#include "driver_node.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace skater_driver
{
class DriverNodelet : public nodelet::Nodelet
{
public:
  ~DriverNodelet() override
  {
    if (node_)
      node_->shutdown();
  }

private:
  void onInit() override
  {
    node_ = std::make_unique<DriverRosNode>(getMTNodeHandle(), getMTPrivateNodeHandle());
    try
    {
      node_->init();
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("skater_driver: %s", e.what());
      node_->shutdown();
      throw;  // the manager reports the failed load (the loader exits with an error)
    }
  }
  std::unique_ptr<DriverRosNode> node_;
};
}  // namespace skater_driver

PLUGINLIB_EXPORT_CLASS(skater_driver::DriverNodelet, nodelet::Nodelet)
