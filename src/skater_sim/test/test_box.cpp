// The interface box on the protocol: one sensor frame per command, heartbeat, set-points,
// watchdog (lockstep and real time), bit-for-bit lockstep reproducibility, and every injected
// fault (drop, delay, duplicate, corrupt, stuck/disconnected pot, encoder glitch, box reset),
// plus the driver-side anomalies the box must survive (repeated, skipped and malformed commands).
#include <gtest/gtest.h>

#include "skater_sim/box.h"
#include "skater_sim/box_runner.h"

#include <skater_can/bus.h>
#include <skater_can/loopback_bus.h>

#include <chrono>
#include <thread>
#include <vector>

namespace sc = skater_can;
namespace sd = skater_description;
using skater_sim::Box;
using skater_sim::BoxConfig;
using skater_sim::FaultSettings;
using skater_sim::Outbox;
using skater_sim::PotFault;
using skater_sim::Vec3;

namespace
{
const sd::Rig& rig()
{
  static const sd::Rig r = sd::loadRig(SKATER_URDF);
  return r;
}

BoxConfig lockstepConfig(uint64_t seed = 7)
{
  BoxConfig c = BoxConfig::defaults();
  c.lockstep = true;
  c.seed = seed;
  return c;
}

sc::Frame command(uint8_t seq, bool enable = false, int16_t s1 = 0, int16_t s2 = 0, bool clear = false,
                  bool estop = false)
{
  sc::CommandFrame c;
  c.seq = seq;
  c.enable = enable;
  c.setpoint = { { s1, s2 } };
  c.clear_fault = clear;
  c.estop = estop;
  return sc::encode(c);
}

/// Frames of one kind in an outbox.
template <class T>
std::vector<T> decoded(const Outbox& out, sc::MessageKind kind)
{
  std::vector<T> v;
  for (int i = 0; i < out.count; ++i)
    if (sc::kindOf(out.frames[i]) == kind)
    {
      T t;
      if (sc::decode(out.frames[i], t).ok())
        v.push_back(t);
    }
  return v;
}

/// Raw frames on the Sensor ID (decodable or not).
std::vector<sc::Frame> sensorFrames(const Outbox& out)
{
  std::vector<sc::Frame> v;
  for (int i = 0; i < out.count; ++i)
    if (out.frames[i].canId() == sc::kSensorId)
      v.push_back(out.frames[i]);
  return v;
}

std::vector<sc::SensorFrame> sensors(const Outbox& out)
{
  return decoded<sc::SensorFrame>(out, sc::MessageKind::kSensor);
}

struct Driver
{
  Box& box;
  uint8_t seq = 0;
  Outbox last;
  bool acknowledged = false;
  /// Sends one command; returns the box's frames. The first one acknowledges the box's
  /// power-up (ClearFault with Enable = 0), as a driver does (protocol 2).
  Outbox& step(bool enable = false, int16_t s1 = 0, int16_t s2 = 0, bool clear = false, bool estop = false)
  {
    last.clear();
    if (!acknowledged)
    {
      acknowledged = true;
      enable = false;
      clear = true;
    }
    box.handleFrame(command(seq++, enable, s1, s2, clear, estop), last);
    return last;
  }
};

skater_sim::PhysicsConfig memo()
{
  return skater_sim::memoIdealConfig(rig());
}

}  // namespace

TEST(Box, AnswersEachCommandWithOneSensorFrame)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  for (int k = 0; k < 300; ++k)
  {
    const auto s = sensors(d.step());
    ASSERT_EQ(s.size(), 1u) << "command " << k;
    EXPECT_EQ(s[0].seq_echo, uint8_t(k));
    EXPECT_FALSE(s[0].seq_anomaly);
    EXPECT_FALSE(s[0].motors_enabled);
    // the pot reads the arm angle through its (erroneous) map, within noise
    const double expect = skater_sim::Pot(box.config().pots[0]).expected(box.physics().state().q(1));
    EXPECT_NEAR(s[0].pot[0], expect, 5.0);
  }
  EXPECT_EQ(box.cycles(), 300u);
  EXPECT_NEAR(box.physics().state().time, 300 * 400e-6, 1e-12);
}

TEST(Box, HeartbeatEveryHundredMillisecondsOfBoxTime)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  std::vector<sc::Heartbeat> hb;
  for (int k = 0; k < 1000; ++k)
    for (const auto& h : decoded<sc::Heartbeat>(d.step(), sc::MessageKind::kHeartbeat))
      hb.push_back(h);
  ASSERT_EQ(hb.size(), 4u);  // 1000 cycles of 0.4 ms = 0.4 s at 10 Hz
  for (size_t i = 0; i < hb.size(); ++i)
  {
    EXPECT_EQ(hb[i].protocol_version, sc::kProtocolVersion);
    EXPECT_EQ(hb[i].counter, i);
    EXPECT_EQ(hb[i].state, sc::BoxState::kDisabled);
    EXPECT_EQ(hb[i].watchdog_100us, box.config().watchdog_100us);
  }
}

TEST(Box, AppliesSetPointsWhenEnabled)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  const double psi1_0 = box.physics().state().q(1);
  d.step();  // acknowledges the power-up
  for (int k = 0; k < 500; ++k)
  {
    const auto s = sensors(d.step(true, 400, 0));
    ASSERT_EQ(s.size(), 1u);
    EXPECT_TRUE(s[0].motors_enabled);
  }
  const auto& m = box.physics().dynamics().config().motor;
  EXPECT_DOUBLE_EQ(box.physics().motorVoltage(0), m.amp_gain * 400 * sc::kDacVoltsPerCount);
  EXPECT_GT(box.physics().state().q(1), psi1_0 + 0.01) << "arm 1 should turn positive";
  EXPECT_EQ(box.state(), sc::BoxState::kEnabled);
  // disabling: amplifiers off, torque zero
  d.step(false, 400, 0);
  EXPECT_FALSE(box.motorsOn());
}

TEST(Box, WatchdogTripsLatchesAndClearsOnlyWhenDisabled)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  for (int k = 0; k < 10; ++k)
    d.step(true, 300, 300);
  ASSERT_TRUE(box.motorsOn());
  // 9 commands lost on the way: 3.6 ms of silence > 2 ms watchdog
  FaultSettings lose;
  lose.drop_rx = 1.0;
  box.setFaults(lose);
  std::vector<sc::Emergency> em;
  for (int k = 0; k < 9; ++k)
    for (const auto& e : decoded<sc::Emergency>(d.step(true, 300, 300), sc::MessageKind::kEmergency))
      em.push_back(e);  // the watchdog trips during the silence, in its cycle
  box.setFaults(FaultSettings());
  Outbox& out = d.step(true, 300, 300);
  EXPECT_TRUE(box.faultFlags() & sc::fault::kWatchdog);
  EXPECT_FALSE(box.motorsOn());
  EXPECT_EQ(box.state(), sc::BoxState::kFault);
  for (const auto& e : decoded<sc::Emergency>(out, sc::MessageKind::kEmergency))
    em.push_back(e);
  ASSERT_EQ(em.size(), 1u);
  EXPECT_EQ(em[0].code, sc::FaultCode::kWatchdog);
  auto s = sensors(out);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_FALSE(s[0].seq_anomaly) << "protocol rule 2: the first command after a watchdog fault resynchronises";
  // still latched while enable is asked for, even with clear_fault
  for (int k = 0; k < 5; ++k)
    d.step(true, 300, 300, true);
  EXPECT_FALSE(box.motorsOn());
  // clear with enable off, then enable again
  d.step(false, 0, 0, true);
  EXPECT_EQ(box.faultFlags(), 0);
  d.step(true, 300, 300);
  EXPECT_TRUE(box.motorsOn());
  // a gap within the watchdog time (3 lost = 1.6 ms) does not trip it
  d.seq = static_cast<uint8_t>(d.seq + 3);
  d.step(true, 300, 300);
  EXPECT_FALSE(box.faultFlags() & sc::fault::kWatchdog);
  EXPECT_TRUE(box.motorsOn());
}

TEST(Box, WatchdogInRealTimeOnALoopbackBus)
{
  BoxConfig cfg = lockstepConfig();
  cfg.lockstep = false;
  Box box(rig(), memo(), cfg);
  auto hub = std::make_shared<sc::LoopbackHub>();
  auto box_bus = hub->connect();
  auto drv = hub->connect();
  skater_sim::BoxRunner runner(box, *box_bus);
  runner.start();
  for (uint8_t k = 0; k < 20; ++k)
  {
    drv->send(command(k, true, 100, 100));
    std::this_thread::sleep_for(std::chrono::microseconds(400));
  }
  // then silence: the box must send an Emergency(watchdog) by itself
  bool tripped = false;
  sc::Frame f;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!tripped && std::chrono::steady_clock::now() < until)
  {
    if (drv->receive(f, std::chrono::milliseconds(50)).ok() && sc::kindOf(f) == sc::MessageKind::kEmergency)
    {
      sc::Emergency e;
      ASSERT_TRUE(sc::decode(f, e).ok());
      tripped = e.code == sc::FaultCode::kWatchdog;
    }
  }
  runner.stop();
  EXPECT_TRUE(tripped);
  EXPECT_FALSE(box.motorsOn());
  EXPECT_TRUE(box.faultFlags() & sc::fault::kWatchdog);
  // (the trip itself shows the box's clock ran on without commands: after the last one no frame
  // arrives, so only its own cycle() can find the silence; how many cycles it ran by then
  // depends on the scheduler, so it is not asserted)
}

TEST(Box, LockstepIsBitForBitReproducibleFromTheSeed)
{
  auto run = [](uint64_t seed) {
    skater_sim::PhysicsConfig p = skater_sim::rigConfig(rig());
    Box box(rig(), p, lockstepConfig(seed));
    FaultSettings f;
    f.drop_tx = 0.05;
    f.corrupt_tx = 0.05;
    box.setFaults(f);
    Driver d{ box };
    std::vector<sc::Frame> frames;
    for (int k = 0; k < 3000; ++k)
    {
      const int16_t s = static_cast<int16_t>(600 * std::sin(k * 0.004));
      Outbox& out = d.step(true, s, int16_t(-s));
      for (int i = 0; i < out.count; ++i)
        frames.push_back(out.frames[i]);
    }
    return std::make_pair(frames, box.physics().state().q);
  };
  const auto a = run(11), b = run(11), c = run(12);
  ASSERT_EQ(a.first.size(), b.first.size());
  for (size_t i = 0; i < a.first.size(); ++i)
    ASSERT_EQ(a.first[i], b.first[i]) << "frame " << i;
  EXPECT_EQ(a.second, b.second);  // exact, not approximately
  bool differs = a.first.size() != c.first.size();
  for (size_t i = 0; !differs && i < a.first.size(); ++i)
    differs = a.first[i] != c.first[i];
  EXPECT_TRUE(differs) << "another seed should give other noise";
}

TEST(BoxFaults, DropReceivedCommandsTimeStillPasses)
{
  Box box(rig(), memo(), lockstepConfig());
  FaultSettings f;
  f.drop_rx = 1.0;
  box.setFaults(f);
  Driver d{ box };
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(sensors(d.step()).size(), 0u);
  EXPECT_EQ(box.cycles(), 10u);
  EXPECT_EQ(box.groundTruth().commands, 0u);
}

TEST(BoxFaults, DropDuplicateAndCorruptAnswers)
{
  Box clean(rig(), memo(), lockstepConfig(3));
  Box faulty(rig(), memo(), lockstepConfig(3));
  Driver dc{ clean }, df{ faulty };
  FaultSettings f;
  f.drop_tx = 1.0;
  faulty.setFaults(f);
  EXPECT_EQ(sensorFrames(df.step()).size(), 0u);
  dc.step();
  f = FaultSettings();
  f.duplicate_tx = 1.0;
  faulty.setFaults(f);
  const auto o = sensorFrames(df.step());
  dc.step();
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0], o[1]);
  f = FaultSettings();
  f.corrupt_tx = 1.0;
  faulty.setFaults(f);
  int undecodable = 0, altered = 0;
  for (int k = 0; k < 200; ++k)
  {
    const auto bad = sensorFrames(df.step());
    const auto good = sensorFrames(dc.step());
    ASSERT_EQ(bad.size(), 1u);
    ASSERT_EQ(good.size(), 1u);
    sc::SensorFrame s;
    if (!sc::decode(bad[0], s).ok())
      ++undecodable;
    else if (bad[0] != good[0])
      ++altered;
  }
  EXPECT_GT(undecodable, 50);             // short DLC, reserved bits, ...
  EXPECT_GT(altered + undecodable, 190);  // a flipped bit may land in noise-free equality rarely
}

TEST(BoxFaults, DelayedAnswersArriveLater)
{
  Box box(rig(), memo(), lockstepConfig());
  FaultSettings f;
  f.delay_tx_cycles = 3;
  box.setFaults(f);
  Driver d{ box };
  std::vector<int> got;
  for (int k = 0; k < 10; ++k)
  {
    const auto s = sensors(d.step());
    for (const auto& x : s)
      got.push_back(x.seq_echo);
    if (k < 3)
      EXPECT_TRUE(s.empty()) << k;
    else
    {
      ASSERT_EQ(s.size(), 1u);
      EXPECT_EQ(s[0].seq_echo, k - 3);
    }
  }
}

TEST(BoxFaults, StuckAndDisconnectedPot)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  d.step(true, 500, 0);
  FaultSettings f;
  f.pot[0] = PotFault::kStuck;
  box.setFaults(f);
  const uint16_t first = sensors(d.step(true, 500, 0))[0].pot[0];
  for (int k = 0; k < 500; ++k)
    EXPECT_EQ(sensors(d.step(true, 500, 0))[0].pot[0], first);
  EXPECT_TRUE(box.motorsOn()) << "a stuck pot reads plausibly: the box cannot tell";
  f.pot[0] = PotFault::kNone;
  f.pot[1] = PotFault::kDisconnected;
  box.setFaults(f);
  Outbox& out = d.step(true, 500, 0);
  const auto s = sensors(out);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].pot[1], 0);
  EXPECT_NE(s[0].pot[0], first) << "pot 1 unstuck follows the arm again";
  EXPECT_TRUE(box.faultFlags() & sc::fault::kPotRange2);
  EXPECT_FALSE(box.motorsOn());
  EXPECT_TRUE(s[0].fault_latched);
}

TEST(BoxFaults, EncoderGlitch)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  const uint16_t before = sensors(d.step())[0].encoder;
  box.encoderGlitch(7);
  Outbox& out = d.step();
  const auto s = sensors(out);
  EXPECT_EQ(uint16_t(s[0].encoder - before), 7);
  EXPECT_TRUE(box.faultFlags() & sc::fault::kEncoder);
  EXPECT_EQ(box.state(), sc::BoxState::kFault);  // an encoder fault latches (protocol.md)
  const auto em = decoded<sc::Emergency>(out, sc::MessageKind::kEmergency);
  ASSERT_EQ(em.size(), 1u);
  EXPECT_EQ(em[0].code, sc::FaultCode::kEncoder);
}

TEST(BoxFaults, BoxResetRestartsCountersAndDisables)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  for (int k = 0; k < 600; ++k)
    d.step(true, 300, 300);
  ASSERT_TRUE(box.motorsOn());
  box.encoderGlitch(5);
  box.resetBox();
  EXPECT_EQ(box.state(), sc::BoxState::kInit);
  EXPECT_FALSE(box.motorsOn());
  EXPECT_EQ(box.faultFlags(), 0);
  // the next command resynchronises whatever its seq; the encoder restarted from zero
  Outbox& out = d.step(false);
  std::vector<sc::Heartbeat> hb = decoded<sc::Heartbeat>(out, sc::MessageKind::kHeartbeat);
  const auto s = sensors(out);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_FALSE(s[0].seq_anomaly);
  EXPECT_LT(std::min<int>(s[0].encoder, 65536 - s[0].encoder), 50);
  for (int k = 0; k < 250; ++k)
    for (const auto& h : decoded<sc::Heartbeat>(d.step(), sc::MessageKind::kHeartbeat))
      hb.push_back(h);
  ASSERT_FALSE(hb.empty());
  EXPECT_EQ(hb[0].counter, 0);
}

TEST(BoxFaults, LockstepTimeIsOneCyclePerCommandAndAFutureOneCannotStallTheLink)
{
  // a dropped Command costs its cycle once (its Seq is accounted), not again at the next one
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  for (int k = 0; k < 10; ++k)
    d.step();
  ASSERT_EQ(box.cycles(), 10u);
  FaultSettings f;
  f.drop_rx = 1.0;
  box.setFaults(f);
  EXPECT_EQ(sensors(d.step()).size(), 0u) << "dropped";
  box.setFaults(FaultSettings());
  EXPECT_EQ(sensors(d.step()).size(), 1u);
  EXPECT_EQ(box.cycles(), 12u) << "one cycle per Command sent, the dropped one included";
  // a Command far ahead (a replay or a stranger's) is not applied, takes one cycle (a frame on
  // the bus) and does not move the box's sequence: the driver's next Command is answered at once
  // (before, the box jumped to it and ignored the driver's Commands for up to 127 cycles, each
  // one lockstep timeout of the driver's)
  Outbox out;
  const uint64_t c = box.cycles();
  box.handleFrame(command(static_cast<uint8_t>(d.seq + 100), true, 900, 900), out);
  EXPECT_EQ(sensors(out).size(), 0u) << "not answered";
  EXPECT_EQ(box.cycles(), c + 1);
  EXPECT_EQ(sensors(d.step()).size(), 1u) << "the driver's next Command is answered";
  EXPECT_EQ(box.cycles(), c + 2);
}

TEST(BoxFaults, RepeatedAndMalformedCommands)
{
  Box box(rig(), memo(), lockstepConfig());
  Outbox out;
  box.handleFrame(command(5), out);
  ASSERT_EQ(sensors(out).size(), 1u);
  const uint64_t c = box.cycles();
  out.clear();
  box.handleFrame(command(5), out);  // duplicate from the driver side
  EXPECT_EQ(out.count, 0);
  EXPECT_EQ(box.cycles(), c + 1) << "every Command frame is one lockstep cycle (the watchdog counts as in real time)";
  EXPECT_TRUE(box.faultFlags() & sc::fault::kSequence);
  EXPECT_TRUE(box.motorsOn() == false);
  sc::Frame bad = command(6);
  bad.dlc = 3;
  out.clear();
  box.handleFrame(bad, out);
  EXPECT_EQ(sensors(out).size(), 0u);
  EXPECT_TRUE(box.faultFlags() & sc::fault::kBadFrame);
  // heartbeat reports the bad frame count
  Driver d{ box, 6 };
  std::vector<sc::Heartbeat> hb;
  for (int k = 0; k < 260; ++k)
    for (const auto& h : decoded<sc::Heartbeat>(d.step(), sc::MessageKind::kHeartbeat))
      hb.push_back(h);
  ASSERT_FALSE(hb.empty());
  EXPECT_EQ(hb[0].bad_frames, 2);  // the duplicate and the short frame (protocol rules 1, 5)
  EXPECT_FALSE(box.faultFlags() & sc::fault::kBadFrame) << "informational: cleared by a valid command";
}

TEST(BoxFaults, EstopCommandAndButton)
{
  Box box(rig(), memo(), lockstepConfig());
  Driver d{ box };
  d.step();  // acknowledges the power-up
  d.step(true, 200, 200);
  ASSERT_TRUE(box.motorsOn());
  auto s = sensors(d.step(true, 200, 200, false, true));
  EXPECT_FALSE(box.motorsOn());
  EXPECT_TRUE(s[0].estop_active);
  d.step(false, 0, 0, true);
  d.step(true, 200, 200);
  EXPECT_TRUE(box.motorsOn());
  box.pressEstopButton();
  EXPECT_FALSE(box.motorsOn());
  EXPECT_TRUE(box.faultFlags() & sc::fault::kEstopButton);
}

TEST(BoxFaults, ValidationNamesTheField)
{
  FaultSettings f;
  f.drop_rx = 1.5;
  Box box(rig(), memo(), lockstepConfig());
  try
  {
    box.setFaults(f);
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("faults/drop_rx"), std::string::npos);
  }
  BoxConfig c = lockstepConfig();
  c.watchdog_100us = 1;
  EXPECT_THROW(Box(rig(), memo(), c), std::invalid_argument);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
