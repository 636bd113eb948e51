// rosrun skater_sim sim: the thin ROS shell around the simulated rig and its interface box.
// Reads parameters once (node_config.h; a bad one refuses to start naming the key), opens the
// CAN transport (~transport, skater_can::openBus), runs the box loop thread (BoxRunner), and
// publishes ~ground_truth (decimated), optionally the world -> middle_body tf; services
// ~reset, ~set_physics, ~inject_fault. Nothing here computes physics.
#include "skater_sim/box_runner.h"
#include "skater_sim/node_config.h"

#include <geometry_msgs/TransformStamped.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <skater_msgs/SimGroundTruth.h>
#include <skater_msgs/SimInjectFault.h>
#include <skater_msgs/SimReset.h>
#include <skater_msgs/SimSetPhysics.h>
#include <tf2_ros/transform_broadcaster.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace
{
using skater_sim::ParamMap;
using skater_sim::ParamValue;

void flatten(const std::string& prefix, XmlRpc::XmlRpcValue& v, ParamMap& out)
{
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (auto it = v.begin(); it != v.end(); ++it)
        flatten(prefix.empty() ? it->first : prefix + "/" + it->first, it->second, out);
      break;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out[prefix] = ParamValue::ofBool(bool(v));
      break;
    case XmlRpc::XmlRpcValue::TypeInt:
      out[prefix] = ParamValue::ofInt(int(v));
      break;
    case XmlRpc::XmlRpcValue::TypeDouble:
      out[prefix] = ParamValue::ofDouble(double(v));
      break;
    case XmlRpc::XmlRpcValue::TypeString:
      out[prefix] = ParamValue::ofString(std::string(v));
      break;
    default:
      throw std::invalid_argument("parameter '~" + prefix + "' has an unsupported type (lists are not used)");
  }
}

skater_sim::FaultSettings toFaults(const skater_msgs::SimInjectFault::Request& r)
{
  skater_sim::FaultSettings f;
  f.drop_rx = r.drop_rx;
  f.drop_tx = r.drop_tx;
  f.duplicate_tx = r.duplicate_tx;
  f.corrupt_tx = r.corrupt_tx;
  f.delay_tx_cycles = r.delay_tx_cycles;
  const uint8_t pots[2] = { r.pot1, r.pot2 };
  for (int i = 0; i < 2; ++i)
  {
    if (pots[i] > 2)
      throw std::invalid_argument("pot" + std::to_string(i + 1) + " = " + std::to_string(pots[i]) +
                                  " unknown; allowed POT_OK (0), POT_STUCK (1), POT_DISCONNECTED (2)");
    f.pot[i] = static_cast<skater_sim::PotFault>(pots[i]);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help")
    {
      std::printf(
          "usage: rosrun skater_sim sim [_PARAM:=VALUE ...] [__name:=NAME]\n"
          "The simulated rig and its interface box on skater_can's protocol (doc/sim.md).\n"
          "Parameters (private, read once at start; an unknown or bad one stops the node naming it):\n"
          "  ~mode               rig | memo-ideal (physics)\n"
          "  ~clock              realtime | lockstep (one 400 us cycle per command frame)\n"
          "  ~transport          vcan0 | udp://HOST:PORT?local=PORT (the driver's UDP pair)\n"
          "  ~inertia            pinned | free\n"
          "  ~seed               random seed (sensor noise, injected faults)\n"
          "  ~ground_truth_rate  [Hz] of ~ground_truth\n"
          "  ~publish_tf         publish the true pose on tf\n"
          "  ~realtime_priority  SCHED_FIFO priority of the box thread (realtime clock)\n"
          "  ~watchdog_ms        the box's command watchdog [ms]\n"
          "  ~initial/psi1 ~initial/psi2 ~initial/psi3   initial angles [rad]\n"
          "  ~urdf               URDF file when robot_description is not set\n"
          "  ~physics/...        friction, stiction, damping, tether, tilt (doc/sim.md sections 4 and 7)\n"
          "Services ~reset ~set_physics ~inject_fault; topics ~ground_truth, parameters ~effective_physics.\n");
      return 0;
    }
  ros::init(argc, argv, "sim");
  ros::NodeHandle nh, pnh("~");

  // ---- configuration, read once
  std::string urdf_text, urdf_key = "robot_description";
  if (!nh.getParam("robot_description", urdf_text))
  {
    std::string path;
    if (pnh.getParam("urdf", path))
      urdf_key = "~urdf";
    else
      path = ros::package::getPath("skater_description") + "/urdf/skater.urdf";
    urdf_text = path;  // loadRig accepts a path
    urdf_key = urdf_key == "~urdf" ? "~urdf (" + path + ")" : "default URDF " + path;
  }
  skater_description::Rig rig;
  skater_sim::NodeConfig cfg;
  std::unique_ptr<skater_can::Bus> bus;
  double joint_z = 0.0;
  try
  {
    rig = skater_description::loadRig(urdf_text);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim: %s rejected by the skater model: %s", urdf_key.c_str(), e.what());
    return 1;
  }
  try
  {
    XmlRpc::XmlRpcValue all;
    ParamMap params;
    if (pnh.getParam("", all))
      flatten("", all, params);
    cfg = skater_sim::loadNodeConfig(params, rig);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim: %s", e.what());
    return 1;
  }
  try
  {
    skater_can::BusOptions bo;
    bo.rx_ids = skater_can::boxRxIds();
    bus = skater_can::openBus(cfg.transport, bo);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim: parameter '~transport' = '%s': %s", cfg.transport.c_str(), e.what());
    return 1;
  }
  {
    auto model = urdf_text.find('<') == std::string::npos ? urdf::parseURDFFile(urdf_text) : urdf::parseURDF(urdf_text);
    auto j = model ? model->getJoint(rig.joint_names[2]) : nullptr;
    if (j)
      joint_z = j->parent_to_joint_origin_transform.position.z;
  }

  skater_sim::Box box(rig, cfg.physics, cfg.box);
  box.physics().reset(cfg.initial_q);
  const uint64_t every = std::max<uint64_t>(1, uint64_t(std::llround(2500.0 / cfg.ground_truth_rate)));
  skater_sim::BoxRunner runner(box, *bus, every);

  // ---- ROS interfaces
  // the physics in use, for models of the rig that plan against the simulator's own (e.g.
  // skater_planner's friction-aware option): ~effective_physics/<physics option> and /inertia
  // (one setParam of the whole tree: a reader never sees half of an update)
  const auto publishPhysics = [&pnh](const skater_sim::PhysicsConfig& p) {
    XmlRpc::XmlRpcValue tree;
    for (const auto& kv : skater_sim::physicsOptionValues(p))
    {
      XmlRpc::XmlRpcValue* node = &tree;
      std::string key = kv.first;
      for (auto slash = key.find('/'); slash != std::string::npos; slash = key.find('/'))
      {
        node = &(*node)[key.substr(0, slash)];
        key = key.substr(slash + 1);
      }
      (*node)[key] = kv.second;
    }
    tree["inertia"] = std::string(p.inertia == skater_description::InertiaMode::kFree ? "free" : "pinned");
    pnh.setParam("effective_physics", tree);
  };
  publishPhysics(cfg.physics);
  ros::Publisher gt_pub = pnh.advertise<skater_msgs::SimGroundTruth>("ground_truth", 1000);
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf;
  if (cfg.publish_tf)
    tf = std::make_unique<tf2_ros::TransformBroadcaster>();

  auto reset_srv = pnh.advertiseService<skater_msgs::SimReset::Request, skater_msgs::SimReset::Response>(
      "reset", [&](skater_msgs::SimReset::Request& rq, skater_msgs::SimReset::Response& rs) {
        const skater_sim::Vec3 q(rq.psi3, rq.psi1, rq.psi2), qd(rq.psi3_dot, rq.psi1_dot, rq.psi2_dot);
        try
        {
          skater_sim::validateInitialState(q, qd, rig);
          runner.requestStateReset(q, qd);
          if (rq.box_reset)
            runner.requestBoxReset();
          rs.success = true;
          rs.message = "state reset requested";
        }
        catch (const std::exception& e)
        {
          rs.success = false;
          rs.message = e.what();
        }
        return true;
      });
  auto phys_srv = pnh.advertiseService<skater_msgs::SimSetPhysics::Request, skater_msgs::SimSetPhysics::Response>(
      "set_physics", [&](skater_msgs::SimSetPhysics::Request& rq, skater_msgs::SimSetPhysics::Response& rs) {
        try
        {
          if (rq.keys.size() != rq.values.size())
            throw std::invalid_argument("keys (" + std::to_string(rq.keys.size()) + ") and values (" +
                                        std::to_string(rq.values.size()) + ") differ in length");
          skater_sim::PhysicsConfig p = runner.physicsConfig();
          if (!rq.mode.empty())
          {
            const auto inertia = p.inertia;
            p = skater_sim::configForMode(rq.mode, rig);
            p.inertia = inertia;
          }
          for (size_t i = 0; i < rq.keys.size(); ++i)
            skater_sim::setPhysicsOption(p, rq.keys[i], rq.values[i]);
          runner.requestPhysics(p);  // validates; nothing changes on error
          publishPhysics(p);
          rs.success = true;
          rs.message = "physics options applied";
        }
        catch (const std::exception& e)
        {
          rs.success = false;
          rs.message = e.what();
        }
        return true;
      });
  auto fault_srv = pnh.advertiseService<skater_msgs::SimInjectFault::Request, skater_msgs::SimInjectFault::Response>(
      "inject_fault", [&](skater_msgs::SimInjectFault::Request& rq, skater_msgs::SimInjectFault::Response& rs) {
        try
        {
          runner.requestFaults(toFaults(rq));
          if (rq.encoder_glitch != 0)
            runner.requestEncoderGlitch(rq.encoder_glitch);
          if (rq.box_reset)
            runner.requestBoxReset();
          if (rq.estop_button)
            runner.requestEstopButton();
          rs.success = true;
          rs.message = "faults set";
        }
        catch (const std::exception& e)
        {
          rs.success = false;
          rs.message = e.what();
        }
        return true;
      });

  runner.start(cfg.realtime_priority);
  if (!runner.warning().empty())
    ROS_WARN("sim: %s", runner.warning().c_str());
  ROS_INFO("sim: %s mode, %s clock, %s, transport %s, seed %llu", cfg.mode.c_str(), cfg.clock.c_str(),
           cfg.inertia.c_str(), bus->description().c_str(), (unsigned long long)cfg.seed);

  ros::AsyncSpinner spinner(1);  // services
  spinner.start();
  ros::WallRate poll(200.0);
  std::vector<skater_sim::GroundTruth> gts;
  gts.reserve(skater_sim::BoxRunner::kGroundTruthRing);
  uint64_t strangers_reported = 0;
  while (ros::ok())
  {
    const skater_can::BusStats bs = bus->stats();
    if (bs.rx_foreign != strangers_reported)
    {  // only the driver commands the box: anybody else's datagrams are dropped unread
      ROS_WARN("sim: ignored %llu datagram(s) from %s (not the driver's address and port; %llu so far)",
               (unsigned long long)(bs.rx_foreign - strangers_reported), skater_can::foreignPeerName(bs).c_str(),
               (unsigned long long)bs.rx_foreign);
      strangers_reported = bs.rx_foreign;
    }
    gts.clear();
    runner.takeGroundTruthSamples(gts);  // every decimated sample, in order (a bag holds them all)
    for (const skater_sim::GroundTruth& g : gts)
    {
      skater_msgs::SimGroundTruth m;
      m.header.stamp = ros::Time::now();
      m.header.frame_id = "world";
      m.sim_time = g.time;
      m.cycle = g.cycle;
      m.psi3 = g.q(0);
      m.psi1 = g.q(1);
      m.psi2 = g.q(2);
      m.psi3_dot = g.qd(0);
      m.psi1_dot = g.qd(1);
      m.psi2_dot = g.qd(2);
      m.angular_momentum = g.angular_momentum;
      m.energy = g.energy;
      m.motors_enabled = g.motors_enabled;
      m.motor_torque[0] = g.motor_torque[0];
      m.motor_torque[1] = g.motor_torque[1];
      m.free_joint_stuck = g.stuck;
      m.fault_flags = g.fault_flags;
      m.box_state = static_cast<uint8_t>(g.state);
      gt_pub.publish(m);
      if (tf)
      {
        geometry_msgs::TransformStamped t;
        t.header = m.header;
        t.child_frame_id = "middle_body";
        t.transform.translation.z = joint_z;
        t.transform.rotation.z = std::sin(0.5 * g.q(0));
        t.transform.rotation.w = std::cos(0.5 * g.q(0));
        tf->sendTransform(t);
      }
    }
    poll.sleep();
  }
  spinner.stop();
  runner.stop();
  return 0;
}
