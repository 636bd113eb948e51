// monitor: the command-line front end of skater_driver, like the memo's monitor.c prompt
// (Walsh & Sastry 1991, sec. 4.1): every driver service (move, pos/status, hold, disable, estop,
// reset, abort, calibrate, load, run, save). Interactive prompt without arguments (line editing
// and history through libedit, kept in $ROS_HOME/skater_monitor_history); one-shot with a command
// on the command line (`rosrun skater_driver monitor move 2.0 3.0 1.5`). Exit status 0 on
// success, 1 on failure. Parsing and formatting live in commands.{h,cpp} (ROS-free, gtested).
#include "commands.h"

#include <editline/readline.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <skater_msgs/DriverCalibrate.h>
#include <skater_msgs/DriverGetState.h>
#include <skater_msgs/DriverLoadScript.h>
#include <skater_msgs/DriverMove.h>
#include <skater_msgs/DriverRunScript.h>
#include <skater_msgs/DriverSaveData.h>
#include <skater_msgs/JointScript.h>
#include <skater_msgs/ScriptProgress.h>
#include <std_srvs/Trigger.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

namespace
{
namespace mon = skater_driver::monitor;

std::string g_ns = "/skater_driver";
std::atomic<bool> g_interrupted{ false };

void onInterrupt(int)
{
  g_interrupted = true;
}

template <typename S>
bool call(const std::string& name, S& srv)
{
  const std::string full = g_ns + "/" + name;
  if (!ros::service::waitForService(full, ros::Duration(5.0)))
  {
    std::printf("error: service %s not available (is skater_driver running?)\n", full.c_str());
    return false;
  }
  if (!ros::service::call(full, srv))
  {
    std::printf("error: call to %s failed\n", full.c_str());
    return false;
  }
  return true;
}

bool command(const std::string& name)
{
  std_srvs::Trigger s;
  if (!call(name, s))
    return false;
  std::printf("%s: %s\n", name.c_str(), s.response.message.c_str());
  return s.response.success;
}

bool readScript(const std::string& file, skater_msgs::JointScript& out, std::string& err)
{
  if (file.size() > 4 && file.compare(file.size() - 4, 4, ".bag") == 0)
  {
    try
    {
      rosbag::Bag bag(file, rosbag::bagmode::Read);
      rosbag::View view(bag);
      for (const rosbag::MessageInstance& m : view)
      {
        auto p = m.instantiate<skater_msgs::JointScript>();
        if (p)
        {
          out = *p;
          return true;
        }
      }
      err = "no skater_msgs/JointScript message in " + file;
    }
    catch (const std::exception& e)
    {
      err = file + ": " + e.what();
    }
    return false;
  }
  try
  {
    YAML::Node y = YAML::LoadFile(file);
    YAML::Node tr = y["trajectory"] ? y["trajectory"] : y;
    out.trajectory.joint_names = tr["joint_names"].as<std::vector<std::string>>();
    for (const auto& p : tr["points"])
    {
      trajectory_msgs::JointTrajectoryPoint pt;
      pt.positions = p["positions"].as<std::vector<double>>();
      if (p["velocities"])
        pt.velocities = p["velocities"].as<std::vector<double>>();
      if (p["accelerations"])
        pt.accelerations = p["accelerations"].as<std::vector<double>>();
      const YAML::Node t = p["time_from_start"];
      if (t.IsMap())
        pt.time_from_start = ros::Duration(t["secs"].as<int>(), t["nsecs"].as<int>());
      else
        pt.time_from_start = ros::Duration(t.as<double>());
      out.trajectory.points.push_back(pt);
    }
    if (y["method"])
      out.method = y["method"].as<std::string>();
    return true;
  }
  catch (const std::exception& e)
  {
    err = file + ": not a script (" + e.what() + ")";
    return false;
  }
}

mon::Progress fromMsg(const skater_msgs::ScriptProgress& m)
{
  mon::Progress p;
  skater_driver::copyProgress(m, p);
  return p;
}

/// Runs the loaded script and, with wait, follows ~script_progress until it ends: a progress line
/// (in place on a terminal), then the end summary. Ctrl-C stops following, not the script.
bool runScript(const mon::Request& q)
{
  std::mutex m;
  skater_msgs::ScriptProgress last;
  bool have = false;
  ros::WallTime last_msg = ros::WallTime::now();
  ros::NodeHandle nh;
  ros::Subscriber sub;
  if (q.wait)
    sub = nh.subscribe<skater_msgs::ScriptProgress>(g_ns + "/script_progress", 20,
                                                    [&](const skater_msgs::ScriptProgress::ConstPtr& p) {
                                                      std::lock_guard<std::mutex> l(m);
                                                      last = *p;
                                                      have = true;
                                                      last_msg = ros::WallTime::now();
                                                    });
  skater_msgs::DriverRunScript s;
  if (q.delay > 0)
    s.request.start_time = ros::Time::now() + ros::Duration(q.delay);
  if (!call("run_script", s))
    return false;
  std::printf("run: %s\n", s.response.message.c_str());
  if (!s.response.success || !q.wait)
    return s.response.success;
  const bool tty = ::isatty(STDOUT_FILENO);
  const double kStall = 10.0;  // [s, wall] without a progress message: stop following
  g_interrupted = false;
  auto old = std::signal(SIGINT, onInterrupt);
  ros::WallTime shown;
  mon::Progress p;
  bool mine = false, done = false, stalled = false;
  {
    std::lock_guard<std::mutex> l(m);
    last_msg = ros::WallTime::now();
  }
  while (ros::ok() && !g_interrupted)
  {
    ros::spinOnce();
    {
      std::lock_guard<std::mutex> l(m);
      if (have && last.script_id == s.response.script_id)
      {
        p = fromMsg(last);
        mine = true;
        done = mon::finished(p);
      }
      stalled = (ros::WallTime::now() - last_msg).toSec() > kStall;
    }
    if (done || stalled)
      break;
    if (mine && (ros::WallTime::now() - shown).toSec() >= 0.5)
    {
      if (tty)
        std::printf("\r\x1b[2K%s", mon::progressLine(p).c_str());
      else
        std::printf("%s\n", mon::progressLine(p).c_str());
      std::fflush(stdout);
      shown = ros::WallTime::now();
    }
    ros::WallDuration(0.02).sleep();
  }
  std::signal(SIGINT, old);
  if (tty && mine)
    std::printf("\r\x1b[2K");
  if (done)
  {
    std::printf("%s", mon::runSummary(p).c_str());
    return p.state == mon::Progress::kDone;
  }
  if (g_interrupted)
    std::printf("run: stopped following script %u (it keeps running; abort stops it)\n", s.response.script_id);
  else
    std::printf("run: no progress of script %u on %s/script_progress for %.0f s (wall); stopped following "
                "(status shows the script's state)\n",
                s.response.script_id, g_ns.c_str(), kStall);
  if (mine)
    std::printf("  last: %s\n", mon::progressLine(p).c_str());
  return false;
}

bool saveData(const mon::Request& q)
{
  skater_msgs::DriverSaveData s;
  s.request.last_seconds = q.seconds;
  s.request.bag_path = q.file;
  if (!call("save_data", s))
    return false;
  std::printf("save: %s\n", s.response.message.c_str());
  if (s.response.success)
    std::printf("  %s\n  %s\n", s.response.bag_file.c_str(), s.response.candump_file.c_str());
  if (!s.response.success || !s.response.contiguous)
  {
    mon::SaveOutcome o;
    o.success = s.response.success;
    o.message = s.response.message;
    o.contiguous = s.response.contiguous;
    o.last_seconds = q.seconds;
    skater_msgs::DriverGetState st;
    if (ros::service::call(g_ns + "/get_state", st))
      o.script_state = st.response.script_state;
    ros::param::get(g_ns + "/record_seconds", o.record_seconds);
    std::printf("%s", mon::explainSave(o).c_str());
  }
  return s.response.success && s.response.contiguous;
}

bool execute(const std::vector<std::string>& words)
{
  mon::Request q;
  const std::string err = mon::parse(words, q);
  if (!err.empty())
  {
    std::printf("%s\n", err.c_str());
    return false;
  }
  const std::string& c = q.name;
  if (c.empty() || c == "quit")
    return true;
  if (c == "help")
  {
    std::printf("%s", mon::helpText().c_str());
    return true;
  }
  if (c == "move")
  {
    skater_msgs::DriverMove s;
    s.request.target[0] = q.target[0];
    s.request.target[1] = q.target[1];
    s.request.duration = q.duration;
    s.request.wait = true;
    if (!call("move", s))
      return false;
    std::printf("move: %s\n", s.response.message.c_str());
    return s.response.success;
  }
  if (c == "pos" || c == "status")
  {
    skater_msgs::DriverGetState s;
    if (!call("get_state", s))
      return false;
    const auto& r = s.response;
    for (std::size_t i = 0; i < r.joint_names.size() && i < r.position.size(); ++i)
      std::printf("%-11s pos %9.5f rad  vel %9.5f rad/s%s\n", r.joint_names[i].c_str(), r.position[i], r.velocity[i],
                  i < 2 ? "" : "  (encoder)");
    if (r.desired.size() == 2 && r.dac.size() == 2 && r.torque.size() == 2)
      std::printf("desired     %9.5f %9.5f rad   motor %6d %6d DAC counts (%7.4f %7.4f N m)\n", r.desired[0],
                  r.desired[1], r.dac[0], r.dac[1], r.torque[0], r.torque[1]);
    if (c == "status")
    {
      std::printf("mode %s, faults: %s%s\n", r.mode.c_str(), r.fault_names.c_str(),
                  r.faults && r.fault_causes ? " (cause still present)" : "");
      if (r.pot_gain.size() == 2)
        std::printf("calibration: %s; gain %.6g / %.6g rad/count, offset %.5f / %.5f rad\n",
                    r.calibrated ? "fitted" : "NOMINAL (run calibrate)", r.pot_gain[0], r.pot_gain[1], r.pot_offset[0],
                    r.pot_offset[1]);
      std::printf("script: %s\nloop: %s\n", r.script_state.c_str(), r.timing.c_str());
    }
    return true;
  }
  if (c == "estop" || c == "reset" || c == "abort" || c == "hold" || c == "disable")
    return command(c);
  if (c == "calibrate")
  {
    skater_msgs::DriverCalibrate s;
    s.request.file = q.file;
    std::printf("calibrating (the arms go to their hard stops slowly)...\n");
    if (!call("calibrate", s))
      return false;
    std::printf("calibrate: %s%s%s\n", s.response.message.c_str(), s.response.saved_to.empty() ? "" : ", saved to ",
                s.response.saved_to.c_str());
    return s.response.success;
  }
  if (c == "load")
  {
    skater_msgs::DriverLoadScript s;
    std::string e = mon::checkReadable(q.file);
    if (e.empty() && !readScript(q.file, s.request.script, e) && e.empty())
      e = "cannot read " + q.file;
    if (!e.empty())
    {
      std::printf("load: %s\n", e.c_str());
      return false;
    }
    if (!call("load_script", s))
      return false;
    if (s.response.success)
      std::printf("load: script %u, %.3f s, %u knots\n", s.response.script_id, s.response.duration, s.response.knots);
    else
      std::printf("load: %s refused: %s\n", q.file.c_str(), s.response.message.c_str());
    return s.response.success;
  }
  if (c == "run")
    return runScript(q);
  if (c == "save")
    return saveData(q);
  std::printf("%s: not implemented\n", c.c_str());
  return false;
}

/// Reads one line: libedit with history on a terminal, plain getline otherwise.
bool readLine(bool tty, std::string& line)
{
  if (!tty)
  {
    std::printf("monitor> ");
    std::fflush(stdout);
    return static_cast<bool>(std::getline(std::cin, line));
  }
  char* l = ::readline("monitor> ");
  if (!l)
    return false;
  line = l;
  std::free(l);
  if (!mon::splitWords(line).empty())
    ::add_history(line.c_str());
  return true;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "monitor", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i)
  {
    const std::string s = argv[i];
    if (s == "--ns" && i + 1 < argc)
      g_ns = argv[++i];
    else if (s == "-h" || s == "--help")
    {
      std::printf("usage: monitor [--ns NS] [COMMAND ARGS...]   (no command: interactive prompt)\n%s"
                  "options: --ns NAMESPACE of the driver node (default /skater_driver)\n"
                  "history: %s (line editing and history on a terminal)\n",
                  mon::helpText().c_str(), mon::historyPath().c_str());
      return 0;
    }
    else
      args.push_back(s);
  }
  if (!g_ns.empty() && g_ns.back() == '/')
    g_ns.pop_back();
  if (!args.empty())
  {
    // a bad command line fails before looking for the master
    mon::Request q;
    const std::string err = mon::parse(args, q);
    if (!err.empty())
    {
      std::printf("%s\n", err.c_str());
      return 1;
    }
    if (q.name == "help")
    {
      std::printf("%s", mon::helpText().c_str());
      return 0;
    }
    const std::string unreadable = q.name == "load" ? mon::checkReadable(q.file) : "";
    if (!unreadable.empty())
    {
      std::printf("load: %s\n", unreadable.c_str());
      return 1;
    }
  }
  if (!ros::master::check())
  {
    std::printf("error: no ROS master at %s\n", ros::master::getURI().c_str());
    return 1;
  }
  ros::NodeHandle nh;
  if (!args.empty())
    return execute(args) ? 0 : 1;
  const bool tty = ::isatty(STDIN_FILENO);
  const std::string hist = mon::historyPath();
  if (tty)
  {
    ::using_history();
    ::stifle_history(1000);
    if (!hist.empty())
      ::read_history(hist.c_str());
  }
  std::printf("skater monitor (driver at %s) - type help\n", g_ns.c_str());
  std::string line;
  while (ros::ok() && readLine(tty, line))
  {
    const auto a = mon::splitWords(line);
    if (!a.empty() && (a[0] == "quit" || a[0] == "exit"))
      break;
    execute(a);
  }
  if (tty && !hist.empty() && ::write_history(hist.c_str()) != 0)
    std::printf("monitor: history not saved to %s\n", hist.c_str());
  return 0;
}
