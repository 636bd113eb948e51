// SocketCAN suite over a real vcan interface (default vcan0, or $SKATER_CAN_IFACE): frames
// both ways, kernel filters, kernel timestamps, error-frame handling (bus-off/restart frames
// injected through vcan), interface down/up and delete/re-create recovered by reopening,
// and interoperability with can-utils cansend/candump. Needs root for `ip link`.
// Run by scripts/test.d/can_vcan.sh: directly where the kernel has vcan, else in the VM.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "skater_can/candump_log.h"
#include "skater_can/codec.h"
#include "skater_can/socketcan_bus.h"

using namespace skater_can;
using namespace std::chrono_literals;

namespace
{
std::string iface()
{
  const char* e = std::getenv("SKATER_CAN_IFACE");
  return e ? e : "vcan0";
}

int sh(const std::string& cmd)
{
  return std::system(cmd.c_str());
}

/// Receives until a data frame (skipping bus events) or timeout.
bool receiveData(Bus& bus, Frame& f, std::chrono::nanoseconds timeout)
{
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end)
  {
    const auto r = bus.receive(f, end - std::chrono::steady_clock::now());
    if (r.status == ReceiveStatus::kFrame)
      return true;
    if (r.status == ReceiveStatus::kTimeout)
      return false;
  }
  return false;
}
}  // namespace

TEST(SocketCan, FramesBothWaysWithKernelTimestamps)
{
  SocketCanBus a(iface()), b(iface());
  CommandFrame c;
  c.seq = 3;
  c.setpoint = { 1234, -1234 };
  const auto before = realtimeNow();
  ASSERT_TRUE(a.send(encode(c))) << a.lastError();
  Frame got;
  ASSERT_TRUE(receiveData(b, got, 2s));
  const auto after = realtimeNow();
  CommandFrame d;
  ASSERT_TRUE(decode(got, d).ok());
  EXPECT_EQ(d.setpoint[1], -1234);
  EXPECT_GE(got.timestamp, before) << "SO_TIMESTAMPNS stamp before the send";
  EXPECT_LE(got.timestamp, after);
  ASSERT_TRUE(b.send(encode(SensorFrame())));
  ASSERT_TRUE(receiveData(a, got, 2s));
  EXPECT_EQ(got.id, kSensorId);
  EXPECT_EQ(a.receive(got, 20ms).status, ReceiveStatus::kTimeout) << "raw sockets do not see their own frames";
  EXPECT_EQ(a.stats().tx_frames, 1U);
  EXPECT_EQ(b.stats().rx_frames, 1U);
}

TEST(SocketCan, KernelFiltersPassOnlyTheProtocolIds)
{
  BusOptions o;
  o.rx_ids = driverRxIds();
  SocketCanBus drv(iface(), o), box(iface());
  Frame other;
  other.id = 0x300;  // not a protocol ID: filtered out
  other.dlc = 1;
  box.send(other);
  drv.send(encode(CommandFrame()));  // the driver's own Command: never looped back to it
  Frame ext = encode(SensorFrame());
  ext.id = kSensorId | kEffFlag;  // extended 0x180: filtered out
  box.send(ext);
  Frame rtr;
  rtr.id = kSensorId | kRtrFlag;  // remote frame: filtered out
  box.send(rtr);
  box.send(encode(Heartbeat()));
  box.send(encode(CommandFrame()));  // somebody else's Command: heard (foreign_commander)
  Frame got;
  ASSERT_TRUE(receiveData(drv, got, 2s));
  EXPECT_EQ(got.id, kHeartbeatId);
  ASSERT_TRUE(receiveData(drv, got, 2s));
  EXPECT_EQ(got.id, kCommandId) << "another socket's Command reaches the driver";
  EXPECT_EQ(drv.receive(got, 50ms).status, ReceiveStatus::kTimeout) << "its own Command did not";
}

TEST(SocketCan, ErrorFramesReportBusOffAndRestart)
{
  // vcan has no controller; error frames written to it are delivered to sockets whose
  // CAN_RAW_ERR_FILTER matches, exactly as a real controller's would be.
  SocketCanBus injector(iface()), bus(iface());
  BusOptions no_err;
  no_err.error_frames = false;
  SocketCanBus deaf(iface(), no_err);
  Frame busoff;
  busoff.id = kErrFlag | 0x40;  // CAN_ERR_BUSOFF
  busoff.dlc = 8;
  Frame restarted;
  restarted.id = kErrFlag | 0x100;  // CAN_ERR_RESTARTED
  restarted.dlc = 8;
  Frame passive;
  passive.id = kErrFlag | 0x04;  // CAN_ERR_CRTL
  passive.dlc = 8;
  passive.data[1] = 0x20;  // CAN_ERR_CRTL_TX_PASSIVE
  ASSERT_TRUE(injector.send(passive)) << injector.lastError();
  ASSERT_TRUE(injector.send(busoff)) << injector.lastError();
  Frame got;
  ReceiveResult r = bus.receive(got, 2s);
  ASSERT_EQ(r.status, ReceiveStatus::kBusEvent);
  EXPECT_EQ(r.event, BusEvent::kErrorPassive);
  r = bus.receive(got, 2s);
  ASSERT_EQ(r.status, ReceiveStatus::kBusEvent);
  EXPECT_EQ(r.event, BusEvent::kBusOff);
  EXPECT_TRUE(got.isError());
  EXPECT_TRUE(bus.stats().is_bus_off);
  ASSERT_TRUE(injector.send(restarted));
  r = bus.receive(got, 2s);
  EXPECT_EQ(r.event, BusEvent::kRestarted);
  EXPECT_FALSE(bus.stats().is_bus_off);
  EXPECT_EQ(bus.stats().bus_off, 1U);
  EXPECT_EQ(bus.stats().restarts, 1U);
  EXPECT_EQ(bus.stats().error_frames, 3U);
  EXPECT_EQ(deaf.receive(got, 50ms).status, ReceiveStatus::kTimeout) << "error frames need CAN_RAW_ERR_FILTER";
}

TEST(SocketCan, InterfaceDownUpAndRecreateAreRecoveredByReopening)
{
  if (geteuid() != 0)
    GTEST_SKIP() << "needs root to run 'ip link set/del/add " << iface() << "' (the VM runs as root)";
  BusOptions o;
  o.reopen_interval = 20ms;
  SocketCanBus a(iface(), o), b(iface(), o);
  const Frame f = encode(CommandFrame());
  ASSERT_TRUE(a.send(f));
  Frame got;
  ASSERT_TRUE(receiveData(b, got, 2s));

  ASSERT_EQ(sh("ip link set " + iface() + " down"), 0);
  EXPECT_FALSE(a.send(f)) << "send on a down interface must fail";
  ReceiveResult r = b.receive(got, 200ms);
  EXPECT_NE(r.status, ReceiveStatus::kFrame);
  ASSERT_EQ(sh("ip link set " + iface() + " up"), 0);
  bool delivered = false;
  for (int i = 0; i < 100 && !delivered; ++i)
  {
    if (a.send(f))
      delivered = receiveData(b, got, 50ms);
    else
      std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(delivered) << "no traffic after down/up: " << a.lastError() << " / " << b.lastError();
  EXPECT_GE(a.stats().tx_errors, 1U);

  // Delete and re-create the interface: the ifindex changes, only a reopen recovers.
  ASSERT_EQ(sh("ip link del " + iface()), 0);
  EXPECT_FALSE(a.send(f));
  b.receive(got, 50ms);
  ASSERT_EQ(sh("ip link add dev " + iface() + " type vcan && ip link set " + iface() + " up"), 0);
  delivered = false;
  for (int i = 0; i < 200 && !delivered; ++i)
  {
    if (a.send(f))
      delivered = receiveData(b, got, 50ms);
    else
      std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(delivered) << "no traffic after re-create: " << a.lastError() << " / " << b.lastError();
  EXPECT_GE(a.stats().reopens, 1U);
  EXPECT_GE(b.stats().reopens, 1U);
  EXPECT_FALSE(a.stats().is_down);
}

namespace
{
/// A real SocketCAN bus whose write(2) fails with ENOBUFS for the next `fail` calls, as a
/// real controller's full TX queue does (vcan forwards synchronously and never fills it).
class FullQueueBus : public SocketCanBus
{
public:
  using SocketCanBus::SocketCanBus;
  int fail = 0;

protected:
  ssize_t writeFrame(int fd, const void* cf, size_t size) override
  {
    if (fail > 0)
    {
      --fail;
      errno = ENOBUFS;
      return -1;
    }
    return SocketCanBus::writeFrame(fd, cf, size);
  }
};
}  // namespace

TEST(SocketCan, EnobufsIsCountedAndSurvived)
{
  FullQueueBus a(iface());
  SocketCanBus b(iface());
  a.fail = 3;
  CommandFrame c;
  for (int i = 0; i < 3; ++i)
    EXPECT_FALSE(a.send(encode(c)));
  EXPECT_EQ(a.stats().tx_enobufs, 3U);
  EXPECT_EQ(a.stats().tx_errors, 0U);
  EXPECT_NE(a.lastError().find("No buffer space"), std::string::npos) << a.lastError();
  EXPECT_FALSE(a.stats().is_down) << "ENOBUFS is not an interface failure";
  c.seq = 99;
  ASSERT_TRUE(a.send(encode(c))) << "the same socket must carry on";
  Frame got;
  ASSERT_TRUE(receiveData(b, got, 2s));
  CommandFrame d;
  ASSERT_TRUE(decode(got, d).ok());
  EXPECT_EQ(d.seq, 99);
  EXPECT_EQ(a.stats().reopens, 0U);
}

TEST(SocketCan, FloodWithoutReaderIsCountedConsistently)
{
  // 20000 frames back to back with a reader that never reads: every send is either sent or
  // counted (the receiver's socket buffer overflows silently, as on a real bus).
  SocketCanBus a(iface()), b(iface());
  int ok = 0;
  for (int i = 0; i < 20000; ++i)
    ok += a.send(encode(CommandFrame())) ? 1 : 0;
  const BusStats s = a.stats();
  std::printf("flood: %d sent, %llu ENOBUFS, %llu other errors\n", ok, static_cast<unsigned long long>(s.tx_enobufs),
              static_cast<unsigned long long>(s.tx_errors));
  EXPECT_EQ(s.tx_frames + s.tx_enobufs + s.tx_errors, 20000U);
  EXPECT_EQ(s.tx_errors, 0U);
  EXPECT_TRUE(a.send(encode(CommandFrame()))) << "bus unusable after flood: " << a.lastError();
}

TEST(SocketCan, CandumpSeesOurFramesAndCansendReachesUs)
{
  const std::string log = "skater_can_candump.log";
  std::remove(log.c_str());
  // candump -L: log format lines on stdout; -n 9: exit after nine frames. candump may take a
  // while to bind in the slow VM, so the trio is re-sent until nine frames are logged, and the
  // check looks for one complete Command, Heartbeat, Emergency run in the log.
  // -x: each line ends in its direction, " T" for frames this host sent (all of ours)
  ASSERT_EQ(sh("(timeout 30 candump -L -x -n 9 " + iface() + " > " + log + " 2>&1 &)"), 0);
  SocketCanBus bus(iface());
  CommandFrame c;
  c.seq = 42;
  c.setpoint = { 2047, -2047 };
  c.enable = true;
  Heartbeat h;
  h.fault_flags = fault::kWatchdog;
  h.state = BoxState::kFault;
  Emergency e;
  e.code = FaultCode::kWatchdog;
  e.fault_flags = fault::kWatchdog;
  std::vector<LogEntry> entries;
  for (int i = 0; i < 100 && entries.size() < 9; ++i)
  {
    if (i % 3 == 0)
    {
      ASSERT_TRUE(bus.send(encode(c)));
      ASSERT_TRUE(bus.send(encode(h)));
      ASSERT_TRUE(bus.send(encode(e)));
    }
    std::this_thread::sleep_for(100ms);
    std::ifstream in(log);
    std::string line;
    entries.clear();
    while (std::getline(in, line))
    {
      LogEntry le;
      if (parseCandumpLine(line, le))
        entries.push_back(le);
    }
  }
  ASSERT_GE(entries.size(), 3U) << "candump logged nothing readable";
  size_t k = 0;
  while (k < entries.size() && kindOf(entries[k].frame) != MessageKind::kCommand)
    ++k;
  ASSERT_LE(k + 3, entries.size()) << "no complete Command/Heartbeat/Emergency run in the candump log";
  EXPECT_EQ(entries[k].iface, iface());
  EXPECT_EQ(entries[k].direction, 'T') << "candump -x marks frames sent by this host";
  CommandFrame cd;
  ASSERT_TRUE(decode(entries[k].frame, cd).ok());
  EXPECT_EQ(cd.seq, 42);
  EXPECT_EQ(cd.setpoint[0], 2047);
  Heartbeat hd;
  ASSERT_TRUE(decode(entries[k + 1].frame, hd).ok());
  EXPECT_EQ(hd.state, BoxState::kFault);
  Emergency ed;
  ASSERT_TRUE(decode(entries[k + 2].frame, ed).ok());
  EXPECT_EQ(ed.code, FaultCode::kWatchdog);
  std::remove(log.c_str());

  // cansend -> our bus, through a kernel filter.
  BusOptions o;
  o.rx_ids = boxRxIds();
  SocketCanBus box(iface(), o);
  const Frame want = encode(c);
  ASSERT_EQ(sh("cansend " + iface() + " 180#00000000000000 && cansend " + iface() + " " + toString(want)), 0);
  Frame got;
  ASSERT_TRUE(receiveData(box, got, 5s));
  EXPECT_EQ(got, want);
  CommandFrame rd;
  EXPECT_TRUE(decode(got, rd).ok());
  // cansend can inject an error frame too (8 hex digits with CAN_ERR_FLAG).
  ASSERT_EQ(sh("cansend " + iface() + " 20000040#0000000000000000"), 0);
  const ReceiveResult r = box.receive(got, 5s);
  EXPECT_EQ(r.status, ReceiveStatus::kBusEvent);
  EXPECT_EQ(r.event, BusEvent::kBusOff);
}

TEST(SocketCan, CanplayerReplaysOurCandumpLog)
{
  // A log written by CandumpWriter is replayed by can-utils' canplayer onto the interface and
  // received (and decoded) by our bus, frame for frame.
  const std::string log = "skater_can_replay.log";
  std::vector<Frame> frames;
  {
    std::ofstream out(log);
    CandumpWriter w(out, iface());
    for (int i = 0; i < 5; ++i)
    {
      SensorFrame s;
      s.seq_echo = static_cast<uint8_t>(250 + i);  // wraps
      s.encoder = static_cast<uint16_t>(65534 + i);
      s.pot = { static_cast<uint16_t>(100 * i), 4095 };
      Frame f = encode(s);
      f.timestamp = std::chrono::seconds(1700000000) + std::chrono::milliseconds(i);
      w.write(f, i % 2 ? 'R' : 'T');  // the direction column canplayer must skip
      frames.push_back(f);
    }
  }
  BusOptions o;
  o.rx_ids = driverRxIds();
  SocketCanBus bus(iface(), o);
  // -t: ignore the (2023) timestamps, replay at once
  ASSERT_EQ(sh("canplayer -t -I " + log + " " + iface() + "=" + iface()), 0);
  SequenceTracker seq;
  EncoderUnwrapper enc;
  for (size_t i = 0; i < frames.size(); ++i)
  {
    Frame got;
    ASSERT_TRUE(receiveData(bus, got, 5s)) << "frame " << i;
    EXPECT_EQ(got, frames[i]);
    SensorFrame s;
    ASSERT_TRUE(decode(got, s).ok());
    EXPECT_TRUE(seq.check(s.seq_echo).ok());
    EXPECT_EQ(enc.update(s.encoder), 65534 + static_cast<int64_t>(i)) << "unwrapped across 2^16";
  }
  std::remove(log.c_str());
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  if (!socketCanAvailable())
  {
    std::fprintf(stderr, "skater_can_test_socketcan: this kernel has no PF_CAN (can-raw); run it in the VM\n");
    return 77;
  }
  return RUN_ALL_TESTS();
}
