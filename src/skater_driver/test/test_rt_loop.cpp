// The real-time loop thread against the simulator's box (skater_sim::Box + BoxRunner, lockstep:
// one answer per command) over skater_can's in-process loopback
// bus: lockstep runs contiguous cycles paced by the answers; e-stop requested from another
// thread reaches the very next command frame; a muted box latches missing frames; the
// real-time mode paces itself by the clock (counts cycles, records timing) with or without
// SCHED_FIFO (refusal is a flag + warning, not an error).
#include "skater_driver/recorder.h"
#include "skater_driver/rt_loop.h"

#include <gtest/gtest.h>
#include <skater_can/bus.h>
#include <skater_can/codec.h>
#include <skater_sim/box.h>
#include <skater_sim/box_runner.h>

#include <thread>

using namespace skater_driver;

namespace
{
struct LoopRig
{
  skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  ControllerParams params;
  std::unique_ptr<Controller> ctl;
  std::unique_ptr<skater_can::Bus> box_bus;
  std::unique_ptr<skater_sim::Box> box;
  std::unique_ptr<skater_sim::BoxRunner> runner;
  std::unique_ptr<RtLoop> loop;

  explicit LoopRig(bool lockstep, const std::string& name, bool gated = false)
  {
    params.clear_fault_cycles = 20;
    PotCalibration c;
    for (auto& m : c.arm)
    {
      m.gain = 5.93 / 4095;
      m.offset = 0.2;
    }
    params.motor.rotor_inertia = 0.0;  // the box runs the memo-ideal physics
    ctl.reset(new Controller(rig, params, c));
    skater_can::BusOptions drv;
    drv.rx_ids = skater_can::driverRxIds();
    skater_can::BusOptions bx;
    bx.rx_ids = skater_can::boxRxIds();
    box_bus = skater_can::openBus("loopback://" + name, bx);
    skater_sim::BoxConfig bc;  // noise-free pots on the nominal map
    bc.lockstep = true;        // one cycle and one answer per command, whatever the driver's clock
    box.reset(new skater_sim::Box(rig, skater_sim::memoIdealConfig(rig), bc));
    runner.reset(new skater_sim::BoxRunner(*box, *box_bus));
    LoopConfig lc;
    lc.lockstep = lockstep;
    lc.sched_fifo = false;
    lc.lock_memory = false;
    lc.lockstep_timeout = gated ? 5.0 : 0.02;
    lc.gated = gated;
    loop.reset(new RtLoop(*ctl, skater_can::openBus("loopback://" + name, drv), lc));
    runner->start();
  }
  ~LoopRig()
  {
    loop->stop();
    runner->stop();
  }
  /// The box stops answering (every sensor frame lost; heartbeats still come).
  void mute()
  {
    skater_sim::FaultSettings f;
    f.drop_tx = 1.0;
    runner->requestFaults(f);
  }
  bool waitReply(uint32_t id, Event& e, double timeout = 2.0)
  {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (std::chrono::steady_clock::now() < end)
    {
      while (loop->popEvent(e))
        if (e.id == id && (e.type == Event::kAccepted || e.type == Event::kRejected))
          return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
};
}  // namespace

TEST(RtLoop, GatedLockstepClockRunsOnlyForWorkAndGrants)
{
  // the clock stands still while nothing needs it (whatever the wall clock does), runs exactly
  // the cycles granted, one cycle per request handed in, and a move to its end
  LoopRig s(true, "rt_gated", true);
  s.loop->start();
  const auto until_idle = [&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!s.loop->idle() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return s.loop->cycles();
  };
  const uint64_t start = until_idle();
  EXPECT_EQ(start, uint64_t(s.params.clear_fault_cycles)) << "start-up: the fault clearing, then still";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(s.loop->cycles(), start) << "0.2 s of wall time is no simulated time";
  const uint64_t target = s.loop->grant(1000);
  EXPECT_EQ(target, start + 1000);
  while (!s.loop->reached(target))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(until_idle(), target) << "exactly the cycles granted";
  Event e;
  Request h;
  h.type = Request::kHold;
  h.id = 7;
  ASSERT_TRUE(s.loop->request(h));
  ASSERT_TRUE(s.waitReply(7, e));
  EXPECT_EQ(until_idle(), target + 1) << "one cycle for the request";
  Request m;
  m.type = Request::kMove;
  m.id = 8;
  m.target = { { 2.6, 3.4 } };
  m.duration = 0.5;
  ASSERT_TRUE(s.loop->request(m));
  ASSERT_TRUE(s.waitReply(8, e));
  ASSERT_EQ(e.type, Event::kAccepted);
  const uint64_t moved = until_idle();
  // the move's 0.5 s = 1250 cycles, timed from the cycle before the request's (last_ref_time_)
  EXPECT_EQ(moved, target + 1 + 1250) << "the move to its end, then still";
  EXPECT_EQ(s.ctl->mode(), Mode::kHold);
}

TEST(RtLoop, GatedSettleStopsAtTheFirstStillStepOrAfterItsMaximum)
{
  // the experiment's settle rule, evaluated by the loop at each step's last cycle: the clock
  // stands still again at a whole number of steps from the grant, and never between steps
  LoopRig s(true, "rt_settle", true);
  s.loop->start();
  const auto until_settled = [&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while ((s.loop->settling() || !s.loop->idle()) && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return s.loop->cycles();
  };
  const auto until_idle = [&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!s.loop->idle() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return s.loop->cycles();
  };
  const uint64_t c0 = until_idle();
  const uint64_t step = 125;
  const double step_s = step * 0.0004;
  // any |psi3'| is below 1e9 rad/s: still from the first step on; 0.12 s of still steps = 3 steps
  s.loop->grantUntilStill(step, step_s, 10.0, 1e9, 0.12);
  const uint64_t c1 = until_settled();
  EXPECT_EQ(c1, c0 + 3 * step) << "stopped at the third still step";
  EXPECT_TRUE(s.loop->settledStill());
  // nothing is below 0 rad/s: never still; the steps run while waited <= 0.3 s: 7 of them
  s.loop->grantUntilStill(step, step_s, 0.3, 0.0, 0.1);
  const uint64_t c2 = until_settled();
  EXPECT_EQ(c2, c1 + 7 * step) << "the maximum: 7 steps of 0.05 s (the 7th ends at 0.35 s > 0.3 s)";
  EXPECT_FALSE(s.loop->settledStill());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(s.loop->cycles(), c2) << "and then the clock stands still";
}

TEST(RtLoop, LockstepContiguousAndEstopInNextFrame)
{
  LoopRig s(true, "rt_lockstep");
  Recorder rec(100000, 300000);
  s.loop->start();
  auto drain = [&] {
    CycleRecord r;
    RawFrame f;
    while (s.loop->popRecord(r))
      rec.add(r);
    while (s.loop->popFrame(f))
      rec.addFrame(f);
  };
  while (s.loop->cycles() < 500)
  {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  Request h;
  h.type = Request::kHold;
  h.id = 1;
  ASSERT_TRUE(s.loop->request(h));
  Event e;
  ASSERT_TRUE(s.waitReply(1, e));
  EXPECT_EQ(e.type, Event::kAccepted);
  while (s.loop->cycles() < 2000)
  {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  Request es;
  es.type = Request::kEstop;
  es.id = 2;
  ASSERT_TRUE(s.loop->request(es));
  ASSERT_TRUE(s.waitReply(2, e));
  while (s.loop->cycles() < 3000)
  {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  s.loop->stop();
  drain();
  const Recorder::Window w = rec.lastSeconds(1e9);
  EXPECT_TRUE(w.contiguous) << w.gap;
  ASSERT_GE(w.records.size(), 3000u);
  // every cycle got its answer (lockstep), no fault before the e-stop
  std::size_t k_estop = 0;
  for (std::size_t i = 1; i < w.records.size(); ++i)
  {
    if (!k_estop && (w.records[i].faults & fault::kEstop))
      k_estop = i;
    if (!k_estop)
      EXPECT_EQ(w.records[i].faults, 0u) << "cycle " << w.records[i].cycle;
    if (!k_estop)
      EXPECT_TRUE(w.records[i].have_sensor) << "cycle " << w.records[i].cycle;
  }
  ASSERT_GT(k_estop, 0u);
  // the command sent in the latching cycle has the motors off; the one before had them on
  EXPECT_EQ(w.records[k_estop].dac[0], 0);
  EXPECT_EQ(w.records[k_estop].dac[1], 0);
  EXPECT_EQ(w.records[k_estop - 1].mode, Mode::kHold);
  // raw frames: the command frame sent in the latching cycle decodes with enable off, estop on
  bool found = false;
  for (const RawFrame& f : w.frames)
  {
    skater_can::CommandFrame c;
    if (f.tx && f.cycle == w.records[k_estop].cycle && skater_can::decode(f.frame, c).ok())
    {
      found = true;
      EXPECT_EQ(c.seq, w.records[k_estop].seq_sent);
      EXPECT_FALSE(c.enable);
      EXPECT_TRUE(c.estop);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_GT(s.loop->timing().cycles.load(), 2999u);
}

TEST(RtLoop, MutedBoxLatchesMissingFrames)
{
  LoopRig s(true, "rt_mute");
  s.loop->start();
  while (s.loop->cycles() < 100)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  s.mute();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!(s.ctl->faults() & fault::kMissingFrames) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  s.loop->stop();
  EXPECT_TRUE(s.ctl->faults() & fault::kMissingFrames);
}

TEST(RtLoop, RealTimeModePacesByTheClock)
{
  LoopRig s(false, "rt_clock");
  s.loop->start();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  s.loop->stop();
  const uint64_t n = s.loop->cycles();
  // 0.4 s at 2500 Hz = 1000 deadlines: cycles plus skipped deadlines account for all of them
  const uint64_t accounted = n + s.loop->timing().skipped.load();
  EXPECT_GT(accounted, 800u);
  EXPECT_LT(accounted, 1200u);
  EXPECT_EQ(s.loop->timing().wake_latency.snapshot().count, n);
  EXPECT_FALSE(s.loop->rtGranted());  // not requested here
}

// ------------------------------------------------------------------ start-up scheduling check
namespace
{
/// 2500 synthetic wake-up latencies: `base_us` each, with `outliers` of `outlier_us` among them.
SchedulingInput samples(double base_us, int outliers = 0, double outlier_us = 0.0)
{
  SchedulingInput in;
  in.fifo_granted = true;
  in.period = 400e-6;
  in.max_missed_frames = 5;
  for (int i = 0; i < 2500; ++i)
    in.wake_latency_ns.push_back(static_cast<int64_t>((i < outliers ? outlier_us : base_us + i % 7) * 1e3));
  return in;
}
}  // namespace

TEST(SchedulingCheck, FifoAndShortWakeUpsCanHoldTheLoop)
{
  const SchedulingReport r = assessScheduling(samples(20.0, 3, 500.0));
  EXPECT_TRUE(r.ready);
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.cycles, 2500u);
  EXPECT_DOUBLE_EQ(r.tolerated_us, 2000.0);
  EXPECT_DOUBLE_EQ(r.max_us, 500.0);
  EXPECT_NEAR(r.late_pct, 0.12, 1e-9);  // 3 of 2500 over one period
  EXPECT_NE(r.text.find("can hold 2500 Hz"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("SCHED_FIFO 80 granted"), std::string::npos) << r.text;
}

TEST(SchedulingCheck, RefusedFifoNamesTheRightsThatGrantIt)
{
  SchedulingInput in = samples(20.0);
  in.fifo_granted = false;
  const SchedulingReport r = assessScheduling(in);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text.find("SCHED_FIFO was refused"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("limits.d"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("setcap cap_sys_nice"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("clock:=lockstep"), std::string::npos) << r.text;
  EXPECT_EQ(r.text.find("~cpu"), std::string::npos) << "the latencies were fine: " << r.text;

  in.fifo_requested = false;
  EXPECT_NE(assessScheduling(in).text.find("~sched_fifo true"), std::string::npos);
}

TEST(SchedulingCheck, OneWakeUpLateByTheWatchdogsToleranceIsEnough)
{
  // FIFO granted, p99 tiny, but one wake-up of 2.0 ms = 5 x 400 us: the box's watchdog would trip
  const SchedulingReport r = assessScheduling(samples(20.0, 1, 2000.0));
  EXPECT_FALSE(r.ok);
  EXPECT_LT(r.p99_us, 100.0);
  EXPECT_NE(r.text.find("a wake-up 2000 us late"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("~cpu"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("safety/max_missed_frames"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("clock:=lockstep"), std::string::npos) << r.text;
  // just under the tolerance: fine
  EXPECT_TRUE(assessScheduling(samples(20.0, 1, 1999.0)).ok);
}

TEST(SchedulingCheck, P99OverTheToleranceAndTheToleranceScalesWithMaxMissedFrames)
{
  SchedulingInput in = samples(30.0, 100, 3000.0);  // 4 % of the wake-ups 3 ms late
  SchedulingReport r = assessScheduling(in);
  EXPECT_FALSE(r.ok);
  EXPECT_DOUBLE_EQ(r.p99_us, 3000.0);
  EXPECT_NE(r.text.find("the p99 wake-up 3000 us late"), std::string::npos) << r.text;
  in.max_missed_frames = 10;  // 4 ms tolerated
  r = assessScheduling(in);
  EXPECT_TRUE(r.ok) << r.text;
  EXPECT_DOUBLE_EQ(r.tolerated_us, 4000.0);
  in.cpu = 1;
  in.max_missed_frames = 5;
  EXPECT_NE(assessScheduling(in).text.find("keep other work off cpu 1"), std::string::npos);
}

TEST(SchedulingCheck, AKernelThatDoesNotPreemptItselfCannotHoldTheLoop)
{
  // the first second was fine, but a preempt=none kernel stalls the loop now and then (the soaks
  // of doc/driver.md: every check said "can hold" and every soak faulted)
  SchedulingInput in = samples(20.0, 3, 500.0);
  in.kernel_preemption = "none";
  const SchedulingReport r = assessScheduling(in);
  EXPECT_FALSE(r.ok) << r.text;
  EXPECT_NE(r.text.find("does not preempt its own code (preemption none)"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("preempt=full"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("clock:=lockstep"), std::string::npos) << r.text;
  in.kernel_preemption = "full";
  EXPECT_TRUE(assessScheduling(in).ok);
  EXPECT_NE(assessScheduling(in).text.find("kernel preemption full"), std::string::npos);
  in.kernel_preemption = "";
  EXPECT_TRUE(assessScheduling(in).ok) << "unknown is not held against it";
}

TEST(SchedulingCheck, KernelPreemptionFromUnameCmdlineDebugfsAndConfig)
{
  const std::string dyn = "#1 SMP PREEMPT_DYNAMIC Debian 6.1 ";
  EXPECT_EQ(kernelPreemption(dyn, "quiet", "", "CONFIG_PREEMPT_NONE=y\nCONFIG_PREEMPT_DYNAMIC=y\n"), "none");
  EXPECT_EQ(kernelPreemption(dyn, "quiet preempt=full ro", "", "CONFIG_PREEMPT_NONE=y\n"), "full") << "the boot option "
                                                                                                      "overrides the "
                                                                                                      "build default";
  EXPECT_EQ(kernelPreemption(dyn, "preempt=full", "none voluntary (full) lazy\n", ""), "full");
  EXPECT_EQ(kernelPreemption(dyn, "", "(none) voluntary full\n", ""), "none") << "debugfs: what runs now";
  EXPECT_EQ(kernelPreemption(dyn, "nopreempt=full", "", ""), "") << "not the option preempt=";
  EXPECT_EQ(kernelPreemption(dyn, "", "", ""), "") << "dynamic, build default unreadable";
  EXPECT_EQ(kernelPreemption("#1 SMP PREEMPT_RT Debian ", "", "", ""), "rt");
  EXPECT_EQ(kernelPreemption("#1 SMP PREEMPT Debian ", "", "", ""), "full");
  EXPECT_EQ(kernelPreemption("#1 SMP Debian ", "", "", "# CONFIG_PREEMPT is not set\nCONFIG_PREEMPT_VOLUNTARY=y\n"),
            "voluntary");
}

TEST(SchedulingCheck, LockstepNeedsNoRealTimeScheduling)
{
  SchedulingInput in;
  in.lockstep = true;
  in.fifo_granted = false;
  const SchedulingReport r = assessScheduling(in);
  EXPECT_TRUE(r.ready);
  EXPECT_TRUE(r.ok);
  EXPECT_NE(r.text.find("lockstep"), std::string::npos);
}

TEST(SchedulingCheck, TheLoopReportsOnceItsFirstCyclesHaveRun)
{
  // the real-time loop keeps the first startup_check seconds of wake-ups (1 s by default); the
  // verdict depends on this machine, only its presence is checked
  LoopRig s(false, "rt_sched_check");
  EXPECT_FALSE(s.loop->schedulingReport().ready);
  s.loop->start();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!s.loop->schedulingReport().ready && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const SchedulingReport r = s.loop->schedulingReport();
  s.loop->stop();
  ASSERT_TRUE(r.ready);
  EXPECT_EQ(r.cycles, 2500u);  // 1 s at 2500 Hz (the default startup_check)
  EXPECT_FALSE(r.ok) << "SCHED_FIFO is not requested here";
  EXPECT_NE(r.text.find("~sched_fifo true"), std::string::npos) << r.text;
}
