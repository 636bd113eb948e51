// monitor: the command-line front end of skater_driver, like the memo's monitor.c prompt
// (Walsh & Sastry 1991, sec. 4.1): move, pos, estop, reset, calibrate, load, run, save, status,
// help. Interactive prompt without arguments; one-shot with a command on the command line
// (`rosrun skater_driver monitor move 2.0 3.0 1.5`). Exit status 0 on success, 1 on failure.
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <skater_msgs/DriverCalibrate.h>
#include <skater_msgs/DriverCommand.h>
#include <skater_msgs/DriverGetState.h>
#include <skater_msgs/DriverLoadScript.h>
#include <skater_msgs/DriverMove.h>
#include <skater_msgs/DriverRunScript.h>
#include <skater_msgs/DriverSaveData.h>
#include <skater_msgs/JointScript.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
std::string g_ns = "/skater_driver";

const char* kHelp =
    "commands:\n"
    "  move Q1 Q2 [DURATION]   move arm1/arm2 to Q1/Q2 [rad] over DURATION [s] (default 2) and wait\n"
    "  pos                     positions, velocities, desired angles and motor commands\n"
    "  estop                   software emergency stop (motors off, latched)\n"
    "  reset                   clear latched faults once their cause is gone\n"
    "  abort                   stop a move/script/calibration and hold\n"
    "  calibrate [FILE]        drive the arms to their hard stops, fit and save the pot calibration\n"
    "  load FILE               load a script: a .bag with a skater_msgs/JointScript, or its YAML\n"
    "  run [DELAY]             run the loaded script now or in DELAY seconds\n"
    "  save [SECONDS] [BAG]    save the last script run (or the last SECONDS) to a bag + candump log\n"
    "  status                  mode, faults, calibration, script, loop timing\n"
    "  help                    this text\n"
    "  quit                    leave the prompt\n"
    "options: --ns NAMESPACE of the driver node (default /skater_driver)\n";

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
  skater_msgs::DriverCommand s;
  if (!call(name, s)) return false;
  std::printf("%s: %s\n", name.c_str(), s.response.message.c_str());
  return s.response.success;
}

bool parseDouble(const std::string& s, double& v)
{
  try
  {
    std::size_t n;
    v = std::stod(s, &n);
    return n == s.size();
  }
  catch (const std::exception&)
  {
    return false;
  }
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
      err = e.what();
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
      if (p["velocities"]) pt.velocities = p["velocities"].as<std::vector<double>>();
      if (p["accelerations"]) pt.accelerations = p["accelerations"].as<std::vector<double>>();
      const YAML::Node t = p["time_from_start"];
      if (t.IsMap()) pt.time_from_start = ros::Duration(t["secs"].as<int>(), t["nsecs"].as<int>());
      else pt.time_from_start = ros::Duration(t.as<double>());
      out.trajectory.points.push_back(pt);
    }
    if (y["method"]) out.method = y["method"].as<std::string>();
    return true;
  }
  catch (const std::exception& e)
  {
    err = file + ": " + e.what();
    return false;
  }
}

bool execute(const std::vector<std::string>& a)
{
  if (a.empty()) return true;
  const std::string& c = a[0];
  if (c == "help" || c == "?")
  {
    std::printf("%s", kHelp);
    return true;
  }
  if (c == "move")
  {
    skater_msgs::DriverMove s;
    double d = 2.0;
    if (a.size() < 3 || a.size() > 4 || !parseDouble(a[1], s.request.target[0]) || !parseDouble(a[2], s.request.target[1]) ||
        (a.size() == 4 && !parseDouble(a[3], d)))
    {
      std::printf("usage: move Q1 Q2 [DURATION]   (angles in rad, duration in s)\n");
      return false;
    }
    s.request.duration = d;
    s.request.wait = true;
    if (!call("move", s)) return false;
    std::printf("move: %s\n", s.response.message.c_str());
    return s.response.success;
  }
  if (c == "pos" || c == "status")
  {
    skater_msgs::DriverGetState s;
    if (!call("get_state", s)) return false;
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
  if (c == "estop" || c == "reset" || c == "abort") return command(c);
  if (c == "calibrate")
  {
    skater_msgs::DriverCalibrate s;
    if (a.size() > 1) s.request.file = a[1];
    std::printf("calibrating (the arms go to their hard stops slowly)...\n");
    if (!call("calibrate", s)) return false;
    std::printf("calibrate: %s%s%s\n", s.response.message.c_str(), s.response.saved_to.empty() ? "" : ", saved to ",
                s.response.saved_to.c_str());
    return s.response.success;
  }
  if (c == "load")
  {
    if (a.size() != 2)
    {
      std::printf("usage: load FILE   (.bag with a skater_msgs/JointScript, or YAML)\n");
      return false;
    }
    skater_msgs::DriverLoadScript s;
    std::string err;
    if (!readScript(a[1], s.request.script, err))
    {
      std::printf("load: %s\n", err.c_str());
      return false;
    }
    if (!call("load_script", s)) return false;
    if (s.response.success)
      std::printf("load: script %u, %.3f s, %u knots\n", s.response.script_id, s.response.duration, s.response.knots);
    else std::printf("load: %s\n", s.response.message.c_str());
    return s.response.success;
  }
  if (c == "run")
  {
    skater_msgs::DriverRunScript s;
    double delay = 0.0;
    if (a.size() > 2 || (a.size() == 2 && !(parseDouble(a[1], delay) && delay >= 0)))
    {
      std::printf("usage: run [DELAY]   (seconds >= 0)\n");
      return false;
    }
    if (delay > 0) s.request.start_time = ros::Time::now() + ros::Duration(delay);
    if (!call("run_script", s)) return false;
    std::printf("run: %s\n", s.response.message.c_str());
    return s.response.success;
  }
  if (c == "save")
  {
    skater_msgs::DriverSaveData s;
    if (a.size() > 1 && !parseDouble(a[1], s.request.last_seconds))
    {
      std::printf("usage: save [SECONDS] [BAG]\n");
      return false;
    }
    if (a.size() > 2) s.request.bag_path = a[2];
    if (!call("save_data", s)) return false;
    std::printf("save: %s\n", s.response.message.c_str());
    if (s.response.success) std::printf("  %s\n  %s\n", s.response.bag_file.c_str(), s.response.candump_file.c_str());
    return s.response.success && s.response.contiguous;
  }
  std::printf("unknown command '%s' (try help)\n", c.c_str());
  return false;
}

std::vector<std::string> split(const std::string& line)
{
  std::istringstream in(line);
  std::vector<std::string> v;
  std::string w;
  while (in >> w) v.push_back(w);
  return v;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "monitor", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i)
  {
    const std::string s = argv[i];
    if (s == "--ns" && i + 1 < argc) g_ns = argv[++i];
    else if (s == "-h" || s == "--help")
    {
      std::printf("usage: monitor [--ns NS] [COMMAND ARGS...]   (no command: interactive prompt)\n%s", kHelp);
      return 0;
    }
    else args.push_back(s);
  }
  if (!g_ns.empty() && g_ns.back() == '/') g_ns.pop_back();
  if (!ros::master::check())
  {
    std::printf("error: no ROS master at %s\n", ros::master::getURI().c_str());
    return 1;
  }
  ros::NodeHandle nh;
  if (!args.empty()) return execute(args) ? 0 : 1;
  std::printf("skater monitor (driver at %s) - type help\n", g_ns.c_str());
  std::string line;
  while (ros::ok())
  {
    std::printf("monitor> ");
    std::fflush(stdout);
    if (!std::getline(std::cin, line)) break;
    const auto a = split(line);
    if (!a.empty() && (a[0] == "quit" || a[0] == "exit")) break;
    execute(a);
  }
  return 0;
}
