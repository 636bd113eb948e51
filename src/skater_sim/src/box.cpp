// The interface box's behaviour on the protocol of skater_can (box.h; rules in doc/sim.md).
#include "skater_sim/box.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skater_sim
{
namespace sc = skater_can;

namespace
{
void check(bool ok, const std::string& key, double v, const std::string& range)
{
  if (!ok)
  {
    std::ostringstream os;
    os << "parameter '" << key << "' = " << v << " is out of range; allowed " << range;
    throw std::invalid_argument(os.str());
  }
}
bool prob(double p)
{
  return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}
constexpr uint64_t kHeartbeatCycles = sc::kHeartbeatPeriodMs * 1000 / sc::kCommandPeriodUs;  // 250
constexpr uint64_t kEmergencyInhibitCycles = sc::kEmergencyInhibitMs * 1000 / sc::kCommandPeriodUs;  // 25
}  // namespace

void FaultSettings::validate() const
{
  check(prob(drop_rx), "faults/drop_rx", drop_rx, "[0, 1]");
  check(prob(drop_tx), "faults/drop_tx", drop_tx, "[0, 1]");
  check(prob(duplicate_tx), "faults/duplicate_tx", duplicate_tx, "[0, 1]");
  check(prob(corrupt_tx), "faults/corrupt_tx", corrupt_tx, "[0, 1]");
  check(delay_tx_cycles >= 0 && delay_tx_cycles <= 1000, "faults/delay_tx_cycles", delay_tx_cycles, "[0, 1000]");
}

BoxConfig BoxConfig::defaults()
{
  BoxConfig c;
  c.pots[0].gain_error = 0.012;
  c.pots[0].offset_error = 9;
  c.pots[0].noise_counts = 0.6;
  c.pots[1].gain_error = -0.008;
  c.pots[1].offset_error = -6;
  c.pots[1].noise_counts = 0.6;
  return c;
}

void BoxConfig::validate() const
{
  check(watchdog_100us >= sc::kWatchdogMin100us && watchdog_100us <= sc::kWatchdogMax100us, "watchdog_ms",
        watchdog_100us / 10.0, "[0.4, 25] ms (protocol Heartbeat.Watchdog)");
  pots[0].validate("sensors/pot1");
  pots[1].validate("sensors/pot2");
  encoder.validate("sensors/encoder");
  check(pot_range_min < pot_range_max && pot_range_max <= sc::kAdcMax, "sensors/pot_range_max", pot_range_max,
        "(sensors/pot_range_min, 4095]");
}

Box::Box(const skater_description::Rig& rig, const PhysicsConfig& physics, const BoxConfig& cfg)
  : physics_(rig, physics), cfg_(cfg), pots_{ { Pot(cfg.pots[0]), Pot(cfg.pots[1]) } }, encoder_(cfg.encoder)
{
  cfg_.validate();
  noise_rng_.seed(cfg.seed);
  fault_rng_.seed(cfg.seed ^ 0x9E3779B97F4A7C15ULL);
  physics_.setMotorsEnabled(false);
  encoder_.zeroAt(physics_.state().q(0));
}

sc::BoxState Box::state() const
{
  if (flags_ & kDisablingFaults)
    return sc::BoxState::kFault;
  if (!seen_command_)
    return sc::BoxState::kInit;
  return physics_.motorsEnabled() ? sc::BoxState::kEnabled : sc::BoxState::kDisabled;
}

void Box::setFaults(const FaultSettings& f)
{
  f.validate();
  faults_ = f;
  for (int i = 0; i < 2; ++i)
    pots_[i].setFault(f.pot[i]);
}

void Box::encoderGlitch(int64_t n)
{
  encoder_.glitch(n);  // the flag travels in the next sensor/heartbeat/emergency frame
  flags_ |= sc::fault::kEncoder;
  emergency_pending_ = true;
  pending_code_ = sc::FaultCode::kEncoder;
}

void Box::pressEstopButton()
{
  flags_ |= sc::fault::kEstopButton;
  emergency_pending_ = true;
  pending_code_ = sc::FaultCode::kEstopButton;
  applyMotors();
}

void Box::resetBox()
{
  seq_.reset();
  seen_command_ = false;
  enable_cmd_ = false;
  setpoint_ = { { 0, 0 } };
  flags_ = 0;
  cycles_since_valid_ = 0;
  emergency_pending_ = false;
  heartbeat_counter_ = 0;
  emergency_counter_ = 0;
  bad_frames_ = 0;
  delayed_count_ = 0;
  encoder_.zeroAt(physics_.state().q(0));
  applyMotors();
}

void Box::applyMotors()
{
  const bool on = seen_command_ && enable_cmd_ && !(flags_ & kDisablingFaults);
  physics_.setMotorsEnabled(on);
  physics_.setDacCounts(0, on ? setpoint_[0] : 0);
  physics_.setDacCounts(1, on ? setpoint_[1] : 0);
}

void Box::latch(uint16_t bits, sc::FaultCode code, Outbox& out)
{
  const uint16_t fresh = bits & ~flags_;
  flags_ |= bits;
  if (fresh)
  {
    emergency_pending_ = true;
    pending_code_ = code;
  }
  applyMotors();
  (void)out;
}

sc::SensorFrame Box::sample(uint8_t seq_echo, bool anomaly)
{
  sc::SensorFrame s;
  s.seq_echo = seq_echo;
  const Vec3& q = physics_.state().q;
  for (int i = 0; i < 2; ++i)
    s.pot[i] = pots_[i].sample(q(i + 1), noise_rng_);
  s.encoder = static_cast<uint16_t>(static_cast<uint64_t>(encoder_.count(q(0))) & 0xFFFFU);
  s.motors_enabled = physics_.motorsEnabled();
  s.fault_latched = (flags_ & kDisablingFaults) != 0;
  s.estop_active = (flags_ & (sc::fault::kEstopCommand | sc::fault::kEstopButton)) != 0;
  s.seq_anomaly = anomaly;
  return s;
}

void Box::sendAnswer(const sc::Frame& f, Outbox& out)
{
  if (faults_.drop_tx > 0 && uni_(fault_rng_) < faults_.drop_tx)
    return;
  sc::Frame g = f;
  if (faults_.corrupt_tx > 0 && uni_(fault_rng_) < faults_.corrupt_tx)
  {
    if (uni_(fault_rng_) < 0.5 && g.dlc > 0)
      g.dlc = static_cast<uint8_t>(g.dlc - 1);
    else
    {
      const int bit = std::min(int(uni_(fault_rng_) * g.dlc * 8), g.dlc * 8 - 1);
      g.data[bit / 8] ^= static_cast<uint8_t>(1U << (bit % 8));
    }
  }
  const int copies = (faults_.duplicate_tx > 0 && uni_(fault_rng_) < faults_.duplicate_tx) ? 2 : 1;
  for (int c = 0; c < copies; ++c)
  {
    if (faults_.delay_tx_cycles > 0)
    {
      if (delayed_count_ < delayed_.size())
      {
        delayed_[(delayed_head_ + delayed_count_) % delayed_.size()] =
            Delayed{ cycles_ + uint64_t(faults_.delay_tx_cycles) + 1, g };  // at least N cycles later
        ++delayed_count_;
      }
    }
    else
    {
      out.push(g);
      ++answers_;
    }
  }
}

void Box::flushDelayed(Outbox& out)
{
  while (delayed_count_ > 0 && delayed_[delayed_head_].release <= cycles_)
  {
    out.push(delayed_[delayed_head_].frame);
    ++answers_;
    delayed_head_ = (delayed_head_ + 1) % delayed_.size();
    --delayed_count_;
  }
}

void Box::handleFrame(const sc::Frame& in, Outbox& out)
{
  if (sc::kindOf(in) != sc::MessageKind::kCommand)
    return;  // not for the box (its filter passes only commands; error frames are the bus's)
  if (faults_.drop_rx > 0 && uni_(fault_rng_) < faults_.drop_rx)
  {
    if (cfg_.lockstep)
      cycle(out);  // the frame was lost, its cycle still passed
    return;
  }
  sc::CommandFrame cmd;
  const sc::Result r = sc::decode(in, cmd);
  if (!r.ok())
  {
    // protocol rule 1: not applied, not answered, counted, informational flag (cleared by the
    // next valid command), no watchdog feed
    ++bad_frames_;
    flags_ |= sc::fault::kBadFrame;
    if (cfg_.lockstep)
      cycle(out);
    return;
  }
  const sc::Result s = seq_.check(cmd.seq);
  if (s.code == sc::ErrorCode::kRepeated || s.code == sc::ErrorCode::kOutOfOrder)
  {
    // rule 5: a duplicate or stale command is ignored (no answer, no time, no watchdog feed)
    ++bad_frames_;
    flags_ |= sc::fault::kSequence;
    return;
  }
  const bool anomaly = s.code == sc::ErrorCode::kCounterJump;  // rule 4: applied, SeqAnomaly
  if (anomaly && cfg_.lockstep)
    for (int k = 0; k < seq_.lastGap(); ++k)
      cycle(out);  // the driver's lost frames were cycles too
  flags_ &= static_cast<uint16_t>(~(sc::fault::kBadFrame | sc::fault::kSequence));
  seen_command_ = true;
  cycles_since_valid_ = 0;
  ++commands_;
  if (cmd.estop)
    latch(sc::fault::kEstopCommand, sc::FaultCode::kEstopCommand, out);
  if (cmd.clear_fault && !cmd.enable && flags_ != 0)
  {
    flags_ = 0;
    emergency_pending_ = true;
    pending_code_ = sc::FaultCode::kCleared;
  }
  enable_cmd_ = cmd.enable;
  setpoint_ = cmd.setpoint;
  applyMotors();
  // sample at the command's arrival, then the set-points act for the coming cycle
  const sc::SensorFrame sf = sample(cmd.seq, anomaly);
  for (int i = 0; i < 2; ++i)  // wiring check: an open wiper reads below the wired range
    if (sf.pot[i] < cfg_.pot_range_min || sf.pot[i] > cfg_.pot_range_max)
      latch(i == 0 ? sc::fault::kPotRange1 : sc::fault::kPotRange2, sc::FaultCode::kPotRange, out);
  sc::SensorFrame answer = sf;
  answer.motors_enabled = physics_.motorsEnabled();
  answer.fault_latched = (flags_ & kDisablingFaults) != 0;
  sc::Frame f;
  if (sc::encode(answer, f).ok())
    sendAnswer(f, out);
  if (cfg_.lockstep)
    cycle(out);
}

void Box::cycle(Outbox& out)
{
  physics_.stepCycle();
  ++cycles_;
  ++cycles_since_valid_;
  // watchdog: armed by the first valid command; trips when the silence exceeds its time
  if (seen_command_ && cycles_since_valid_ * sc::kCommandPeriodUs > uint64_t(cfg_.watchdog_100us) * 100U &&
      !(flags_ & sc::fault::kWatchdog))
  {
    latch(sc::fault::kWatchdog, sc::FaultCode::kWatchdog, out);
    seq_.reset();  // rule 2: the first command after a watchdog fault resynchronises
  }
  if (emergency_pending_ && (!emergency_sent_ever_ || cycles_ - last_emergency_cycle_ >= kEmergencyInhibitCycles))
  {
    sc::Emergency e;
    e.code = pending_code_;
    e.fault_flags = flags_ & sc::fault::kDefinedMask;
    e.counter = emergency_counter_++;
    sc::Frame f;
    if (sc::encode(e, f).ok())
      out.push(f);
    emergency_pending_ = false;
    emergency_sent_ever_ = true;
    last_emergency_cycle_ = cycles_;
  }
  if (cycles_ % kHeartbeatCycles == 0)
  {
    sc::Heartbeat h;
    h.counter = heartbeat_counter_++;
    h.fault_flags = flags_ & sc::fault::kDefinedMask;
    h.watchdog_100us = cfg_.watchdog_100us;
    h.state = state();
    h.bad_frames = bad_frames_;
    sc::Frame f;
    if (sc::encode(h, f).ok())
      out.push(f);
  }
  flushDelayed(out);
}

GroundTruth Box::groundTruth() const
{
  GroundTruth g;
  g.time = physics_.state().time;
  g.cycle = cycles_;
  g.q = physics_.state().q;
  g.qd = physics_.velocity();
  g.angular_momentum = physics_.angularMomentum();
  g.energy = physics_.energy();
  g.motors_enabled = physics_.motorsEnabled();
  g.motor_torque = { { physics_.motorTorque(0), physics_.motorTorque(1) } };
  g.stuck = physics_.state().stuck;
  g.fault_flags = flags_;
  g.state = state();
  g.commands = commands_;
  g.answers = answers_;
  return g;
}

}  // namespace skater_sim
