// skater_driver node: the thin ROS shell around the ROS-free core. Reads the parameters once into
// a validated DriverConfig, opens the bus, runs the real-time loop (RtLoop) and wires it to the
// monitor's services, /joint_states, the controller-state and script-progress topics,
// /diagnostics and the planner's script topic. No control computation happens here.
#include "driver_node.h"

#include "skater_driver/config.h"
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"
#include "skater_driver/script_validator.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosbag/bag.h>
#include <sensor_msgs/JointState.h>
#include <skater_can/candump_log.h>
#include <skater_can/loopback_bus.h>
#include <skater_params/ros_params.h>
#include <skater_msgs/ControllerState.h>
#include <skater_msgs/DriverAdvance.h>
#include <skater_msgs/DriverCalibrate.h>
#include <skater_msgs/DriverCommand.h>
#include <skater_msgs/DriverGetState.h>
#include <skater_msgs/DriverLoadScript.h>
#include <skater_msgs/DriverMove.h>
#include <skater_msgs/DriverRunScript.h>
#include <skater_msgs/DriverSaveData.h>
#include <skater_msgs/JointScript.h>
#include <skater_msgs/ScriptProgress.h>

#include <sys/stat.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <cerrno>
#include <cstring>
#include <list>
#include <memory>
#include <sstream>

namespace skater_driver
{
namespace
{
std::string timingSummary(const TimingStats& t)
{
  const auto w = t.wake_latency.snapshot();
  const auto c = t.compute.snapshot();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "cycles %llu, wake latency p50 %.0f p99 %.0f p99.9 %.0f max %.0f us, late %llu (skipped %llu), "
                "overruns %llu, compute p50 %.0f p99 %.0f max %.0f us",
                (unsigned long long)t.cycles.load(), w.percentile(0.5), w.percentile(0.99), w.percentile(0.999), w.max_us,
                (unsigned long long)t.late.load(), (unsigned long long)t.skipped.load(),
                (unsigned long long)t.overruns.load(), c.percentile(0.5), c.percentile(0.99), c.max_us);
  return buf;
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

/// planner message -> core Script (no validation here). Velocities (accelerations) are passed on
/// as given if any point has them, so that a row of the wrong length is rejected by the
/// validator with its row number, never silently dropped with all the others.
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
    if (any_v) s.velocities.push_back(p.velocities);
    if (any_a) s.accelerations.push_back(p.accelerations);
  }
  return s;
}

const char* codeText(Event::Code c)
{
  switch (c)
  {
    case Event::kOk: return "ok";
    case Event::kFaultLatched: return "a fault is latched (reset first)";
    case Event::kCausepresent: return "the fault's cause is still present";
    case Event::kStartMismatch: return "the script's start is farther than script/start_tolerance from the current reference";
    case Event::kBusy: return "busy (calibrating, or no sensor data yet)";
    case Event::kBadTarget: return "target outside the joint limits minus safety/limit_margin, or bad duration";
    case Event::kNotCalibrated: return "no sensor data yet";
    case Event::kCalibrationFailed: return "a hard stop was not found within calibration/timeout";
    case Event::kScriptRunning: return "a script is running: abort (or disable) it first";
  }
  return "?";
}
}  // namespace

class DriverNode
{
public:
  DriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh) {}

  /// @throw std::exception with a message naming the bad parameter/file.
  void init()
  {
    std::string urdf;
    std::string urdf_file;
    if (pnh_.getParam("urdf_file", urdf_file) && !urdf_file.empty())
      rig_ = skater_description::loadRig(urdf_file);
    else if (nh_.getParam("robot_description", urdf))
    {
      // loadRig reads text that starts with '<' as XML, anything else as a path
      const std::size_t first = urdf.find_first_not_of(" \t\r\n");
      if (first == std::string::npos || urdf[first] != '<')
        throw ConfigError("parameter '" + nh_.resolveName("robot_description") + "' is not URDF XML");
      rig_ = skater_description::loadRig(urdf.substr(first));
    }
    else
      throw ConfigError("no robot description: set 'robot_description' or '~urdf_file'");
    const skater_params::ParamMap params = skater_params::readNamespace(pnh_);
    cfg_ = DriverConfig::load(skater_params::ParamReader(params, pnh_.getNamespace() + "/"), rig_);
    script_topic_ = cfg_.script_topic;
    run_on_receive_ = cfg_.run_on_receive;
    start_stamp_ = ros::Time::now();
    pnh_.param<std::string>("interface_name", iface_name_, "");
    if (iface_name_.empty())
      iface_name_ = cfg_.bus.rfind("udp://", 0) == 0 ? "udp0" : cfg_.bus.rfind("loopback://", 0) == 0 ? "loop0" : cfg_.bus;
    // ~publish_clock (lockstep only): the loop's simulated time becomes ROS time (/clock), and the
    // driver's messages are stamped with it, so a lockstep run records a bag in simulated time.
    pnh_.param("publish_clock", publish_clock_, false);
    if (publish_clock_ && !cfg_.loop.lockstep)
      throw ConfigError("parameter '" + pnh_.resolveName("publish_clock") + "' = true needs '" +
                        pnh_.resolveName("clock") + "' = lockstep (real time runs on the wall clock)");
    // the epoch of /clock: the wall clock at start, or (gated lockstep, where a run is a function
    // of its inputs, stamps included) a fixed one, ~clock_epoch [s since 1970], default 1e9
    clock_epoch_ = ros::Time(ros::WallTime::now().sec, ros::WallTime::now().nsec);
    if (cfg_.loop.gated) clock_epoch_ = ros::Time(pnh_.param("clock_epoch", 1.0e9));

    PotCalibration cal;
    cal.arm = cfg_.nominal_pot;
    cal.fitted = false;
    struct stat st;
    if (!cfg_.calibration_file.empty() && ::stat(cfg_.calibration_file.c_str(), &st) == 0)
    {
      cal = PotCalibration::loadYaml(cfg_.calibration_file);  // a bad file stops the node
      ROS_INFO("potentiometer calibration loaded from %s", cfg_.calibration_file.c_str());
    }
    else
    {
      ROS_WARN("no calibration file (%s): using the nominal potentiometer map (gain %.6g rad/count, offset %.4g rad); "
               "run the calibrate service",
               cfg_.calibration_file.empty() ? "~calibration_file not set" : cfg_.calibration_file.c_str(),
               cfg_.nominal_pot[0].gain, cfg_.nominal_pot[0].offset);
    }
    calibration_ = cal;

    skater_can::BusOptions bo;
    bo.rx_ids = skater_can::driverRxIds();
    std::unique_ptr<skater_can::Bus> bus = skater_can::openBus(cfg_.bus, bo);
    const std::string loopback = "loopback://";
    if (cfg_.bus.rfind(loopback, 0) == 0)
    {
      if (!cfg_.loop.lockstep)
        throw ConfigError("parameter '" + pnh_.resolveName("bus") + "' = '" + cfg_.bus + "' needs '" +
                          pnh_.resolveName("clock") + "' = lockstep (an in-process box has no clock of its own)");
      in_process_hub_ = skater_can::LoopbackHub::named(cfg_.bus.substr(loopback.size()));
    }
    controller_.reset(new Controller(rig_, cfg_.controller, cal));
    const double rate = 1.0 / cfg_.loop.period;
    recorder_.reset(new Recorder(static_cast<std::size_t>(cfg_.record_seconds * rate) + 16,
                                 static_cast<std::size_t>(cfg_.record_seconds * rate * 3) + 48));
    loop_.reset(new RtLoop(*controller_, std::move(bus), cfg_.loop));

    js_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 50);
    if (publish_clock_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 50);
    cs_pub_ = pnh_.advertise<skater_msgs::ControllerState>("controller_state", 50);
    progress_pub_ = pnh_.advertise<skater_msgs::ScriptProgress>("script_progress", 10, true);
    srv_.push_back(pnh_.advertiseService("move", &DriverNode::move, this));
    srv_.push_back(pnh_.advertiseService("get_state", &DriverNode::getState, this));
    srv_.push_back(pnh_.advertiseService("estop", &DriverNode::estop, this));
    srv_.push_back(pnh_.advertiseService("reset", &DriverNode::reset, this));
    srv_.push_back(pnh_.advertiseService("abort", &DriverNode::abort, this));
    srv_.push_back(pnh_.advertiseService("hold", &DriverNode::hold, this));
    srv_.push_back(pnh_.advertiseService("disable", &DriverNode::disable, this));
    srv_.push_back(pnh_.advertiseService("calibrate", &DriverNode::calibrate, this));
    srv_.push_back(pnh_.advertiseService("load_script", &DriverNode::loadScript, this));
    srv_.push_back(pnh_.advertiseService("run_script", &DriverNode::runScript, this));
    srv_.push_back(pnh_.advertiseService("save_data", &DriverNode::saveData, this));
    if (cfg_.loop.gated) srv_.push_back(pnh_.advertiseService("advance", &DriverNode::advance, this));
    script_sub_ = nh_.subscribe(script_topic_, 2, &DriverNode::scriptCallback, this);

    updater_.setHardwareID("skater interface box on " + cfg_.bus);
    updater_.add("loop", this, &DriverNode::diagLoop);
    updater_.add("can", this, &DriverNode::diagCan);
    updater_.add("safety", this, &DriverNode::diagSafety);
    updater_.add("calibration", this, &DriverNode::diagCalibration);
    diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { updater_.update(); });

    running_ = true;
    if (in_process_hub_)
      // in-process rig: the box is another endpoint of the hub (the simulator's nodelet, loaded in
      // any order, maybe after this one returns: a nodelet manager loads one at a time); the first
      // Command must find it, or lockstep would wait out a lost frame
      starter_ = std::thread([this] {
        const double wait_s = 60.0;
        ROS_INFO("skater_driver: waiting for the box on %s (the simulator's nodelet in this manager)", cfg_.bus.c_str());
        const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wait_s);
        while (running_ && ros::WallTime::now() < end && !in_process_hub_->waitForEndpoints(2, std::chrono::milliseconds(100)))
        {
        }
        if (!running_) return;
        if (in_process_hub_->endpoints() < 2)
        {
          ROS_FATAL("skater_driver: no box on '%s' after %.0f s: load skater_sim/Sim with ~transport %s into the same "
                    "nodelet manager",
                    cfg_.bus.c_str(), wait_s, cfg_.bus.c_str());
          ros::requestShutdown();
          return;
        }
        if (running_) startLoop();
      });
    else
      startLoop();
    pump_ = std::thread(&DriverNode::pumpThread, this);
    events_thread_ = std::thread(&DriverNode::eventThread, this);
  }

  void shutdown()
  {
    running_ = false;
    if (starter_.joinable()) starter_.join();
    {
      std::lock_guard<std::mutex> l(saves_mutex_);
      for (auto& f : saves_) f.wait();
    }
    if (loop_) loop_->stop();
    cv_.notify_all();
    if (pump_.joinable()) pump_.join();
    if (events_thread_.joinable()) events_thread_.join();
  }

private:
  void startLoop()
  {
    loop_->start();
    // the loop sets its warnings before its first cycle
    for (int i = 0; i < 100 && loop_->cycles() == 0; ++i) ros::WallDuration(0.01).sleep();
    const std::string w = loop_->warnings();
    if (!w.empty()) ROS_WARN("real-time loop: %s", w.c_str());
    ROS_INFO("skater_driver: %s mode at %.0f Hz on %s, SCHED_FIFO %s, mlockall %s", cfg_.loop.lockstep ? "lockstep" : "real-time",
             1.0 / cfg_.loop.period, cfg_.bus.c_str(), loop_->rtGranted() ? "granted" : "refused",
             loop_->memoryLocked() ? "granted" : "refused");
  }

  // ---------------------------------------------------------------- plumbing
  uint32_t submit(Request r)
  {
    r.id = next_id_.fetch_add(1);
    if (!loop_->request(r)) return 0;
    return r.id;
  }

  /// Wait for the loop's answer to request `id` (accepted/rejected); false on timeout.
  bool waitReply(uint32_t id, Event& out, double timeout, Event::Type want1 = Event::kAccepted,
                 Event::Type want2 = Event::kRejected)
  {
    std::unique_lock<std::mutex> l(ev_mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (running_ && ros::ok())
    {
      for (auto it = replies_.begin(); it != replies_.end(); ++it)
        if (it->id == id && (it->type == want1 || it->type == want2))
        {
          out = *it;
          replies_.erase(it);
          return true;
        }
      if (cv_.wait_until(l, deadline) == std::cv_status::timeout) return false;
    }
    return false;
  }

  void eventThread()
  {
    while (running_)
    {
      Event e;
      bool any = false;
      while (loop_->popEvent(e))
      {
        any = true;
        if (e.type == Event::kRetired)
        {
          std::lock_guard<std::mutex> l(script_mutex_);
          in_use_.erase(e.script);
          continue;
        }
        if (e.type == Event::kFault)
        {
          ROS_ERROR("skater_driver: fault latched, motors off: %s", faultNames(e.faults).c_str());
          std::lock_guard<std::mutex> l(progress_mutex_);
          if (progress_.state == skater_msgs::ScriptProgress::STATE_RUNNING ||
              progress_.state == skater_msgs::ScriptProgress::STATE_WAITING)
          {
            progress_.state = skater_msgs::ScriptProgress::STATE_ABORTED;
            progress_.message = "fault: " + faultNames(e.faults);
            progress_pub_.publish(progress_);  // at once: a gated clock may stand still from now on
          }
        }
        if (e.type == Event::kScriptDone)
        {
          std::lock_guard<std::mutex> l(progress_mutex_);
          progress_.state = skater_msgs::ScriptProgress::STATE_DONE;
          progress_.message = "done";
          progress_.fraction = 1.0;
          progress_pub_.publish(progress_);  // at once: a gated clock may stand still from now on
        }
        std::lock_guard<std::mutex> l(ev_mutex_);
        replies_.push_back(e);
        while (replies_.size() > 256) replies_.pop_front();
      }
      if (any) cv_.notify_all();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  /// Drains the loop's records and frames: history, decimated topics, progress.
  void pumpThread()
  {
    const double rate = 1.0 / cfg_.loop.period;
    const uint64_t js_every = std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(rate / cfg_.joint_states_rate)));
    const uint64_t cs_every = std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(rate / cfg_.controller_state_rate)));
    const uint64_t pr_every = std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(rate / cfg_.progress_rate)));
    double se[2] = { 0, 0 }, me[2] = { 0, 0 };
    uint64_t n = 0;
    bool was_running = false;
    while (running_)
    {
      CycleRecord r;
      RawFrame f;
      bool any = false;
      while (loop_->popFrame(f)) recorder_->addFrame(f);
      while (loop_->popRecord(r))
      {
        any = true;
        recorder_->add(r);
        if (r.cycle % js_every == 0)
        {
          if (publish_clock_)
          {
            rosgraph_msgs::Clock c;
            c.clock = stampOf(r);
            clock_pub_.publish(c);
          }
          sensor_msgs::JointState js;
          js.header.stamp = stampOf(r);
          js.name = { "arm1_joint", "arm2_joint", "free_joint" };
          js.position = { r.q[0], r.q[1], r.psi3 };
          js.velocity = { r.qd[0], r.qd[1], r.psi3_dot };
          js.effort = { r.tau[0], r.tau[1], 0.0 };
          js_pub_.publish(js);
        }
        if (r.cycle % cs_every == 0)
        {
          skater_msgs::ControllerState m = toMsg(r);
          m.header.stamp = stampOf(r);
          cs_pub_.publish(m);
        }
        // script progress: RMS / max tracking error while the script runs
        std::lock_guard<std::mutex> l(progress_mutex_);
        if (r.script_time >= 0.0)
        {
          if (!was_running)
          {
            se[0] = se[1] = me[0] = me[1] = 0;
            n = 0;
            progress_.psi3_start = r.psi3;
            progress_.state = skater_msgs::ScriptProgress::STATE_RUNNING;
          }
          was_running = true;
          ++n;
          for (int j = 0; j < 2; ++j)
          {
            se[j] += r.e[j] * r.e[j];
            me[j] = std::max(me[j], std::abs(r.e[j]));
          }
          progress_.elapsed = r.script_time;
        }
        else
        {
          was_running = false;
        }
        if (n)
          for (int j = 0; j < 2; ++j)
          {
            progress_.rms_error[j] = std::sqrt(se[j] / n);
            progress_.max_error[j] = me[j];
          }
        progress_.psi3 = r.psi3;
        if (r.cycle % pr_every == 0 && progress_.state != skater_msgs::ScriptProgress::STATE_NONE)
        {
          progress_.header.stamp = stampOf(r);
          progress_.fraction = progress_.duration > 0 ? std::min(1.0, std::max(0.0, progress_.elapsed / progress_.duration)) : 0.0;
          progress_pub_.publish(progress_);
        }
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  bool current(CycleRecord& r) const { return recorder_->latest(r); }

  /// Stamp of a cycle: its loop time on /clock with ~publish_clock, else ROS time now.
  ros::Time stampOf(const CycleRecord& r) const
  {
    return publish_clock_ ? clock_epoch_ + ros::Duration(r.time) : ros::Time::now();
  }

  template <typename Res>
  bool simple(Request::Type t, Res& res, double timeout = 2.0)
  {
    Request r;
    r.type = t;
    const uint32_t id = submit(r);
    Event e;
    if (!id)
    {
      res.success = false;
      res.message = "request queue full";
      return true;
    }
    if (!waitReply(id, e, timeout))
    {
      res.success = false;
      res.message = "no answer from the real-time loop within " + std::to_string(timeout) + " s";
      return true;
    }
    res.success = e.type == Event::kAccepted;
    res.message = res.success ? "ok" : std::string(codeText(e.code)) + (e.faults ? ": " + faultNames(e.faults) : "");
    return true;
  }

  // ---------------------------------------------------------------- services
  bool move(skater_msgs::DriverMove::Request& req, skater_msgs::DriverMove::Response& res)
  {
    const ScriptLimits& L = cfg_.script;
    const char* names[2] = { "arm1_joint", "arm2_joint" };
    CycleRecord cur;
    if (!current(cur) || !cur.have_sensor)
    {
      res.success = false;
      res.message = "no sensor data from the box yet";
      return true;
    }
    if (!(std::isfinite(req.duration) && req.duration > 0.0))
    {
      res.success = false;
      res.message = "duration = " + std::to_string(req.duration) + " s must be finite and > 0";
      return true;
    }
    for (int j = 0; j < 2; ++j)
    {
      const double lo = L.joint[j].lower + L.position_margin, hi = L.joint[j].upper - L.position_margin;
      char buf[256];
      if (!(std::isfinite(req.target[j]) && req.target[j] >= lo && req.target[j] <= hi))
      {
        std::snprintf(buf, sizeof buf, "target %s = %g rad outside [lower + margin, upper - margin] = [%.4f, %.4f] rad",
                      names[j], req.target[j], lo, hi);
        res.success = false;
        res.message = buf;
        return true;
      }
      const double from = cur.mode == Mode::kIdle ? cur.q[j] : cur.q_d[j];
      const double d = std::abs(req.target[j] - from);
      const double vpk = 1.875 * d / req.duration, apk = 5.7735 * d / (req.duration * req.duration);
      if (vpk > L.max_velocity || apk > L.max_acceleration)
      {
        std::snprintf(buf, sizeof buf,
                      "move of %s by %.4f rad in %.3f s needs peak velocity %.3f rad/s (limit %.3f) and acceleration "
                      "%.3f rad/s^2 (limit %.3f): make it longer",
                      names[j], d, req.duration, vpk, L.max_velocity, apk, L.max_acceleration);
        res.success = false;
        res.message = buf;
        return true;
      }
    }
    Request r;
    r.type = Request::kMove;
    r.target = { { req.target[0], req.target[1] } };
    r.duration = req.duration;
    const uint32_t id = submit(r);
    Event e;
    if (!id || !waitReply(id, e, 2.0))
    {
      res.success = false;
      res.message = "no answer from the real-time loop";
      return true;
    }
    if (e.type != Event::kAccepted)
    {
      res.success = false;
      res.message = std::string(codeText(e.code)) + (e.faults ? ": " + faultNames(e.faults) : "");
      return true;
    }
    res.success = true;
    res.message = "moving";
    if (req.wait)
    {
      const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(req.duration * 10 + 10);
      ros::WallDuration(0.01).sleep();
      while (ros::ok() && ros::WallTime::now() < give_up)
      {
        if (current(cur) && cur.mode != Mode::kMove) break;
        ros::WallDuration(0.005).sleep();
      }
      if (cur.faults)
      {
        res.success = false;
        res.message = "move stopped by a fault: " + faultNames(cur.faults);
      }
      else
      {
        char buf[160];
        std::snprintf(buf, sizeof buf, "done: arm1 %.4f rad, arm2 %.4f rad", cur.q[0], cur.q[1]);
        res.message = buf;
      }
    }
    return true;
  }

  bool getState(skater_msgs::DriverGetState::Request&, skater_msgs::DriverGetState::Response& res)
  {
    CycleRecord r;
    current(r);
    res.mode = modeName(r.mode);
    res.joint_names = { "arm1_joint", "arm2_joint", "free_joint" };
    res.position = { r.q[0], r.q[1], r.psi3 };
    res.velocity = { r.qd[0], r.qd[1], r.psi3_dot };
    res.desired = { r.q_d[0], r.q_d[1] };
    res.dac = { r.dac[0], r.dac[1] };
    res.torque = { r.tau[0], r.tau[1] };
    res.faults = r.faults;
    res.fault_names = faultNames(r.faults);
    res.fault_causes = r.causes;
    {
      std::lock_guard<std::mutex> l(cal_mutex_);
      res.calibrated = calibration_.fitted;
      res.pot_gain = { calibration_.arm[0].gain, calibration_.arm[1].gain };
      res.pot_offset = { calibration_.arm[0].offset, calibration_.arm[1].offset };
    }
    {
      std::lock_guard<std::mutex> l(progress_mutex_);
      static const char* st[] = { "none", "loaded", "waiting", "running", "done", "aborted" };
      res.script_state = progress_.state < 6 ? st[progress_.state] : "?";
    }
    res.cycles = loop_->cycles();
    res.timing = timingSummary(loop_->timing());
    return true;
  }

  bool estop(skater_msgs::DriverCommand::Request&, skater_msgs::DriverCommand::Response& res)
  {
    return simple(Request::kEstop, res);
  }
  bool reset(skater_msgs::DriverCommand::Request&, skater_msgs::DriverCommand::Response& res)
  {
    return simple(Request::kReset, res, 5.0);
  }
  bool hold(skater_msgs::DriverCommand::Request&, skater_msgs::DriverCommand::Response& res)
  {
    return simple(Request::kHold, res);
  }
  bool disable(skater_msgs::DriverCommand::Request&, skater_msgs::DriverCommand::Response& res)
  {
    return simple(Request::kDisable, res);
  }
  bool abort(skater_msgs::DriverCommand::Request&, skater_msgs::DriverCommand::Response& res)
  {
    simple(Request::kAbort, res);
    std::lock_guard<std::mutex> l(progress_mutex_);
    if (res.success && (progress_.state == skater_msgs::ScriptProgress::STATE_RUNNING ||
                        progress_.state == skater_msgs::ScriptProgress::STATE_WAITING))
    {
      progress_.state = skater_msgs::ScriptProgress::STATE_ABORTED;
      progress_.message = "aborted";
    }
    return true;
  }

  bool calibrate(skater_msgs::DriverCalibrate::Request& req, skater_msgs::DriverCalibrate::Response& res)
  {
    Request r;
    r.type = Request::kCalibrate;
    const uint32_t id = submit(r);
    Event e;
    if (!id || !waitReply(id, e, 2.0) || e.type != Event::kAccepted)
    {
      res.success = false;
      res.message = std::string("calibration refused: ") + (id ? codeText(e.code) : "queue full");
      return true;
    }
    const double timeout = 4 * cfg_.controller.calibration.timeout + 20.0;
    if (!waitReply(id, e, timeout, Event::kCalibrationData, Event::kRejected))
    {
      res.success = false;
      res.message = "calibration did not finish within " + std::to_string(timeout) + " s";
      return true;
    }
    if (e.type == Event::kRejected)
    {
      res.success = false;
      res.message = std::string("calibration failed: ") + codeText(e.code);
      return true;
    }
    // the loop no longer writes the data (it is holding); fit both arms
    const CalibrationData& d = controller_->calibrationData();
    PotCalibration cal;
    cal.fitted = true;
    cal.stamp = "calibrated " + std::to_string(ros::WallTime::now().toSec());
    try
    {
      for (int a = 0; a < 2; ++a)
      {
        std::vector<double> lo(d.counts[a][0].begin(), d.counts[a][0].begin() + d.n[a][0]);
        std::vector<double> hi(d.counts[a][1].begin(), d.counts[a][1].begin() + d.n[a][1]);
        const JointLimits& lim = controller_->dynamics().limit(a);
        cal.arm[a] = fitPotentiometer(lo, lim.lower, hi, lim.upper);
      }
    }
    catch (const std::exception& ex)
    {
      res.success = false;
      res.message = std::string("calibration fit failed: ") + ex.what();
      return true;
    }
    Request ap;
    ap.type = Request::kApplyCalibration;
    ap.maps = cal.arm;
    const uint32_t aid = submit(ap);
    if (!aid || !waitReply(aid, e, 2.0))
    {
      res.success = false;
      res.message = "could not apply the calibration";
      return true;
    }
    {
      std::lock_guard<std::mutex> l(cal_mutex_);
      calibration_ = cal;
    }
    for (int a = 0; a < 2; ++a)
    {
      res.gain.push_back(cal.arm[a].gain);
      res.offset.push_back(cal.arm[a].offset);
      res.residual.push_back(cal.arm[a].residual);
    }
    const std::string file = req.file.empty() ? cfg_.calibration_file : req.file;
    res.success = true;
    char buf[256];
    std::snprintf(buf, sizeof buf, "arm1 gain %.6g offset %.5f (residual %.2g rad), arm2 gain %.6g offset %.5f (residual %.2g rad)",
                  cal.arm[0].gain, cal.arm[0].offset, cal.arm[0].residual, cal.arm[1].gain, cal.arm[1].offset,
                  cal.arm[1].residual);
    res.message = buf;
    if (!file.empty())
    {
      try
      {
        cal.saveYaml(file);
        res.saved_to = file;
      }
      catch (const std::exception& ex)
      {
        res.success = false;
        res.message += std::string("; not saved: ") + ex.what();
      }
    }
    ROS_INFO("calibration: %s", res.message.c_str());
    return true;
  }

  /// Validate and keep a script; returns the error ("" if loaded).
  std::string load(const skater_msgs::JointScript& msg, uint32_t& id, double& duration, uint32_t& knots)
  {
    CycleRecord cur;
    if (!current(cur) || !cur.have_sensor) return "no sensor data from the box yet";
    const std::array<double, 2> at = cur.mode == Mode::kIdle ? cur.q : cur.q_d;
    const ValidationResult v = validateScript(toScript(msg), cfg_.script, at);
    if (!v.ok) return "script rejected: " + v.error;
    std::unique_ptr<ScriptInterpolator> s(new ScriptInterpolator(v.normalized));
    duration = s->duration();
    knots = static_cast<uint32_t>(s->knots());
    std::lock_guard<std::mutex> l(script_mutex_);
    loaded_ = std::move(s);
    loaded_id_ = id = next_script_id_++;
    {
      std::lock_guard<std::mutex> lp(progress_mutex_);
      progress_ = skater_msgs::ScriptProgress();
      progress_.state = skater_msgs::ScriptProgress::STATE_LOADED;
      progress_.script_id = id;
      progress_.duration = duration;
      progress_.message = "loaded";
    }
    return "";
  }

  bool loadScript(skater_msgs::DriverLoadScript::Request& req, skater_msgs::DriverLoadScript::Response& res)
  {
    const std::string err = load(req.script, res.script_id, res.duration, res.knots);
    res.success = err.empty();
    res.message = res.success ? "loaded" : err;
    if (!res.success) ROS_WARN("%s", err.c_str());
    return true;
  }

  /// Run the loaded script at ROS time `start` (zero = now). "" on success.
  std::string run(const ros::Time& start, uint32_t& id)
  {
    Request r;
    r.type = Request::kRunScript;
    {
      std::lock_guard<std::mutex> l(script_mutex_);
      if (!loaded_) return "no script loaded";
      r.script = loaded_.get();
      in_use_[loaded_.get()] = std::move(loaded_);  // owned until the loop retires it
      id = loaded_id_;
    }
    const double delay = start.isZero() ? 0.0 : (start - ros::Time::now()).toSec();
    r.start_time = loop_->now() + std::max(0.0, delay) + 2 * cfg_.loop.period;
    const uint32_t rid = submit(r);
    Event e;
    if (!rid || !waitReply(rid, e, 2.0)) return "no answer from the real-time loop";
    if (e.type != Event::kAccepted) return std::string("run refused: ") + codeText(e.code) + (e.faults ? ": " + faultNames(e.faults) : "");
    std::lock_guard<std::mutex> lp(progress_mutex_);
    progress_.state = skater_msgs::ScriptProgress::STATE_WAITING;
    progress_.message = delay > 0 ? "waiting for the start time" : "starting";
    return "";
  }

  bool runScript(skater_msgs::DriverRunScript::Request& req, skater_msgs::DriverRunScript::Response& res)
  {
    const std::string err = run(req.start_time, res.script_id);
    res.success = err.empty();
    res.message = res.success ? "running" : err;
    return true;
  }

  void scriptCallback(const skater_msgs::JointScript::ConstPtr& msg)
  {
    uint32_t id, knots;
    double duration;
    const std::string err = load(*msg, id, duration, knots);
    if (!err.empty())
    {
      ROS_ERROR("script from %s: %s", script_topic_.c_str(), err.c_str());
      std::lock_guard<std::mutex> lp(progress_mutex_);
      progress_.state = skater_msgs::ScriptProgress::STATE_NONE;
      progress_.message = err;
      progress_.header.stamp = ros::Time::now();
      progress_pub_.publish(progress_);
      return;
    }
    ROS_INFO("script %u from %s loaded: %.3f s, %u knots", id, script_topic_.c_str(), duration, knots);
    // a latched script from before this driver started is loaded, never run on its own
    if (run_on_receive_ && msg->header.stamp < start_stamp_)
      ROS_WARN("script %u from %s is older than this driver (latched): loaded, not run (call run_script)", id,
               script_topic_.c_str());
    else if (run_on_receive_)
    {
      const std::string e = run(ros::Time(0), id);
      if (!e.empty()) ROS_ERROR("script %u: %s", id, e.c_str());
    }
  }

  /// Gated lockstep: run the clock `seconds` (or, with still_velocity, in steps until the body is
  /// still), answer with the state where it stood still again.
  bool advance(skater_msgs::DriverAdvance::Request& req, skater_msgs::DriverAdvance::Response& res)
  {
    res.success = false;
    const double max_s = 1e9 * cfg_.loop.period;
    const auto bad = [&](const char* name, double v, const std::string& range) {
      res.message = std::string(name) + " = " + std::to_string(v) + " outside " + range;
      return true;
    };
    if (!std::isfinite(req.seconds) || req.seconds < 0.0 || req.seconds > max_s)
      return bad("seconds", req.seconds, "[0, " + std::to_string(max_s) + "]");
    const bool until_still = req.still_velocity > 0.0;
    if (!std::isfinite(req.still_velocity) || req.still_velocity < 0.0)
      return bad("still_velocity", req.still_velocity, "[0, inf)");
    if (until_still && !(std::isfinite(req.check_period) && req.check_period >= cfg_.loop.period && req.check_period <= max_s))
      return bad("check_period", req.check_period, "[" + std::to_string(cfg_.loop.period) + ", " + std::to_string(max_s) + "] with still_velocity > 0");
    if (until_still && !(std::isfinite(req.still_time) && req.still_time >= 0.0))
      return bad("still_time", req.still_time, "[0, inf) with still_velocity > 0");
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(600.0);
    // runs `cycles` and waits until the clock stands still again; the state of its last cycle
    const auto run = [&](uint64_t cycles, CycleRecord& at) {
      const uint64_t target = loop_->grant(cycles);
      while (ros::ok() && ros::WallTime::now() < end)
      {
        if (loop_->reached(target) && loop_->stoppedRecord(at) && at.cycle >= target) return true;
        ros::WallDuration(0.0001).sleep();
      }
      res.message = "the loop did not reach cycle " + std::to_string(target) + " within 600 s of wall time";
      return false;
    };
    CycleRecord r;
    res.start_time = loop_->stoppedRecord(r) ? r.time : 0.0;
    if (!until_still)
    {
      if (!run(static_cast<uint64_t>(std::llround(req.seconds / cfg_.loop.period)), r)) return true;
    }
    else
    {
      // the experiment's settle rule (skater_bringup experiment, settle_still), evaluated by the
      // loop at each step's last cycle
      const uint64_t step = static_cast<uint64_t>(std::llround(req.check_period / cfg_.loop.period));
      loop_->grantUntilStill(step, step * cfg_.loop.period, req.seconds, req.still_velocity, req.still_time);
      bool done = false;
      while (ros::ok() && ros::WallTime::now() < end)
      {
        if (!loop_->settling() && loop_->idle() && loop_->stoppedRecord(r) && r.cycle >= loop_->cycles())
        {
          done = true;
          break;
        }
        ros::WallDuration(0.0001).sleep();
      }
      if (!done)
      {
        res.message = "the loop did not settle within 600 s of wall time";
        return true;
      }
      res.still = loop_->settledStill();
    }
    // the recorder (save_data, the topics) has every cycle up to the stop before the answer
    CycleRecord latest;
    while (ros::ok() && ros::WallTime::now() < end && !(current(latest) && latest.cycle >= r.cycle))
      ros::WallDuration(0.0002).sleep();
    res.success = true;
    res.message = "ok";
    res.time = r.time;
    res.cycle = r.cycle;
    res.psi3 = r.psi3;
    res.psi3_dot = r.psi3_dot;
    res.q[0] = r.q[0];
    res.q[1] = r.q[1];
    return true;
  }

  /// Writes a window's samples (rosbag) and frames (candump log) as NAME.partial, then renames.
  /// @throw std::runtime_error naming the file
  void writeWindow(const Recorder::Window& w, const std::string& bag_file, const std::string& candump_file) const
  {
    {
      // the candump log beside the bag, on another thread (each takes about as long; the gated
      // clock stands still while an experiment saves)
      const std::string candump_tmp = candump_file + ".partial";
      auto candump = std::async(std::launch::async, [&w, &candump_tmp, this] {
        std::ofstream log(candump_tmp);
        if (!log) throw std::runtime_error("cannot write " + candump_tmp);
        skater_can::CandumpWriter wr(log, iface_name_);
        for (const RawFrame& f : w.frames)
        {
          // transmitted frames carry their send time (CLOCK_REALTIME, RtLoop), received ones the
          // kernel's receive time: one clock, the wall clock (the bag's is the ROS clock)
          skater_can::Frame fr = f.frame;
          if (fr.timestamp.count() == 0) fr.timestamp = std::chrono::nanoseconds(1);
          wr.write(fr, f.tx ? 'T' : 'R');
        }
        log.close();
        if (!log) throw std::runtime_error("error writing " + candump_tmp);
      });
      try
      {
        rosbag::Bag bag(bag_file + ".partial", rosbag::bagmode::Write);
        const ros::Time t0 = ros::Time::now() - ros::Duration(w.records.back().time - w.records.front().time);
        for (const CycleRecord& r : w.records)
        {
          skater_msgs::ControllerState m = toMsg(r);
          const ros::Time t = publish_clock_ ? stampOf(r) : t0 + ros::Duration(r.time - w.records.front().time);
          m.header.stamp = t;
          m.header.seq = static_cast<uint32_t>(r.cycle);
          bag.write("/skater_driver/samples", t, m);
        }
        bag.close();
      }
      catch (...)
      {
        candump.wait();  // it reads the window: finish before it goes out of scope
        throw;
      }
      candump.get();  // rethrows its error
      // complete files appear under their names (a background save is waited for by name)
      if (std::rename(candump_tmp.c_str(), candump_file.c_str()) != 0 ||
          std::rename((bag_file + ".partial").c_str(), bag_file.c_str()) != 0)
        throw std::runtime_error("cannot rename " + bag_file + ".partial: " + std::strerror(errno));
    }
  }

  bool saveData(skater_msgs::DriverSaveData::Request& req, skater_msgs::DriverSaveData::Response& res)
  {
    const Recorder::Window w = req.last_seconds > 0 ? recorder_->lastSeconds(req.last_seconds) : recorder_->lastScript();
    if (w.records.empty())
    {
      res.success = false;
      res.message = req.last_seconds > 0 ? "no samples recorded yet" : "no script run recorded (give last_seconds)";
      return true;
    }
    std::string dir = cfg_.data_dir;
    if (dir.empty())
    {
      const char* rh = std::getenv("ROS_HOME");
      dir = rh ? rh : (std::string(std::getenv("HOME") ? std::getenv("HOME") : "/tmp") + "/.ros");
    }
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "skater_%llu", (unsigned long long)(ros::WallTime::now().toNSec() / 1000000ULL));
    res.bag_file = req.bag_path.empty() ? dir + "/" + stamp + ".bag" : req.bag_path;
    if (req.candump_path.empty())
    {
      std::string b = res.bag_file;
      if (b.size() > 4 && b.compare(b.size() - 4, 4, ".bag") == 0) b.resize(b.size() - 4);
      res.candump_file = b + ".log";
    }
    else
    {
      res.candump_file = req.candump_path;
    }
    const auto write = [this](const Recorder::Window& w, const std::string& bag_file, const std::string& candump_file) {
      writeWindow(w, bag_file, candump_file);
    };
    if (req.background)
    {
      std::lock_guard<std::mutex> l(saves_mutex_);
      saves_.remove_if([](std::future<void>& f) {
        return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
      });
      auto shared = std::make_shared<Recorder::Window>(w);
      const std::string bag_file = res.bag_file, candump_file = res.candump_file;
      saves_.push_back(std::async(std::launch::async, [write, shared, bag_file, candump_file] {
        try
        {
          write(*shared, bag_file, candump_file);
        }
        catch (const std::exception& e)
        {
          ROS_ERROR("save_data (background) %s: %s", bag_file.c_str(), e.what());
        }
      }));
    }
    else
    {
      try
      {
        write(w, res.bag_file, res.candump_file);
      }
      catch (const std::exception& e)
      {
        res.success = false;
        res.message = std::string("save failed: ") + e.what();
        return true;
      }
    }
    res.samples = w.records.size();
    res.frames = w.frames.size();
    res.first_cycle = w.records.front().cycle;
    res.last_cycle = w.records.back().cycle;
    res.contiguous = w.contiguous;
    res.success = true;
    res.message = std::to_string(res.samples) + " samples (cycles " + std::to_string(res.first_cycle) + ".." +
                  std::to_string(res.last_cycle) + "), " + std::to_string(res.frames) + " frames; " +
                  (w.contiguous ? "no sample missing" : "GAP: " + w.gap);
    return true;
  }

  // ---------------------------------------------------------------- diagnostics
  void diagLoop(diagnostic_updater::DiagnosticStatusWrapper& s)
  {
    const TimingStats& t = loop_->timing();
    const auto w = t.wake_latency.snapshot();
    const auto c = t.compute.snapshot();
    if (!loop_->running()) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "loop not running");
    else if (!cfg_.loop.lockstep && (!loop_->rtGranted() || !loop_->memoryLocked()))
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "SCHED_FIFO or mlockall refused");
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    s.add("mode", cfg_.loop.lockstep ? "lockstep" : "realtime");
    s.add("sched_fifo", loop_->rtGranted());
    s.add("mlockall", loop_->memoryLocked());
    s.add("cycles", loop_->cycles());
    s.add("wake latency p50 [us]", w.percentile(0.5));
    s.add("wake latency p99 [us]", w.percentile(0.99));
    s.add("wake latency p99.9 [us]", w.percentile(0.999));
    s.add("wake latency max [us]", w.max_us);
    s.add("late cycles", t.late.load());
    s.add("skipped deadlines", t.skipped.load());
    s.add("overruns", t.overruns.load());
    s.add("compute p99 [us]", c.percentile(0.99));
    s.add("compute max [us]", c.max_us);
    s.add("records dropped", loop_->counters().records_dropped.load());
    s.add("warnings", loop_->warnings());
  }
  void diagCan(diagnostic_updater::DiagnosticStatusWrapper& s)
  {
    const skater_can::BusStats b = loop_->busStats();
    const LoopCounters& c = loop_->counters();
    if (b.is_bus_off || b.is_down) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, b.is_bus_off ? "bus-off" : "interface down");
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    s.add("bus", cfg_.bus);
    s.add("tx frames", b.tx_frames);
    s.add("tx ENOBUFS", b.tx_enobufs);
    s.add("tx errors", b.tx_errors);
    s.add("rx frames", b.rx_frames);
    s.add("rx errors", b.rx_errors);
    s.add("error frames", b.error_frames);
    s.add("bus-off events", b.bus_off);
    s.add("sensor frames", c.sensor_frames.load());
    s.add("stale/out-of-sequence sensor frames", c.stale_frames.load());
    s.add("decode errors", c.decode_errors.load());
    s.add("heartbeats", c.heartbeats.load());
    s.add("box state", int(c.box_state.load()));
    s.add("box fault flags", int(c.box_fault_flags.load()));
    s.add("box protocol version", int(c.box_version.load()));
    s.add("box resets seen", c.box_resets.load());
    s.add("foreign Commands on the bus", c.foreign_commands.load());
    s.add("encoder jumps (re-homed)", c.encoder_jumps.load());
    s.add("encoder counts re-homed", c.encoder_rehomed.load());
    s.add("datagrams from strangers (dropped)", b.rx_foreign);
    if (b.rx_foreign) s.add("last stranger", skater_can::foreignPeerName(b));
  }
  void diagSafety(diagnostic_updater::DiagnosticStatusWrapper& s)
  {
    CycleRecord r;
    current(r);
    if (r.faults & fault::kEstop) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "e-stop");
    else if (r.faults) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "fault latched: " + faultNames(r.faults));
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, std::string("ok, ") + modeName(r.mode));
    s.add("latched", faultNames(r.faults));
    s.add("causes present", faultNames(r.causes));
    s.add("estop", (r.faults & fault::kEstop) != 0);
    s.add("sensor frame this cycle", r.have_sensor);
    s.add("mode", modeName(r.mode));
  }
  void diagCalibration(diagnostic_updater::DiagnosticStatusWrapper& s)
  {
    std::lock_guard<std::mutex> l(cal_mutex_);
    if (calibration_.fitted) s.summary(diagnostic_msgs::DiagnosticStatus::OK, "calibrated");
    else s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "nominal potentiometer map (not calibrated)");
    for (int a = 0; a < 2; ++a)
    {
      const std::string p = a == 0 ? "arm1 " : "arm2 ";
      s.add(p + "gain [rad/count]", calibration_.arm[a].gain);
      s.add(p + "offset [rad]", calibration_.arm[a].offset);
      s.add(p + "residual [rad]", calibration_.arm[a].residual);
    }
    s.add("file", cfg_.calibration_file);
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  skater_description::Rig rig_;
  DriverConfig cfg_;
  std::string script_topic_, iface_name_;
  bool run_on_receive_ = true;
  ros::Time start_stamp_;
  bool publish_clock_ = false;
  ros::Time clock_epoch_;
  ros::Publisher clock_pub_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<RtLoop> loop_;
  ros::Publisher js_pub_, cs_pub_, progress_pub_;
  std::vector<ros::ServiceServer> srv_;
  ros::Subscriber script_sub_;
  ros::Timer diag_timer_;
  std::atomic<bool> running_{ false };
  std::thread pump_, events_thread_, starter_;
  std::mutex saves_mutex_;
  std::list<std::future<void>> saves_;  ///< background save_data writes (waited for at shutdown)
  std::shared_ptr<skater_can::LoopbackHub> in_process_hub_;  ///< loopback:// bus: the in-process rig
  std::atomic<uint32_t> next_id_{ 1 };
  std::mutex ev_mutex_;
  std::condition_variable cv_;
  std::deque<Event> replies_;
  std::mutex script_mutex_;
  std::unique_ptr<ScriptInterpolator> loaded_;
  uint32_t loaded_id_ = 0, next_script_id_ = 1;
  std::map<const ScriptInterpolator*, std::unique_ptr<ScriptInterpolator>> in_use_;
  std::mutex progress_mutex_;
  skater_msgs::ScriptProgress progress_;
  std::mutex cal_mutex_;
  PotCalibration calibration_;
};

}  // namespace skater_driver

namespace skater_driver
{
const char* driverUsage()
{
  return
      "usage: rosrun skater_driver driver [_PARAM:=VALUE ...] [__name:=NAME]\n"
      "The skater monitor: 2500 Hz sliding-mode joint loops over CAN to the interface box.\n"
      "Parameters (private, read once at start; defaults and ranges: config/driver.yaml, doc/driver.md):\n"
      "  ~bus                 can0 | vcan0 | udp://HOST:PORT?local=PORT (the simulator's UDP pair) |\n"
      "                       loopback://NAME (lockstep, the nodelet beside the simulator's: same process)\n"
      "  ~clock               realtime | lockstep (one box cycle per command frame, simulator only)\n"
      "  ~publish_clock       lockstep: publish the loop time on /clock (false)\n"
      "  ~calibration_file    pot calibration YAML, loaded if it exists, written by ~calibrate (\"\" = nominal)\n"
      "  ~script_topic        skater_msgs/JointScript topic to load scripts from (/planner/script)\n"
      "  ~run_on_receive      run a script as soon as it arrives on ~script_topic (true)\n"
      "  ~urdf_file           URDF file (else the robot_description parameter)\n"
      "  ~interface_name      interface name written in the candump logs\n"
      "  ~rate ~sched_fifo ~rt_priority ~cpu ~lock_memory ~spin_us ~lockstep_timeout   loop timing\n"
      "  ~lockstep_gated      lockstep: the clock runs only for work and ~advance (false)\n"
      "  ~clock_epoch         gated lockstep: /clock at cycle 0 [s since 1970] (1e9)\n"
      "  ~safety/* ~script/* ~hold/* ~calibration/* ~motor/* ~pot/*   limits, gains and models\n"
      "  ~joint_states_rate ~controller_state_rate ~progress_rate ~record_seconds ~data_dir   outputs\n"
      "Services ~move ~get_state ~estop ~reset ~abort ~hold ~disable ~calibrate ~load_script ~run_script\n"
      "~save_data; topics /joint_states ~controller_state ~script_progress /diagnostics.\n"
      "The CLI: rosrun skater_driver monitor.\n";
}

DriverRosNode::DriverRosNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh)
{
  node_.reset(new DriverNode(nh_, pnh_));
}
DriverRosNode::~DriverRosNode() { shutdown(); }
void DriverRosNode::init() { node_->init(); }
void DriverRosNode::shutdown()
{
  if (node_) node_->shutdown();
}
}  // namespace skater_driver
