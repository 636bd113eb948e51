// The sim node's parameters, read once into a validated struct (ROS-free: the node flattens its
// private namespace into a skater_params::ParamMap, read here with skater_params::ParamReader). Every key is checked: an unknown key, a wrong type or a
// value out of range fails at start-up with a message naming the key, value and allowed range.
#pragma once

#include "skater_sim/box.h"
#include "skater_sim/physics.h"

#include <skater_params/params.h>

#include <map>
#include <string>
#include <vector>

namespace skater_sim
{
/// Parameters are read through the workspace's one reader (skater_params).
using skater_params::ParamMap;
using skater_params::ParamValue;

/// Everything the sim node needs.
struct NodeConfig
{
  std::string mode = "rig";                                     ///< physics preset: "memo-ideal" or "rig"
  std::string clock = "lockstep";                               ///< "lockstep" or "realtime"
  std::string transport = "udp://127.0.0.1:20000?local=20001";  ///< skater_can::openBus spec
  std::string inertia = "pinned";                               ///< "pinned" or "free"
  uint64_t seed = 1;
  double ground_truth_rate = 50.0;  ///< [Hz of simulated time]
  bool publish_tf = false;          ///< world -> middle_body (the driver publishes the measured one)
  bool realtime_priority = false;   ///< try SCHED_FIFO + mlockall for the box thread
  Vec3 initial_q = Vec3::Zero();    ///< (psi3, psi1, psi2) [rad]; arms default to mid-range
  PhysicsConfig physics;
  BoxConfig box;
};

/// Builds and validates the node config. @throw std::invalid_argument naming the key.
NodeConfig loadNodeConfig(const ParamMap& params, const skater_description::Rig& rig);

/// Applies one physics option by its parameter name (without the "physics/" prefix), e.g.
/// "free_joint/coulomb_torque". @throw std::invalid_argument for an unknown key or bad type.
void setPhysicsOption(PhysicsConfig& cfg, const std::string& key, double value);
/// Every physics option's current value, by the names setPhysicsOption accepts.
std::map<std::string, double> physicsOptionValues(const PhysicsConfig& cfg);
/// The physics option names setPhysicsOption accepts.
std::vector<std::string> physicsOptionNames();

/// Checks arm angles against the rig's limits and finiteness. @throw std::invalid_argument.
void validateInitialState(const Vec3& q, const Vec3& qd, const skater_description::Rig& rig);

}  // namespace skater_sim
