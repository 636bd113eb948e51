// candump log writer/reader.
#include "skater_can/candump_log.h"

#include <cstdio>
#include <stdexcept>

namespace skater_can
{
std::string formatCandumpLine(const Frame& frame, const std::string& iface, char direction)
{
  const auto ns = frame.timestamp.count();
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%010lld.%06lld) ", static_cast<long long>(ns / 1000000000LL),
                static_cast<long long>((ns % 1000000000LL) / 1000LL));
  std::string line = std::string(buf) + iface + " " + toString(frame);
  if (direction == 'T' || direction == 'R')
  {
    line += ' ';
    line += direction;
  }
  return line;
}

namespace
{
constexpr long long kMaxSeconds = 9000000000LL;  // year 2255; 9e18 ns < INT64_MAX
}  // namespace

bool parseCandumpLine(const std::string& line, LogEntry& entry)
{
  // "(" digits "." 6 or 9 digits ")" " " [padding] iface " " frame [" T" | " R"]
  if (line.size() < 4 || line[0] != '(')
    return false;
  const size_t close = line.find(')');
  const size_t dot = line.find('.');
  if (close == std::string::npos || dot == std::string::npos || dot > close || dot == 1)
    return false;
  const size_t frac_digits = close - dot - 1;
  if (frac_digits != 6 && frac_digits != 9)  // candump's us, or ns with -N
    return false;
  long long sec = 0, frac = 0;
  for (size_t i = 1; i < dot; ++i)
  {
    if (line[i] < '0' || line[i] > '9')
      return false;
    sec = sec * 10 + (line[i] - '0');
    if (sec > kMaxSeconds)  // keeps the ns timestamp within int64 (found by the fuzzer)
      return false;
  }
  for (size_t i = dot + 1; i < close; ++i)
  {
    if (line[i] < '0' || line[i] > '9')
      return false;
    frac = frac * 10 + (line[i] - '0');
  }
  if (close + 1 >= line.size() || line[close + 1] != ' ')
    return false;
  // the interface name, right-aligned by candump to the longest name of the log
  size_t name = close + 2;
  while (name < line.size() && line[name] == ' ')
    ++name;
  const size_t sp = line.find(' ', name);
  if (name >= line.size() || sp == std::string::npos || sp == name)
    return false;
  std::string text = line.substr(sp + 1);
  while (!text.empty() && (text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  char direction = 0;
  const size_t last = text.rfind(' ');
  if (last != std::string::npos)
  {
    const std::string extra = text.substr(last + 1);
    if (extra != "T" && extra != "R")
      return false;  // only candump -x's direction may follow the frame
    direction = extra[0];
    text = text.substr(0, last);
    while (!text.empty() && text.back() == ' ')
      text.pop_back();
  }
  Frame f;
  if (!parseFrame(text, f))
    return false;
  f.timestamp = std::chrono::seconds(sec) +
                (frac_digits == 6 ? std::chrono::nanoseconds(frac * 1000) : std::chrono::nanoseconds(frac));
  entry.frame = f;
  entry.iface = line.substr(name, sp - name);
  entry.direction = direction;
  return true;
}

void CandumpWriter::write(const Frame& frame, char direction)
{
  Frame f = frame;
  if (f.timestamp.count() == 0)
    f.timestamp = realtimeNow();
  out_ << formatCandumpLine(f, iface_, direction) << '\n';
}

std::vector<LogEntry> readCandumpLog(std::istream& in)
{
  std::vector<LogEntry> entries;
  std::string line;
  size_t number = 0;
  while (std::getline(in, line))
  {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    LogEntry e;
    if (!parseCandumpLine(line, e))
      throw std::runtime_error("candump log line " + std::to_string(number) + " is malformed: '" + line + "'");
    entries.push_back(e);
  }
  return entries;
}

}  // namespace skater_can
