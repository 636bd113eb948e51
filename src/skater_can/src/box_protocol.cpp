// BoxProtocol and DriverLink: the rules of doc/protocol.md, executable (see box_protocol.h).
#include "skater_can/box_protocol.h"

#include <stdexcept>
#include <string>

namespace skater_can
{
namespace
{
long long ms(std::chrono::nanoseconds t)
{
  return std::chrono::duration_cast<std::chrono::milliseconds>(t).count();
}
}  // namespace

void BoxConfig::validate() const
{
  if (watchdog_100us < kWatchdogMin100us || watchdog_100us > kWatchdogMax100us)
    throw std::invalid_argument("box config watchdog_100us = " + std::to_string(watchdog_100us) + " outside [" +
                                std::to_string(kWatchdogMin100us) + ", " + std::to_string(kWatchdogMax100us) +
                                "] (0.1 ms units)");
  if (heartbeat_period < std::chrono::milliseconds(10) || heartbeat_period > std::chrono::seconds(1))
    throw std::invalid_argument("box config heartbeat_period = " + std::to_string(ms(heartbeat_period)) +
                                " ms outside [10, 1000] ms");
  if (emergency_inhibit < std::chrono::milliseconds(kEmergencyInhibitMs))
    throw std::invalid_argument("box config emergency_inhibit = " + std::to_string(ms(emergency_inhibit)) +
                                " ms below " + std::to_string(kEmergencyInhibitMs) + " ms (bus-load budget)");
}

FaultCode faultCodeOf(uint16_t f)
{
  if (f & fault::kWatchdog)
    return FaultCode::kWatchdog;
  if (f & fault::kEstopCommand)
    return FaultCode::kEstopCommand;
  if (f & fault::kEstopButton)
    return FaultCode::kEstopButton;
  if (f & (fault::kOvercurrent1 | fault::kOvercurrent2))
    return FaultCode::kOvercurrent;
  if (f & (fault::kPotRange1 | fault::kPotRange2))
    return FaultCode::kPotRange;
  if (f & fault::kEncoder)
    return FaultCode::kEncoder;
  if (f & fault::kBadFrame)
    return FaultCode::kBadFrame;
  if (f & fault::kBusError)
    return FaultCode::kBusError;
  return FaultCode::kCleared;
}

BoxProtocol::BoxProtocol(const BoxConfig& config)
  : config_(config), watchdog_(std::chrono::microseconds(100 * config.watchdog_100us))
{
  config_.validate();
  // rule 4, protocol 2: a jump is plausible only while the watchdog has not expired, i.e. at
  // most watchdog / period commands lost; a seq further ahead is a replay or a stranger's
  seq_.setMaxJump(int(config_.watchdog_100us) * 100 / int(kCommandPeriodUs) + 1);
}

void BoxProtocol::motorsOff()
{
  setpoint_ = { { 0, 0 } };
}

void BoxProtocol::latch(uint16_t faults)
{
  const uint16_t fresh = static_cast<uint16_t>(faults & kLatchingFaults & ~latched_);
  if (!fresh)
    return;
  latched_ = static_cast<uint16_t>(latched_ | fresh);
  state_ = BoxState::kFault;
  motorsOff();
  if (!emergency_pending_ || emergency_code_ == FaultCode::kCleared)
    emergency_code_ = faultCodeOf(fresh);
  emergency_pending_ = true;
}

bool BoxProtocol::onFrame(const Frame& in, std::chrono::nanoseconds now, const BoxSample& sample, Frame& answer)
{
  if (in.canId() != kCommandId || in.isError())
    return false;  // not for the box
  CommandFrame c;
  if (!decode(in, c).ok())
  {
    ++bad_frames_;
    info_ = static_cast<uint16_t>(info_ | fault::kBadFrame);
    return false;
  }
  if (armed_ && now - last_valid_ > watchdog_)
  {  // the watchdog expired before this (late) command; poll() was not called in time
    latch(fault::kWatchdog);
    seq_.reset();
    armed_ = false;
  }
  const Result r = seq_.check(c.seq);
  if (r.code == ErrorCode::kRepeated || r.code == ErrorCode::kOutOfOrder)
  {
    ++bad_frames_;
    info_ = static_cast<uint16_t>(info_ | fault::kSequence);
    return false;
  }
  armed_ = true;
  last_valid_ = now;
  info_ = 0;
  latch(sample.hw_faults);
  if (c.estop)
    latch(fault::kEstopCommand);
  if (c.clear_fault && !c.enable)
    power_up_ = false;  // the driver acknowledged this power-up
  if (c.clear_fault && !c.enable && latched_ != 0)
  {
    uint16_t keep = static_cast<uint16_t>(latched_ & sample.hw_faults);  // causes still present
    if (c.estop)
      keep = static_cast<uint16_t>(keep | fault::kEstopCommand);
    if (keep != latched_)
    {
      latched_ = keep;
      if (latched_ == 0)
      {
        emergency_pending_ = true;
        emergency_code_ = FaultCode::kCleared;
      }
    }
  }
  if (latched_ != 0)
  {
    state_ = BoxState::kFault;
    motorsOff();
  }
  else if (power_up_)
  {
    state_ = BoxState::kInit;  // Enable ignored until the power-up is acknowledged
    motorsOff();
  }
  else if (c.enable)
  {
    state_ = BoxState::kEnabled;
    setpoint_ = c.setpoint;
  }
  else
  {
    state_ = BoxState::kDisabled;
    motorsOff();
  }
  SensorFrame s;
  s.seq_echo = c.seq;
  s.pot = { { sample.pot[0] > kAdcMax ? kAdcMax : sample.pot[0], sample.pot[1] > kAdcMax ? kAdcMax : sample.pot[1] } };
  s.encoder = sample.encoder;
  s.motors_enabled = amplifiersOn();
  s.fault_latched = latched_ != 0;
  s.estop_active = ((latched_ | sample.hw_faults) & (fault::kEstopCommand | fault::kEstopButton)) != 0;
  s.seq_anomaly = r.code == ErrorCode::kCounterJump;
  s.power_up = power_up_;
  encode(s, answer);  // cannot fail: every field is in range
  return true;
}

size_t BoxProtocol::poll(std::chrono::nanoseconds now, uint16_t hw_faults, std::array<Frame, 2>& out)
{
  size_t n = 0;
  latch(hw_faults);
  if (armed_ && now - last_valid_ > watchdog_)
  {
    latch(fault::kWatchdog);
    seq_.reset();  // the next command resynchronises
    armed_ = false;
  }
  if (emergency_pending_ && (!emergency_sent_once_ || now - last_emergency_ >= config_.emergency_inhibit))
  {
    Emergency e;
    e.code = emergency_code_;
    e.fault_flags = latched_;
    e.counter = emergency_counter_++;
    encode(e, out[n++]);
    emergency_pending_ = false;
    emergency_sent_once_ = true;
    last_emergency_ = now;
  }
  if (!heartbeat_started_)
  {
    heartbeat_started_ = true;
    next_heartbeat_ = now;
  }
  if (now >= next_heartbeat_)
  {
    Heartbeat h;
    h.counter = heartbeat_counter_++;
    h.fault_flags = faultFlags();
    h.watchdog_100us = config_.watchdog_100us;
    h.state = state_;
    h.bad_frames = bad_frames_;
    encode(h, out[n++]);
    next_heartbeat_ += config_.heartbeat_period;
    if (next_heartbeat_ <= now)  // fell behind (poll not called for a while): no burst
      next_heartbeat_ = now + config_.heartbeat_period;
  }
  return n;
}

// ------------------------------------------------------------------ DriverLink

void DriverLinkConfig::validate() const
{
  if (max_missed < 1 || max_missed > 1000)
    throw std::invalid_argument("driver link config max_missed = " + std::to_string(max_missed) +
                                " outside [1, 1000] cycles");
  if (heartbeat_timeout < std::chrono::milliseconds(150) || heartbeat_timeout > std::chrono::seconds(10))
    throw std::invalid_argument("driver link config heartbeat_timeout = " + std::to_string(ms(heartbeat_timeout)) +
                                " ms outside [150, 10000] ms");
  if (!(encoder_max_rate >= 0.0 && encoder_max_rate <= 1e7))
    throw std::invalid_argument("driver link config encoder_max_rate = " + std::to_string(encoder_max_rate) +
                                " counts/s outside [0, 1e7]");
  if (encoder_step_slack < 1 || encoder_step_slack > 1000)
    throw std::invalid_argument("driver link config encoder_step_slack = " + std::to_string(encoder_step_slack) +
                                " outside [1, 1000] counts");
}

DriverLink::DriverLink(const DriverLinkConfig& config) : config_(config)
{
  config_.validate();
}

Result DriverLink::makeCommand(const std::array<int16_t, 2>& setpoint, bool enable, bool estop, bool clear_fault,
                               std::chrono::nanoseconds now, Frame& out)
{
  CommandFrame c;
  c.seq = next_seq_;
  c.setpoint = setpoint;
  c.enable = enable;
  c.estop = estop;
  c.clear_fault = clear_fault;
  Frame f;
  Result r = encode(c, f);  // validates the caller's set-points even when they are overridden
  if (!r.ok())
    return r;
  if (!sent_any_)
    first_command_ = now;
  updateComm(now);
  if (!comm_ok_ || version_mismatch_ || box_reset_)
  {
    c.enable = false;
    c.setpoint = { { 0, 0 } };
    r = encode(c, f);
  }
  out = f;
  current_seq_ = next_seq_;
  next_seq_ = seqNext(next_seq_);
  sent_any_ = true;
  fresh_this_cycle_ = false;
  return r;
}

void DriverLink::freshSensor(const SensorFrame& s, std::chrono::nanoseconds now)
{
  fresh_this_cycle_ = true;
  sensor_ = s;
  have_last_echo_ = true;
  last_echo_ = s.seq_echo;
  missed_in_row_ = 0;
  ++counters_.fresh;
  if (s.seq_anomaly)
    ++counters_.box_seq_anomalies;
  // box identity: PowerUp after our acknowledgement = the box was power-cycled (protocol 2)
  bool rehome = false;
  if (s.power_up && acknowledged_ && !box_reset_)
  {
    box_reset_ = true;
    ++counters_.box_resets;
    rehome = true;  // its encoder counter restarted: the step is not motion
  }
  if (!s.power_up)
  {
    acknowledged_ = true;
    box_reset_ = false;
  }
  const int64_t before = encoder_count_;
  const int64_t unwrapped = encoder_.update(s.encoder) + encoder_offset_;
  if (have_fresh_time_ && !rehome && config_.encoder_max_rate > 0.0)
  {
    const double dt = std::chrono::duration<double>(now - last_fresh_).count();
    const double allowed = config_.encoder_max_rate * (dt > 0.0 ? dt : 0.0) + config_.encoder_step_slack;
    const double step = static_cast<double>(unwrapped - before);
    if (step > allowed || step < -allowed)
    {
      events_ = static_cast<uint16_t>(events_ | link_fault::kEncoderJump);
      ++counters_.encoder_jumps;
      rehome = true;
    }
  }
  if (rehome && have_fresh_time_)
  {
    encoder_offset_ += before - unwrapped;  // continue from the last plausible count
    rehomed_ += unwrapped - before;
    encoder_count_ = before;
  }
  else
  {
    encoder_count_ = unwrapped;
  }
  have_fresh_time_ = true;
  last_fresh_ = now;
  updateComm(now);
}

LinkEvent DriverLink::onFrame(const Frame& in, std::chrono::nanoseconds now)
{
  switch (kindOf(in))
  {
    case MessageKind::kSensor:
    {
      SensorFrame s;
      if (!decode(in, s).ok())
      {
        ++counters_.invalid;
        return LinkEvent::kInvalid;
      }
      const int behind = sent_any_ ? seqDiff(s.seq_echo, current_seq_) : -1;
      if (behind == 0 && !fresh_this_cycle_)
      {
        freshSensor(s, now);
        return LinkEvent::kFreshSensor;
      }
      if (have_last_echo_ && s.seq_echo == last_echo_)
      {
        ++counters_.repeated;
        return LinkEvent::kRepeatedSensor;
      }
      if (behind > 0 && behind <= 16)  // answers to one of the last 16 commands
      {
        ++counters_.late;
        return LinkEvent::kLateSensor;
      }
      ++counters_.foreign;
      return LinkEvent::kForeignSensor;
    }
    case MessageKind::kHeartbeat:
    {
      Heartbeat h;
      const Result r = decode(in, h);
      if (r.code == ErrorCode::kVersionMismatch)
      {
        if (!version_mismatch_)
          ++counters_.version_mismatches;
        version_mismatch_ = true;
        box_version_ = static_cast<uint8_t>(r.value);
        updateComm(now);
        return LinkEvent::kVersionMismatch;
      }
      if (!r.ok())
      {
        ++counters_.invalid;
        return LinkEvent::kInvalid;
      }
      version_mismatch_ = false;  // a heartbeat of our version: the box we expect
      box_version_ = h.protocol_version;
      heartbeat_ = h;
      heartbeat_seen_ = true;
      last_heartbeat_ = now;
      ++counters_.heartbeats;
      updateComm(now);
      return LinkEvent::kHeartbeat;
    }
    case MessageKind::kEmergency:
    {
      // details only: whether a fault is latched is the Sensor's word (a forged Emergency
      // cannot stop the rig, doc/protocol.md "Threat model")
      Emergency e;
      if (!decode(in, e).ok())
      {
        ++counters_.invalid;
        return LinkEvent::kInvalid;
      }
      emergency_ = e;
      ++counters_.emergencies;
      return LinkEvent::kEmergency;
    }
    case MessageKind::kCommand:
      // the driver never receives its own frames (SocketCAN without RECV_OWN_MSGS, UDP): a
      // Command on the bus is somebody else commanding the box
      events_ = static_cast<uint16_t>(events_ | link_fault::kForeignCommand);
      ++counters_.foreign_commands;
      return LinkEvent::kForeignCommand;
    case MessageKind::kUnknown:
      break;
  }
  return LinkEvent::kIgnored;
}

bool DriverLink::endCycle(std::chrono::nanoseconds now)
{
  if (sent_any_ && !fresh_this_cycle_)
  {
    ++counters_.missed;
    ++missed_in_row_;
  }
  updateComm(now);
  uint16_t f = events_;
  events_ = 0;
  if (sent_any_ && missed_in_row_ >= config_.max_missed)
    f |= link_fault::kMissedSensors;
  const std::chrono::nanoseconds since = heartbeat_seen_ ? now - last_heartbeat_ : now - first_command_;
  if (sent_any_ && since > config_.heartbeat_timeout)
    f |= link_fault::kHeartbeatLost;
  if (version_mismatch_)
    f |= link_fault::kVersion;
  if (box_reset_)
    f |= link_fault::kBoxReset;
  if (counters_.fresh > 0 && (sensor_.fault_latched || sensor_.estop_active))
    f |= link_fault::kBoxFault;
  faults_ = f;
  return comm_ok_;
}

void DriverLink::updateComm(std::chrono::nanoseconds now)
{
  const bool heartbeat_ok = heartbeat_seen_ && now - last_heartbeat_ <= config_.heartbeat_timeout;
  const bool sensor_ok = counters_.fresh > 0 && missed_in_row_ < config_.max_missed;
  const bool ok = heartbeat_ok && sensor_ok && !version_mismatch_;
  if (comm_ok_ && !ok)
    ++counters_.comm_faults;
  comm_ok_ = ok;
}

}  // namespace skater_can
