// candump log writer/reader.
#include "skater_can/candump_log.h"

#include <cstdio>
#include <stdexcept>

namespace skater_can
{
std::string formatCandumpLine(const Frame& frame, const std::string& iface)
{
  const auto ns = frame.timestamp.count();
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%lld.%06lld) ", static_cast<long long>(ns / 1000000000LL),
                static_cast<long long>((ns % 1000000000LL) / 1000LL));
  return std::string(buf) + iface + " " + toString(frame);
}

namespace
{
constexpr long long kMaxSeconds = 9000000000LL;  // year 2255; 9e18 ns < INT64_MAX
}  // namespace

bool parseCandumpLine(const std::string& line, LogEntry& entry)
{
  // "(" digits "." 6 digits ")" " " iface " " frame
  if (line.size() < 4 || line[0] != '(')
    return false;
  const size_t close = line.find(')');
  const size_t dot = line.find('.');
  if (close == std::string::npos || dot == std::string::npos || dot > close || dot == 1 || close - dot - 1 != 6)
    return false;
  long long sec = 0, usec = 0;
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
    usec = usec * 10 + (line[i] - '0');
  }
  if (close + 1 >= line.size() || line[close + 1] != ' ')
    return false;
  const size_t sp = line.find(' ', close + 2);
  if (sp == std::string::npos || sp == close + 2)
    return false;
  std::string text = line.substr(sp + 1);
  // candump -L may append nothing else; strip a trailing CR and spaces
  while (!text.empty() && (text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  Frame f;
  if (!parseFrame(text, f))
    return false;
  f.timestamp = std::chrono::seconds(sec) + std::chrono::microseconds(usec);
  entry.frame = f;
  entry.iface = line.substr(close + 2, sp - close - 2);
  return true;
}

void CandumpWriter::write(const Frame& frame)
{
  Frame f = frame;
  if (f.timestamp.count() == 0)
    f.timestamp = realtimeNow();
  out_ << formatCandumpLine(f, iface_) << '\n';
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
