// The driver node's adapters between ROS and the core (ros_adapters.h).
#include "ros_adapters.h"

#include <rosbag/bag.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <future>
#include <stdexcept>

namespace skater_driver
{
skater_description::Rig loadRig(const ros::NodeHandle& nh, const ros::NodeHandle& pnh)
{
  std::string urdf, urdf_file;
  if (pnh.getParam("urdf_file", urdf_file) && !urdf_file.empty())
    return skater_description::loadRig(urdf_file);
  if (!nh.getParam("robot_description", urdf))
    throw ConfigError("no robot description: set 'robot_description' or '~urdf_file'");
  // loadRig reads text that starts with '<' as XML, anything else as a path
  const std::size_t first = urdf.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || urdf[first] != '<')
    throw ConfigError("parameter '" + nh.resolveName("robot_description") + "' is not URDF XML");
  return skater_description::loadRig(urdf.substr(first));
}

skater_msgs::ControllerState toMsg(const CycleRecord& r)
{
  skater_msgs::ControllerState m;
  m.cycle = r.cycle;
  m.loop_time = r.time;
  m.mode = static_cast<uint8_t>(r.mode);
  m.faults = r.faults;
  m.have_sensor = r.have_sensor;
  m.seq_sent = r.seq_sent;
  m.seq_echo = r.seq_echo;
  for (int j = 0; j < 2; ++j)
  {
    m.q_desired[j] = r.q_d[j];
    m.qd_desired[j] = r.qd_d[j];
    m.qdd_desired[j] = r.qdd_d[j];
    m.q[j] = r.q[j];
    m.qd[j] = r.qd[j];
    m.error[j] = r.e[j];
    m.s[j] = r.s[j];
    m.tau_eq[j] = r.tau_eq[j];
    m.tau[j] = r.tau[j];
    m.dac[j] = r.dac[j];
    m.quiet[j] = r.quiet[j];
    m.pot[j] = r.pot[j];
  }
  m.encoder = r.encoder;
  m.psi3 = r.psi3;
  m.psi3_dot = r.psi3_dot;
  m.script_time = r.script_time;
  m.wake_latency_ns = r.wake_latency_ns;
  m.compute_ns = r.compute_ns;
  return m;
}

skater_msgs::ScriptProgress toMsg(const ProgressReport& p)
{
  skater_msgs::ScriptProgress m;
  copyProgress(p, m);
  return m;
}

Script toScript(const skater_msgs::JointScript& js)
{
  Script s;
  const auto& tr = js.trajectory;
  s.joint_names = tr.joint_names;
  bool any_v = false, any_a = false;
  for (const auto& p : tr.points)
  {
    any_v = any_v || !p.velocities.empty();
    any_a = any_a || !p.accelerations.empty();
  }
  for (const auto& p : tr.points)
  {
    s.times.push_back(p.time_from_start.toSec());
    s.positions.push_back(p.positions);
    if (any_v)
      s.velocities.push_back(p.velocities);
    if (any_a)
      s.accelerations.push_back(p.accelerations);
  }
  return s;
}

void writeSamplesBag(const Recorder::Window& w, const std::string& path,
                     const std::function<ros::Time(const CycleRecord&)>& stamp)
{
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (const CycleRecord& r : w.records)
  {
    skater_msgs::ControllerState m = toMsg(r);
    const ros::Time t = stamp(r);
    m.header.stamp = t;
    m.header.seq = static_cast<uint32_t>(r.cycle);
    bag.write("/skater_driver/samples", t, m);
  }
  bag.close();
}

void writeWindow(const Recorder::Window& w, const SavePaths& to, const std::string& iface,
                 const std::function<ros::Time(const CycleRecord&)>& stamp)
{
  const std::string candump_tmp = to.candump + ".partial", bag_tmp = to.bag + ".partial";
  auto candump = std::async(std::launch::async, [&] { writeCandump(w, candump_tmp, iface); });
  try
  {
    writeSamplesBag(w, bag_tmp, stamp);
  }
  catch (...)
  {
    candump.wait();  // it reads the window: finish before it goes out of scope
    throw;
  }
  candump.get();  // rethrows its error
  if (std::rename(candump_tmp.c_str(), to.candump.c_str()) != 0 || std::rename(bag_tmp.c_str(), to.bag.c_str()) != 0)
    throw std::runtime_error("cannot rename " + bag_tmp + ": " + std::strerror(errno));
}

}  // namespace skater_driver
