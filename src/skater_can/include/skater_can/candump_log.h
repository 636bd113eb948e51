// can-utils candump log format ("candump -l" / "candump -L", read by canplayer, log2asc and
// cantools' log parser): one frame per line, "(SECONDS.MICROSECONDS) IFACE ID#DATA", as
// candump writes it: the interface name right-aligned to the longest one of the log (several
// interfaces), nanoseconds with -N ("(SECONDS.NANOSECONDS)"), and with -x a direction " T"
// (sent by this host) or " R" (received) after the frame (log2asc reads it; canplayer ignores it).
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
  Frame frame;         ///< frame.timestamp = the logged time (us or ns resolution, as logged)
  std::string iface;   ///< interface name as logged (padding removed)
  char direction = 0;  ///< 'T' sent, 'R' received (candump -x), 0 if not logged
};

/// Formats one log line (no newline), e.g. "(1700000000.123456) vcan0 100#0102030405";
/// direction 'T' or 'R' appends " T"/" R" as candump -x does (0: nothing).
std::string formatCandumpLine(const Frame& frame, const std::string& iface, char direction = 0);

/// Parses one log line; false (entry unchanged) for malformed lines.
bool parseCandumpLine(const std::string& line, LogEntry& entry);

/// Writes frames as candump log lines.
class CandumpWriter
{
public:
  /// `iface` is the interface name written on each line (e.g. "vcan0", "can0").
  CandumpWriter(std::ostream& out, std::string iface) : out_(out), iface_(std::move(iface))
  {
  }
  /// Writes one line; a frame without timestamp is stamped with realtimeNow(). direction: 'T'
  /// (this node sent it) or 'R' (received), written as candump -x does; 0 writes none.
  void write(const Frame& frame, char direction = 0);

private:
  std::ostream& out_;
  std::string iface_;
};

/// Reads all lines of a candump log; blank lines are skipped.
/// @throw std::runtime_error naming the line number and text of a malformed line
std::vector<LogEntry> readCandumpLog(std::istream& in);

}  // namespace skater_can
