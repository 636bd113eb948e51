// The monitor CLI's ROS-free logic (commands.h).
#include "commands.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace skater_driver
{
namespace monitor
{
namespace
{
std::string fmt(const char* f, double a)
{
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

const CommandInfo* find(const std::string& name)
{
  for (const CommandInfo& c : commands())
    if (name == c.name)
      return &c;
  return nullptr;
}

std::string usage(const CommandInfo& c)
{
  return std::string("usage: ") + c.name + (*c.args ? " " : "") + c.args;
}

std::string tooMany(const CommandInfo& c, const std::vector<std::string>& w, std::size_t max)
{
  std::string extra;
  for (std::size_t i = max + 1; i < w.size(); ++i)
    extra += (extra.empty() ? "'" : " '") + w[i] + "'";
  return std::string(c.name) + ": unexpected " + extra + " (" + usage(c) + ")";
}
}  // namespace

const std::vector<CommandInfo>& commands()
{
  static const std::vector<CommandInfo> k = {
    { "move", "Q1 Q2 [DURATION]", "move arm1/arm2 to Q1/Q2 [rad] over DURATION [s] (default 2) and wait" },
    { "pos", "", "positions, velocities, desired angles and motor commands" },
    { "status", "", "mode, faults, calibration, script, loop timing" },
    { "hold", "", "hold the arms where they are (closed loop)" },
    { "disable", "", "motors off, idle (stops a script; move or hold engage them again)" },
    { "estop", "", "software emergency stop (motors off, latched until reset)" },
    { "reset", "", "clear latched faults once their cause is gone" },
    { "abort", "", "stop a move/script/calibration and hold" },
    { "calibrate", "[FILE]", "drive the arms to their hard stops, fit and save the pot calibration" },
    { "load", "FILE", "load a script: a .bag with a skater_msgs/JointScript, or its YAML" },
    { "run", "[DELAY] [--no-wait]", "run the loaded script now or in DELAY [s]; shows progress and a summary" },
    { "save", "[SECONDS] [BAG]", "save the last script run (or the last SECONDS; 0 = the run) to a bag + candump log" },
    { "help", "", "this text" },
    { "quit", "", "leave the prompt (also exit, Ctrl-D)" },
  };
  return k;
}

std::string helpText()
{
  std::string s = "commands:\n";
  for (const CommandInfo& c : commands())
  {
    std::string head = std::string(c.name) + (*c.args ? " " : "") + c.args;
    head.resize(std::max<std::size_t>(head.size() + 1, 26), ' ');
    s += "  " + head + c.help + "\n";
  }
  return s;
}

std::vector<std::string> splitWords(const std::string& line)
{
  std::istringstream in(line);
  std::vector<std::string> v;
  std::string w;
  while (in >> w)
    v.push_back(w);
  return v;
}

std::size_t editDistance(const std::string& a, const std::string& b)
{
  // optimal string alignment distance
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i)
    d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j)
    d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j)
    {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({ d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost });
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::vector<std::string> suggestions(const std::string& word)
{
  std::vector<std::pair<std::size_t, std::string>> c;
  const std::size_t limit = word.size() <= 4 ? 1 : 2;
  for (const CommandInfo& k : commands())
  {
    const std::string name = k.name;
    const std::size_t d = editDistance(word, name);
    if (d <= limit)
      c.emplace_back(d, name);
    else if (word.size() >= 2 && name.compare(0, word.size(), word) == 0)
      c.emplace_back(limit + 1, name);
  }
  std::stable_sort(c.begin(), c.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& p : c)
    out.push_back(p.second);
  return out;
}

std::string parseNumber(const std::string& word, const char* what, double& value)
{
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || std::isspace(static_cast<unsigned char>(word[0])))
    return "'" + word + "' is not a number (" + what + ")";
  if (!std::isfinite(v))
    return "'" + word + "' is not finite (" + what + ")";
  value = v;
  return "";
}

std::string parse(const std::vector<std::string>& w, Request& out)
{
  out = Request();
  if (w.empty())
    return "";
  std::string name = w[0];
  if (name == "?")
    name = "help";
  if (name == "exit")
    name = "quit";
  const CommandInfo* c = find(name);
  if (!c)
  {
    std::string e = "unknown command '" + w[0] + "'";
    const std::vector<std::string> s = suggestions(w[0]);
    if (!s.empty())
    {
      e += "; did you mean ";
      for (std::size_t i = 0; i < s.size() && i < 3; ++i)
        e += (i ? (i + 1 == std::min<std::size_t>(s.size(), 3) ? " or '" : ", '") : "'") + s[i] + "'";
      e += "?";
    }
    else
    {
      e += " (help lists the commands)";
    }
    return e;
  }
  out.name = name;
  const std::string cn = name + ": ";
  if (name == "move")
  {
    if (w.size() < 3)
      return cn + "needs Q1 and Q2 (" + usage(*c) + ")";
    if (w.size() > 4)
      return tooMany(*c, w, 3);
    std::string e;
    if (!(e = parseNumber(w[1], "Q1 [rad]", out.target[0])).empty())
      return cn + e;
    if (!(e = parseNumber(w[2], "Q2 [rad]", out.target[1])).empty())
      return cn + e;
    if (w.size() == 4)
    {
      if (!(e = parseNumber(w[3], "DURATION [s]", out.duration)).empty())
        return cn + e;
      if (!(out.duration > 0))
        return cn + "DURATION '" + w[3] + "' must be > 0 s";
    }
    return "";
  }
  if (name == "calibrate")
  {
    if (w.size() > 2)
      return tooMany(*c, w, 1);
    if (w.size() == 2)
      out.file = w[1];
    return "";
  }
  if (name == "load")
  {
    if (w.size() < 2)
      return cn + "needs a FILE (" + usage(*c) + ")";
    if (w.size() > 2)
      return tooMany(*c, w, 1);
    out.file = w[1];
    return "";
  }
  if (name == "run")
  {
    bool have_delay = false;
    for (std::size_t i = 1; i < w.size(); ++i)
    {
      if (w[i] == "--no-wait")
      {
        out.wait = false;
        continue;
      }
      if (have_delay)
        return cn + "unexpected '" + w[i] + "' (" + usage(*c) + ")";
      std::string e = parseNumber(w[i], "DELAY [s]", out.delay);
      if (!e.empty())
        return cn + e;
      if (out.delay < 0)
        return cn + "DELAY '" + w[i] + "' must be >= 0 s";
      have_delay = true;
    }
    return "";
  }
  if (name == "save")
  {
    if (w.size() > 3)
      return tooMany(*c, w, 2);
    const bool is_bag = w.size() == 2 && w[1].size() > 4 && w[1].compare(w[1].size() - 4, 4, ".bag") == 0;
    if (is_bag)
    {
      double ignored;
      if (!parseNumber(w[1], "", ignored).empty())
      {
        out.file = w[1];  // save BAG: the last script run to BAG
        return "";
      }
    }
    if (w.size() > 1)
    {
      std::string e = parseNumber(w[1], "SECONDS; 0 = the last script run", out.seconds);
      if (!e.empty())
        return cn + e + " (" + usage(*c) + ")";
      if (out.seconds < 0)
        return cn + "SECONDS '" + w[1] + "' must be >= 0";
    }
    if (w.size() > 2)
      out.file = w[2];
    return "";
  }
  // commands without arguments
  if (w.size() > 1)
    return tooMany(*c, w, 0);
  return "";
}

std::string checkReadable(const std::string& file)
{
  struct stat st;
  if (::stat(file.c_str(), &st) != 0)
    return "cannot read '" + file + "': " + std::strerror(errno);
  if (S_ISDIR(st.st_mode))
    return "'" + file + "' is a directory, not a script file";
  std::ifstream in(file);
  if (!in)
    return "cannot read '" + file + "': " + std::strerror(errno);
  return "";
}

std::string stateName(int state)
{
  return state >= Progress::kNone && state <= Progress::kAborted ?
             progressStateName(static_cast<Progress::State>(state)) :
             "state " + std::to_string(state);
}

bool finished(const Progress& p)
{
  return p.state == Progress::kDone || p.state == Progress::kAborted;
}

std::string progressLine(const Progress& p)
{
  char b[256];
  std::snprintf(b, sizeof b, "script %u %-8s %5.1f %%  %.3f/%.3f s  rms %.2f %.2f mrad  psi3 %+.2f deg", p.script_id,
                stateName(static_cast<int>(p.state)).c_str(), 100.0 * p.fraction, p.elapsed, p.duration,
                1e3 * p.rms_error[0], 1e3 * p.rms_error[1], p.psi3 * 180.0 / M_PI);
  return b;
}

std::string runSummary(const Progress& p)
{
  std::string s = "script " + std::to_string(p.script_id) + " " + stateName(static_cast<int>(p.state));
  if (!p.message.empty() && p.message != stateName(static_cast<int>(p.state)))
    s += " (" + p.message + ")";
  s += "\n  duration      " + fmt("%.3f s", p.elapsed) + " of " + fmt("%.3f s", p.duration);
  char b[256];
  std::snprintf(b, sizeof b,
                "\n  tracking rms  arm1 %.3f mrad, arm2 %.3f mrad\n  tracking max  arm1 %.3f mrad, arm2 %.3f mrad",
                1e3 * p.rms_error[0], 1e3 * p.rms_error[1], 1e3 * p.max_error[0], 1e3 * p.max_error[1]);
  s += b;
  const double d = p.psi3 - p.psi3_start;
  std::snprintf(b, sizeof b, "\n  final psi3    %+.5f rad (%+.2f deg), change %+.5f rad (%+.2f deg)\n", p.psi3,
                p.psi3 * 180.0 / M_PI, d, d * 180.0 / M_PI);
  s += b;
  return s;
}

std::string explainSave(const SaveOutcome& s)
{
  if (s.last_seconds > 0)
    return "";
  const std::string keep = s.record_seconds > 0 ? fmt("%.0f s", s.record_seconds) : std::string("~record_seconds");
  const std::string param = "the driver's ~record_seconds";
  const bool ran = s.script_state == "done" || s.script_state == "aborted" || s.script_state == "running";
  if (!s.success && s.message.find("no script run") != std::string::npos)
  {
    if (ran)
      return "  a script did run (script state: " + s.script_state + "), but the driver keeps only the last " + keep +
             " of loop time (a lockstep simulation runs it several times faster than the wall clock) and the run has "
             "rolled out of that buffer; save SECONDS saves what is left, and raising " +
             param + " keeps runs longer\n";
    return "  no script has run since the driver started (script state: " +
           (s.script_state.empty() ? std::string("unknown") : s.script_state) +
           "); save SECONDS saves the last SECONDS\n";
  }
  if (s.success && !s.contiguous && s.message.find("but history holds") != std::string::npos)
    return "  the start of the script run has rolled out of the driver's buffer (it keeps the last " + keep +
           "): the bag holds only the end of the run; save sooner after a run, or raise " + param + "\n";
  return "";
}

std::string historyPath()
{
  const char* rh = std::getenv("ROS_HOME");
  if (rh && *rh)
    return std::string(rh) + "/skater_monitor_history";
  const char* h = std::getenv("HOME");
  if (h && *h)
    return std::string(h) + "/.ros/skater_monitor_history";
  return "";
}

}  // namespace monitor
}  // namespace skater_driver
