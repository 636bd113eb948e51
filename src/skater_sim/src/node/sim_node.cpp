// The simulator's ROS shell (sim_node.h): parameters once (node_config.h; a bad one refuses to
// start naming the key), the CAN transport (~transport, skater_can::openBus), the box (BoxRunner:
// its loop thread, or synchronously on the driver's thread for an in-process lockstep rig),
// ~ground_truth (decimated) and optionally the world -> middle_body tf; services ~reset,
// ~set_physics, ~inject_fault. Nothing here computes physics.
#include "sim_node.h"

#include "skater_sim/box_runner.h"
#include "skater_sim/node_config.h"

#include <geometry_msgs/TransformStamped.h>
#include <ros/package.h>
#include <skater_can/loopback_bus.h>
#include <skater_msgs/SimGroundTruth.h>
#include <skater_params/ros_params.h>
#include <skater_msgs/SimInjectFault.h>
#include <skater_msgs/SimReset.h>
#include <skater_msgs/SimSetPhysics.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace
{
using skater_sim::ParamMap;
using skater_sim::ParamValue;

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

namespace skater_sim
{
const char* simUsage()
{
  return "usage: rosrun skater_sim sim [_PARAM:=VALUE ...] [__name:=NAME]\n"
         "       (or the nodelet skater_sim/Sim: sim_rig.launch runs it beside the driver's in lockstep)\n"
         "The simulated rig and its interface box on skater_can's protocol (doc/sim.md).\n"
         "Parameters (private, read once at start; an unknown or bad one stops the node naming it):\n"
         "  ~mode               rig | memo-ideal (physics)\n"
         "  ~clock              realtime | lockstep (one 400 us cycle per command frame)\n"
         "  ~transport          vcan0 | udp://HOST:PORT?local=PORT (the driver's UDP pair) |\n"
         "                      loopback://NAME (lockstep: the box answers inside the driver's send, same process)\n"
         "  ~inertia            pinned | free\n"
         "  ~seed               random seed (sensor noise, injected faults)\n"
         "  ~ground_truth_rate  [Hz] of ~ground_truth\n"
         "  ~publish_tf         publish the true pose on tf\n"
         "  ~realtime_priority  SCHED_FIFO priority of the box thread (realtime clock)\n"
         "  ~watchdog_ms        the box's command watchdog [ms]\n"
         "  ~initial/psi1 ~initial/psi2 ~initial/psi3   initial angles [rad]\n"
         "  ~urdf               URDF file when robot_description is not set\n"
         "  ~physics/...        friction, stiction, damping, tether, tilt (doc/sim.md sections 4 and 7)\n"
         "Services ~reset ~set_physics ~inject_fault; topics ~ground_truth, parameters ~effective_physics.\n";
}

class SimNodeImpl
{
public:
  SimNodeImpl(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh)
  {
  }
  ~SimNodeImpl()
  {
    shutdown();
  }

  void init()
  {
    std::string urdf_text, urdf_key = "robot_description";
    if (!nh_.getParam("robot_description", urdf_text))
    {
      std::string path;
      if (pnh_.getParam("urdf", path))
        urdf_key = "~urdf";
      else
        path = ros::package::getPath("skater_description") + "/urdf/skater.urdf";
      urdf_text = path;  // loadRig accepts a path
      urdf_key = urdf_key == "~urdf" ? "~urdf (" + path + ")" : "default URDF " + path;
    }
    try
    {
      rig_ = skater_description::loadRig(urdf_text);
    }
    catch (const std::exception& e)
    {
      throw std::runtime_error(urdf_key + " rejected by the skater model: " + e.what());
    }
    cfg_ = loadNodeConfig(skater_params::readNamespace(pnh_), rig_);
    const std::string loopback = "loopback://";
    const bool in_process = cfg_.transport.rfind(loopback, 0) == 0;
    if (in_process && !cfg_.box.lockstep)
      throw std::invalid_argument("parameter '~transport' = '" + cfg_.transport +
                                  "' (in-process) needs '~clock' = lockstep; real time runs its own box thread on "
                                  "udp:// or SocketCAN");
    box_ = std::make_unique<Box>(rig_, cfg_.physics, cfg_.box);
    box_->physics().reset(cfg_.initial_q);
    const uint64_t every =
        std::max<uint64_t>(1, uint64_t(std::llround(skater_can::kCommandRate / cfg_.ground_truth_rate)));
    skater_can::BusOptions bo;
    bo.rx_ids = skater_can::boxRxIds();
    try
    {
      if (in_process)  // the box answers inside the driver's send (LoopbackHub::connectSynchronous)
        bus_ = skater_can::LoopbackHub::named(cfg_.transport.substr(loopback.size()))
                   ->connectSynchronous(
                       [this](const skater_can::Frame& f) {
                         // the runner is made right after the endpoint (it sends on it)
                         BoxRunner* r;
                         while (!(r = driven_.load(std::memory_order_acquire)))
                           std::this_thread::yield();
                         r->onFrame(f);
                       },
                       bo, cfg_.transport);
      else
        bus_ = skater_can::openBus(cfg_.transport, bo);
    }
    catch (const std::exception& e)
    {
      throw std::runtime_error("parameter '~transport' = '" + cfg_.transport + "': " + e.what());
    }
    runner_ = std::make_unique<BoxRunner>(*box_, *bus_, every);

    // the physics in use, for models of the rig that plan against the simulator's own (e.g.
    // skater_planner's friction-aware option): ~effective_physics/<physics option> and /inertia
    publishPhysics(cfg_.physics);
    gt_pub_ = pnh_.advertise<skater_msgs::SimGroundTruth>("ground_truth", 1000);
    if (cfg_.publish_tf)
      tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    reset_srv_ = pnh_.advertiseService("reset", &SimNodeImpl::reset, this);
    phys_srv_ = pnh_.advertiseService("set_physics", &SimNodeImpl::setPhysics, this);
    fault_srv_ = pnh_.advertiseService("inject_fault", &SimNodeImpl::injectFault, this);

    if (in_process)
      driven_.store(runner_.get(), std::memory_order_release);
    else
    {
      runner_->start(cfg_.realtime_priority);
      if (!runner_->warning().empty())
        ROS_WARN("sim: %s", runner_->warning().c_str());
    }
    ROS_INFO("sim: %s mode, %s clock, %s, transport %s%s, seed %llu", cfg_.mode.c_str(), cfg_.clock.c_str(),
             cfg_.inertia.c_str(), bus_->description().c_str(),
             in_process ? " (in-process: the box steps inside the driver's send)" : "", (unsigned long long)cfg_.seed);
    running_ = true;
    publisher_ = std::thread(&SimNodeImpl::publishLoop, this);
  }

  void shutdown()
  {
    running_ = false;
    if (publisher_.joinable())
      publisher_.join();
    bus_.reset();  // an in-process box: no delivery after this (the hub waits for one in progress)
    if (runner_)
      runner_->stop();
    runner_.reset();
  }

private:
  /// One setParam of the whole tree: a reader never sees half of an update.
  void publishPhysics(const PhysicsConfig& p)
  {
    XmlRpc::XmlRpcValue tree;
    for (const auto& kv : physicsOptionValues(p))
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
    pnh_.setParam("effective_physics", tree);
  }

  /// A service's answer: `ok` if `apply` returns, else its exception's message (nothing changed).
  template <typename Res, typename F>
  static bool answer(Res& rs, const char* ok, F&& apply)
  {
    try
    {
      apply();
      rs.success = true;
      rs.message = ok;
    }
    catch (const std::exception& e)
    {
      rs.success = false;
      rs.message = e.what();
    }
    return true;
  }

  bool reset(skater_msgs::SimReset::Request& rq, skater_msgs::SimReset::Response& rs)
  {
    return answer(rs, "state reset requested", [&] {
      const Vec3 q(rq.psi3, rq.psi1, rq.psi2), qd(rq.psi3_dot, rq.psi1_dot, rq.psi2_dot);
      validateInitialState(q, qd, rig_);
      runner_->requestStateReset(q, qd);
      if (rq.box_reset)
        runner_->requestBoxReset();
    });
  }

  bool setPhysics(skater_msgs::SimSetPhysics::Request& rq, skater_msgs::SimSetPhysics::Response& rs)
  {
    return answer(rs, "physics options applied", [&] {
      if (rq.keys.size() != rq.values.size())
        throw std::invalid_argument("keys (" + std::to_string(rq.keys.size()) + ") and values (" +
                                    std::to_string(rq.values.size()) + ") differ in length");
      PhysicsConfig p = runner_->physicsConfig();
      if (!rq.mode.empty())
      {
        const auto inertia = p.inertia;
        p = configForMode(rq.mode, rig_);
        p.inertia = inertia;
      }
      for (size_t i = 0; i < rq.keys.size(); ++i)
        setPhysicsOption(p, rq.keys[i], rq.values[i]);
      runner_->requestPhysics(p);  // validates; nothing changes on error
      publishPhysics(p);
    });
  }

  bool injectFault(skater_msgs::SimInjectFault::Request& rq, skater_msgs::SimInjectFault::Response& rs)
  {
    return answer(rs, "faults set", [&] {
      runner_->requestFaults(toFaults(rq));
      if (rq.encoder_glitch != 0)
        runner_->requestEncoderGlitch(rq.encoder_glitch);
      if (rq.box_reset)
        runner_->requestBoxReset();
      if (rq.estop_button)
        runner_->requestEstopButton();
    });
  }

  /// Every decimated ground-truth sample, in order (a bag holds them all); strangers' datagrams.
  void publishLoop()
  {
    std::vector<GroundTruth> gts;
    gts.reserve(BoxRunner::kGroundTruthRing);
    uint64_t strangers_reported = 0;
    ros::WallRate poll(200.0);
    while (running_ && ros::ok())
    {
      const skater_can::BusStats bs = bus_->stats();
      if (bs.rx_foreign != strangers_reported)
      {  // only the driver commands the box: anybody else's datagrams are dropped unread
        ROS_WARN("sim: ignored %llu datagram(s) from %s (not the driver's address and port; %llu so far)",
                 (unsigned long long)(bs.rx_foreign - strangers_reported), skater_can::foreignPeerName(bs).c_str(),
                 (unsigned long long)bs.rx_foreign);
        strangers_reported = bs.rx_foreign;
      }
      gts.clear();
      runner_->takeGroundTruthSamples(gts);
      for (const GroundTruth& g : gts)
        publish(g);
      poll.sleep();
    }
  }

  void publish(const GroundTruth& g)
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
    gt_pub_.publish(m);
    if (tf_)
    {
      geometry_msgs::TransformStamped t;
      t.header = m.header;
      t.child_frame_id = "middle_body";
      t.transform.translation.z = rig_.free_joint_z;
      t.transform.rotation.z = std::sin(0.5 * g.q(0));
      t.transform.rotation.w = std::cos(0.5 * g.q(0));
      tf_->sendTransform(t);
    }
  }

  ros::NodeHandle nh_, pnh_;
  skater_description::Rig rig_;
  NodeConfig cfg_;
  std::unique_ptr<Box> box_;
  std::unique_ptr<skater_can::Bus> bus_;
  std::unique_ptr<BoxRunner> runner_;
  std::atomic<BoxRunner*> driven_{ nullptr };  ///< in-process: the runner the driver's sends step
  ros::Publisher gt_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  ros::ServiceServer reset_srv_, phys_srv_, fault_srv_;
  std::atomic<bool> running_{ false };
  std::thread publisher_;
};

SimNode::SimNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : impl_(new SimNodeImpl(nh, pnh))
{
}
SimNode::~SimNode() = default;
void SimNode::init()
{
  impl_->init();
}
void SimNode::shutdown()
{
  impl_->shutdown();
}

}  // namespace skater_sim
