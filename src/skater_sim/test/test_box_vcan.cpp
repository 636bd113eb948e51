// The simulated interface box on a real SocketCAN vcan0 (run by scripts/test.d/sim_vcan.sh
// directly where the kernel has vcan, else inside ../shared/tools/in-vcan-vm): a client on a
// second raw socket exchanges lockstep command/sensor frames with the box through the kernel,
// and the real-time box trips its watchdog when the client falls silent.
#include <gtest/gtest.h>

#include "skater_sim/box.h"
#include "skater_sim/box_runner.h"

#include <skater_can/bus.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace sc = skater_can;

namespace
{
std::string iface()
{
  const char* e = std::getenv("SKATER_SIM_VCAN");
  return e ? e : "vcan0";
}

const skater_description::Rig& rig()
{
  static const auto r = skater_description::loadRig(SKATER_URDF);
  return r;
}

std::unique_ptr<sc::Bus> open(bool box)
{
  sc::BusOptions o;
  o.rx_ids = box ? sc::boxRxIds() : sc::driverRxIds();
  return sc::openBus(iface(), o);
}
}  // namespace

TEST(BoxVcan, LockstepExchangeThroughTheKernel)
{
  auto box_bus = open(true);
  auto drv = open(false);
  skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
  bc.lockstep = true;
  skater_sim::Box box(rig(), skater_sim::rigConfig(rig()), bc);
  skater_sim::BoxRunner runner(box, *box_bus);
  runner.start();
  int answered = 0, heartbeats = 0;
  const int n = 600;
  for (int k = 0; k < n; ++k)
  {
    sc::CommandFrame c;
    c.seq = static_cast<uint8_t>(k);
    c.enable = k > 0;  // the first Command acknowledges the box's power-up (protocol 2)
    c.clear_fault = k == 0;
    c.setpoint = { { 200, -200 } };
    ASSERT_TRUE(drv->send(sc::encode(c)));
    sc::Frame f;
    for (;;)
    {
      if (!drv->receive(f, std::chrono::seconds(2)).ok())
        break;
      if (sc::kindOf(f) == sc::MessageKind::kHeartbeat)
        ++heartbeats;
      sc::SensorFrame s;
      if (sc::kindOf(f) == sc::MessageKind::kSensor && sc::decode(f, s).ok() && s.seq_echo == c.seq)
      {
        EXPECT_NE(f.timestamp.count(), 0) << "kernel receive timestamp";
        ++answered;
        break;
      }
    }
  }
  runner.stop();
  EXPECT_EQ(answered, n);
  EXPECT_GE(heartbeats, 2);  // 600 cycles = 240 ms of box time
  EXPECT_EQ(box.cycles(), uint64_t(n));
  EXPECT_TRUE(box.motorsOn());
}

TEST(BoxVcan, RealTimeWatchdogOnSilence)
{
  auto box_bus = open(true);
  auto drv = open(false);
  skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
  bc.lockstep = false;
  skater_sim::Box box(rig(), skater_sim::memoIdealConfig(rig()), bc);
  skater_sim::BoxRunner runner(box, *box_bus);
  runner.start();
  sc::CommandFrame c;
  c.enable = true;
  drv->send(sc::encode(c));
  bool tripped = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  sc::Frame f;
  while (!tripped && std::chrono::steady_clock::now() < until)
  {
    sc::Emergency e;
    if (drv->receive(f, std::chrono::milliseconds(100)).ok() && sc::kindOf(f) == sc::MessageKind::kEmergency &&
        sc::decode(f, e).ok())
      tripped = e.code == sc::FaultCode::kWatchdog;
  }
  runner.stop();
  EXPECT_TRUE(tripped);
  EXPECT_FALSE(box.motorsOn());
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
