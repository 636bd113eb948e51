// DBC-name view of the codec (see signals.h).
#include "skater_can/signals.h"

#include <set>

namespace skater_can
{
namespace
{
Result missing(const char* name)
{
  return Result{ ErrorCode::kOutOfRange, name, 0, 0, 0 };
}

/// Checks that `signals` has exactly the names in `names`; stores the first offender in `bad`.
bool sameNames(const SignalMap& signals, const std::set<std::string>& names, std::string& bad)
{
  for (const auto& n : names)
    if (!signals.count(n))
    {
      bad = n;
      return false;
    }
  for (const auto& kv : signals)
    if (!names.count(kv.first))
    {
      bad = kv.first;
      return false;
    }
  return true;
}

thread_local std::string g_bad_name;  // keeps Result::field valid after return

/// Raw values must fit the signal's bit width before the typed range checks of encode().
Result width(const SignalMap& s, const char* name, int64_t min, int64_t max)
{
  const int64_t v = s.at(name);
  if (v < min || v > max)
    return Result{ ErrorCode::kOutOfRange, name, v, min, max };
  return Result{};
}

#define SKATER_CAN_WIDTH(name, min, max)                                                                               \
  do                                                                                                                   \
  {                                                                                                                    \
    const Result w = width(s, name, min, max);                                                                         \
    if (!w.ok())                                                                                                       \
      return w;                                                                                                        \
  } while (0)
}  // namespace

std::string messageName(const Frame& frame)
{
  switch (kindOf(frame))
  {
    case MessageKind::kCommand:
      return "Command";
    case MessageKind::kSensor:
      return "Sensor";
    case MessageKind::kHeartbeat:
      return "Heartbeat";
    case MessageKind::kEmergency:
      return "Emergency";
    case MessageKind::kUnknown:
      break;
  }
  return "";
}

Result toSignals(const Frame& frame, std::string& message, SignalMap& s)
{
  Result r;
  s.clear();
  message = messageName(frame);
  switch (kindOf(frame))
  {
    case MessageKind::kCommand:
    {
      CommandFrame c;
      r = decode(frame, c);
      if (r.ok())
        s = { { "Seq", c.seq },       { "Setpoint1", c.setpoint[0] }, { "Setpoint2", c.setpoint[1] },
              { "Enable", c.enable }, { "Estop", c.estop },           { "ClearFault", c.clear_fault } };
      break;
    }
    case MessageKind::kSensor:
    {
      SensorFrame m;
      r = decode(frame, m);
      if (r.ok())
        s = { { "SeqEcho", m.seq_echo },
              { "Pot1", m.pot[0] },
              { "Pot2", m.pot[1] },
              { "Encoder", m.encoder },
              { "MotorsEnabled", m.motors_enabled },
              { "FaultLatched", m.fault_latched },
              { "EstopActive", m.estop_active },
              { "SeqAnomaly", m.seq_anomaly },
              { "PowerUp", m.power_up } };
      break;
    }
    case MessageKind::kHeartbeat:
    {
      Heartbeat h;
      r = decode(frame, h);
      if (r.ok())
        s = { { "ProtocolVersion", h.protocol_version },
              { "Counter", h.counter },
              { "FaultFlags", h.fault_flags },
              { "WatchdogTimeout", h.watchdog_100us },
              { "BoxState", static_cast<int64_t>(h.state) },
              { "BadFrames", h.bad_frames } };
      break;
    }
    case MessageKind::kEmergency:
    {
      Emergency e;
      r = decode(frame, e);
      if (r.ok())
        s = { { "FaultCode", static_cast<int64_t>(e.code) },
              { "FaultFlags", e.fault_flags },
              { "Counter", e.counter } };
      break;
    }
    case MessageKind::kUnknown:
    {
      CommandFrame dummy;
      r = decode(frame, dummy);  // yields the typed frame-type / unknown-id error
      break;
    }
  }
  return r;
}

Result fromSignals(const std::string& message, const SignalMap& s, Frame& frame)
{
  std::string bad;
  if (message == "Command")
  {
    if (!sameNames(s, { "Seq", "Setpoint1", "Setpoint2", "Enable", "Estop", "ClearFault" }, bad))
      return missing((g_bad_name = bad).c_str());
    SKATER_CAN_WIDTH("Seq", 0, 255);
    SKATER_CAN_WIDTH("Setpoint1", -2048, 2047);
    SKATER_CAN_WIDTH("Setpoint2", -2048, 2047);
    SKATER_CAN_WIDTH("Enable", 0, 1);
    SKATER_CAN_WIDTH("Estop", 0, 1);
    SKATER_CAN_WIDTH("ClearFault", 0, 1);
    CommandFrame c;
    c.seq = static_cast<uint8_t>(s.at("Seq"));
    c.setpoint[0] = static_cast<int16_t>(s.at("Setpoint1"));
    c.setpoint[1] = static_cast<int16_t>(s.at("Setpoint2"));
    c.enable = s.at("Enable") != 0;
    c.estop = s.at("Estop") != 0;
    c.clear_fault = s.at("ClearFault") != 0;
    return encode(c, frame);
  }
  if (message == "Sensor")
  {
    if (!sameNames(s,
                   { "SeqEcho", "Pot1", "Pot2", "Encoder", "MotorsEnabled", "FaultLatched", "EstopActive", "SeqAnomaly",
                     "PowerUp" },
                   bad))
      return missing((g_bad_name = bad).c_str());
    SKATER_CAN_WIDTH("SeqEcho", 0, 255);
    SKATER_CAN_WIDTH("Pot1", 0, 4095);
    SKATER_CAN_WIDTH("Pot2", 0, 4095);
    SKATER_CAN_WIDTH("Encoder", 0, 65535);
    for (const char* b : { "MotorsEnabled", "FaultLatched", "EstopActive", "SeqAnomaly", "PowerUp" })
      SKATER_CAN_WIDTH(b, 0, 1);
    SensorFrame m;
    m.seq_echo = static_cast<uint8_t>(s.at("SeqEcho"));
    m.pot[0] = static_cast<uint16_t>(s.at("Pot1"));
    m.pot[1] = static_cast<uint16_t>(s.at("Pot2"));
    m.encoder = static_cast<uint16_t>(s.at("Encoder"));
    m.motors_enabled = s.at("MotorsEnabled") != 0;
    m.fault_latched = s.at("FaultLatched") != 0;
    m.estop_active = s.at("EstopActive") != 0;
    m.seq_anomaly = s.at("SeqAnomaly") != 0;
    m.power_up = s.at("PowerUp") != 0;
    return encode(m, frame);
  }
  if (message == "Heartbeat")
  {
    if (!sameNames(s, { "ProtocolVersion", "Counter", "FaultFlags", "WatchdogTimeout", "BoxState", "BadFrames" }, bad))
      return missing((g_bad_name = bad).c_str());
    SKATER_CAN_WIDTH("ProtocolVersion", 0, 255);
    SKATER_CAN_WIDTH("Counter", 0, 255);
    SKATER_CAN_WIDTH("FaultFlags", 0, 65535);
    SKATER_CAN_WIDTH("WatchdogTimeout", 0, 255);
    SKATER_CAN_WIDTH("BoxState", 0, 255);
    SKATER_CAN_WIDTH("BadFrames", 0, 65535);
    Heartbeat h;
    h.protocol_version = static_cast<uint8_t>(s.at("ProtocolVersion"));
    h.counter = static_cast<uint8_t>(s.at("Counter"));
    h.fault_flags = static_cast<uint16_t>(s.at("FaultFlags"));
    h.watchdog_100us = static_cast<uint8_t>(s.at("WatchdogTimeout"));
    h.state = static_cast<BoxState>(s.at("BoxState"));
    h.bad_frames = static_cast<uint16_t>(s.at("BadFrames"));
    return encode(h, frame);
  }
  if (message == "Emergency")
  {
    if (!sameNames(s, { "FaultCode", "FaultFlags", "Counter" }, bad))
      return missing((g_bad_name = bad).c_str());
    SKATER_CAN_WIDTH("FaultCode", 0, 255);
    SKATER_CAN_WIDTH("FaultFlags", 0, 65535);
    SKATER_CAN_WIDTH("Counter", 0, 255);
    Emergency e;
    e.code = static_cast<FaultCode>(s.at("FaultCode"));
    e.fault_flags = static_cast<uint16_t>(s.at("FaultFlags"));
    e.counter = static_cast<uint8_t>(s.at("Counter"));
    return encode(e, frame);
  }
  return Result{ ErrorCode::kUnknownId, "message", 0, 0, 0 };
}
#undef SKATER_CAN_WIDTH

}  // namespace skater_can
