// The interface box (memo 4.1: "routing, the decoding for the optical encoder, the amplifiers,
// and any filtering for the potentiometers") as the driver sees it on CAN: it answers each
// command frame with a sensor frame, sends the heartbeat, applies the motor set-points, runs its
// watchdog and latches faults, and injects faults on request. The protocol rules themselves
// (acceptance, watchdog, latching, heartbeat/emergency scheduling) are skater_can::BoxProtocol,
// shared with the driver's side; this class adds the rig: physics, sensors, box time, faults.
//
// Box is the deterministic core: no threads, no I/O, no clock; frames in, frames out, one
// cycle() per 400 us. BoxRunner (box_runner.h) puts it on a skater_can::Bus in real time or in
// lockstep. Rules: skater_can/doc/protocol.md "Box rules": latched faults (watchdog, e-stops,
// overcurrent, pot range, encoder, bus error) switch the amplifiers off (BoxState::kFault) until
// cleared; the sequence and bad-frame flags are informational, cleared by the next valid command.
#pragma once

#include "skater_sim/physics.h"
#include "skater_sim/sensors.h"

#include <skater_can/box_protocol.h>
#include <skater_can/codec.h>
#include <skater_can/frame.h>
#include <skater_can/protocol.h>

#include <array>
#include <cstdint>
#include <random>

namespace skater_sim
{
/// Fault injection, settable at run time (probabilities per frame in [0, 1]).
struct FaultSettings
{
  double drop_rx = 0.0;       ///< command frames lost before the box sees them
  double drop_tx = 0.0;       ///< sensor answers lost
  double duplicate_tx = 0.0;  ///< sensor answers sent twice
  double corrupt_tx = 0.0;    ///< sensor answers with a flipped payload bit or a short DLC
  int delay_tx_cycles = 0;    ///< sensor answers held back this many cycles [0, 1000]
  std::array<PotFault, 2> pot{ { PotFault::kNone, PotFault::kNone } };
  /// amplifier i reports its current limit (fault::kOvercurrent1/2) while set
  std::array<bool, 2> overcurrent{ { false, false } };

  /// @throw std::invalid_argument naming the field.
  void validate() const;
};

/// Box configuration (validated once).
struct BoxConfig
{
  bool lockstep = true;  ///< one command frame = one physics cycle (else: real time)
  uint8_t watchdog_100us = skater_can::kWatchdogDefault100us;  ///< [4, 250] x 0.1 ms
  uint64_t seed = 1;                                           ///< sensor noise and fault injection streams
  std::array<PotParams, 2> pots;
  EncoderParams encoder;
  uint16_t pot_range_min = 16;    ///< readings below are a wiring fault [counts]
  uint16_t pot_range_max = 4079;  ///< readings above are a wiring fault [counts]

  /// Realistic defaults: pots with a percent-level gain error, offsets of ~10 counts, 0.6
  /// counts of noise (assumptions, doc/sim.md).
  static BoxConfig defaults();
  /// @throw std::invalid_argument naming the key.
  void validate() const;
};

/// Frames the box wants to send after a call; fixed capacity, no allocation.
struct Outbox
{
  std::array<skater_can::Frame, 16> frames;
  int count = 0;
  void push(const skater_can::Frame& f)
  {
    if (count < int(frames.size()))
      frames[count++] = f;
  }
  void clear()
  {
    count = 0;
  }
};

/// What the node publishes as ground truth (a plain copy).
struct GroundTruth
{
  double time = 0.0;              ///< simulated time [s]
  uint64_t cycle = 0;             ///< cycles simulated
  Vec3 q = Vec3::Zero();          ///< (psi3, psi1, psi2) [rad]
  Vec3 qd = Vec3::Zero();         ///< [rad/s]
  double angular_momentum = 0.0;  ///< about the pivot [N m s]
  double energy = 0.0;            ///< [J]
  bool motors_enabled = false;
  std::array<double, 2> motor_torque{ { 0.0, 0.0 } };  ///< [N m]
  bool stuck = false;                                  ///< free joint in stiction
  uint16_t fault_flags = 0;
  skater_can::BoxState state = skater_can::BoxState::kInit;
  uint64_t commands = 0;  ///< valid commands accepted
  uint64_t answers = 0;   ///< sensor frames sent
};

class Box
{
public:
  /// @throw std::invalid_argument on a bad config.
  Box(const skater_description::Rig& rig, const PhysicsConfig& physics, const BoxConfig& cfg);

  /// Handles one received frame; answers go to out. In lockstep a command advances the
  /// physics by one cycle (plus the cycles a sequence jump says were lost).
  void handleFrame(const skater_can::Frame& in, Outbox& out);
  /// One 400 us cycle of box time: physics, watchdog, heartbeat, delayed frames. Real-time mode
  /// calls it from the clock; lockstep calls it from handleFrame.
  void cycle(Outbox& out);

  /// Replaces the fault injection settings. @throw std::invalid_argument.
  void setFaults(const FaultSettings& f);
  const FaultSettings& faults() const
  {
    return faults_;
  }
  /// One-shot encoder glitch of n counts (the decoder flags a quadrature error).
  void encoderGlitch(int64_t n);
  /// Box reset (power cycle): state kInit, faults cleared, counters and encoder zeroed,
  /// amplifiers off. The rig keeps moving.
  void resetBox();
  /// Hardware stop button.
  void pressEstopButton();

  Physics& physics()
  {
    return physics_;
  }
  const Physics& physics() const
  {
    return physics_;
  }
  GroundTruth groundTruth() const;
  const BoxConfig& config() const
  {
    return cfg_;
  }
  /// Latched plus informational fault bits (as in the Heartbeat).
  uint16_t faultFlags() const
  {
    return proto_.faultFlags();
  }
  /// Cycles of box time so far.
  uint64_t cycles() const
  {
    return cycles_;
  }
  skater_can::BoxState state() const;
  bool motorsOn() const
  {
    return physics_.motorsEnabled();
  }

private:
  void sendAnswer(const skater_can::Frame& f, Outbox& out);
  void flushDelayed(Outbox& out);
  void applyMotors();
  void poll(uint16_t hw, Outbox& out);
  std::chrono::nanoseconds now() const
  {
    return std::chrono::nanoseconds(int64_t(cycles_) * skater_can::kCommandPeriodUs * 1000);
  }
  /// Fault bits the hardware asserts now: pots outside the wired range, one-shot pulses.
  uint16_t hardwareFaults(const std::array<uint16_t, 2>& pots) const;
  skater_can::BoxSample sample();

  Physics physics_;
  BoxConfig cfg_;
  FaultSettings faults_;
  std::array<Pot, 2> pots_;
  Encoder encoder_;
  std::mt19937_64 noise_rng_;
  std::mt19937_64 fault_rng_;
  std::uniform_real_distribution<double> uni_{ 0.0, 1.0 };
  skater_can::BoxConfig proto_cfg_;
  skater_can::BoxProtocol proto_;
  uint16_t hw_pulse_ = 0;        // one-shot hardware faults (button press, encoder glitch)
  bool have_clock_seq_ = false;  // lockstep: the last Command Seq accounted as box time
  uint8_t clock_seq_ = 0;
  Outbox pending_;  // frames produced outside handleFrame/cycle (button press)
  uint64_t cycles_ = 0;
  uint64_t commands_ = 0;
  uint64_t answers_ = 0;
  struct Delayed
  {
    uint64_t release = 0;
    skater_can::Frame frame;
  };
  std::array<Delayed, 1024> delayed_{};
  size_t delayed_head_ = 0, delayed_count_ = 0;
};

/// Fault bits that switch the amplifiers off (BoxState::kFault).
constexpr uint16_t kDisablingFaults =
    skater_can::fault::kWatchdog | skater_can::fault::kEstopCommand | skater_can::fault::kEstopButton |
    skater_can::fault::kOvercurrent1 | skater_can::fault::kOvercurrent2 | skater_can::fault::kPotRange1 |
    skater_can::fault::kPotRange2 | skater_can::fault::kEncoder | skater_can::fault::kBusError;

}  // namespace skater_sim
