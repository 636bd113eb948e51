// The timing/error rules of doc/protocol.md, executed: BoxProtocol (watchdog, acceptance,
// fault latch/clear, heartbeat/emergency scheduling) and DriverLink (sensor matching, misses,
// comm fault and recovery), alone and against each other.
#include <gtest/gtest.h>

#include "skater_can/box_protocol.h"

using namespace skater_can;
using namespace std::chrono_literals;
using std::chrono::nanoseconds;

namespace
{
Frame command(uint8_t seq, bool enable = false, std::array<int16_t, 2> sp = { { 0, 0 } }, bool estop = false,
              bool clear = false)
{
  CommandFrame c;
  c.seq = seq;
  c.setpoint = sp;
  c.enable = enable;
  c.estop = estop;
  c.clear_fault = clear;
  return encode(c);
}

SensorFrame answerOf(const Frame& f)
{
  SensorFrame s;
  EXPECT_TRUE(decode(f, s).ok());
  return s;
}

/// poll() and return the frames as (emergency?, heartbeat?) decoded.
struct Polled
{
  bool has_emergency = false, has_heartbeat = false;
  Emergency emergency;
  Heartbeat heartbeat;
};
Polled poll(BoxProtocol& box, nanoseconds now, uint16_t hw = 0)
{
  std::array<Frame, 2> out;
  const size_t n = box.poll(now, hw, out);
  Polled p;
  for (size_t i = 0; i < n; ++i)
  {
    if (decode(out[i], p.emergency).ok())
      p.has_emergency = true;
    else if (decode(out[i], p.heartbeat).ok())
      p.has_heartbeat = true;
    else
      ADD_FAILURE() << "poll produced " << toString(out[i]);
  }
  return p;
}
}  // namespace

TEST(Box, AcceptsNextAndJumpRejectsRepeatAndOutOfOrderAndInvalid)
{
  BoxProtocol box;
  BoxSample sample;
  sample.pot = { { 1000, 3000 } };
  sample.encoder = 65535;
  Frame ans;
  ASSERT_TRUE(box.onFrame(command(200, false, { { 0, 0 } }, false, true), 0ms, sample, ans)) << "first command: any "
                                                                                                "seq";
  SensorFrame s = answerOf(ans);
  EXPECT_EQ(s.seq_echo, 200);
  EXPECT_EQ(s.pot[1], 3000);
  EXPECT_EQ(s.encoder, 65535);
  EXPECT_FALSE(s.seq_anomaly);
  EXPECT_FALSE(s.power_up) << "acknowledged by ClearFault with Enable = 0";
  EXPECT_EQ(box.state(), BoxState::kDisabled);
  ASSERT_TRUE(box.onFrame(command(201), 400us, sample, ans));
  EXPECT_FALSE(box.onFrame(command(201), 800us, sample, ans)) << "repeat is not answered";
  EXPECT_FALSE(box.onFrame(command(199), 900us, sample, ans)) << "out of order is not answered";
  EXPECT_EQ(box.badFrames(), 2);
  EXPECT_TRUE(box.faultFlags() & fault::kSequence);
  EXPECT_EQ(box.latchedFaults(), 0) << "sequence errors are informational";
  ASSERT_TRUE(box.onFrame(command(205), 1ms, sample, ans)) << "jump: commands lost, newest applied";
  EXPECT_TRUE(answerOf(ans).seq_anomaly);
  EXPECT_FALSE(box.faultFlags() & fault::kSequence) << "cleared by the next valid command";
  Frame bad = command(206);
  bad.data[4] |= 0x80;  // reserved bit 39
  EXPECT_FALSE(box.onFrame(bad, 1100us, sample, ans));
  EXPECT_TRUE(box.faultFlags() & fault::kBadFrame);
  EXPECT_EQ(box.badFrames(), 3);
  Frame ext = command(206);
  ext.id |= kEffFlag;
  EXPECT_FALSE(box.onFrame(ext, 1150us, sample, ans));
  EXPECT_FALSE(box.onFrame(encode(Heartbeat()), 1160us, sample, ans)) << "not a command: ignored";
  EXPECT_EQ(box.badFrames(), 4);
  ASSERT_TRUE(box.onFrame(command(206, true, { { 500, -500 } }), 1200us, sample, ans));
  EXPECT_EQ(box.state(), BoxState::kEnabled);
  EXPECT_EQ(box.setpoint()[1], -500);
  EXPECT_TRUE(answerOf(ans).motors_enabled);
}

TEST(Box, PowerUpIsFlaggedAndEnableIgnoredUntilAcknowledged)
{
  // protocol 2: a box that (re)starts says so in every Sensor and does not enable its
  // amplifiers on a driver's Enable = 1 until that driver acknowledges the power-up
  BoxProtocol box;
  BoxSample sample;
  Frame ans;
  nanoseconds t = 0ns;
  uint8_t seq = 10;
  for (int k = 0; k < 5; ++k, t += 400us)
  {
    ASSERT_TRUE(box.onFrame(command(seq++, true, { { 700, 700 } }), t, sample, ans));
    EXPECT_TRUE(answerOf(ans).power_up);
    EXPECT_FALSE(answerOf(ans).motors_enabled);
    EXPECT_FALSE(box.amplifiersOn());
    EXPECT_EQ(box.setpoint()[0], 0);
    EXPECT_EQ(box.state(), BoxState::kInit);
    EXPECT_EQ(box.latchedFaults(), 0) << "a power-up is not a fault";
  }
  ASSERT_TRUE(box.onFrame(command(seq++, true, { { 0, 0 } }, false, true), t, sample, ans));
  EXPECT_TRUE(answerOf(ans).power_up) << "ClearFault with Enable = 1 is no acknowledgement";
  t += 400us;
  ASSERT_TRUE(box.onFrame(command(seq++, false, { { 0, 0 } }, false, true), t, sample, ans));
  EXPECT_FALSE(answerOf(ans).power_up);
  EXPECT_EQ(box.state(), BoxState::kDisabled);
  t += 400us;
  ASSERT_TRUE(box.onFrame(command(seq++, true, { { 700, 700 } }), t, sample, ans));
  EXPECT_TRUE(box.amplifiersOn());
  EXPECT_EQ(box.setpoint()[0], 700);
  // a power cycle (a new BoxProtocol) flags it again
  box = BoxProtocol();
  ASSERT_TRUE(box.onFrame(command(seq++, true, { { 700, 700 } }), t, sample, ans));
  EXPECT_TRUE(answerOf(ans).power_up);
  EXPECT_FALSE(box.amplifiersOn());
}

TEST(Box, SequenceJumpsAreBoundedByTheWatchdog)
{
  // With the default 2 ms watchdog at most 5 commands can be lost without a watchdog fault,
  // so a Command more than 6 ahead is not the driver's: not applied, not answered.
  BoxProtocol box;
  EXPECT_EQ(box.maxJump(), 6);
  BoxSample sample;
  Frame ans;
  ASSERT_TRUE(box.onFrame(command(0, false, { { 0, 0 } }, false, true), 0us, sample, ans));
  ASSERT_TRUE(box.onFrame(command(1, true, { { 300, 300 } }), 400us, sample, ans));
  EXPECT_FALSE(box.onFrame(command(8, true, { { 2000, 2000 } }), 500us, sample, ans)) << "7 ahead";
  EXPECT_FALSE(box.onFrame(command(100, true, { { 2000, 2000 } }), 600us, sample, ans)) << "99 ahead";
  EXPECT_EQ(box.setpoint()[0], 300);
  EXPECT_TRUE(box.faultFlags() & fault::kSequence);
  ASSERT_TRUE(box.onFrame(command(2, true, { { 310, 310 } }), 800us, sample, ans)) << "the driver's next";
  ASSERT_TRUE(box.onFrame(command(8, true, { { 320, 320 } }), 1200us, sample, ans)) << "6 ahead: 5 lost";
  EXPECT_TRUE(answerOf(ans).seq_anomaly);
  BoxConfig slow;
  slow.watchdog_100us = 250;  // 25 ms = 62.5 periods
  EXPECT_EQ(BoxProtocol(slow).maxJump(), 63);
}

TEST(Box, WatchdogStopsMotorsLatchesAndNeedsAnExplicitClear)
{
  BoxConfig cfg;
  cfg.watchdog_100us = 20;  // 2.0 ms
  BoxProtocol box(cfg);
  BoxSample sample;
  Frame ans;
  nanoseconds t = 0ns;
  Polled p = poll(box, t);
  EXPECT_TRUE(p.has_heartbeat);
  EXPECT_EQ(p.heartbeat.state, BoxState::kInit);
  EXPECT_EQ(p.heartbeat.watchdog_100us, 20);
  ASSERT_TRUE(box.onFrame(command(255, false, { { 0, 0 } }, false, true), t, sample, ans));  // acknowledge
  t += 400us;
  uint8_t seq = 0;
  for (; seq < 10; ++seq, t += 400us)
  {
    ASSERT_TRUE(box.onFrame(command(seq, true, { { 100, 100 } }), t, sample, ans));
    EXPECT_FALSE(poll(box, t).has_emergency);
  }
  EXPECT_TRUE(box.amplifiersOn());
  // Commands stop. At 2.0 ms after the last one nothing happens yet; just after, the watchdog fires.
  const nanoseconds last = t - 400us;
  EXPECT_FALSE(poll(box, last + 2ms).has_emergency);
  EXPECT_TRUE(box.amplifiersOn());
  p = poll(box, last + 2ms + 1us);
  ASSERT_TRUE(p.has_emergency);
  EXPECT_EQ(p.emergency.code, FaultCode::kWatchdog);
  EXPECT_EQ(p.emergency.fault_flags, fault::kWatchdog);
  EXPECT_FALSE(box.amplifiersOn());
  EXPECT_EQ(box.setpoint()[0], 0);
  EXPECT_EQ(box.state(), BoxState::kFault);
  EXPECT_FALSE(poll(box, last + 3ms).has_emergency) << "one emergency per event";
  // Commands come back (any seq resynchronises) but the fault stays latched, also with Enable.
  t = last + 5ms;
  ASSERT_TRUE(box.onFrame(command(77, true, { { 100, 100 } }), t, sample, ans));
  SensorFrame s = answerOf(ans);
  EXPECT_TRUE(s.fault_latched);
  EXPECT_FALSE(s.motors_enabled);
  EXPECT_FALSE(s.seq_anomaly) << "after a watchdog fault the first command resynchronises";
  ASSERT_TRUE(box.onFrame(command(78, true, { { 100, 100 } }, false, true), t += 400us, sample, ans));
  EXPECT_EQ(box.state(), BoxState::kFault) << "clear with Enable = 1 is refused";
  ASSERT_TRUE(box.onFrame(command(79, false, { { 0, 0 } }, false, true), t += 400us, sample, ans));
  EXPECT_EQ(box.state(), BoxState::kDisabled);
  EXPECT_EQ(box.latchedFaults(), 0);
  // The "cleared" Emergency waits for the 10 ms inhibit time after the watchdog one.
  uint8_t next = 80;
  p = poll(box, t);
  while (!p.has_emergency && t < last + 20ms)
  {
    ASSERT_TRUE(box.onFrame(command(next++), t += 400us, sample, ans));
    p = poll(box, t);
  }
  ASSERT_TRUE(p.has_emergency);
  EXPECT_GE(t, last + 2ms + 1us + 10ms);
  EXPECT_LT(t, last + 2ms + 1us + 10ms + 400us);
  EXPECT_EQ(p.emergency.code, FaultCode::kCleared);
  EXPECT_EQ(p.emergency.fault_flags, 0);
  EXPECT_EQ(p.emergency.counter, 1);
  ASSERT_TRUE(box.onFrame(command(next, true, { { 7, 8 } }), t += 400us, sample, ans));
  EXPECT_TRUE(box.amplifiersOn());
  EXPECT_EQ(box.setpoint()[1], 8);
}

TEST(Box, RepeatedCommandsDoNotFeedTheWatchdog)
{
  BoxProtocol box;  // 2 ms
  BoxSample sample;
  Frame ans;
  ASSERT_TRUE(box.onFrame(command(1, true), 0ms, sample, ans));
  for (nanoseconds t = 400us; t <= 2ms; t += 400us)
  {
    EXPECT_FALSE(box.onFrame(command(1, true), t, sample, ans));
    poll(box, t);
  }
  EXPECT_EQ(box.latchedFaults(), 0);
  poll(box, 2400us);
  EXPECT_TRUE(box.latchedFaults() & fault::kWatchdog) << "a driver stuck re-sending one frame trips the watchdog";
  EXPECT_FALSE(box.amplifiersOn());
}

TEST(Box, LateCommandAfterExpiryLatchesEvenWithoutPoll)
{
  BoxProtocol box;
  BoxSample sample;
  Frame ans;
  ASSERT_TRUE(box.onFrame(command(1, true), 0ms, sample, ans));
  ASSERT_TRUE(box.onFrame(command(2, true), 5ms, sample, ans));
  EXPECT_TRUE(answerOf(ans).fault_latched);
  EXPECT_FALSE(box.amplifiersOn());
}

TEST(Box, EstopAndHardwareFaultsLatchUntilTheCauseIsGoneAndCleared)
{
  BoxProtocol box;
  BoxSample sample;
  Frame ans;
  nanoseconds t = 0ns;
  poll(box, t);
  ASSERT_TRUE(box.onFrame(command(1, true), t, sample, ans));
  ASSERT_TRUE(box.onFrame(command(2, true, { { 0, 0 } }, true), t += 400us, sample, ans));
  SensorFrame s = answerOf(ans);
  EXPECT_TRUE(s.estop_active);
  EXPECT_FALSE(s.motors_enabled);
  Polled p = poll(box, t);
  ASSERT_TRUE(p.has_emergency);
  EXPECT_EQ(p.emergency.code, FaultCode::kEstopCommand);
  // The button is pressed while the command estop is latched; 2 ms later an overcurrent.
  sample.hw_faults = fault::kEstopButton;
  ASSERT_TRUE(box.onFrame(command(3), t += 400us, sample, ans));
  p = poll(box, t, sample.hw_faults);
  EXPECT_FALSE(p.has_emergency) << "inhibit time: at most one emergency per 10 ms";
  ASSERT_TRUE(box.onFrame(command(4), t += 400us, sample, ans));
  p = poll(box, t, fault::kOvercurrent2 | sample.hw_faults);
  EXPECT_FALSE(p.has_emergency);
  uint8_t seq = 5;
  for (int i = 0; i < 25; ++i)  // 10 ms of commands: the watchdog stays fed
  {
    ASSERT_TRUE(box.onFrame(command(seq++), t += 400us, sample, ans));
    p = poll(box, t, sample.hw_faults);
    if (p.has_emergency)
      break;
  }
  ASSERT_TRUE(p.has_emergency) << "deferred emergency after the inhibit time";
  EXPECT_EQ(p.emergency.code, FaultCode::kEstopButton);
  EXPECT_EQ(p.emergency.fault_flags, fault::kEstopCommand | fault::kEstopButton | fault::kOvercurrent2);
  // Clear while the button is still pressed: only the gone causes clear.
  ASSERT_TRUE(box.onFrame(command(seq++, false, { { 0, 0 } }, false, true), t += 400us, sample, ans));
  EXPECT_EQ(box.latchedFaults(), fault::kEstopButton);
  EXPECT_EQ(box.state(), BoxState::kFault);
  sample.hw_faults = 0;
  ASSERT_TRUE(box.onFrame(command(seq++, false, { { 0, 0 } }, false, true), t += 400us, sample, ans));
  EXPECT_EQ(box.latchedFaults(), 0);
  EXPECT_EQ(box.state(), BoxState::kDisabled);
}

TEST(Box, HeartbeatEvery100msWithCountersAndNoBurstAfterAStall)
{
  BoxProtocol box;
  int beats = 0;
  uint8_t last_counter = 0;
  for (nanoseconds t = 0ns; t <= 1s; t += 400us)
  {
    const Polled p = poll(box, t);
    if (p.has_heartbeat)
    {
      if (beats > 0)
        EXPECT_EQ(p.heartbeat.counter, static_cast<uint8_t>(last_counter + 1));
      last_counter = p.heartbeat.counter;
      ++beats;
    }
  }
  EXPECT_EQ(beats, 11);  // t = 0, 100, ..., 1000 ms
  EXPECT_TRUE(poll(box, 5s).has_heartbeat);
  EXPECT_FALSE(poll(box, 5s + 1ms).has_heartbeat) << "no catch-up burst after a stall";
}

TEST(Box, ConfigErrorsNameKeyValueAndRange)
{
  BoxConfig c;
  c.watchdog_100us = 3;
  try
  {
    BoxProtocol b(c);
    ADD_FAILURE();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("watchdog_100us = 3 outside [4, 250]"), std::string::npos) << e.what();
  }
  c = BoxConfig();
  c.heartbeat_period = 5ms;
  EXPECT_THROW(BoxProtocol{ c }, std::invalid_argument);
  c = BoxConfig();
  c.emergency_inhibit = 1ms;
  EXPECT_THROW(BoxProtocol{ c }, std::invalid_argument);
  DriverLinkConfig d;
  d.max_missed = 0;
  EXPECT_THROW(DriverLink{ d }, std::invalid_argument);
  d = DriverLinkConfig();
  d.heartbeat_timeout = 50ms;
  EXPECT_THROW(DriverLink{ d }, std::invalid_argument);
}

TEST(Driver, ClassifiesSensorsAndForcesDisableUntilTheLinkIsUp)
{
  DriverLink link;
  Frame cmd;
  ASSERT_TRUE(link.makeCommand({ { 300, -300 } }, true, false, false, 0ns, cmd).ok());
  CommandFrame c;
  ASSERT_TRUE(decode(cmd, c).ok());
  EXPECT_FALSE(c.enable) << "no heartbeat yet: enable forced off";
  EXPECT_EQ(c.setpoint[0], 0);
  EXPECT_EQ(link.onFrame(encode(Heartbeat()), 100us), LinkEvent::kHeartbeat);
  SensorFrame s;
  s.seq_echo = c.seq;
  s.encoder = 65530;
  EXPECT_EQ(link.onFrame(encode(s), 200us), LinkEvent::kFreshSensor);
  EXPECT_EQ(link.onFrame(encode(s), 210us), LinkEvent::kRepeatedSensor);
  EXPECT_TRUE(link.endCycle(300us));
  EXPECT_TRUE(link.commOk());
  ASSERT_TRUE(link.makeCommand({ { 300, -300 } }, true, false, false, 400us, cmd).ok());
  ASSERT_TRUE(decode(cmd, c).ok());
  EXPECT_TRUE(c.enable);
  EXPECT_EQ(c.seq, 1);
  EXPECT_EQ(c.setpoint[0], 300);
  SensorFrame late = s;
  late.seq_echo = 0;
  EXPECT_EQ(link.onFrame(encode(late), 450us), LinkEvent::kRepeatedSensor);
  SensorFrame foreign = s;
  foreign.seq_echo = 100;
  EXPECT_EQ(link.onFrame(encode(foreign), 460us), LinkEvent::kForeignSensor);
  s.seq_echo = 1;
  s.encoder = 4;  // +10 across the wrap
  EXPECT_EQ(link.onFrame(encode(s), 500us), LinkEvent::kFreshSensor);
  EXPECT_EQ(link.encoderCount(), 65540);
  // Cycle 2's answer arrives only after cycle 3 started: late.
  ASSERT_TRUE(link.makeCommand({ { 0, 0 } }, true, false, false, 800us, cmd).ok());
  EXPECT_TRUE(link.endCycle(1100us));
  ASSERT_TRUE(link.makeCommand({ { 0, 0 } }, true, false, false, 1200us, cmd).ok());
  s.seq_echo = 2;
  EXPECT_EQ(link.onFrame(encode(s), 1250us), LinkEvent::kLateSensor);
  EXPECT_EQ(link.counters().late, 1U);
  EXPECT_EQ(link.counters().missed, 1U);
  // Out-of-range set-points are refused and do not consume a sequence number.
  EXPECT_EQ(link.makeCommand({ { 5000, 0 } }, true, false, false, 1300us, cmd).code, ErrorCode::kOutOfRange);
  Frame bad = encode(Heartbeat());
  bad.data[0] = 9;
  EXPECT_EQ(link.onFrame(bad, 1400us), LinkEvent::kVersionMismatch);
  EXPECT_FALSE(link.commOk());
  ASSERT_TRUE(link.makeCommand({ { 100, 0 } }, true, false, false, 1500us, cmd).ok());
  ASSERT_TRUE(decode(cmd, c).ok());
  EXPECT_EQ(c.seq, 4);
  EXPECT_FALSE(c.enable) << "never enable against another protocol version";
}

TEST(DriverAndBox, LoopWithLossesFaultsAndRecovers)
{
  // 2500 Hz for 1 s of simulated time; the bus loses Sensor frames in bursts. The driver must
  // survive isolated losses, declare a comm fault after 5 in a row (while the box's 2 ms
  // watchdog stops the motors), and both must recover by the rules.
  BoxProtocol box;
  DriverLink link;
  BoxSample sample;
  std::array<Frame, 2> out;
  bool box_faulted = false, driver_faulted = false, recovered = false;
  int64_t truth = 0;
  for (int k = 0; k < 2500; ++k)
  {
    const nanoseconds t = k * 400us;
    for (size_t i = 0, n = box.poll(t, 0, out); i < n; ++i)
    {
      const LinkEvent ev = link.onFrame(out[i], t);
      if (ev == LinkEvent::kEmergency && link.lastEmergency().code == FaultCode::kWatchdog)
        box_faulted = true;
    }
    const bool clear = link.lastSensor().fault_latched && link.commOk();  // as a driver sees it
    Frame cmd;
    ASSERT_TRUE(link.makeCommand({ { 200, -200 } }, !clear, false, clear, t, cmd).ok());
    const bool command_lost = (k >= 1000 && k < 1010)   // 4 ms outage: trips the watchdog
                              || k == 500 || k == 501;  // 2 commands lost: a seq jump the box sees
    const bool sensor_lost = k % 97 == 0;               // isolated losses
    truth += 30;
    sample.encoder = static_cast<uint16_t>(truth & 0xFFFF);
    Frame ans;
    if (!command_lost && box.onFrame(cmd, t + 50us, sample, ans) && !sensor_lost)
      link.onFrame(ans, t + 250us);
    const bool ok = link.endCycle(t + 350us);
    if (!ok && k > 100)
      driver_faulted = true;
    if (driver_faulted && ok && box.amplifiersOn())
      recovered = true;
  }
  EXPECT_TRUE(box_faulted) << "the 4 ms outage must trip the 2 ms watchdog";
  EXPECT_TRUE(driver_faulted) << "10 missed cycles must exceed max_missed = 5";
  EXPECT_TRUE(recovered) << "after the outage: clear, re-enable";
  EXPECT_TRUE(box.amplifiersOn());
  EXPECT_GT(link.counters().missed, 20U);
  EXPECT_EQ(link.counters().comm_faults, 1U);
  EXPECT_GE(link.counters().box_seq_anomalies, 1U) << "the box saw the command gap";
  // Unwrapping survives every loss: the last fresh sample is within one step of the truth.
  EXPECT_NEAR(static_cast<double>(link.encoderCount()), static_cast<double>(truth), 30.0 * 2);
  EXPECT_GT(truth, 65536) << "the test crossed the 16-bit wrap";
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

namespace
{
/// One lockstep-style cycle of a DriverLink against a BoxProtocol (both directions in order):
/// returns the link's fault bits after the cycle. `tamper` may rewrite the box's frames.
struct Pair
{
  BoxProtocol box;
  DriverLink link;
  BoxSample sample;
  nanoseconds t{ 0 };
  bool drop_heartbeats = false;
  uint8_t heartbeat_version = kProtocolVersion;
  explicit Pair(DriverLinkConfig c = DriverLinkConfig()) : link(c)
  {
    sample.pot = { { 2000, 2000 } };
  }
  uint16_t cycle(bool enable, bool clear = false)
  {
    Frame cmd, ans;
    EXPECT_TRUE(link.makeCommand({ { 100, 100 } }, enable, false, clear, t, cmd).ok());
    if (box.onFrame(cmd, t, sample, ans))
      link.onFrame(ans, t);
    std::array<Frame, 2> out;
    const size_t n = box.poll(t, 0, out);
    for (size_t i = 0; i < n; ++i)
    {
      Frame f = out[i];
      if (kindOf(f) == MessageKind::kHeartbeat)
      {
        if (drop_heartbeats)
          continue;
        f.data[0] = heartbeat_version;  // a man in the middle rewriting the version
      }
      link.onFrame(f, t);
    }
    link.endCycle(t);
    t += 400us;
    return link.faults();
  }
  /// Start-up: acknowledge the power-up, then run enabled until the link is up.
  void start()
  {
    for (int k = 0; k < 5; ++k)
      cycle(false, true);
    for (int k = 0; k < 5; ++k)
      ASSERT_EQ(cycle(true), 0) << k;
    ASSERT_TRUE(box.amplifiersOn());
  }
};
}  // namespace

TEST(DriverLinkTrust, BoxResetIsSeenInTheCycleItHappensAndEnableIsWithheld)
{
  Pair p;
  p.start();
  p.sample.encoder = 1050;
  p.cycle(true);
  const int64_t before = p.link.encoderCount();
  p.box = BoxProtocol();  // power cycle: counters and encoder restart
  p.sample.encoder = 3;
  EXPECT_TRUE(p.cycle(true) & link_fault::kBoxReset) << "in the first cycle after the reset";
  EXPECT_EQ(p.link.counters().box_resets, 1U);
  EXPECT_EQ(p.link.encoderCount(), before) << "re-homed: the counter's restart is not motion";
  // the link withholds Enable until the driver acknowledges the new power-up
  Frame cmd;
  ASSERT_TRUE(p.link.makeCommand({ { 100, 100 } }, true, false, false, p.t, cmd).ok());
  CommandFrame c;
  ASSERT_TRUE(decode(cmd, c).ok());
  EXPECT_FALSE(c.enable);
  EXPECT_EQ(c.setpoint[0], 0);
  // acknowledging (ClearFault, Enable = 0) ends it: the answer to that command says so
  EXPECT_FALSE(p.cycle(false, true) & link_fault::kBoxReset);
  p.sample.encoder = 5;
  EXPECT_EQ(p.cycle(true), 0);
  EXPECT_EQ(p.link.encoderCount(), before + 2) << "continues from the last count before the reset";
}

TEST(DriverLinkTrust, HeartbeatLossAfterTheTimeoutAndVersionMismatchAtOnce)
{
  Pair p;
  p.start();
  p.drop_heartbeats = true;
  int cycles = 0;
  while (!(p.cycle(true) & link_fault::kHeartbeatLost) && cycles < 2000)
    ++cycles;
  // the last heartbeat came at a multiple of 100 ms; lost once 300 ms have passed since it
  EXPECT_GE(cycles, 500) << "not before 2 periods";
  EXPECT_LE(cycles, 1000) << "300 ms after the last heartbeat = within 3 periods of the drop";
  EXPECT_FALSE(p.link.commOk());
  p.drop_heartbeats = false;
  for (int k = 0; k < 300; ++k)
    p.cycle(true);
  EXPECT_FALSE(p.link.faults() & link_fault::kHeartbeatLost);
  p.heartbeat_version = 1;
  cycles = 0;
  while (!(p.cycle(true) & link_fault::kVersion) && cycles < 300)
    ++cycles;
  EXPECT_LE(cycles, 250) << "at the next heartbeat";
  EXPECT_EQ(p.link.boxVersion(), 1);
  Frame cmd;
  ASSERT_TRUE(p.link.makeCommand({ { 100, 100 } }, true, false, false, p.t, cmd).ok());
  CommandFrame c;
  ASSERT_TRUE(decode(cmd, c).ok());
  EXPECT_FALSE(c.enable) << "never enable against another protocol version";
}

TEST(DriverLinkTrust, ForeignCommandsAndEncoderJumpsAreEventsOfTheirCycle)
{
  DriverLinkConfig cfg;
  cfg.encoder_max_rate = 2500.0 * 4;  // 4 counts per 400 us cycle
  Pair p(cfg);
  p.start();
  CommandFrame stranger;
  stranger.seq = 77;
  stranger.enable = true;
  EXPECT_EQ(p.link.onFrame(encode(stranger), p.t), LinkEvent::kForeignCommand);
  EXPECT_TRUE(p.cycle(true) & link_fault::kForeignCommand);
  EXPECT_FALSE(p.cycle(true) & link_fault::kForeignCommand) << "an event: gone the next cycle";
  EXPECT_EQ(p.link.counters().foreign_commands, 1U);
  const int64_t c0 = p.link.encoderCount();
  p.sample.encoder = static_cast<uint16_t>(p.sample.encoder + 6);  // 4 + slack 2: plausible
  EXPECT_FALSE(p.cycle(true) & link_fault::kEncoderJump);
  EXPECT_EQ(p.link.encoderCount(), c0 + 6);
  p.sample.encoder = static_cast<uint16_t>(p.sample.encoder + 500);  // a glitch
  EXPECT_TRUE(p.cycle(true) & link_fault::kEncoderJump);
  EXPECT_EQ(p.link.encoderCount(), c0 + 6) << "the glitch is not motion: re-homed";
  EXPECT_EQ(p.link.encoderRehomed(), 500);
  p.sample.encoder = static_cast<uint16_t>(p.sample.encoder + 1);
  EXPECT_FALSE(p.cycle(true) & link_fault::kEncoderJump);
  EXPECT_EQ(p.link.encoderCount(), c0 + 7);
}

TEST(DriverLinkTrust, AForgedEmergencyIsReportedNotBelieved)
{
  Pair p;
  p.start();
  Emergency e;
  e.code = FaultCode::kWatchdog;
  e.fault_flags = fault::kWatchdog;
  EXPECT_EQ(p.link.onFrame(encode(e), p.t), LinkEvent::kEmergency);
  EXPECT_FALSE(p.cycle(true) & link_fault::kBoxFault) << "the box's own Sensor says nothing is latched";
  p.box = BoxProtocol();
  // a real latched fault (an e-stop) is the Sensor's word
  Pair q;
  q.start();
  Frame cmd, ans;
  ASSERT_TRUE(q.link.makeCommand({ { 0, 0 } }, false, true, false, q.t, cmd).ok());
  ASSERT_TRUE(q.box.onFrame(cmd, q.t, q.sample, ans));
  q.link.onFrame(ans, q.t);
  q.link.endCycle(q.t);
  EXPECT_TRUE(q.link.faults() & link_fault::kBoxFault);
}
