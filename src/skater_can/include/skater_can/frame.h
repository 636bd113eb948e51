// A classic CAN frame as carried by every transport of skater_can: the same fields and the
// same can_id flag convention as Linux's `struct can_frame` (<linux/can.h>), plus a receive
// timestamp. Header-only; no OS dependency.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace skater_can
{
/// can_id flag: 29-bit extended frame format (same value as Linux CAN_EFF_FLAG).
constexpr uint32_t kEffFlag = 0x80000000U;
/// can_id flag: remote transmission request (CAN_RTR_FLAG).
constexpr uint32_t kRtrFlag = 0x40000000U;
/// can_id flag: error message frame (CAN_ERR_FLAG); the low bits are the error class.
constexpr uint32_t kErrFlag = 0x20000000U;
constexpr uint32_t kSffMask = 0x000007FFU;  ///< standard 11-bit identifier mask
constexpr uint32_t kEffMask = 0x1FFFFFFFU;  ///< extended 29-bit identifier mask
constexpr uint8_t kMaxDlc = 8;              ///< classic CAN payload limit

/// One classic CAN 2.0 frame.
struct Frame
{
  uint32_t id = 0;                ///< identifier plus kEffFlag/kRtrFlag/kErrFlag, as can_id
  uint8_t dlc = 0;                ///< payload length, 0..8 (a value > 8 is invalid)
  std::array<uint8_t, 8> data{};  ///< payload; bytes past dlc are zero by convention
  /// Receive time in ns since the Unix epoch (CLOCK_REALTIME; kernel SO_TIMESTAMPNS on
  /// SocketCAN and UDP); 0 when the transport has none or the frame was built locally.
  std::chrono::nanoseconds timestamp{ 0 };

  bool isExtended() const
  {
    return (id & kEffFlag) != 0;
  }
  bool isRemote() const
  {
    return (id & kRtrFlag) != 0;
  }
  bool isError() const
  {
    return (id & kErrFlag) != 0;
  }
  /// The bare identifier without flags (11 or 29 bits).
  uint32_t canId() const
  {
    return id & (isExtended() ? kEffMask : kSffMask);
  }
};

/// Equal id, dlc and first dlc payload bytes; the timestamp is ignored.
inline bool operator==(const Frame& a, const Frame& b)
{
  if (a.id != b.id || a.dlc != b.dlc)
    return false;
  for (uint8_t i = 0; i < a.dlc && i < kMaxDlc; ++i)
    if (a.data[i] != b.data[i])
      return false;
  return true;
}
inline bool operator!=(const Frame& a, const Frame& b)
{
  return !(a == b);
}

/// Formats a frame in can-utils' cansend/candump syntax: "100#0102AB", "12345678#..", "100#R".
std::string toString(const Frame& frame);

/// Parses can-utils' cansend syntax ("123#DEADBEEF", "1F334455#11.22", "123#R", 8 hex digits
/// = extended id unless the error flag is set, as in can-utils lib.c). Returns false and leaves
/// `frame` unchanged on malformed input (including more than 8 data bytes).
bool parseFrame(const std::string& text, Frame& frame);

/// Current CLOCK_REALTIME in ns since the epoch (the timestamp base of Frame::timestamp).
std::chrono::nanoseconds realtimeNow();

}  // namespace skater_can
