// The driver's core (Controller + RtLoop) against the simulator's box (skater_sim::Box +
// BoxRunner, the same code the sim node runs) over a real SocketCAN vcan0, lockstep: move and
// hold within a stated error, e-stop zeroing the motors in the next command frame and latching,
// reset. Needs a kernel with vcan: scripts/test.d/driver_vcan.sh runs it directly where vcan0
// exists and otherwise inside ../shared/tools/in-vcan-vm; without vcan0 it is skipped, saying why.
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"

#include <gtest/gtest.h>
#include <skater_can/bus.h>
#include <skater_description/planar_model.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <thread>

using namespace skater_driver;

namespace
{
const char* kIface = "vcan0";

bool waitCycles(RtLoop& loop, uint64_t n, Recorder* rec = nullptr)
{
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (loop.cycles() < n && std::chrono::steady_clock::now() < end)
  {
    CycleRecord r;
    RawFrame f;
    while (rec && loop.popRecord(r))
      rec->add(r);
    while (rec && loop.popFrame(f))
      rec->addFrame(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  CycleRecord r;
  while (rec && loop.popRecord(r))
    rec->add(r);
  return loop.cycles() >= n;
}

bool reply(RtLoop& loop, uint32_t id, Event::Type& type)
{
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  Event e;
  while (std::chrono::steady_clock::now() < end)
  {
    while (loop.popEvent(e))
      if (e.id == id && (e.type == Event::kAccepted || e.type == Event::kRejected))
      {
        type = e.type;
        return true;
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}
}  // namespace

TEST(VcanSim, MoveHoldEstopOverSocketCan)
{
  std::unique_ptr<skater_can::Bus> drv_bus, box_bus;
  try
  {
    skater_can::BusOptions d, b;
    d.rx_ids = skater_can::driverRxIds();
    b.rx_ids = skater_can::boxRxIds();
    drv_bus = skater_can::openBus(kIface, d);
    box_bus = skater_can::openBus(kIface, b);
  }
  catch (const std::exception& e)
  {
    GTEST_SKIP() << "no SocketCAN " << kIface << " here (" << e.what()
                 << "): run by scripts/test.d/driver_vcan.sh inside ../shared/tools/in-vcan-vm";
  }
  const auto rig = skater_description::loadRig(SKATER_URDF);
  skater_sim::BoxConfig bc = skater_sim::BoxConfig::defaults();
  bc.lockstep = true;
  skater_sim::Box box(rig, skater_sim::rigConfig(rig), bc);
  skater_sim::BoxRunner runner(box, *box_bus);
  runner.start(false);

  ControllerParams p;
  p.clear_fault_cycles = 50;
  PotCalibration cal;
  for (auto& m : cal.arm)
  {
    m.gain = 5.93 / 4095;  // nominal map (the box's pots have their default errors)
    m.offset = 0.2;
  }
  Controller ctl(rig, p, cal);
  LoopConfig lc;
  lc.lockstep = true;
  lc.sched_fifo = false;
  lc.lock_memory = false;
  lc.lockstep_timeout = 0.2;  // the VM is slow
  RtLoop loop(ctl, std::move(drv_bus), lc);
  Recorder rec(20000, 60000);
  loop.start();
  ASSERT_TRUE(waitCycles(loop, 200, &rec));
  Request r;
  r.type = Request::kMove;
  r.id = 1;
  r.target = { { 2.6, 3.4 } };
  r.duration = 1.0;
  ASSERT_TRUE(loop.request(r));
  Event::Type t;
  ASSERT_TRUE(reply(loop, 1, t));
  ASSERT_EQ(t, Event::kAccepted);
  const uint64_t c0 = loop.cycles();
  ASSERT_TRUE(waitCycles(loop, c0 + 2500 + 1250, &rec));  // 1 s move + 0.5 s hold
  {
    const Recorder::Window w = rec.lastSeconds(0.4);
    ASSERT_GT(w.records.size(), 900u);
    EXPECT_TRUE(w.contiguous) << w.gap;
    for (const auto& x : w.records)
    {
      EXPECT_EQ(x.faults, 0u) << faultNames(x.faults);
      EXPECT_TRUE(x.have_sensor);
      // stated: hold error < 8 mrad (driver-measured): the quiet hold's 4 mrad band + pot noise
      EXPECT_NEAR(x.q[0], 2.6, 8e-3);
      EXPECT_NEAR(x.q[1], 3.4, 8e-3);
    }
  }
  // E-stop in the middle of a second move, where the motors are driven: in the quiet hold the
  // command may round to zero counts, so an e-stop there would show nothing.
  Request back;
  back.type = Request::kMove;
  back.id = 4;
  back.target = { { 2.2, 3.0 } };
  back.duration = 1.0;
  ASSERT_TRUE(loop.request(back));
  ASSERT_TRUE(reply(loop, 4, t));
  ASSERT_EQ(t, Event::kAccepted);
  const uint64_t c_back = loop.cycles();
  ASSERT_TRUE(waitCycles(loop, c_back + 1000, &rec));  // 0.4 s into the 1 s move
  Request es;
  es.type = Request::kEstop;
  es.id = 2;
  ASSERT_TRUE(loop.request(es));
  ASSERT_TRUE(reply(loop, 2, t));
  const uint64_t c1 = loop.cycles();
  ASSERT_TRUE(waitCycles(loop, c1 + 250, &rec));
  const Recorder::Window w = rec.lastSeconds(1.0);
  std::size_t k = 0;
  for (std::size_t i = 1; i < w.records.size(); ++i)
    if ((w.records[i].faults & fault::kEstop) && !(w.records[i - 1].faults & fault::kEstop))
      k = i;
  ASSERT_GT(k, 250u);
  // driven before it: the last 0.1 s before the e-stop commanded some nonzero counts
  bool driven = false;
  for (std::size_t i = k - 250; i < k; ++i)
    driven |= (w.records[i].dac[0] | w.records[i].dac[1]) != 0;
  EXPECT_TRUE(driven);
  for (std::size_t i = k; i < w.records.size(); ++i)
  {
    EXPECT_EQ(w.records[i].dac[0], 0);
    EXPECT_EQ(w.records[i].dac[1], 0);
    EXPECT_TRUE(w.records[i].faults & fault::kEstop);
  }
  Request rs;
  rs.type = Request::kReset;
  rs.id = 3;
  ASSERT_TRUE(loop.request(rs));
  ASSERT_TRUE(reply(loop, 3, t));
  EXPECT_EQ(t, Event::kAccepted);
  loop.stop();
  runner.stop();
  EXPECT_EQ(ctl.faults(), 0u);
}
