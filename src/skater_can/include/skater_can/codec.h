// Encoder/decoder for the interface box protocol (protocol.h, dbc/skater_box.dbc), sequence
// arithmetic with wrap-around, and free-joint encoder unwrapping. Real-time safe: no
// allocation, no exceptions in the Result-returning functions; decode never reads past
// Frame::data and leaves its output untouched on any error.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "skater_can/frame.h"
#include "skater_can/protocol.h"

namespace skater_can
{
/// What went wrong in encode/decode/sequence checks.
enum class ErrorCode : uint8_t
{
  kOk = 0,
  kUnknownId,        ///< identifier not in the protocol (value = id)
  kBadFrameType,     ///< extended, remote or error frame where a data frame was expected
  kWrongDlc,         ///< value = dlc received, min = max = dlc required
  kReservedBit,      ///< value = index (0..63, LSB of byte 0 = 0) of a set reserved bit
  kOutOfRange,       ///< value outside [min, max] for `field`
  kVersionMismatch,  ///< Heartbeat protocol version != kProtocolVersion
  kCounterJump,      ///< seq skipped ahead: value = seq, min = max = expected seq
  kRepeated,         ///< seq equals the last accepted one
  kOutOfOrder,       ///< seq is behind the last accepted one
};

/// Name of an ErrorCode, e.g. "wrong DLC".
const char* toString(ErrorCode code);

/// Outcome of an encode, decode or sequence check, naming the field, bad value and limits.
struct Result
{
  ErrorCode code = ErrorCode::kOk;
  const char* field = "";  ///< signal or frame property concerned (static string)
  int64_t value = 0;       ///< the offending value
  int64_t min = 0;         ///< allowed minimum (or expected value)
  int64_t max = 0;         ///< allowed maximum (or expected value)

  bool ok() const
  {
    return code == ErrorCode::kOk;
  }
  /// Human-readable, e.g. "out of range: CommandFrame.setpoint[0] = 3000, allowed [-2047, 2047]".
  /// Allocates; not for the real-time loop.
  std::string message() const;
};
using DecodeError = Result;

/// Thrown by the throwing encode() overloads; what() = Result::message().
class CodecError : public std::invalid_argument
{
public:
  explicit CodecError(const Result& result) : std::invalid_argument(result.message()), result_(result)
  {
  }
  const Result& result() const
  {
    return result_;
  }

private:
  Result result_;
};

/// Which protocol message an identifier carries.
enum class MessageKind : uint8_t
{
  kUnknown,
  kEmergency,
  kCommand,
  kSensor,
  kHeartbeat,
};
/// Kind of a frame's identifier (kUnknown for extended/remote/error frames too).
MessageKind kindOf(const Frame& frame);

/// Encodes `in` into `out` after range checks. On error `out` is unchanged.
Result encode(const CommandFrame& in, Frame& out) noexcept;
Result encode(const SensorFrame& in, Frame& out) noexcept;
Result encode(const Heartbeat& in, Frame& out) noexcept;
Result encode(const Emergency& in, Frame& out) noexcept;

/// Encodes or throws CodecError naming the bad field, value and range.
/// @throw CodecError when a field is out of range.
Frame encode(const CommandFrame& in);
Frame encode(const SensorFrame& in);
Frame encode(const Heartbeat& in);
Frame encode(const Emergency& in);

/// Decodes `in`; checks frame type, id, DLC, reserved bits, ranges (in that order).
/// On error `out` is unchanged.
Result decode(const Frame& in, CommandFrame& out) noexcept;
Result decode(const Frame& in, SensorFrame& out) noexcept;
Result decode(const Frame& in, Heartbeat& out) noexcept;
Result decode(const Frame& in, Emergency& out) noexcept;

/// Signed distance from sequence number `from` to `to` modulo 256, in [-128, 127]:
/// seqDiff(255, 1) == 2, seqDiff(1, 255) == -2.
constexpr int seqDiff(uint8_t from, uint8_t to)
{
  return static_cast<int>(static_cast<int8_t>(static_cast<uint8_t>(to - from)));
}
/// Next sequence number (wraps 255 -> 0).
constexpr uint8_t seqNext(uint8_t seq)
{
  return static_cast<uint8_t>(seq + 1U);
}

/// Classifies a stream of 8-bit sequence numbers (command seq, sensor seq_echo,
/// heartbeat/emergency counters) with the rules of doc/protocol.md:
/// next (+1) accepted; jump (+2..+127) accepted with kCounterJump; repeat (0) rejected with
/// kRepeated; behind (-128..-1) rejected with kOutOfOrder. The first value after construction
/// or reset() is accepted as is (resynchronisation).
class SequenceTracker
{
public:
  /// Checks `seq` against the last accepted value and, if accepted (ok() or kCounterJump),
  /// makes it the new last value. kCounterJump's min/max hold the expected seq.
  Result check(uint8_t seq) noexcept;
  /// Forgets the history: the next check() accepts anything.
  void reset() noexcept
  {
    valid_ = false;
  }
  /// Largest forward jump accepted as kCounterJump, [2, 127] (default 127); a seq further
  /// ahead is kOutOfOrder (protocol 2: the box bounds it by its watchdog, doc/protocol.md).
  void setMaxJump(int d) noexcept
  {
    max_jump_ = d < 2 ? 2 : (d > 127 ? 127 : d);
  }
  int maxJump() const
  {
    return max_jump_;
  }
  bool valid() const
  {
    return valid_;
  }
  uint8_t last() const
  {
    return last_;
  }
  /// Frames missed in the last kCounterJump (seqDiff - 1), 0 otherwise.
  int lastGap() const
  {
    return last_gap_;
  }

private:
  bool valid_ = false;
  uint8_t last_ = 0;
  int last_gap_ = 0;
  int max_jump_ = 127;
};

/// Unwraps the 16-bit free-joint encoder count into a continuous 64-bit count. Correct as long
/// as the true motion between two accepted samples is below 2^15 counts in magnitude.
class EncoderUnwrapper
{
public:
  /// Feeds a raw count; returns the continuous count. The first sample maps to itself
  /// (so the continuous count starts in [0, 65535]).
  int64_t update(uint16_t raw) noexcept;
  /// Continuous count after the last update() (0 before any).
  int64_t count() const
  {
    return count_;
  }
  void reset() noexcept
  {
    valid_ = false;
    count_ = 0;
  }

private:
  bool valid_ = false;
  uint16_t last_ = 0;
  int64_t count_ = 0;
};

}  // namespace skater_can
