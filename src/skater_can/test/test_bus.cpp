// Bus-layer tests that need no kernel CAN: loopback hub, scripted bus, cannelloni UDP
// transport over 127.0.0.1, the transport factory, and the candump log writer/reader.
#include <arpa/inet.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <sstream>
#include <thread>

#include "skater_can/candump_log.h"
#include "skater_can/codec.h"
#include "skater_can/loopback_bus.h"
#include "skater_can/socketcan_bus.h"
#include "skater_can/udp_bus.h"

using namespace skater_can;
using namespace std::chrono_literals;

namespace
{
Frame frameOf(uint32_t id, std::initializer_list<uint8_t> bytes)
{
  Frame f;
  f.id = id;
  for (uint8_t b : bytes)
    f.data[f.dlc++] = b;
  return f;
}

/// A UDP port free right now on 127.0.0.1 (bound then released).
uint16_t freePort()
{
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

/// Sends a raw datagram to `to_ip`:port from `from_ip`:`from_port` (0 = any free port).
void sendRaw(uint16_t port, const std::vector<uint8_t>& bytes, const char* from_ip = "127.0.0.1",
             uint16_t from_port = 0, const char* to_ip = "127.0.0.1")
{
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_port = htons(from_port);
  inet_pton(AF_INET, from_ip, &src.sin_addr);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&src), sizeof src), 0);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(port);
  inet_pton(AF_INET, to_ip, &dst.sin_addr);
  ASSERT_EQ(sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst),
            static_cast<ssize_t>(bytes.size()));
  close(fd);
}
}  // namespace

// ------------------------------------------------------------------ loopback

TEST(Loopback, FramesReachOtherEndpointsOnlyWithTimestamps)
{
  auto hub = std::make_shared<LoopbackHub>();
  auto a = hub->connect();
  auto b = hub->connect();
  auto c = hub->connect();
  const Frame f = encode(CommandFrame());
  const auto before = realtimeNow();
  ASSERT_TRUE(a->send(f));
  Frame got;
  for (Bus* bus : { static_cast<Bus*>(b.get()), static_cast<Bus*>(c.get()) })
  {
    ASSERT_EQ(bus->receive(got, 100ms).status, ReceiveStatus::kFrame);
    EXPECT_EQ(got, f);
    EXPECT_GE(got.timestamp, before);
    EXPECT_LE(got.timestamp, realtimeNow());
  }
  EXPECT_EQ(a->receive(got, 0ns).status, ReceiveStatus::kTimeout) << "no self-reception";
  EXPECT_EQ(a->stats().tx_frames, 1U);
  EXPECT_EQ(b->stats().rx_frames, 1U);
}

TEST(Loopback, ReceiveTimesOutAndWakesOnSend)
{
  auto hub = std::make_shared<LoopbackHub>();
  auto a = hub->connect();
  auto b = hub->connect();
  Frame got;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(b->receive(got, 20ms).status, ReceiveStatus::kTimeout);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 20ms);
  std::thread sender([&] {
    std::this_thread::sleep_for(10ms);
    a->send(encode(SensorFrame()));
  });
  EXPECT_EQ(b->receive(got, 5s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, kSensorId);
  sender.join();
}

TEST(Loopback, FiltersAndErrorFrames)
{
  auto hub = std::make_shared<LoopbackHub>();
  BusOptions driver;
  driver.rx_ids = driverRxIds();
  BusOptions quiet;
  quiet.error_frames = false;
  auto box = hub->connect();
  auto drv = hub->connect(driver);
  auto q = hub->connect(quiet);
  box->send(frameOf(0x300, { 1 }));  // no protocol ID: not for the driver (it hears Commands: foreign ones)
  box->send(encode(SensorFrame()));
  Frame ext = encode(SensorFrame());
  ext.id = kSensorId | kEffFlag;  // same number, extended: filtered out
  box->send(ext);
  Frame err = frameOf(kErrFlag | 0x40, { 0, 0, 0, 0, 0, 0, 0, 0 });
  box->send(err);
  Frame got;
  ASSERT_EQ(drv->receive(got, 100ms).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, kSensorId);
  EXPECT_EQ(drv->receive(got, 100ms).status, ReceiveStatus::kBusEvent);
  EXPECT_TRUE(got.isError());
  EXPECT_EQ(drv->receive(got, 0ns).status, ReceiveStatus::kTimeout);
  int frames = 0;
  while (q->receive(got, 0ns).status == ReceiveStatus::kFrame)
    ++frames;
  EXPECT_EQ(frames, 3) << "no filter: all data frames, but no error frame";
}

TEST(Loopback, NamedHubsThroughTheFactory)
{
  auto a = openBus("loopback://test_named");
  auto b = openBus("loopback://test_named");
  auto other = openBus("loopback://other");
  ASSERT_TRUE(a->send(encode(Heartbeat())));
  Frame got;
  EXPECT_EQ(b->receive(got, 100ms).status, ReceiveStatus::kFrame);
  EXPECT_EQ(other->receive(got, 0ns).status, ReceiveStatus::kTimeout);
  EXPECT_EQ(a->description(), "loopback://test_named");
}

TEST(Loopback, SynchronousEndpointAnswersInsideTheSendersSend)
{
  auto hub = std::make_shared<LoopbackHub>();
  BusOptions driver_opts;
  driver_opts.rx_ids = driverRxIds();
  auto drv = hub->connect(driver_opts);
  std::unique_ptr<LoopbackBus> box;
  std::vector<std::thread::id> handler_threads;
  BusOptions box_opts;
  box_opts.rx_ids = boxRxIds();
  box = hub->connectSynchronous(
      [&](const Frame& in) {
        handler_threads.push_back(std::this_thread::get_id());
        CommandFrame c;
        ASSERT_TRUE(decode(in, c).ok());
        SensorFrame s;
        s.seq_echo = c.seq;
        box->send(encode(s));  // re-enters the hub from inside its delivery
      },
      box_opts);
  EXPECT_EQ(hub->endpoints(), 2U);
  for (uint8_t seq = 1; seq <= 3; ++seq)
  {
    CommandFrame c;
    c.seq = seq;
    ASSERT_TRUE(drv->send(encode(c)));
    Frame got;
    // already there when send() returned: a zero timeout finds it
    ASSERT_EQ(drv->receive(got, 0ns).status, ReceiveStatus::kFrame) << "seq " << int(seq);
    SensorFrame s;
    ASSERT_TRUE(decode(got, s).ok());
    EXPECT_EQ(s.seq_echo, seq);
  }
  drv->send(encode(Heartbeat()));  // not a box RX ID: filtered before the handler
  ASSERT_EQ(handler_threads.size(), 3U);
  for (const auto& id : handler_threads)
    EXPECT_EQ(id, std::this_thread::get_id()) << "the handler runs in the sender's thread";
  Frame got;
  EXPECT_EQ(box->receive(got, 0ns).status, ReceiveStatus::kTimeout) << "a synchronous endpoint queues nothing";
  EXPECT_EQ(box->stats().rx_frames, 3U);
  EXPECT_THROW(hub->connectSynchronous(LoopbackHub::Handler()), std::invalid_argument);
}

TEST(Loopback, SynchronousEndpointIsNeverCalledAfterItIsGone)
{
  auto hub = std::make_shared<LoopbackHub>();
  auto drv = hub->connect();
  std::atomic<int> calls{ 0 };
  std::atomic<bool> alive{ true };
  auto box = hub->connectSynchronous([&](const Frame&) {
    EXPECT_TRUE(alive.load()) << "called after its endpoint was destroyed";
    std::this_thread::sleep_for(50us);
    ++calls;
  });
  std::atomic<bool> stop{ false };
  std::thread sender([&] {
    while (!stop)
      drv->send(encode(CommandFrame()));
  });
  while (calls < 20)
    std::this_thread::sleep_for(1ms);
  box.reset();  // waits for a delivery in progress
  alive = false;
  const int after = calls;
  std::this_thread::sleep_for(5ms);
  stop = true;
  sender.join();
  EXPECT_EQ(calls.load(), after);
  EXPECT_EQ(hub->endpoints(), 1U);
}

TEST(Loopback, WaitForEndpoints)
{
  auto hub = std::make_shared<LoopbackHub>();
  auto a = hub->connect();
  EXPECT_FALSE(hub->waitForEndpoints(2, 10ms));
  std::thread late([&] {
    std::this_thread::sleep_for(10ms);
    auto b = hub->connect();
    std::this_thread::sleep_for(50ms);
  });
  EXPECT_TRUE(hub->waitForEndpoints(2, 5s));
  late.join();
}

// ------------------------------------------------------------------ scripted

TEST(Scripted, ExpectedRequestGetsItsReply)
{
  ScriptedBus bus;
  CommandFrame c;
  c.seq = 5;
  SensorFrame s;
  s.seq_echo = 5;
  s.pot = { 100, 200 };
  bus.expect(encode(c), { encode(s) });
  EXPECT_EQ(bus.pendingExpectations(), 1U);
  Frame got;
  EXPECT_EQ(bus.receive(got, 0ns).status, ReceiveStatus::kTimeout) << "no reply before the request";
  ASSERT_TRUE(bus.send(encode(c)));
  ASSERT_EQ(bus.receive(got, 100ms).status, ReceiveStatus::kFrame);
  SensorFrame d;
  ASSERT_TRUE(decode(got, d).ok());
  EXPECT_EQ(d.pot[1], 200);
  EXPECT_TRUE(bus.verify());
}

TEST(Scripted, UnexpectedFramesAreRecordedAndAnsweredByTheResponder)
{
  ScriptedBus bus;
  CommandFrame want;
  want.seq = 1;
  bus.expect(encode(want));
  CommandFrame other;
  other.seq = 2;
  bus.setResponder([](const Frame& f) {
    CommandFrame c;
    SensorFrame s;
    if (decode(f, c).ok())
      s.seq_echo = c.seq;
    return std::vector<Frame>{ encode(s) };
  });
  bus.send(encode(other));
  EXPECT_FALSE(bus.verify());
  ASSERT_EQ(bus.unexpected().size(), 1U);
  EXPECT_EQ(bus.pendingExpectations(), 1U);
  Frame got;
  ASSERT_EQ(bus.receive(got, 100ms).status, ReceiveStatus::kFrame);
  SensorFrame s;
  ASSERT_TRUE(decode(got, s).ok());
  EXPECT_EQ(s.seq_echo, 2);
  EXPECT_EQ(bus.sent().size(), 1U);
}

TEST(Scripted, SendFailuresAndEventsAreReportedAndSurvived)
{
  ScriptedBus bus;
  bus.failSends(2);
  const Frame f = encode(CommandFrame());
  EXPECT_FALSE(bus.send(f));
  EXPECT_FALSE(bus.send(f));
  EXPECT_TRUE(bus.send(f));
  EXPECT_EQ(bus.stats().tx_enobufs, 2U);
  EXPECT_EQ(bus.stats().tx_frames, 1U);
  EXPECT_NE(bus.lastError().find("No buffer space"), std::string::npos);
  bus.injectEvent(BusEvent::kBusOff);
  bus.injectEvent(BusEvent::kRestarted);
  Frame got;
  ReceiveResult r = bus.receive(got, 10ms);
  EXPECT_EQ(r.status, ReceiveStatus::kBusEvent);
  EXPECT_EQ(r.event, BusEvent::kBusOff);
  EXPECT_TRUE(bus.stats().is_bus_off);
  r = bus.receive(got, 10ms);
  EXPECT_EQ(r.event, BusEvent::kRestarted);
  EXPECT_FALSE(bus.stats().is_bus_off);
  EXPECT_EQ(bus.stats().bus_off, 1U);
  EXPECT_EQ(bus.stats().restarts, 1U);
}

// ------------------------------------------------------------------ UDP / cannelloni

class Udp : public ::testing::Test
{
protected:
  void SetUp() override
  {
    pa = freePort();
    pb = freePort();
    while (pb == pa)
      pb = freePort();
    a = openBus("udp://127.0.0.1:" + std::to_string(pb) + "?local=" + std::to_string(pa));
    b = openBus("udp://127.0.0.1:" + std::to_string(pa) + "?local=" + std::to_string(pb));
  }
  uint16_t pa = 0, pb = 0;
  std::unique_ptr<Bus> a, b;
};

TEST_F(Udp, FramesBothWaysWithKernelTimestamps)
{
  CommandFrame c;
  c.seq = 9;
  c.setpoint = { -1000, 1000 };
  const auto before = realtimeNow();
  ASSERT_TRUE(a->send(encode(c)));
  Frame got;
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  CommandFrame d;
  ASSERT_TRUE(decode(got, d).ok());
  EXPECT_EQ(d.setpoint[0], -1000);
  EXPECT_GE(got.timestamp, before);
  EXPECT_LE(got.timestamp, realtimeNow());
  ASSERT_TRUE(b->send(encode(SensorFrame())));
  ASSERT_EQ(a->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, kSensorId);
  EXPECT_EQ(a->receive(got, 10ms).status, ReceiveStatus::kTimeout);
  EXPECT_EQ(a->stats().tx_frames, 1U);
  EXPECT_EQ(a->stats().rx_frames, 1U);
}

TEST_F(Udp, WireFormatIsCannelloniV2AndMultiFrameDatagramsAreSplit)
{
  // A datagram as cannelloni sends it: 3 frames (standard, extended, error) in one packet.
  std::vector<uint8_t> dg = { 2,    0,    17,   0,    3,                                  // version, DATA, seq, count
                              0x00, 0x00, 0x01, 0x80, 2, 0xAB, 0xCD,                      // 0x180, 2 bytes
                              0x92, 0x34, 0x56, 0x78, 1, 0xEE,                            // 0x12345678 | EFF
                              0x20, 0x00, 0x00, 0x40, 8, 0,    0,    0, 0, 0, 0, 0, 0 };  // error: bus-off
  a.reset();  // the raw socket plays the peer, from the peer's address and port
  sendRaw(pb, dg, "127.0.0.1", pa);
  Frame got;
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, 0x180U);
  EXPECT_EQ(got.dlc, 2);
  EXPECT_EQ(got.data[1], 0xCD);
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, 0x12345678U | kEffFlag);
  EXPECT_EQ(b->receive(got, 1s).status, ReceiveStatus::kBusEvent);
  EXPECT_TRUE(got.isError());
  // And what we send is the same encoding: header {2,0,seq,0,1} + frame.
  uint8_t buf[32];
  const size_t n = cannelloniPutFrame(frameOf(0x100, { 1, 2, 3 }), buf, kCannelloniHeaderSize, sizeof buf);
  cannelloniPutHeader(buf, 7, 1);
  const std::vector<uint8_t> want = { 2, 0, 7, 0, 1, 0, 0, 1, 0, 3, 1, 2, 3 };
  EXPECT_EQ(std::vector<uint8_t>(buf, buf + n), want);
}

TEST_F(Udp, MalformedDatagramsAreReportedAndSurvived)
{
  Frame got;
  a.reset();  // the raw socket plays the peer, from the peer's address and port
  sendRaw(pb, { 1, 0, 0, 0, 1, 0, 0, 1, 0, 0 }, "127.0.0.1", pa);  // version 1
  EXPECT_EQ(b->receive(got, 1s).event, BusEvent::kTransportError);
  sendRaw(pb, { 2, 0, 0, 0, 1, 0, 0, 1, 0, 0x88, 0, 1, 2, 3, 4, 5, 6, 7, 8 }, "127.0.0.1", pa);  // CAN FD frame
  EXPECT_EQ(b->receive(got, 1s).event, BusEvent::kTransportError);
  sendRaw(pb, { 2, 0, 0, 0, 2, 0, 0, 1, 0, 1, 42 }, "127.0.0.1", pa);  // count 2 but only one frame
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.data[0], 42);
  EXPECT_EQ(b->receive(got, 1s).event, BusEvent::kTransportError);
  EXPECT_EQ(b->stats().rx_errors, 3U);
  a = openBus("udp://127.0.0.1:" + std::to_string(pb) + "?local=" + std::to_string(pa));
  ASSERT_TRUE(a->send(frameOf(0x100, { 44 })));
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.data[0], 44);
}

TEST_F(Udp, OnlyThePeersAddressAndPortAreHeardAndStrangersAreNamed)
{
  // Well-formed datagrams (a Command) from anyone but the peer 127.0.0.1:pa are dropped
  // unread: another address, and - the hole before protocol 2 - the peer's address with
  // another port (any local process).
  const std::vector<uint8_t> cmd = { 2, 0, 0, 0, 1, 0, 0, 1, 0, 5, 1, 0, 0, 0, 1 };
  Frame got;
  sendRaw(pb, cmd, "127.0.0.2");
  EXPECT_EQ(b->receive(got, 50ms).status, ReceiveStatus::kTimeout);
  const uint16_t stranger = freePort();
  sendRaw(pb, cmd, "127.0.0.1", stranger);
  EXPECT_EQ(b->receive(got, 50ms).status, ReceiveStatus::kTimeout);
  const BusStats st = b->stats();
  EXPECT_EQ(st.rx_foreign, 2U);
  EXPECT_EQ(st.rx_frames, 0U);
  EXPECT_EQ(foreignPeerName(st), "127.0.0.1:" + std::to_string(stranger));
  // the bus binds loopback by default: a datagram to another local address never arrives,
  // even from the right peer
  a.reset();
  sendRaw(pb, cmd, "127.0.0.1", pa, "127.0.0.2");
  EXPECT_EQ(b->receive(got, 50ms).status, ReceiveStatus::kTimeout);
  sendRaw(pb, cmd, "127.0.0.1", pa);
  EXPECT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame) << "the peer itself is heard";
  // an explicit bind address exposes it (0.0.0.0: every interface)
  b.reset();
  b = openBus("udp://127.0.0.1:" + std::to_string(pa) + "?local=" + std::to_string(pb) + "&bind=0.0.0.0");
  sendRaw(pb, cmd, "127.0.0.1", pa, "127.0.0.2");
  EXPECT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_THROW(openBus("udp://127.0.0.1:1?local=2&bind=nowhere"), std::runtime_error);
  EXPECT_THROW(openBus("udp://127.0.0.1:1?local=2&colour=red"), std::invalid_argument);
}

TEST_F(Udp, UserSpaceFilterLikeTheKernelOne)
{
  BusOptions o;
  o.rx_ids = boxRxIds();
  b.reset();
  b = openBus("udp://127.0.0.1:" + std::to_string(pa) + "?local=" + std::to_string(pb), o);
  a->send(encode(SensorFrame()));
  a->send(encode(CommandFrame()));
  Frame got;
  ASSERT_EQ(b->receive(got, 1s).status, ReceiveStatus::kFrame);
  EXPECT_EQ(got.id, kCommandId);
}

TEST(UdpPeerAbsent, SendsSurviveAnUnreachablePeer)
{
  const uint16_t p = freePort();
  auto bus = openBus("udp://127.0.0.1:" + std::to_string(freePort()) + "?local=" + std::to_string(p));
  int ok = 0;
  for (int i = 0; i < 20; ++i)
    ok += bus->send(encode(CommandFrame())) ? 1 : 0;
  const BusStats s = bus->stats();
  EXPECT_EQ(s.tx_frames + s.tx_errors + s.tx_enobufs, 20U);
  EXPECT_GT(ok, 0);
  Frame got;
  EXPECT_EQ(bus->receive(got, 10ms).status, ReceiveStatus::kTimeout);
}

// ------------------------------------------------------------------ factory

TEST(Factory, BadSpecsNameTheSpecAndTheForms)
{
  for (const char* spec : { "", "udp://", "udp://127.0.0.1", "udp://127.0.0.1:0", "udp://127.0.0.1:70000",
                            "udp://127.0.0.1:20000?remote=1", "udp://127.0.0.1:x", "loopback://", "socketcan://",
                            "can 0", "averyveryverylongname0" })
  {
    try
    {
      openBus(spec);
      ADD_FAILURE() << "accepted: " << spec;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + spec + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("accepted forms"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(openBus("udp://no.such.host.invalid:20000"), std::runtime_error);
}

TEST(Factory, SocketCanSpecReachesTheKernel)
{
  // Here the interface does not exist (and on this CI kernel PF_CAN may not either): the error
  // must name the interface. The real SocketCAN suite runs over vcan0 (skater_can_test_socketcan).
  try
  {
    openBus("socketcan://nosuchcan9");
    ADD_FAILURE() << "opened a nonexistent interface";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("nosuchcan9"), std::string::npos) << e.what();
  }
}

TEST(ErrorFrames, ClassificationOfLinuxErrorClasses)
{
  Frame f = frameOf(kErrFlag | 0x40, { 0, 0, 0, 0, 0, 0, 0, 0 });
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kBusOff);
  f.id = kErrFlag | 0x100;
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kRestarted);
  f.id = kErrFlag | 0x04;
  f.data[1] = 0x10;  // RX passive
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kErrorPassive);
  f.data[1] = 0x08;  // TX warning
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kErrorWarning);
  f.data[1] = 0x01;  // RX overflow
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kControllerOverflow);
  f.id = kErrFlag | 0x20;
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kNoAck);
  f.id = kErrFlag | 0x01;
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kTxTimeout);
  f.id = kErrFlag | 0x08;
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kProtocolViolation);
  f.id = kErrFlag | 0x02;
  EXPECT_EQ(classifyErrorFrame(f), BusEvent::kLostArbitration);
  for (int e = 0; e <= static_cast<int>(BusEvent::kTransportError); ++e)
    EXPECT_STRNE(toString(static_cast<BusEvent>(e)), "invalid event");
}

// ------------------------------------------------------------------ candump log

TEST(Candump, WriterAndReaderRoundTrip)
{
  std::ostringstream out;
  CandumpWriter w(out, "vcan0");
  Frame a = encode(CommandFrame());
  a.timestamp = std::chrono::seconds(1700000000) + std::chrono::microseconds(123456) + std::chrono::nanoseconds(789);
  Frame b = frameOf(0x12345678 | kEffFlag, { 0xDE, 0xAD });
  b.timestamp = std::chrono::seconds(1700000001);
  Frame c = frameOf(kErrFlag | 0x40, { 0, 0, 0, 0, 0, 0, 0, 0 });
  c.timestamp = std::chrono::seconds(1700000002) + std::chrono::microseconds(5);
  w.write(a);
  w.write(b);
  w.write(c);
  EXPECT_EQ(out.str(), "(1700000000.123456) vcan0 100#0000000000\n"
                       "(1700000001.000000) vcan0 12345678#DEAD\n"
                       "(1700000002.000005) vcan0 20000040#0000000000000000\n");
  std::istringstream in(out.str() + "\n");
  const auto entries = readCandumpLog(in);
  ASSERT_EQ(entries.size(), 3U);
  EXPECT_EQ(entries[0].frame, a);
  EXPECT_EQ(entries[0].frame.timestamp, std::chrono::seconds(1700000000) + std::chrono::microseconds(123456));
  EXPECT_EQ(entries[1].frame, b);
  EXPECT_EQ(entries[2].frame, c);
  EXPECT_EQ(entries[2].iface, "vcan0");
}

TEST(Candump, ReadsEveryVariantCandumpWritesAndWritesTheDirection)
{
  // candump.c: "(%010llu.%06llu) " (or %09llu with -N), the device "%*s " right-aligned to the
  // longest name of the log, the frame, and with -x " T" (sent by this host) or " R"
  std::istringstream in("(1700000000.123456)  vcan0 100#0000000000 T\n"
                        "(1700000000.123856) vcan10 180#01FF0F00020300 R\n"
                        "(1700000000.124256)  vcan0 100#0100000000\n"
                        "(1700000001.123456789)   can0 700#0201000014010000\n");
  const auto e = readCandumpLog(in);
  ASSERT_EQ(e.size(), 4U);
  EXPECT_EQ(e[0].iface, "vcan0");
  EXPECT_EQ(e[0].direction, 'T');
  EXPECT_EQ(e[1].iface, "vcan10");
  EXPECT_EQ(e[1].direction, 'R');
  EXPECT_EQ(e[1].frame.id, kSensorId);
  EXPECT_EQ(e[2].direction, 0);
  EXPECT_EQ(e[3].iface, "can0");
  EXPECT_EQ(e[3].frame.timestamp, std::chrono::seconds(1700000001) + std::chrono::nanoseconds(123456789));
  LogEntry x;
  for (const char* bad : { "(1700000000.123456) vcan0 100#00 X", "(1700000000.123456) vcan0 100#00 T R",
                           "(1700000000.1234567) vcan0 100#00" })
    EXPECT_FALSE(parseCandumpLine(bad, x)) << bad;
  // the writer marks the direction as candump -x does, and reads back
  std::ostringstream out;
  CandumpWriter w(out, "vcan0");
  Frame a = encode(CommandFrame());
  a.timestamp = std::chrono::seconds(1700000000);
  w.write(a, 'T');
  w.write(a, 'R');
  EXPECT_EQ(out.str(), "(1700000000.000000) vcan0 100#0000000000 T\n(1700000000.000000) vcan0 100#0000000000 R\n");
}

TEST(Candump, Log2ascFromCanUtilsReadsOurLogWithDirectionsAndTimes)
{
  // can-utils' own converter (scripts/deps.sh installs can-utils) on a log CandumpWriter wrote
  if (std::system("command -v log2asc > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "log2asc (can-utils) not installed: scripts/deps.sh installs it";
  char dir[] = "/tmp/skater_candump_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string log = std::string(dir) + "/t.log", asc = std::string(dir) + "/t.asc";
  {
    std::ofstream out(log);
    CandumpWriter w(out, "vcan0");
    CommandFrame c;
    c.seq = 7;
    Frame f = encode(c);
    f.timestamp = std::chrono::seconds(1700000000) + std::chrono::microseconds(100);
    w.write(f, 'T');
    SensorFrame s;
    s.seq_echo = 7;
    Frame g = encode(s);
    g.timestamp = std::chrono::seconds(1700000000) + std::chrono::microseconds(350);
    w.write(g, 'R');
  }
  ASSERT_EQ(std::system(("log2asc -I " + log + " -O " + asc + " vcan0").c_str()), 0);
  std::ifstream in(asc);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("0.000000 1  100             Tx   d 5 07 00 00 00 00"), std::string::npos) << text;
  EXPECT_NE(text.find("0.000250 1  180             Rx   d 7 07"), std::string::npos) << text;
  std::remove(log.c_str());
  std::remove(asc.c_str());
  rmdir(dir);
}

TEST(Candump, ReadsCanUtilsLinesAndRejectsMalformedOnes)
{
  LogEntry e;
  ASSERT_TRUE(parseCandumpLine("(1436509052.249713) can0 180#01FF0F00020300", e));
  EXPECT_EQ(e.iface, "can0");
  EXPECT_EQ(e.frame.id, kSensorId);
  SensorFrame s;
  EXPECT_TRUE(decode(e.frame, s).ok());
  EXPECT_EQ(s.pot[0], 4095);
  for (const char* bad :
       { "", "1436509052.249713 can0 180#01", "(1436509052.2497) can0 180#01", "(1436509052.249713) can0",
         "(1436509052.249713)  180#01", "(x.249713) can0 180#01", "(1436509052.249713) can0 180#0",
         "(9436509052.249713) can0 187#00FF0F" /* ns overflow, found by the fuzzer */ })
    EXPECT_FALSE(parseCandumpLine(bad, e)) << bad;
  std::istringstream in("(1.000000) vcan0 100#00\n(2.000000) vcan0 garbage\n");
  try
  {
    readCandumpLog(in);
    ADD_FAILURE();
  }
  catch (const std::runtime_error& ex)
  {
    EXPECT_NE(std::string(ex.what()).find("line 2"), std::string::npos) << ex.what();
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
