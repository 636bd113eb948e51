// The ROS-free part of the monitor CLI (monitor.cpp): the command table, argument parsing with
// errors that name the bad value, "did you mean" for unknown commands, the progress line and end
// summary of `run`, the explanation of a `save` that found no (or part of a) script run, and the
// history file's path. Tested by test/test_monitor_commands.cpp without a master.
#pragma once

#include "skater_driver/progress_report.h"

#include <cstddef>
#include <string>
#include <vector>

namespace skater_driver
{
namespace monitor
{
/// One command of the prompt.
struct CommandInfo
{
  const char* name;
  const char* args;  ///< usage of its arguments, e.g. "Q1 Q2 [DURATION]"
  const char* help;  ///< one line
};

/// Every command, in the order `help` lists them (aliases not included).
const std::vector<CommandInfo>& commands();

/// The help text: one line per command.
std::string helpText();

/// Whitespace-separated words of a line.
std::vector<std::string> splitWords(const std::string& line);

/// Levenshtein distance (insertions, deletions, substitutions, transpositions of neighbours).
std::size_t editDistance(const std::string& a, const std::string& b);

/// The command names closest to `word` (distance <= 1 for words up to 4 letters, else <= 2, or
/// `word` a prefix of the name), best first; empty if none is close.
std::vector<std::string> suggestions(const std::string& word);

/// A parsed command line. Fields not used by `name` keep their defaults.
struct Request
{
  std::string name;                 ///< canonical command name ("" for an empty line)
  double target[2] = { 0.0, 0.0 };  ///< move: arm1/arm2 [rad]
  double duration = 2.0;            ///< move [s]
  double delay = 0.0;               ///< run: start in DELAY [s]
  bool wait = true;                 ///< run: follow the progress until the script ends (--no-wait: return)
  double seconds = 0.0;             ///< save: last SECONDS (0 = the last script run)
  std::string file;                 ///< calibrate, load: FILE; save: BAG
};

/// Parses a command line (already split). Returns "" and fills `out`, or an error message that
/// names the bad word and what was expected, e.g. "move: 'abc' is not a number (DURATION [s])".
/// Unknown commands get "unknown command 'mvoe'; did you mean 'move'?".
std::string parse(const std::vector<std::string>& words, Request& out);

/// A number: the whole word must be a finite decimal number. Returns "" or "'WORD' is not a
/// number (WHAT)" / "'WORD' is not finite (WHAT)".
std::string parseNumber(const std::string& word, const char* what, double& value);

/// "" if `file` can be opened for reading, else "cannot read 'FILE': <OS error>" (strerror), or
/// "'FILE' is a directory".
std::string checkReadable(const std::string& file);

/// The driver's ~script_progress, read back (skater_driver::copyProgress from the message).
using Progress = skater_driver::ProgressReport;

/// "none", "loaded", ..., "aborted"; "state N" for another value.
std::string stateName(int state);

/// True once the script has ended (done or aborted).
bool finished(const Progress& p);

/// One line, e.g. "script 3 running  42.0 %  1.260/3.000 s  rms 1.20 0.90 mrad  psi3 +12.30 deg".
std::string progressLine(const Progress& p);

/// The end summary of a run: outcome, duration, RMS/max tracking error per arm [mrad], final psi3
/// and its change [rad and deg].
std::string runSummary(const Progress& p);

/// What the driver's save_data said, and what the monitor knows around it.
struct SaveOutcome
{
  bool success = false;
  std::string message;
  bool contiguous = true;
  double last_seconds = 0.0;    ///< as requested (0 = the last script run)
  std::string script_state;     ///< get_state's script_state ("" = unknown)
  double record_seconds = 0.0;  ///< the driver's ~record_seconds (0 = unknown)
};

/// Lines to print after the driver's answer: why a script-run save found nothing or only part of
/// the run when the history buffer rolled over, and what to do instead. "" when nothing to add.
std::string explainSave(const SaveOutcome& s);

/// The history file: $ROS_HOME/skater_monitor_history, else $HOME/.ros/skater_monitor_history
/// ("" if neither variable is set).
std::string historyPath();

}  // namespace monitor
}  // namespace skater_driver
