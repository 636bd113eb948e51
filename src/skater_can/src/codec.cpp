// Bit-exact encode/decode of the box protocol. Layout (Intel byte order, bit 0 = LSB of
// data[0]) exactly as in dbc/skater_box.dbc; every frame is packed into a 64-bit word.
#include "skater_can/codec.h"

#include <sstream>

namespace skater_can
{
namespace
{
uint64_t load(const Frame& f)
{
  uint64_t raw = 0;
  const uint8_t n = f.dlc <= kMaxDlc ? f.dlc : kMaxDlc;
  for (uint8_t i = 0; i < n; ++i)
    raw |= static_cast<uint64_t>(f.data[i]) << (8U * i);
  return raw;
}

Frame store(uint32_t id, uint8_t dlc, uint64_t raw)
{
  Frame f;
  f.id = id;
  f.dlc = dlc;
  for (uint8_t i = 0; i < dlc; ++i)
    f.data[i] = static_cast<uint8_t>(raw >> (8U * i));
  return f;
}

constexpr uint64_t bits(uint64_t raw, unsigned start, unsigned len)
{
  return (raw >> start) & ((1ULL << len) - 1ULL);
}
constexpr uint64_t put(uint64_t value, unsigned start, unsigned len)
{
  return (value & ((1ULL << len) - 1ULL)) << start;
}
constexpr int64_t signExtend(uint64_t v, unsigned len)
{
  const uint64_t sign = 1ULL << (len - 1U);
  return static_cast<int64_t>((v ^ sign)) - static_cast<int64_t>(sign);
}

Result fail(ErrorCode code, const char* field, int64_t value, int64_t min, int64_t max)
{
  return Result{ code, field, value, min, max };
}

Result range(const char* field, int64_t value, int64_t min, int64_t max)
{
  if (value < min || value > max)
    return fail(ErrorCode::kOutOfRange, field, value, min, max);
  return Result{};
}

/// Frame type, id, DLC and reserved-bit checks shared by all decoders.
Result checkFrame(const Frame& in, uint32_t id, uint8_t dlc, uint64_t used_mask)
{
  if (in.isExtended() || in.isRemote() || in.isError())
    return fail(ErrorCode::kBadFrameType, "frame type", in.id, id, id);
  if (in.id != id)
    return fail(ErrorCode::kUnknownId, "id", in.id, id, id);
  if (in.dlc != dlc)
    return fail(ErrorCode::kWrongDlc, "dlc", in.dlc, dlc, dlc);
  const uint64_t frame_mask = dlc >= 8 ? ~0ULL : ((1ULL << (8U * dlc)) - 1ULL);
  const uint64_t reserved = load(in) & frame_mask & ~used_mask;
  if (reserved != 0)
  {
    int bit = 0;
    while (((reserved >> bit) & 1ULL) == 0)
      ++bit;
    return fail(ErrorCode::kReservedBit, "reserved bit", bit, 0, 0);
  }
  return Result{};
}

// Used-bit masks (1 = belongs to a signal).
constexpr uint64_t kCommandUsed = (1ULL << 35) - 1ULL;                          // bits 0..34
constexpr uint64_t kSensorUsed = (1ULL << 53) - 1ULL;                           // bits 0..52
constexpr uint64_t kHeartbeatUsed = ~(put(0x1F, 27, 5) | put(0xF, 44, 4));      // 27..31, 44..47 reserved
constexpr uint64_t kEmergencyUsed = ((1ULL << 32) - 1ULL) & ~put(0x1F, 19, 5);  // 19..23 reserved

template <typename T>
Frame encodeOrThrow(const T& in)
{
  Frame f;
  const Result r = encode(in, f);
  if (!r.ok())
    throw CodecError(r);
  return f;
}
}  // namespace

const char* toString(ErrorCode code)
{
  switch (code)
  {
    case ErrorCode::kOk:
      return "ok";
    case ErrorCode::kUnknownId:
      return "unknown id";
    case ErrorCode::kBadFrameType:
      return "not a standard data frame";
    case ErrorCode::kWrongDlc:
      return "wrong DLC";
    case ErrorCode::kReservedBit:
      return "reserved bit set";
    case ErrorCode::kOutOfRange:
      return "out of range";
    case ErrorCode::kVersionMismatch:
      return "protocol version mismatch";
    case ErrorCode::kCounterJump:
      return "counter jump";
    case ErrorCode::kRepeated:
      return "repeated counter";
    case ErrorCode::kOutOfOrder:
      return "out-of-order counter";
  }
  return "invalid error code";
}

std::string Result::message() const
{
  std::ostringstream os;
  os << toString(code);
  switch (code)
  {
    case ErrorCode::kOk:
      break;
    case ErrorCode::kUnknownId:
    case ErrorCode::kBadFrameType:
      os << ": " << field << " 0x" << std::hex << value << " is not a protocol data frame";
      break;
    case ErrorCode::kReservedBit:
      os << ": bit " << value << " of the payload must be 0";
      break;
    case ErrorCode::kWrongDlc:
    case ErrorCode::kVersionMismatch:
    case ErrorCode::kCounterJump:
    case ErrorCode::kRepeated:
    case ErrorCode::kOutOfOrder:
      os << ": " << field << " = " << value << ", expected " << min;
      break;
    case ErrorCode::kOutOfRange:
      os << ": " << field << " = " << value << ", allowed [" << min << ", " << max << "]";
      break;
  }
  return os.str();
}

MessageKind kindOf(const Frame& frame)
{
  if (frame.isExtended() || frame.isRemote() || frame.isError())
    return MessageKind::kUnknown;
  switch (frame.id)
  {
    case kEmergencyId:
      return MessageKind::kEmergency;
    case kCommandId:
      return MessageKind::kCommand;
    case kSensorId:
      return MessageKind::kSensor;
    case kHeartbeatId:
      return MessageKind::kHeartbeat;
    default:
      return MessageKind::kUnknown;
  }
}

// ---- CommandFrame: Seq 0|8, Setpoint1 8|12 signed, Setpoint2 20|12 signed, Enable 32,
//      Estop 33, ClearFault 34, reserved 35..39.
Result encode(const CommandFrame& in, Frame& out) noexcept
{
  Result r = range("CommandFrame.setpoint[0]", in.setpoint[0], kSetpointMin, kSetpointMax);
  if (r.ok())
    r = range("CommandFrame.setpoint[1]", in.setpoint[1], kSetpointMin, kSetpointMax);
  if (!r.ok())
    return r;
  const uint64_t raw = put(in.seq, 0, 8) | put(static_cast<uint64_t>(in.setpoint[0]), 8, 12) |
                       put(static_cast<uint64_t>(in.setpoint[1]), 20, 12) | put(in.enable, 32, 1) |
                       put(in.estop, 33, 1) | put(in.clear_fault, 34, 1);
  out = store(kCommandId, kCommandDlc, raw);
  return r;
}

Result decode(const Frame& in, CommandFrame& out) noexcept
{
  Result r = checkFrame(in, kCommandId, kCommandDlc, kCommandUsed);
  if (!r.ok())
    return r;
  const uint64_t raw = load(in);
  CommandFrame c;
  c.seq = static_cast<uint8_t>(bits(raw, 0, 8));
  c.setpoint[0] = static_cast<int16_t>(signExtend(bits(raw, 8, 12), 12));
  c.setpoint[1] = static_cast<int16_t>(signExtend(bits(raw, 20, 12), 12));
  c.enable = bits(raw, 32, 1) != 0;
  c.estop = bits(raw, 33, 1) != 0;
  c.clear_fault = bits(raw, 34, 1) != 0;
  r = range("CommandFrame.setpoint[0]", c.setpoint[0], kSetpointMin, kSetpointMax);
  if (r.ok())
    r = range("CommandFrame.setpoint[1]", c.setpoint[1], kSetpointMin, kSetpointMax);
  if (r.ok())
    out = c;
  return r;
}

// ---- SensorFrame: SeqEcho 0|8, Pot1 8|12, Pot2 20|12, Encoder 32|16, MotorsEnabled 48,
//      FaultLatched 49, EstopActive 50, SeqAnomaly 51, PowerUp 52 (v2), reserved 53..55.
Result encode(const SensorFrame& in, Frame& out) noexcept
{
  Result r = range("SensorFrame.pot[0]", in.pot[0], 0, kAdcMax);
  if (r.ok())
    r = range("SensorFrame.pot[1]", in.pot[1], 0, kAdcMax);
  if (!r.ok())
    return r;
  const uint64_t raw = put(in.seq_echo, 0, 8) | put(in.pot[0], 8, 12) | put(in.pot[1], 20, 12) |
                       put(in.encoder, 32, 16) | put(in.motors_enabled, 48, 1) | put(in.fault_latched, 49, 1) |
                       put(in.estop_active, 50, 1) | put(in.seq_anomaly, 51, 1) | put(in.power_up, 52, 1);
  out = store(kSensorId, kSensorDlc, raw);
  return r;
}

Result decode(const Frame& in, SensorFrame& out) noexcept
{
  const Result r = checkFrame(in, kSensorId, kSensorDlc, kSensorUsed);
  if (!r.ok())
    return r;
  const uint64_t raw = load(in);
  SensorFrame s;
  s.seq_echo = static_cast<uint8_t>(bits(raw, 0, 8));
  s.pot[0] = static_cast<uint16_t>(bits(raw, 8, 12));
  s.pot[1] = static_cast<uint16_t>(bits(raw, 20, 12));
  s.encoder = static_cast<uint16_t>(bits(raw, 32, 16));
  s.motors_enabled = bits(raw, 48, 1) != 0;
  s.fault_latched = bits(raw, 49, 1) != 0;
  s.estop_active = bits(raw, 50, 1) != 0;
  s.seq_anomaly = bits(raw, 51, 1) != 0;
  s.power_up = bits(raw, 52, 1) != 0;
  out = s;  // every 12-bit pot value is in range
  return r;
}

// ---- Heartbeat: ProtocolVersion 0|8, Counter 8|8, FaultFlags 16|11, reserved 27..31,
//      WatchdogTimeout 32|8 (0.1 ms), BoxState 40|4, reserved 44..47, BadFrames 48|16.
Result encode(const Heartbeat& in, Frame& out) noexcept
{
  Result r = range("Heartbeat.protocol_version", in.protocol_version, kProtocolVersion, kProtocolVersion);
  if (r.ok())
    r = range("Heartbeat.fault_flags", in.fault_flags, 0, fault::kDefinedMask);
  if (r.ok())
    r = range("Heartbeat.watchdog_100us", in.watchdog_100us, kWatchdogMin100us, kWatchdogMax100us);
  if (r.ok())
    r = range("Heartbeat.state", static_cast<uint8_t>(in.state), 0, kBoxStateMax);
  if (!r.ok())
    return r;
  const uint64_t raw = put(in.protocol_version, 0, 8) | put(in.counter, 8, 8) | put(in.fault_flags, 16, 11) |
                       put(in.watchdog_100us, 32, 8) | put(static_cast<uint8_t>(in.state), 40, 4) |
                       put(in.bad_frames, 48, 16);
  out = store(kHeartbeatId, kHeartbeatDlc, raw);
  return r;
}

Result decode(const Frame& in, Heartbeat& out) noexcept
{
  Result r = checkFrame(in, kHeartbeatId, kHeartbeatDlc, kHeartbeatUsed);
  if (!r.ok())
    return r;
  const uint64_t raw = load(in);
  Heartbeat h;
  h.protocol_version = static_cast<uint8_t>(bits(raw, 0, 8));
  h.counter = static_cast<uint8_t>(bits(raw, 8, 8));
  h.fault_flags = static_cast<uint16_t>(bits(raw, 16, 11));
  h.watchdog_100us = static_cast<uint8_t>(bits(raw, 32, 8));
  const auto state = static_cast<uint8_t>(bits(raw, 40, 4));
  h.bad_frames = static_cast<uint16_t>(bits(raw, 48, 16));
  if (h.protocol_version != kProtocolVersion)
    return fail(ErrorCode::kVersionMismatch, "Heartbeat.protocol_version", h.protocol_version, kProtocolVersion,
                kProtocolVersion);
  r = range("Heartbeat.watchdog_100us", h.watchdog_100us, kWatchdogMin100us, kWatchdogMax100us);
  if (r.ok())
    r = range("Heartbeat.state", state, 0, kBoxStateMax);
  if (!r.ok())
    return r;
  h.state = static_cast<BoxState>(state);
  out = h;
  return r;
}

// ---- Emergency: FaultCode 0|8, FaultFlags 8|11, reserved 19..23, Counter 24|8.
Result encode(const Emergency& in, Frame& out) noexcept
{
  Result r = range("Emergency.code", static_cast<uint8_t>(in.code), 0, kFaultCodeMax);
  if (r.ok())
    r = range("Emergency.fault_flags", in.fault_flags, 0, fault::kDefinedMask);
  if (!r.ok())
    return r;
  const uint64_t raw = put(static_cast<uint8_t>(in.code), 0, 8) | put(in.fault_flags, 8, 11) | put(in.counter, 24, 8);
  out = store(kEmergencyId, kEmergencyDlc, raw);
  return r;
}

Result decode(const Frame& in, Emergency& out) noexcept
{
  Result r = checkFrame(in, kEmergencyId, kEmergencyDlc, kEmergencyUsed);
  if (!r.ok())
    return r;
  const uint64_t raw = load(in);
  const auto code = static_cast<uint8_t>(bits(raw, 0, 8));
  r = range("Emergency.code", code, 0, kFaultCodeMax);
  if (!r.ok())
    return r;
  Emergency e;
  e.code = static_cast<FaultCode>(code);
  e.fault_flags = static_cast<uint16_t>(bits(raw, 8, 11));
  e.counter = static_cast<uint8_t>(bits(raw, 24, 8));
  out = e;
  return r;
}

Frame encode(const CommandFrame& in)
{
  return encodeOrThrow(in);
}
Frame encode(const SensorFrame& in)
{
  return encodeOrThrow(in);
}
Frame encode(const Heartbeat& in)
{
  return encodeOrThrow(in);
}
Frame encode(const Emergency& in)
{
  return encodeOrThrow(in);
}

Result SequenceTracker::check(uint8_t seq) noexcept
{
  last_gap_ = 0;
  if (!valid_)
  {
    valid_ = true;
    last_ = seq;
    return Result{};
  }
  const int d = seqDiff(last_, seq);
  const uint8_t expected = seqNext(last_);
  if (d == 1)
  {
    last_ = seq;
    return Result{};
  }
  if (d == 0)
    return fail(ErrorCode::kRepeated, "seq", seq, expected, expected);
  if (d < 0 || d > max_jump_)
    return fail(ErrorCode::kOutOfOrder, "seq", seq, expected, expected);
  last_gap_ = d - 1;
  last_ = seq;
  return fail(ErrorCode::kCounterJump, "seq", seq, expected, expected);
}

int64_t EncoderUnwrapper::update(uint16_t raw) noexcept
{
  if (!valid_)
  {
    valid_ = true;
    count_ = raw;
  }
  else
  {
    count_ += static_cast<int16_t>(static_cast<uint16_t>(raw - last_));
  }
  last_ = raw;
  return count_;
}

}  // namespace skater_can
