// can-utils candump log format ("candump -l" / "candump -L", read by canplayer, log2asc and
// cantools' log parser): one frame per line, "(SECONDS.MICROSECONDS) IFACE ID#DATA".
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "skater_can/frame.h"

namespace skater_can
{
/// One parsed log line.
struct LogEntry
{
  Frame frame;        ///< frame.timestamp = the logged time (us resolution)
  std::string iface;  ///< interface name as logged
};

/// Formats one log line (no newline), e.g. "(1700000000.123456) vcan0 100#0102030405".
std::string formatCandumpLine(const Frame& frame, const std::string& iface);

/// Parses one log line; false (entry unchanged) for malformed lines.
bool parseCandumpLine(const std::string& line, LogEntry& entry);

/// Writes frames as candump log lines.
class CandumpWriter
{
public:
  /// `iface` is the interface name written on each line (e.g. "vcan0", "can0").
  CandumpWriter(std::ostream& out, std::string iface) : out_(out), iface_(std::move(iface)) {}
  /// Writes one line; a frame without timestamp is stamped with realtimeNow().
  void write(const Frame& frame);

private:
  std::ostream& out_;
  std::string iface_;
};

/// Reads all lines of a candump log; blank lines are skipped.
/// @throw std::runtime_error naming the line number and text of a malformed line
std::vector<LogEntry> readCandumpLog(std::istream& in);

}  // namespace skater_can
