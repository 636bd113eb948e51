// skater_driver node: the thin ROS shell around the ROS-free core. Reads the parameters once into
// a validated DriverConfig, opens the bus, runs the real-time loop (RtLoop) and wires it to the
// monitor's services, /joint_states, the controller-state and script-progress topics,
// /diagnostics and the planner's script topic. Everything else lives in the core: the move check
// (move.h), the loop's answers and the gated clock's advance (loop_client.h), script ownership
// (script_store.h), the progress statistics (progress.h), the calibration procedure
// (calibration_procedure.h), the save-data windows, file names and candump log (recorder.h).
#include "driver_node.h"

#include "driver_diagnostics.h"
#include "follow_script_server.h"
#include "ros_adapters.h"
#include "skater_driver/calibration_procedure.h"
#include "skater_driver/config.h"
#include "skater_driver/loop_client.h"
#include "skater_driver/progress.h"
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"
#include "skater_driver/script_store.h"
#include "skater_driver/script_validator.h"

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <skater_can/loopback_bus.h>
#include <skater_params/ros_params.h>
#include <skater_msgs/ControllerState.h>
#include <skater_msgs/DriverAdvance.h>
#include <skater_msgs/DriverCalibrate.h>
#include <skater_msgs/DriverGetState.h>
#include <skater_msgs/DriverLoadScript.h>
#include <skater_msgs/DriverMove.h>
#include <skater_msgs/DriverRunScript.h>
#include <skater_msgs/DriverSaveData.h>
#include <skater_msgs/JointScript.h>
#include <skater_msgs/ScriptProgress.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <future>
#include <list>
#include <memory>

namespace skater_driver
{
namespace
{
constexpr bool sameStates()
{
  using P = ProgressReport;
  using M = skater_msgs::ScriptProgress;
  return int(P::kNone) == M::STATE_NONE && int(P::kLoaded) == M::STATE_LOADED && int(P::kWaiting) == M::STATE_WAITING &&
         int(P::kRunning) == M::STATE_RUNNING && int(P::kDone) == M::STATE_DONE && int(P::kAborted) == M::STATE_ABORTED;
}
static_assert(sameStates(), "ProgressReport's states are skater_msgs/ScriptProgress's");
}  // namespace

class DriverNode
{
public:
  // statuses named after this driver ("skater_driver: loop"), not the process (a nodelet manager)
  DriverNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh, pnh.getNamespace())
  {
  }

  /// @throw std::exception with a message naming the bad parameter/file.
  void init()
  {
    rig_ = loadRig(nh_, pnh_);
    const skater_params::ParamMap params = skater_params::readNamespace(pnh_);
    cfg_ = DriverConfig::load(skater_params::ParamReader(params, pnh_.getNamespace() + "/"), rig_);
    script_topic_ = cfg_.script_topic;
    run_on_receive_ = cfg_.run_on_receive;
    start_stamp_ = ros::Time::now();
    pnh_.param<std::string>("interface_name", iface_name_, "");
    if (iface_name_.empty())
      iface_name_ = cfg_.bus.rfind("udp://", 0) == 0      ? "udp0" :
                    cfg_.bus.rfind("loopback://", 0) == 0 ? "loop0" :
                                                            cfg_.bus;
    // ~publish_clock (lockstep only): the loop's simulated time becomes ROS time (/clock), and the
    // driver's messages are stamped with it, so a lockstep run records a bag in simulated time.
    pnh_.param("publish_clock", publish_clock_, false);
    if (publish_clock_ && !cfg_.loop.lockstep)
      throw ConfigError("parameter '" + pnh_.resolveName("publish_clock") + "' = true needs '" +
                        pnh_.resolveName("clock") + "' = lockstep (real time runs on the wall clock)");
    // the epoch of /clock: the wall clock at start, or (gated lockstep, where a run is a function
    // of its inputs, stamps included) a fixed one, ~clock_epoch [s since 1970], default 1e9
    clock_epoch_ = ros::Time(ros::WallTime::now().sec, ros::WallTime::now().nsec);
    if (cfg_.loop.gated)
      clock_epoch_ = ros::Time(pnh_.param("clock_epoch", 1.0e9));

    std::string note;
    const PotCalibration cal = startupCalibration(cfg_.calibration_file, cfg_.nominal_pot, note);  // a bad file throws
    if (cal.fitted)
      ROS_INFO("%s", note.c_str());
    else
      ROS_WARN("%s", note.c_str());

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
    client_.reset(new LoopClient(*loop_, scripts_));
    calibration_.reset(new CalibrationProcedure(*client_, *controller_, cal, cfg_.controller.calibration.timeout));

    js_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 50);
    if (publish_clock_)
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 50);
    cs_pub_ = pnh_.advertise<skater_msgs::ControllerState>("controller_state", 50);
    progress_pub_ = pnh_.advertise<skater_msgs::ScriptProgress>("script_progress", 10, true);
    srv_.push_back(pnh_.advertiseService("move", &DriverNode::move, this));
    srv_.push_back(pnh_.advertiseService("get_state", &DriverNode::getState, this));
    srv_.push_back(command("estop", Request::kEstop));
    srv_.push_back(command("reset", Request::kReset, 5.0));
    srv_.push_back(command("hold", Request::kHold));
    srv_.push_back(command("disable", Request::kDisable));
    srv_.push_back(pnh_.advertiseService("abort", &DriverNode::abort, this));
    srv_.push_back(pnh_.advertiseService("calibrate", &DriverNode::calibrate, this));
    srv_.push_back(pnh_.advertiseService("load_script", &DriverNode::loadScript, this));
    srv_.push_back(pnh_.advertiseService("run_script", &DriverNode::runScript, this));
    srv_.push_back(pnh_.advertiseService("save_data", &DriverNode::saveData, this));
    if (cfg_.loop.gated)
      srv_.push_back(pnh_.advertiseService("advance", &DriverNode::advance, this));
    script_sub_ = nh_.subscribe(script_topic_, 2, &DriverNode::scriptCallback, this);
    follow_.reset(new FollowScriptServer(
        pnh_, "follow_script",
        [this](const skater_msgs::JointScript& m, uint32_t& id, double& d, uint32_t& k) { return load(m, id, d, k); },
        [this](const ros::Time& start, uint32_t& id) { return run(start, id); }, progress_, *client_,
        cfg_.progress_rate, running_));

    updater_.setHardwareID("skater interface box on " + cfg_.bus);
    diagnostics_.reset(new DriverDiagnostics(updater_, cfg_, *loop_, *recorder_, *calibration_));
    diag_timer_ = nh_.createTimer(ros::Duration(0.5), [this](const ros::TimerEvent&) { updater_.update(); });

    running_ = true;
    client_->start([this](const Event& e) { onEvent(e); });
    if (in_process_hub_)
      starter_ = std::thread(&DriverNode::startWhenTheBoxIsThere, this);
    else
      startLoop();
    pump_ = std::thread(&DriverNode::pumpThread, this);
    follow_->start();
  }

  void shutdown()
  {
    running_ = false;
    if (starter_.joinable())
      starter_.join();
    {
      std::lock_guard<std::mutex> l(saves_mutex_);
      for (auto& f : saves_)
        f.wait();
    }
    if (follow_)
      follow_->shutdown();  // a goal being followed ends (running_ is false)
    if (client_)
      client_->stop();  // waiting service calls give up
    if (loop_)
      loop_->stop();
    if (pump_.joinable())
      pump_.join();
  }

private:
  // ------------------------------------------------------------------------- start, threads
  void startLoop()
  {
    loop_->start();
    // the loop sets its warnings before its first cycle
    for (int i = 0; i < 100 && loop_->cycles() == 0; ++i)
      ros::WallDuration(0.01).sleep();
    const std::string w = loop_->warnings();
    if (!w.empty())
      ROS_WARN("real-time loop: %s", w.c_str());
    ROS_INFO("skater_driver: %s mode at %.0f Hz on %s, SCHED_FIFO %s, mlockall %s",
             cfg_.loop.lockstep ? "lockstep" : "real-time", 1.0 / cfg_.loop.period, cfg_.bus.c_str(),
             loop_->rtGranted() ? "granted" : "refused", loop_->memoryLocked() ? "granted" : "refused");
    // the start-up scheduling check (RtLoop, the loop's first second in real time), logged once
    // and shown on /diagnostics with the loop
    if (cfg_.loop.lockstep)
      diagnostics_->setScheduling(loop_->schedulingReport());
    else
      sched_check_ = nh_.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) {
        const SchedulingReport r = loop_->schedulingReport();
        if (!r.ready)
          return;
        sched_check_.stop();
        diagnostics_->setScheduling(r);
        ROS_LOG(r.ok ? ros::console::levels::Info : ros::console::levels::Warn, ROSCONSOLE_DEFAULT_NAME, "%s",
                r.text.c_str());
      });
  }

  /// The in-process rig: the box is another endpoint of the hub (the simulator's nodelet, loaded
  /// in any order, maybe after this one returns: a nodelet manager loads one at a time); the first
  /// Command must find it, or lockstep would wait out a lost frame.
  void startWhenTheBoxIsThere()
  {
    const double wait_s = 60.0;
    ROS_INFO("skater_driver: waiting for the box on %s (the simulator's nodelet in this manager)", cfg_.bus.c_str());
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wait_s);
    while (running_ && ros::WallTime::now() < end &&
           !in_process_hub_->waitForEndpoints(2, std::chrono::milliseconds(100)))
    {
    }
    if (!running_)
      return;
    if (in_process_hub_->endpoints() < 2)
    {
      ROS_FATAL("skater_driver: no box on '%s' after %.0f s: load skater_sim/Sim with ~transport %s into the same "
                "nodelet manager",
                cfg_.bus.c_str(), wait_s, cfg_.bus.c_str());
      ros::requestShutdown();
      return;
    }
    startLoop();
  }

  /// The loop's events (LoopClient's event thread): a fault or a script's end ends the progress
  /// at once (a gated clock may stand still from now on).
  void onEvent(const Event& e)
  {
    if (e.type == Event::kFault)
    {
      ROS_ERROR("skater_driver: fault latched, motors off: %s. %s", faultNames(e.faults).c_str(),
                faultAdvice(e.faults).c_str());
      if (progress_.abort("fault: " + faultNames(e.faults) + ". " + faultAdvice(e.faults)))
        publishProgress();
    }
    if (e.type == Event::kScriptDone)
    {
      progress_.done();
      publishProgress();
    }
  }

  /// Now, or at `stamp` (the cycle's it reports).
  void publishProgress(const ros::Time& stamp = ros::Time())
  {
    skater_msgs::ScriptProgress m = toMsg(progress_.snapshot());
    CycleRecord r;
    m.header.stamp = !stamp.isZero() ? stamp : current(r) ? stampOf(r) : ros::Time::now();
    progress_pub_.publish(m);
  }

  /// Drains the loop's records and frames: history, decimated topics, progress.
  void pumpThread()
  {
    const double rate = 1.0 / cfg_.loop.period;
    const auto every = [rate](double hz) {
      return std::max<uint64_t>(1, static_cast<uint64_t>(std::lround(rate / hz)));
    };
    const uint64_t js_every = every(cfg_.joint_states_rate), cs_every = every(cfg_.controller_state_rate),
                   pr_every = every(cfg_.progress_rate);
    while (running_)
    {
      CycleRecord r;
      RawFrame f;
      bool any = false;
      while (loop_->popFrame(f))
        recorder_->addFrame(f);
      while (loop_->popRecord(r))
      {
        any = true;
        recorder_->add(r);
        progress_.add(r);
        if (r.cycle % js_every == 0)
          publishJointStates(r);
        if (r.cycle % cs_every == 0)
        {
          skater_msgs::ControllerState m = toMsg(r);
          m.header.stamp = stampOf(r);
          cs_pub_.publish(m);
        }
        if (r.cycle % pr_every == 0 && progress_.state() != ProgressReport::kNone)
          publishProgress(stampOf(r));
      }
      if (!any)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void publishJointStates(const CycleRecord& r)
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

  bool current(CycleRecord& r) const
  {
    return recorder_->latest(r);
  }

  /// Stamp of a cycle: its loop time on /clock with ~publish_clock, else ROS time now.
  ros::Time stampOf(const CycleRecord& r) const
  {
    return publish_clock_ ? clock_epoch_ + ros::Duration(r.time) : ros::Time::now();
  }

  // ------------------------------------------------------------------------- services
  /// A std_srvs/Trigger service that hands one request to the loop and answers with its reply.
  ros::ServiceServer command(const std::string& name, Request::Type type, double timeout = 2.0)
  {
    return pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        name, [this, type, timeout](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          Request r;
          r.type = type;
          const Reply rep = client_->call(r, timeout);
          res.success = rep.ok();
          res.message = rep.text();
          return true;
        });
  }

  bool abort(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
  {
    Request r;
    r.type = Request::kAbort;
    const Reply rep = client_->call(r);
    res.success = rep.ok();
    res.message = rep.text();
    if (res.success)
      progress_.abort("aborted");
    return true;
  }

  bool move(skater_msgs::DriverMove::Request& req, skater_msgs::DriverMove::Response& res)
  {
    res.success = false;
    CycleRecord cur;
    if (!current(cur) || !cur.have_sensor)
    {
      res.message = "no sensor data from the box yet";
      return true;
    }
    // the controller checks again, from where its reference is when the request arrives
    const std::array<double, 2> from = cur.mode == Mode::kIdle ? cur.q : cur.q_d;
    const std::array<double, 2> target{ { req.target[0], req.target[1] } };
    const MoveCheck check = checkMove(cfg_.script, from, target, req.duration);
    if (!check.ok())
    {
      res.message = describe(check, cfg_.script, req.duration);
      return true;
    }
    Request r;
    r.type = Request::kMove;
    r.target = target;
    r.duration = req.duration;
    const Reply rep = client_->call(r);
    if (!rep.ok())
    {
      res.message = rep.text();
      return true;
    }
    res.success = true;
    res.message = "moving";
    if (!req.wait)
      return true;
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(req.duration * 10 + 10);
    ros::WallDuration(0.01).sleep();
    while (ros::ok() && ros::WallTime::now() < give_up && !(current(cur) && cur.mode != Mode::kMove))
      ros::WallDuration(0.005).sleep();
    if (cur.faults)
    {
      res.success = false;
      res.message = "move stopped by a fault: " + faultNames(cur.faults) + ". " + faultAdvice(cur.faults);
      return true;
    }
    char buf[160];
    std::snprintf(buf, sizeof buf, "done: arm1 %.4f rad, arm2 %.4f rad", cur.q[0], cur.q[1]);
    res.message = buf;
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
    const PotCalibration cal = calibration_->current();
    res.calibrated = cal.fitted;
    res.pot_gain = { cal.arm[0].gain, cal.arm[1].gain };
    res.pot_offset = { cal.arm[0].offset, cal.arm[1].offset };
    res.script_state = progressStateName(progress_.state());
    res.cycles = loop_->cycles();
    res.timing = timingSummary(loop_->timing());
    return true;
  }

  bool calibrate(skater_msgs::DriverCalibrate::Request& req, skater_msgs::DriverCalibrate::Response& res)
  {
    const std::string stamp = "calibrated " + std::to_string(ros::WallTime::now().toSec());
    const CalibrationOutcome out = calibration_->run(req.file.empty() ? cfg_.calibration_file : req.file, stamp);
    res.success = out.success;
    res.message = out.message;
    res.saved_to = out.saved_to;
    if (!out.applied)
      return true;
    for (int a = 0; a < 2; ++a)
    {
      res.gain.push_back(out.cal.arm[a].gain);
      res.offset.push_back(out.cal.arm[a].offset);
      res.residual.push_back(out.cal.arm[a].residual);
    }
    ROS_INFO("calibration: %s", res.message.c_str());
    return true;
  }

  /// Validate and keep a script; returns the error ("" if loaded).
  std::string load(const skater_msgs::JointScript& msg, uint32_t& id, double& duration, uint32_t& knots)
  {
    CycleRecord cur;
    if (!current(cur) || !cur.have_sensor)
      return "no sensor data from the box yet";
    const std::array<double, 2> at = cur.mode == Mode::kIdle ? cur.q : cur.q_d;
    const ValidationResult v = validateScript(toScript(msg), cfg_.script, at);
    if (!v.ok)
      return "script rejected: " + v.error;
    std::unique_ptr<ScriptInterpolator> s(new ScriptInterpolator(v.normalized));
    duration = s->duration();
    knots = static_cast<uint32_t>(s->knots());
    id = scripts_.load(std::move(s));
    progress_.loaded(id, duration);
    return "";
  }

  bool loadScript(skater_msgs::DriverLoadScript::Request& req, skater_msgs::DriverLoadScript::Response& res)
  {
    const std::string err = load(req.script, res.script_id, res.duration, res.knots);
    res.success = err.empty();
    res.message = res.success ? "loaded" : err;
    if (!res.success)
      ROS_WARN("%s", err.c_str());
    return true;
  }

  /// Run the loaded script at ROS time `start` (zero = now). "" on success.
  std::string run(const ros::Time& start, uint32_t& id)
  {
    const double delay = start.isZero() ? 0.0 : (start - ros::Time::now()).toSec();
    const Reply rep = client_->runScript(delay, id);
    if (rep.status == Reply::kNoScript)
      return rep.text();
    if (rep.status == Reply::kRejected)
      return "run refused: " + rep.text();
    if (!rep.ok())
      return rep.text();
    progress_.starting(delay > 0);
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
      progress_.refused(err);
      publishProgress();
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
      if (!e.empty())
        ROS_ERROR("script %u: %s", id, e.c_str());
    }
  }

  /// Gated lockstep: run the clock `seconds` (or, with still_velocity, in steps until the body is
  /// still), answer with the state where it stood still again.
  bool advance(skater_msgs::DriverAdvance::Request& req, skater_msgs::DriverAdvance::Response& res)
  {
    const AdvanceResult a = client_->advance(
        AdvanceRequest{ req.seconds, req.still_velocity, req.check_period, req.still_time }, *recorder_);
    res.success = a.success;
    res.message = a.message;
    res.start_time = a.start_time;
    res.time = a.time;
    res.cycle = a.cycle;
    res.psi3 = a.psi3;
    res.psi3_dot = a.psi3_dot;
    res.q[0] = a.q[0];
    res.q[1] = a.q[1];
    res.still = a.still;
    return true;
  }

  /// save_data's files for a window (writeWindow): stamps on /clock with ~publish_clock, else
  /// the last sample is now. @throw std::runtime_error naming the file
  void save(const Recorder::Window& w, const SavePaths& to) const
  {
    const ros::Time t0 = ros::Time::now() - ros::Duration(w.records.back().time - w.records.front().time);
    writeWindow(w, to, iface_name_, [&](const CycleRecord& r) {
      return publish_clock_ ? stampOf(r) : t0 + ros::Duration(r.time - w.records.front().time);
    });
  }

  bool saveData(skater_msgs::DriverSaveData::Request& req, skater_msgs::DriverSaveData::Response& res)
  {
    const Recorder::Window w =
        req.last_seconds > 0 ? recorder_->lastSeconds(req.last_seconds) : recorder_->lastScript();
    if (w.records.empty())
    {
      res.success = false;
      res.message = req.last_seconds > 0 ? "no samples recorded yet" : "no script run recorded (give last_seconds)";
      return true;
    }
    const SavePaths to =
        savePaths(cfg_.data_dir, req.bag_path, req.candump_path, ros::WallTime::now().toNSec() / 1000000ULL);
    res.bag_file = to.bag;
    res.candump_file = to.candump;
    if (req.background)
    {
      std::lock_guard<std::mutex> l(saves_mutex_);
      saves_.remove_if(
          [](std::future<void>& f) { return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; });
      auto shared = std::make_shared<Recorder::Window>(w);
      saves_.push_back(std::async(std::launch::async, [this, shared, to] {
        try
        {
          save(*shared, to);
        }
        catch (const std::exception& e)
        {
          ROS_ERROR("save_data (background) %s: %s", to.bag.c_str(), e.what());
        }
      }));
    }
    else
    {
      try
      {
        save(w, to);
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

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  skater_description::Rig rig_;
  DriverConfig cfg_;
  std::string script_topic_, iface_name_;
  bool run_on_receive_ = true;
  ros::Time start_stamp_;
  bool publish_clock_ = false;
  ros::Time clock_epoch_;
  // the core: the store outlives the loop (declared before it: destroyed after it)
  ScriptStore scripts_;
  ProgressTracker progress_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<RtLoop> loop_;
  std::unique_ptr<LoopClient> client_;
  std::unique_ptr<CalibrationProcedure> calibration_;
  std::unique_ptr<DriverDiagnostics> diagnostics_;
  std::shared_ptr<skater_can::LoopbackHub> in_process_hub_;  ///< loopback:// bus: the in-process rig
  // ROS
  ros::Publisher js_pub_, cs_pub_, progress_pub_, clock_pub_;
  std::vector<ros::ServiceServer> srv_;
  std::unique_ptr<FollowScriptServer> follow_;
  ros::Subscriber script_sub_;
  ros::Timer diag_timer_;
  ros::WallTimer sched_check_;
  std::atomic<bool> running_{ false };
  std::thread pump_, starter_;
  std::mutex saves_mutex_;
  std::list<std::future<void>> saves_;  ///< background save_data writes (waited for at shutdown)
};

const char* driverUsage()
{
  return "usage: rosrun skater_driver driver [_PARAM:=VALUE ...] [__name:=NAME]\n"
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
         "~save_data (~advance when gated); action ~follow_script (skater_msgs/FollowScript: a script,\n"
         "feedback = progress, result = its tracking summary, preemptable); topics /joint_states\n"
         "~controller_state ~script_progress /diagnostics.\n"
         "The CLI: rosrun skater_driver monitor.\n";
}

DriverRosNode::DriverRosNode(const ros::NodeHandle& nh, const ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh)
{
  node_.reset(new DriverNode(nh_, pnh_));
}
DriverRosNode::~DriverRosNode()
{
  shutdown();
}
void DriverRosNode::init()
{
  node_->init();
}
void DriverRosNode::shutdown()
{
  if (node_)
    node_->shutdown();
}
}  // namespace skater_driver
