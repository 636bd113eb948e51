// The monitor CLI's ROS-free part (src/monitor/commands.h): parsing with errors that name the bad
// value, "did you mean", every driver command known, the run's progress line and summary, the
// save explanation when the history buffer rolled over, the history path. No master needed.
#include "commands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

using namespace skater_driver::monitor;

namespace
{
std::string parseLine(const std::string& line, Request& r)
{
  return parse(splitWords(line), r);
}

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(MonitorCommands, EveryDriverServiceHasACommand)
{
  // the driver's services (driver_node.cpp) -> the command that calls them
  std::set<std::string> names;
  for (const CommandInfo& c : commands())
    names.insert(c.name);
  for (const char* c :
       { "move", "pos", "status", "hold", "disable", "estop", "reset", "abort", "calibrate", "load", "run", "save" })
  {
    EXPECT_TRUE(names.count(c)) << "no command '" << c << "'";
    EXPECT_TRUE(contains(helpText(), std::string("  ") + c)) << "help does not list '" << c << "'";
  }
  Request r;
  EXPECT_EQ(parseLine("hold", r), "");
  EXPECT_EQ(r.name, "hold");
  EXPECT_EQ(parseLine("disable", r), "");
  EXPECT_EQ(r.name, "disable");
}

TEST(MonitorCommands, MoveParsesAndNamesTheBadValue)
{
  Request r;
  ASSERT_EQ(parseLine("move 2.0 3.5 1.5", r), "");
  EXPECT_EQ(r.name, "move");
  EXPECT_DOUBLE_EQ(r.target[0], 2.0);
  EXPECT_DOUBLE_EQ(r.target[1], 3.5);
  EXPECT_DOUBLE_EQ(r.duration, 1.5);
  ASSERT_EQ(parseLine("move 2 3", r), "");
  EXPECT_DOUBLE_EQ(r.duration, 2.0);

  const std::string e = parseLine("move 3.0 abc", r);
  EXPECT_TRUE(contains(e, "'abc' is not a number")) << e;
  EXPECT_TRUE(contains(e, "Q2")) << e;
  EXPECT_TRUE(contains(parseLine("move 3.0 2.0 1.5x", r), "'1.5x' is not a number (DURATION"))
      << parseLine("move 3.0 2.0 1.5x", r);
  EXPECT_TRUE(contains(parseLine("move nan 2", r), "'nan' is not finite")) << parseLine("move nan 2", r);
  EXPECT_TRUE(contains(parseLine("move 1 2 0", r), "DURATION '0' must be > 0")) << parseLine("move 1 2 0", r);
  EXPECT_TRUE(contains(parseLine("move 1", r), "needs Q1 and Q2")) << parseLine("move 1", r);
  EXPECT_TRUE(contains(parseLine("move 1 2 3 4", r), "unexpected '4'")) << parseLine("move 1 2 3 4", r);
}

TEST(MonitorCommands, OtherArguments)
{
  Request r;
  ASSERT_EQ(parseLine("run", r), "");
  EXPECT_TRUE(r.wait);
  EXPECT_DOUBLE_EQ(r.delay, 0.0);
  ASSERT_EQ(parseLine("run 2.5 --no-wait", r), "");
  EXPECT_FALSE(r.wait);
  EXPECT_DOUBLE_EQ(r.delay, 2.5);
  EXPECT_TRUE(contains(parseLine("run soon", r), "'soon' is not a number (DELAY")) << parseLine("run soon", r);
  EXPECT_TRUE(contains(parseLine("run -1", r), "DELAY '-1' must be >= 0")) << parseLine("run -1", r);
  ASSERT_EQ(parseLine("save 5 /tmp/x.bag", r), "");
  EXPECT_DOUBLE_EQ(r.seconds, 5.0);
  EXPECT_EQ(r.file, "/tmp/x.bag");
  ASSERT_EQ(parseLine("save /tmp/x.bag", r), "");  // BAG alone: the last script run
  EXPECT_DOUBLE_EQ(r.seconds, 0.0);
  EXPECT_EQ(r.file, "/tmp/x.bag");
  EXPECT_TRUE(contains(parseLine("save ten", r), "'ten' is not a number (SECONDS")) << parseLine("save ten", r);
  EXPECT_TRUE(contains(parseLine("save ten /tmp/x.bag", r), "'ten' is not a number (SECONDS"))
      << parseLine("save ten /tmp/x.bag", r);
  EXPECT_TRUE(contains(parseLine("load", r), "needs a FILE")) << parseLine("load", r);
  ASSERT_EQ(parseLine("load a.yaml", r), "");
  EXPECT_EQ(r.file, "a.yaml");
  EXPECT_TRUE(contains(parseLine("estop now", r), "unexpected 'now'")) << parseLine("estop now", r);
  ASSERT_EQ(parseLine("?", r), "");
  EXPECT_EQ(r.name, "help");
  ASSERT_EQ(parseLine("exit", r), "");
  EXPECT_EQ(r.name, "quit");
  ASSERT_EQ(parseLine("   ", r), "");
  EXPECT_EQ(r.name, "");
}

TEST(MonitorCommands, DidYouMean)
{
  EXPECT_EQ(editDistance("move", "move"), 0u);
  EXPECT_EQ(editDistance("mvoe", "move"), 1u);  // transposition
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("", "abc"), 3u);
  Request r;
  std::string e = parseLine("mvoe 1 2", r);
  EXPECT_TRUE(contains(e, "unknown command 'mvoe'; did you mean 'move'?")) << e;
  e = parseLine("stauts", r);
  EXPECT_TRUE(contains(e, "did you mean 'status'")) << e;
  e = parseLine("calib", r);
  EXPECT_TRUE(contains(e, "did you mean 'calibrate'")) << e;
  e = parseLine("xyzzy", r);
  EXPECT_TRUE(contains(e, "unknown command 'xyzzy'")) << e;
  EXPECT_FALSE(contains(e, "did you mean")) << e;
  EXPECT_TRUE(contains(e, "help")) << e;
}

TEST(MonitorCommands, NumbersWholeWordOnly)
{
  double v = 7.0;
  EXPECT_EQ(parseNumber("-1.5e-1", "X", v), "");
  EXPECT_DOUBLE_EQ(v, -0.15);
  v = 7.0;
  EXPECT_EQ(parseNumber("", "X", v), "'' is not a number (X)");
  EXPECT_EQ(parseNumber("1,5", "X", v), "'1,5' is not a number (X)");
  EXPECT_EQ(parseNumber("inf", "X", v), "'inf' is not finite (X)");
  EXPECT_DOUBLE_EQ(v, 7.0);  // unchanged on error
}

TEST(MonitorCommands, UnreadableFileNamesFileAndOsError)
{
  const std::string e = checkReadable("nosuch_dir_of_the_test/nosuch.yaml");
  EXPECT_TRUE(contains(e, "'nosuch_dir_of_the_test/nosuch.yaml'")) << e;
  EXPECT_TRUE(contains(e, "No such file or directory")) << e;
  EXPECT_TRUE(contains(checkReadable("/"), "is a directory")) << checkReadable("/");
  const char* tmp = std::getenv("TMPDIR");
  const std::string f = std::string(tmp ? tmp : "/tmp") + "/test_monitor_commands_readable.yaml";
  std::ofstream(f) << "a: 1\n";
  EXPECT_EQ(checkReadable(f), "");
  std::remove(f.c_str());
}

TEST(MonitorCommands, ProgressAndSummary)
{
  Progress p;
  p.state = Progress::kRunning;
  p.script_id = 3;
  p.elapsed = 1.26;
  p.duration = 3.0;
  p.fraction = 0.42;
  p.rms_error[0] = 1.2e-3;
  p.rms_error[1] = 0.9e-3;
  p.psi3 = 12.3 * M_PI / 180.0;
  const std::string l = progressLine(p);
  EXPECT_TRUE(contains(l, "script 3 running")) << l;
  EXPECT_TRUE(contains(l, "42.0 %")) << l;
  EXPECT_TRUE(contains(l, "1.260/3.000 s")) << l;
  EXPECT_TRUE(contains(l, "rms 1.20 0.90 mrad")) << l;
  EXPECT_TRUE(contains(l, "psi3 +12.30 deg")) << l;
  EXPECT_FALSE(finished(p));

  p.state = Progress::kDone;
  p.message = "done";
  p.elapsed = 3.0;
  p.max_error[0] = 4.5e-3;
  p.max_error[1] = 2.25e-3;
  p.psi3_start = 0.5;
  p.psi3 = 0.5 + M_PI / 2;
  EXPECT_TRUE(finished(p));
  const std::string s = runSummary(p);
  EXPECT_TRUE(contains(s, "script 3 done\n")) << s;
  EXPECT_TRUE(contains(s, "duration      3.000 s of 3.000 s")) << s;
  EXPECT_TRUE(contains(s, "tracking rms  arm1 1.200 mrad, arm2 0.900 mrad")) << s;
  EXPECT_TRUE(contains(s, "tracking max  arm1 4.500 mrad, arm2 2.250 mrad")) << s;
  EXPECT_TRUE(contains(s, "final psi3    +2.07080 rad")) << s;
  EXPECT_TRUE(contains(s, "change +1.57080 rad (+90.00 deg)")) << s;

  p.state = Progress::kAborted;
  p.message = "fault: tracking_error";
  EXPECT_TRUE(finished(p));
  EXPECT_TRUE(contains(runSummary(p), "script 3 aborted (fault: tracking_error)")) << runSummary(p);
  EXPECT_EQ(stateName(9), "state 9");
}

TEST(MonitorCommands, SaveExplainsTheRolledOverBuffer)
{
  SaveOutcome o;
  o.success = false;
  o.message = "no script run recorded (give last_seconds)";
  o.script_state = "done";
  o.record_seconds = 60;
  std::string e = explainSave(o);
  EXPECT_TRUE(contains(e, "a script did run")) << e;
  EXPECT_TRUE(contains(e, "last 60 s")) << e;
  EXPECT_TRUE(contains(e, "rolled out")) << e;
  EXPECT_TRUE(contains(e, "~record_seconds")) << e;

  o.script_state = "none";
  e = explainSave(o);
  EXPECT_TRUE(contains(e, "no script has run")) << e;
  EXPECT_FALSE(contains(e, "rolled out")) << e;

  o.success = true;
  o.contiguous = false;
  o.script_state = "done";
  o.message = "150000 samples (cycles 10..150009), 3 frames; GAP: window cycles 0..150009 but history holds 10..150009";
  e = explainSave(o);
  EXPECT_TRUE(contains(e, "start of the script run has rolled out")) << e;

  o.contiguous = true;
  o.message = "fine";
  EXPECT_EQ(explainSave(o), "");
  o.success = false;
  o.message = "no samples recorded yet";
  o.last_seconds = 5;
  EXPECT_EQ(explainSave(o), "");
}

TEST(MonitorCommands, HistoryPathFollowsRosHome)
{
  const char* old_rh = std::getenv("ROS_HOME");
  const std::string keep = old_rh ? old_rh : "";
  ::setenv("ROS_HOME", "/some/ros_home", 1);
  EXPECT_EQ(historyPath(), "/some/ros_home/skater_monitor_history");
  ::unsetenv("ROS_HOME");
  ::setenv("HOME", std::getenv("HOME") ? std::getenv("HOME") : "/home/x", 1);
  EXPECT_EQ(historyPath(), std::string(std::getenv("HOME")) + "/.ros/skater_monitor_history");
  if (old_rh)
    ::setenv("ROS_HOME", keep.c_str(), 1);
}
