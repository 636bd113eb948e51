// Text form of frames in can-utils' cansend/candump syntax, and the realtime clock.
#include "skater_can/frame.h"

#include <cctype>
#include <cstdio>
#include <ctime>

namespace skater_can
{
namespace
{
int hexValue(char c)
{
  if (c >= '0' && c <= '9')
    return c - '0';
  if (c >= 'a' && c <= 'f')
    return c - 'a' + 10;
  if (c >= 'A' && c <= 'F')
    return c - 'A' + 10;
  return -1;
}
}  // namespace

std::string toString(const Frame& frame)
{
  char buf[64];
  int n = 0;
  if (frame.isExtended() || frame.isError())
    n = std::snprintf(buf, sizeof buf, "%08X#", frame.id & (kEffMask | kErrFlag));
  else
    n = std::snprintf(buf, sizeof buf, "%03X#", frame.id & kSffMask);
  std::string s(buf, static_cast<size_t>(n));
  if (frame.isRemote())
  {
    s += 'R';  // can-utils: "R" plus the requested length digit when non-zero
    if (frame.dlc > 0 && frame.dlc <= kMaxDlc)
      s += static_cast<char>('0' + frame.dlc);
    return s;
  }
  for (uint8_t i = 0; i < frame.dlc && i < kMaxDlc; ++i)
  {
    std::snprintf(buf, sizeof buf, "%02X", frame.data[i]);
    s += buf;
  }
  return s;
}

bool parseFrame(const std::string& text, Frame& frame)
{
  const size_t hash = text.find('#');
  if (hash != 3 && hash != 8)
    return false;
  uint32_t id = 0;
  for (size_t i = 0; i < hash; ++i)
  {
    const int v = hexValue(text[i]);
    if (v < 0)
      return false;
    id = (id << 4) | static_cast<uint32_t>(v);
  }
  Frame f;
  if (hash == 3)
  {
    if (id > kSffMask)
      return false;
    f.id = id;
  }
  else
  {
    // As can-utils: 8 digits = extended frame, unless it is an error frame (CAN_ERR_FLAG);
    // other flag bits in the text are dropped.
    f.id = (id & kErrFlag) ? (id & (kErrFlag | kEffMask)) : ((id & kEffMask) | kEffFlag);
  }
  size_t i = hash + 1;
  if (i < text.size() && (text[i] == 'R' || text[i] == 'r'))
  {
    f.id |= kRtrFlag;
    if (i + 1 < text.size())  // optional RTR length digit
    {
      const int v = hexValue(text[i + 1]);
      if (v < 0 || v > kMaxDlc || i + 2 != text.size())
        return false;
      f.dlc = static_cast<uint8_t>(v);
    }
    frame = f;
    return true;
  }
  while (i < text.size())
  {
    if (text[i] == '.')
    {
      ++i;
      continue;
    }
    if (i + 1 >= text.size() || f.dlc >= kMaxDlc)
      return false;
    const int hi = hexValue(text[i]);
    const int lo = hexValue(text[i + 1]);
    if (hi < 0 || lo < 0)
      return false;
    f.data[f.dlc++] = static_cast<uint8_t>(hi * 16 + lo);
    i += 2;
  }
  frame = f;
  return true;
}

std::chrono::nanoseconds realtimeNow()
{
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

}  // namespace skater_can
