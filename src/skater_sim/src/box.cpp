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
constexpr uint64_t kHeartbeatCycles = sc::kHeartbeatPeriodMs * 1000 / sc::kCommandPeriodUs;          // 250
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

namespace
{
skater_can::BoxConfig protocolConfig(const BoxConfig& c)
{
  skater_can::BoxConfig p;
  p.watchdog_100us = c.watchdog_100us;
  return p;
}
}  // namespace

Box::Box(const skater_description::Rig& rig, const PhysicsConfig& physics, const BoxConfig& cfg)
  : physics_(rig, physics)
  , cfg_(cfg)
  , pots_{ { Pot(cfg.pots[0]), Pot(cfg.pots[1]) } }
  , encoder_(cfg.encoder)
  , proto_cfg_(protocolConfig((cfg.validate(), cfg)))
  , proto_(proto_cfg_)
{
  noise_rng_.seed(cfg.seed);
  fault_rng_.seed(cfg.seed ^ 0x9E3779B97F4A7C15ULL);
  physics_.setMotorsEnabled(false);
  encoder_.zeroAt(physics_.state().q(0));
}

sc::BoxState Box::state() const
{
  return proto_.state();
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
  encoder_.glitch(n);
  hw_pulse_ |= sc::fault::kEncoder;  // the decoder saw an illegal quadrature transition
}

void Box::pressEstopButton()
{
  poll(sc::fault::kEstopButton, pending_);  // the button cuts the amplifiers at once
}

void Box::resetBox()
{
  proto_ = sc::BoxProtocol(proto_cfg_);
  have_clock_seq_ = false;
  hw_pulse_ = 0;
  delayed_count_ = 0;
  pending_.clear();
  encoder_.zeroAt(physics_.state().q(0));
  applyMotors();
}

void Box::applyMotors()
{
  const bool on = proto_.amplifiersOn();
  physics_.setMotorsEnabled(on);
  physics_.setDacCounts(0, on ? proto_.setpoint()[0] : 0);
  physics_.setDacCounts(1, on ? proto_.setpoint()[1] : 0);
}

uint16_t Box::hardwareFaults(const std::array<uint16_t, 2>& pots) const
{
  uint16_t hw = hw_pulse_;
  if (faults_.overcurrent[0])
    hw |= sc::fault::kOvercurrent1;
  if (faults_.overcurrent[1])
    hw |= sc::fault::kOvercurrent2;
  // wiring check: an open wiper reads below the wired range
  if (pots[0] < cfg_.pot_range_min || pots[0] > cfg_.pot_range_max)
    hw |= sc::fault::kPotRange1;
  if (pots[1] < cfg_.pot_range_min || pots[1] > cfg_.pot_range_max)
    hw |= sc::fault::kPotRange2;
  return hw;
}

sc::BoxSample Box::sample()
{
  sc::BoxSample s;
  const Vec3& q = physics_.state().q;
  for (int i = 0; i < 2; ++i)
    s.pot[i] = pots_[i].sample(q(i + 1), noise_rng_);
  s.encoder = static_cast<uint16_t>(static_cast<uint64_t>(encoder_.count(q(0))) & 0xFFFFU);
  s.hw_faults = hardwareFaults(s.pot);
  return s;
}

void Box::poll(uint16_t hw, Outbox& out)
{
  std::array<sc::Frame, 2> frames;
  const size_t n = proto_.poll(now(), hw, frames);
  for (size_t i = 0; i < n; ++i)
    out.push(frames[i]);
  hw_pulse_ = 0;
  applyMotors();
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
  for (int i = 0; i < pending_.count; ++i)
    out.push(pending_.frames[i]);
  pending_.clear();
  if (sc::kindOf(in) != sc::MessageKind::kCommand)
    return;  // not for the box (its filter passes only commands; error frames are the bus's)
  sc::CommandFrame cmd;
  const bool decodable = sc::decode(in, cmd).ok();
  if (cfg_.lockstep && decodable)
  {
    // lockstep: the driver's Commands are the clock, one per 400 us cycle. Commands that never
    // arrived (a gap in Seq since the last one that did: lost, or dropped by drop_rx, which
    // accounts its own cycle below) are their cycles, as real time would have run them, up to
    // the largest gap the protocol accepts; a Seq further ahead is no driver's (a replay, a
    // stranger's): not time, and - rejected by the protocol - it cannot move the box's
    // sequence, so the driver's next Command is answered as usual (no stalled link)
    if (have_clock_seq_)
    {
      const int d = sc::seqDiff(clock_seq_, cmd.seq);
      if (d > 1 && d <= proto_.maxJump())
        for (int k = 1; k < d; ++k)
          cycle(out);
      if (d > 0 && d <= proto_.maxJump())
        clock_seq_ = cmd.seq;
    }
    else
    {
      clock_seq_ = cmd.seq;
      have_clock_seq_ = true;
    }
  }
  if (faults_.drop_rx > 0 && uni_(fault_rng_) < faults_.drop_rx)
  {
    if (cfg_.lockstep)
      cycle(out);  // the frame was lost, its cycle still passed (once: its Seq is accounted)
    return;
  }
  // sample at the command's arrival; the new set-points then act for the coming cycle
  const sc::BoxSample s = sample();
  sc::Frame answer;
  const bool valid = proto_.onFrame(in, now(), s, answer);
  if (valid)
  {
    hw_pulse_ = 0;  // latched by onFrame
    ++commands_;
    applyMotors();
    sendAnswer(answer, out);
  }
  // lockstep: every Command frame is a cycle of the driver's clock, valid or not (repeated, out
  // of order, malformed): the watchdog counts the same as in real time
  if (cfg_.lockstep)
    cycle(out);
}

void Box::cycle(Outbox& out)
{
  for (int i = 0; i < pending_.count; ++i)
    out.push(pending_.frames[i]);
  pending_.clear();
  physics_.stepCycle();
  ++cycles_;
  // what the hardware asserts now, read without noise (no draw from the sensor stream)
  std::array<uint16_t, 2> pots{};
  for (int i = 0; i < 2; ++i)
    pots[i] = pots_[i].fault() == PotFault::kDisconnected ? 0 : cfg_.pot_range_min;
  poll(hardwareFaults(pots), out);  // watchdog, latching, Emergency, Heartbeat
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
  g.fault_flags = proto_.faultFlags();
  g.state = state();
  g.commands = commands_;
  g.answers = answers_;
  return g;
}

}  // namespace skater_sim
