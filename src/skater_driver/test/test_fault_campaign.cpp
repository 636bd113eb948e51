// The fault campaign of issue 12: the driver's core (Controller + RtLoop) against the
// simulator's box (skater_sim::Box + BoxRunner, the code the sim node runs), lockstep, on the
// in-process loopback bus (what SocketCAN does: every node sees every other node's frames) and
// on the UDP transport. Each case injects one fault - through the box (reset, encoder glitch,
// stuck pot, corrupted answers), a man in the middle on the driver's bus (heartbeats dropped,
// version rewritten) or a third node (a stranger's Commands, a forged Emergency, a hostile UDP
// sender) - and asserts the named fault, the cycles from injection to detection against the
// bound of doc/driver.md, zero DAC from the latching cycle on, and a clean reset afterwards.
// It prints one table row per case (fault, cycles to detect, DAC counts x cycles before zero).
// The loop runs on the gated lockstep clock: it stands still while the test injects, so each
// injection takes effect at a fixed cycle and every count below is exact and repeatable.
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"

#include <gtest/gtest.h>
#include <skater_can/bus.h>
#include <skater_can/codec.h>
#include <skater_can/udp_bus.h>
#include <skater_description/planar_model.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <thread>

using namespace skater_driver;
namespace sc = skater_can;

namespace
{
/// The driver's bus with a man in the middle: drops Heartbeats or rewrites their version.
class MitmBus : public sc::Bus
{
public:
  explicit MitmBus(std::unique_ptr<sc::Bus> inner) : inner_(std::move(inner))
  {
  }
  std::atomic<bool> drop_heartbeats{ false };
  std::atomic<int> heartbeat_version{ sc::kProtocolVersion };
  bool send(const sc::Frame& f) override
  {
    return inner_->send(f);
  }
  sc::ReceiveResult receive(sc::Frame& f, std::chrono::nanoseconds timeout) override
  {
    for (;;)
    {
      const sc::ReceiveResult r = inner_->receive(f, timeout);
      if (r.status != sc::ReceiveStatus::kFrame || sc::kindOf(f) != sc::MessageKind::kHeartbeat)
        return r;
      if (drop_heartbeats)
        continue;
      f.data[0] = static_cast<uint8_t>(heartbeat_version.load());
      return r;
    }
  }
  sc::BusStats stats() const override
  {
    return inner_->stats();
  }
  std::string description() const override
  {
    return "mitm:" + inner_->description();
  }
  std::string lastError() const override
  {
    return inner_->lastError();
  }

private:
  std::unique_ptr<sc::Bus> inner_;
};

struct Row
{
  const char* fault;
  long cycles;
  long dac_cycles;
  long saturated;
};
/// DAC counts at the supply voltage (the controller's motor model: V / (amp_gain x volts per count))
const int kDacSaturated =
    static_cast<int>(MotorParams().supply_voltage / (MotorParams().amp_gain * sc::kDacVoltsPerCount));
/// doc/driver.md: at most this many saturated cycles before a stuck pot latches (35 ms)
constexpr long kStuckSaturatedBound = 88;
std::vector<Row>& table()
{
  static std::vector<Row> t;
  return t;
}

struct Rig
{
  skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  std::unique_ptr<sc::Bus> box_bus;
  MitmBus* mitm = nullptr;
  std::unique_ptr<skater_sim::Box> box;
  std::unique_ptr<skater_sim::BoxRunner> runner;
  std::unique_ptr<Controller> ctl;
  std::unique_ptr<RtLoop> loop;
  Recorder rec{ 200000, 10 };
  uint32_t next_id = 1;
  long last_saturated = 0;  ///< saturated cycles before the last expectLatch's latch

  Rig(std::unique_ptr<sc::Bus> drv_bus, std::unique_ptr<sc::Bus> bx_bus, double lockstep_timeout = 30.0)
    : box_bus(std::move(bx_bus))
  {
    skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
    bc.lockstep = true;
    box.reset(new skater_sim::Box(rig, skater_sim::rigConfig(rig), bc));
    runner.reset(new skater_sim::BoxRunner(*box, *box_bus, 10));
    runner->start(false);
    ControllerParams p;
    p.clear_fault_cycles = 50;
    PotCalibration cal;
    for (auto& m : cal.arm)
    {
      m.gain = 5.93 / 4095;  // nominal map (the box's pots have their default errors)
      m.offset = 0.2;
    }
    ctl.reset(new Controller(rig, p, cal));
    LoopConfig lc;
    lc.lockstep = true;
    lc.sched_fifo = false;
    lc.lock_memory = false;
    lc.lockstep_timeout = lockstep_timeout;  // wall time for a lost answer (only the corruption case has any)
    lc.gated = true;
    lc.link.encoder_max_rate = 30.0 * p.encoder_counts_per_rev / (2 * M_PI);  // driver.yaml's 30 rad/s
    auto m = std::make_unique<MitmBus>(std::move(drv_bus));
    mitm = m.get();
    loop.reset(new RtLoop(*ctl, std::move(m), lc));
    loop->start();
  }
  ~Rig()
  {
    loop->stop();
    runner->stop();
  }
  void drain()
  {
    CycleRecord r;
    RawFrame f;
    while (loop->popRecord(r))
      rec.add(r);
    while (loop->popFrame(f))
    {
    }
  }
  /// Runs the gated clock to cycle n (or on, while the controller is busy) and waits till it stands.
  bool waitCycles(uint64_t n)
  {
    const uint64_t now = loop->cycles();
    const uint64_t target = loop->grant(n > now ? n - now : 0);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (!loop->reached(target) && std::chrono::steady_clock::now() < end)
    {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    drain();
    return loop->cycles() >= n;
  }
  /// The clock standing still (after start-up or a request's one cycle).
  void settle()
  {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!loop->idle() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    drain();
  }
  Event::Type ask(Request r)
  {
    r.id = next_id++;
    EXPECT_TRUE(loop->request(r));
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    Event e;
    while (std::chrono::steady_clock::now() < end)
    {
      while (loop->popEvent(e))
        if (e.id == r.id && (e.type == Event::kAccepted || e.type == Event::kRejected))
        {
          settle();  // the request's cycle, and any work it started, done: the clock stands
          return e.type;
        }
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return Event::kNone;
  }
  /// Start-up, hold, then a move to a known shape and 0.3 s of hold.
  void start()
  {
    settle();  // start-up (the fault clearing), then the clock stands
    ASSERT_TRUE(waitCycles(300));
    ASSERT_EQ(ctl->faults(), 0u) << faultNames(ctl->faults());
    Request h;
    h.type = Request::kHold;
    ASSERT_EQ(ask(h), Event::kAccepted);
    Request m;
    m.type = Request::kMove;
    m.target = { { 2.6, 3.4 } };
    m.duration = 0.6;
    ASSERT_EQ(ask(m), Event::kAccepted);
    ASSERT_TRUE(waitCycles(loop->cycles() + 2500));
    ASSERT_EQ(ctl->faults(), 0u) << faultNames(ctl->faults());
  }
  /// Runs until `bit` latches (at most `max_cycles` after `from`); checks zero DAC from the
  /// latching cycle on and records the table row. Returns the cycles from `from` to the latch.
  long expectLatch(const char* name, uint32_t bit, uint64_t from, long max_cycles)
  {
    waitCycles(from + static_cast<uint64_t>(max_cycles) + 50);
    const Recorder::Window w = rec.cycles(from, from + static_cast<uint64_t>(max_cycles) + 50);
    long latch = -1, dac = 0, saturated = 0;
    for (const auto& r : w.records)
    {
      const long k = static_cast<long>(r.cycle) - static_cast<long>(from);
      if (latch < 0 && (r.faults & bit))
        latch = k;
      if (latch < 0)
        dac += std::abs(r.dac[0]) + std::abs(r.dac[1]);
      if (latch < 0 && (std::abs(r.dac[0]) >= kDacSaturated || std::abs(r.dac[1]) >= kDacSaturated))
        ++saturated;
      if (latch >= 0)
      {
        EXPECT_EQ(r.dac[0], 0) << name << " cycle " << k;
        EXPECT_EQ(r.dac[1], 0) << name << " cycle " << k;
      }
    }
    EXPECT_GE(latch, 0) << name << " never latched within " << max_cycles << " cycles (" << faultNames(ctl->faults())
                        << ")";
    EXPECT_LE(latch, max_cycles) << name;
    table().push_back({ name, latch, dac, saturated });
    std::printf("fault campaign: %-22s detected after %5ld cycles, DAC counts x cycles before zero %ld, "
                "saturated cycles %ld\n",
                name, latch, dac, saturated);
    last_saturated = saturated;
    return latch;
  }
  /// Reset is accepted and leaves no fault.
  void expectCleanReset(const char* name)
  {
    Request r;
    r.type = Request::kReset;
    EXPECT_EQ(ask(r), Event::kAccepted) << name;
    waitCycles(loop->cycles() + 50);
    EXPECT_EQ(ctl->faults(), 0u) << name << ": " << faultNames(ctl->faults());
  }
};

std::unique_ptr<sc::Bus> loopBus(const std::string& hub, bool driver)
{
  sc::BusOptions o;
  o.rx_ids = driver ? sc::driverRxIds() : sc::boxRxIds();
  return sc::openBus("loopback://" + hub, o);
}

struct Campaign : ::testing::Test
{
  std::unique_ptr<Rig> r;
  std::string hub;
  void SetUp() override
  {
    hub = std::string("campaign_") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    // the corruption case loses answers: each costs the lockstep link its timeout (wall time)
    const bool lossy = hub.find("Corrupted") != std::string::npos;
    r.reset(new Rig(loopBus(hub, true), loopBus(hub, false), lossy ? 0.2 : 30.0));
    r->start();
  }
  void TearDown() override
  {
    r.reset();
  }
};
}  // namespace

TEST_F(Campaign, BoxResetLatchesInItsCycleAndPsi3IsRehomed)
{
  r->waitCycles(r->loop->cycles() + 10);
  const int64_t before = r->rec.lastSeconds(0.004).records.back().encoder;
  const uint64_t c0 = r->loop->cycles();
  r->runner->requestBoxReset();
  // the box's first answer after the reset carries PowerUp: the cycle after the next
  r->expectLatch("box_reset", fault::kBoxReset, c0, 3);
  EXPECT_NEAR(static_cast<double>(r->rec.lastSeconds(0.004).records.back().encoder), static_cast<double>(before), 3.0)
      << "psi3 continues from before the reset (re-homed), not from the box's new zero";
  r->expectCleanReset("box_reset");
}

TEST_F(Campaign, EncoderGlitchIsAJumpNotMotion)
{
  r->waitCycles(r->loop->cycles() + 10);
  const int64_t before = r->rec.lastSeconds(0.004).records.back().encoder;
  const uint64_t c0 = r->loop->cycles();
  r->runner->requestEncoderGlitch(500);
  r->expectLatch("sensor_jump (encoder)", fault::kSensorJump, c0, 3);
  EXPECT_NEAR(static_cast<double>(r->rec.lastSeconds(0.004).records.back().encoder), static_cast<double>(before), 3.0)
      << "the glitch's 500 counts are not in psi3";
  r->expectCleanReset("encoder glitch");
}

TEST_F(Campaign, HeartbeatLossLatchesAfterThreePeriods)
{
  const uint64_t c0 = r->loop->cycles();
  r->mitm->drop_heartbeats = true;
  // 300 ms after the last heartbeat, which came at most 100 ms before: <= 750 cycles + 1
  r->expectLatch("heartbeat_lost", fault::kHeartbeatLost, c0, 751);
  r->mitm->drop_heartbeats = false;
  r->waitCycles(r->loop->cycles() + 300);  // a heartbeat again
  r->expectCleanReset("heartbeat_lost");
}

TEST_F(Campaign, VersionRewrittenLatchesAtTheNextHeartbeat)
{
  const uint64_t c0 = r->loop->cycles();
  r->mitm->heartbeat_version = 1;
  r->expectLatch("protocol_version", fault::kVersion, c0, 251);
  Request rs;
  rs.type = Request::kReset;
  EXPECT_EQ(r->ask(rs), Event::kRejected) << "no reset while the box speaks another version";
  Request m;
  m.type = Request::kHold;
  EXPECT_EQ(r->ask(m), Event::kRejected);
  r->mitm->heartbeat_version = sc::kProtocolVersion;
  r->waitCycles(r->loop->cycles() + 300);
  r->expectCleanReset("protocol_version");
}

TEST_F(Campaign, StuckPotWhileHoldingIsFoundBeforeTheArmMovesFar)
{
  skater_sim::FaultSettings f;
  f.pot[0] = skater_sim::PotFault::kStuck;
  std::vector<skater_sim::GroundTruth> gts;
  r->runner->takeGroundTruthSamples(gts);
  ASSERT_FALSE(gts.empty());
  const uint64_t c0 = r->loop->cycles();
  const double q0 = gts.back().q(1);
  r->runner->requestFaults(f);
  // holding, the torque on a stuck arm is the quiet hold's or the law's small correction: the
  // bound is the time a 25 mrad/s^2 push needs to carry a healthy arm 16 counts (1.4 s)
  const long k = r->expectLatch("sensor_stuck (hold)", fault::kSensorStuck, c0, 2500 * 5);
  gts.clear();
  r->runner->takeGroundTruthSamples(gts);
  double moved = -1.0;
  for (const auto& g : gts)
    if (g.cycle <= c0 + static_cast<uint64_t>(k))
      moved = std::abs(g.q(1) - q0);
  // (without the check the arm ran 2.5 rad onto its stop.) At the latch it has moved about what
  // the check allows: stuck_counts (16) plus the reading's +-1 and the window's start, 20 counts
  std::printf("fault campaign: stuck pot (hold): arm 1 had moved %.4f rad when it latched\n", moved);
  EXPECT_GE(moved, 0.0);
  EXPECT_LT(moved, 20 * 5.93 / 4095) << "more than the check lets pass";
  r->runner->requestFaults(skater_sim::FaultSettings());
  r->waitCycles(r->loop->cycles() + 20);
  r->expectCleanReset("stuck pot (hold)");
}

TEST_F(Campaign, StuckPotDuringAMoveIsFoundWithinTheDerivedTime)
{
  // the pot sticks as a 1 s move begins (the gated clock stands still between the two requests)
  skater_sim::FaultSettings f;
  f.pot[0] = skater_sim::PotFault::kStuck;
  const uint64_t c0 = r->loop->cycles();
  r->runner->requestFaults(f);
  Request m;
  m.type = Request::kMove;
  m.id = 999;
  m.target = { { 3.6, 3.4 } };
  m.duration = 1.0;
  ASSERT_TRUE(r->loop->request(m));
  // the tracking law saturates within tens of ms; then <= 35 ms to detect (doc/driver.md): bound
  // 0.2 s, the tracking_error_max bound (0.3 rad at the move's 1.4 rad/s) is later
  r->expectLatch("sensor_stuck (move)", fault::kSensorStuck, c0, 500);
  EXPECT_LE(r->last_saturated, kStuckSaturatedBound) << "saturated DAC before the latch beyond doc/driver.md's bound";
  r->runner->requestFaults(skater_sim::FaultSettings());
  r->waitCycles(r->loop->cycles() + 20);
  r->expectCleanReset("stuck pot (move)");
}

TEST_F(Campaign, CorruptedAnswersLatchAtTheFirstImplausibleOne)
{
  skater_sim::FaultSettings f;
  f.corrupt_tx = 0.2;
  const uint64_t c0 = r->loop->cycles();
  r->runner->requestFaults(f);
  // Half the corrupted answers are short (undecodable: missing), half flip one of 56 bits; a flip
  // of a pot bit >= 4 (16 counts > the 8-count slack), an encoder bit >= 3, a flag bit
  // (FaultLatched, EstopActive, PowerUp) latches at once: >= 32 of 56, so p >= 0.2 x 0.5 x 32/56
  // = 0.057 per answer, and 250 cycles pass without one with probability < 1e-6.
  constexpr uint32_t kAny =
      fault::kSensorJump | fault::kMissingFrames | fault::kBoxFault | fault::kBoxReset | fault::kSequence;
  // (corruption is switched off once a fault is seen: each lost answer costs the lockstep link
  // its timeout)
  while (!(r->ctl->faults() & kAny) && r->loop->cycles() < c0 + 300)
    r->waitCycles(r->loop->cycles() + 1);
  r->runner->requestFaults(skater_sim::FaultSettings());
  r->expectLatch("corrupted answers 20 %", kAny, c0, 250);
  r->waitCycles(r->loop->cycles() + 20);
  r->expectCleanReset("corrupted answers");
}

TEST_F(Campaign, AStrangersCommandOnTheBusLatchesAndTheForgedEmergencyDoesNot)
{
  auto stranger = loopBus(hub, false);
  // a forged Emergency first: reported, not believed
  sc::Emergency e;
  e.code = sc::FaultCode::kWatchdog;
  e.fault_flags = sc::fault::kWatchdog;
  ASSERT_TRUE(stranger->send(sc::encode(e)));
  r->waitCycles(r->loop->cycles() + 250);
  EXPECT_EQ(r->ctl->faults(), 0u) << faultNames(r->ctl->faults());
  sc::CommandFrame c;
  // far ahead of the driver's sequence (its Seq is its cycle count mod 256): the box rejects it
  // (rule 4's bound). One within the bound would be applied for a cycle and hold the driver's
  // next Commands out until its Seq passes it (in lockstep one timeout each): CAN cannot tell
  // the sender, doc/protocol.md "Threat model"
  c.seq = static_cast<uint8_t>((r->loop->cycles() + 100) % 256);
  c.enable = true;
  c.setpoint = { { 1500, 1500 } };
  const uint64_t c0 = r->loop->cycles();
  ASSERT_TRUE(stranger->send(sc::encode(c)));
  r->expectLatch("foreign_commander", fault::kForeignCommander, c0, 3);
  r->waitCycles(r->loop->cycles() + 100);
  r->expectCleanReset("foreign_commander");
}

TEST(CampaignUdp, AHostileLocalSenderMovesNothingAndIsNamed)
{
  // the simulator's box and the driver on the UDP transport, as the launch files run them; a
  // third local socket sends well-formed enabling Commands to the box's port
  auto freePort = [] {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    close(fd);
    return ntohs(a.sin_port);
  };
  const uint16_t pd = freePort();
  uint16_t pb = freePort();
  while (pb == pd)
    pb = freePort();
  sc::BusOptions d, b;
  d.rx_ids = sc::driverRxIds();
  b.rx_ids = sc::boxRxIds();
  const std::string ds = "udp://127.0.0.1:" + std::to_string(pb) + "?local=" + std::to_string(pd);
  const std::string bs = "udp://127.0.0.1:" + std::to_string(pd) + "?local=" + std::to_string(pb);
  Rig rig(sc::openBus(ds, d), sc::openBus(bs, b));
  Request disable;
  disable.type = Request::kDisable;
  ASSERT_TRUE(rig.waitCycles(300));
  ASSERT_EQ(rig.ask(disable), Event::kAccepted);  // idle: nobody should move the arms
  skater_sim::GroundTruth g0, g1;
  rig.waitCycles(rig.loop->cycles() + 50);
  while (!rig.runner->takeGroundTruth(g0))
    rig.waitCycles(rig.loop->cycles() + 5);
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&src), sizeof src), 0);
  socklen_t len = sizeof src;
  getsockname(fd, reinterpret_cast<sockaddr*>(&src), &len);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(pb);
  dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (int k = 0; k < 2000; ++k)
  {
    sc::CommandFrame c;
    c.seq = static_cast<uint8_t>(k);
    c.enable = true;
    c.clear_fault = k == 0;
    c.setpoint = { { 1500, -1500 } };
    uint8_t buf[32];
    const size_t n = sc::cannelloniPutFrame(sc::encode(c), buf, sc::kCannelloniHeaderSize, sizeof buf);
    sc::cannelloniPutHeader(buf, static_cast<uint8_t>(k), 1);
    sendto(fd, buf, n, 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst);
    if (k % 100 == 0)
      rig.waitCycles(rig.loop->cycles() + 20);
  }
  close(fd);
  rig.waitCycles(rig.loop->cycles() + 100);
  while (!rig.runner->takeGroundTruth(g1))
    rig.waitCycles(rig.loop->cycles() + 5);
  EXPECT_FALSE(g1.motors_enabled);
  EXPECT_LT(std::abs(g1.q(1) - g0.q(1)), 1e-3) << "arm 1 moved";
  EXPECT_LT(std::abs(g1.q(2) - g0.q(2)), 1e-3) << "arm 2 moved";
  const sc::BusStats st = rig.box_bus->stats();
  EXPECT_EQ(st.rx_foreign, 2000U);
  EXPECT_EQ(sc::foreignPeerName(st), "127.0.0.1:" + std::to_string(ntohs(src.sin_port)));
  EXPECT_EQ(rig.ctl->faults(), 0u) << faultNames(rig.ctl->faults());
}

// The table of every case run in this process, printed once at the end (a report, not a test).
class PrintTable : public ::testing::Environment
{
public:
  void TearDown() override
  {
    for (const Row& r : table())
      std::printf("| %s | %ld | %ld | %ld |\n", r.fault, r.cycles, r.dac_cycles, r.saturated);
  }
};
const ::testing::Environment* const kPrintTable = ::testing::AddGlobalTestEnvironment(new PrintTable);
